cyclo_test(hhc_tests
  SOURCES api_test.cc budget_test.cc campaign_simulation_test.cc controller_test.cc derivative_test.cc ift_test.cc
    linear_test.cc rotor_optimise_test.cc stall_derivative_test.cc sweep_test.cc table_optimise_test.cc
    known_sensitivity_test.cc
  LIBS cyclo::hhc cyclo::api)

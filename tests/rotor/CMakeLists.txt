cyclo_test(rotor_tests
  SOURCES kinematics_test.cc indicial_test.cc model_test.cc jet_test.cc registry_test.cc
  LIBS cyclo::rotor)
cyclo_test(rotor_loads_tests
  SOURCES blade_mass_test.cc inertial_loads_test.cc inertial_wiring_test.cc pin_loads_test.cc dmst_test.cc dmst_wiring_test.cc
  LIBS cyclo::rotor)

# Aerofoil tables and dynamic stall (MODEL 11.1, 11.2). Golden data: tests/data/ua/ (OpenFAST v4.0.5's
# UnsteadyAero driver, see its README.md).
cyclo_test(rotor_stall_tests
  SOURCES aerofoil_test.cc separation_test.cc dynamic_stall_test.cc table_model_test.cc
  LIBS cyclo::rotor)
target_compile_definitions(rotor_stall_tests PRIVATE CYCLO_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")

cyclo_test(vortex_tests
  SOURCES vortex_summation_test.cc vortex_plate_test.cc vortex_rotor_test.cc vortex_model_test.cc
  LIBS cyclo::vortex)

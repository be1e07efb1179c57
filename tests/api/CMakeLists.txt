cyclo_test(api_tests
  SOURCES performance_codec_test.cc cli_test.cc rig_codec_test.cc robustness_test.cc simulation_codec_test.cc
          aerofoil_codec_test.cc aerofoil_response_test.cc chunked_sweep_test.cc mass_moment_test.cc
          vortex_api_test.cc
  LIBS cyclo::api)
# The examples the CLI tests run (examples/simulations) and the test data (tests/data).
target_compile_definitions(api_tests PRIVATE CYCLO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             CYCLO_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")

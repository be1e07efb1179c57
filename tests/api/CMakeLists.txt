cyclo_test(api_tests
  SOURCES performance_codec_test.cc cli_test.cc rig_codec_test.cc robustness_test.cc simulation_codec_test.cc
  LIBS cyclo::api)
# The examples the CLI tests run (examples/simulations).
target_compile_definitions(api_tests PRIVATE CYCLO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

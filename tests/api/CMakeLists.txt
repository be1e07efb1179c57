cyclo_test(api_tests
  SOURCES performance_codec_test.cc cli_test.cc rig_codec_test.cc robustness_test.cc aerofoil_codec_test.cc
  LIBS cyclo::api)

cyclo_test(camgen_tests
  SOURCES centreline_test.cc cam_test.cc export_test.cc threemf_test.cc
  LIBS cyclo::camgen cyclo::lib3mf nlohmann_json::nlohmann_json)
cyclo_test(cam_api_tests
  SOURCES cam_api_test.cc
  LIBS cyclo::api cyclo::lib3mf)
cyclo_test(camgen_contact_tests
  SOURCES cam_loads_test.cc contact_test.cc
  LIBS cyclo::camgen)

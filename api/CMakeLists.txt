add_library(cyclo_api
  src/aerofoil.cc
  src/aerofoil_response.cc
  src/cam.cc
  src/campaign.cc
  src/harmonics.cc
  src/hhc.cc
  src/operations.cc
  src/performance.cc
  src/problem.cc
  src/reader.cc
  src/rig.cc
  src/simulation.cc
  src/campaign_controller.cc
  src/chunked.cc
)
add_library(cyclo::api ALIAS cyclo_api)
target_include_directories(cyclo_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_api PUBLIC cyclo::rotor cyclo::hhc cyclo::rig nlohmann_json::nlohmann_json)
# The cam operation's header exposes camgen's option and check structs.
target_link_libraries(cyclo_api PUBLIC cyclo::camgen)
# SHA-256 of a cam's request (written into its 3MF).
find_package(OpenSSL REQUIRED)
target_link_libraries(cyclo_api PRIVATE OpenSSL::Crypto)

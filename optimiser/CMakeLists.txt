add_library(cyclo_optimiser
  src/indicial.cc
  src/kinematics.cc
  src/model.cc
)
add_library(cyclo::optimiser ALIAS cyclo_optimiser)
target_include_directories(cyclo_optimiser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_optimiser PUBLIC Eigen3::Eigen)

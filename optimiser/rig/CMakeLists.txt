# Rig data: reduction of force-torque records, transfer-function calibration, identification of the
# sensitivity matrix from perturbation runs. It needs no rotor model: plain records in, numbers out.
add_library(cyclo_rig
  src/calibration.cc
  src/identification.cc
  src/reduction.cc
)
add_library(cyclo::rig ALIAS cyclo_rig)
# cyclo/rotor/validation.h (header-only: the options name their fields as the rotor's do) from the rotor's headers.
target_include_directories(cyclo_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/optimiser/rotor/include)
# Boost.Math (header-only, libboost-dev): Student's t quantile of the mass-moment fit's confidence.
find_package(Boost REQUIRED)
target_link_libraries(cyclo_rig PUBLIC Eigen3::Eigen PRIVATE Boost::headers)

# The rotor model: pitch kinematics, the blade-element revolution in stages (kinematics, inflow,
# aerodynamics, loads), the model registry and the built-in models. Eigen only (the dual numbers).
# A new built-in model is one file under src/aerodynamics/, src/inflow/ or src/loads/, listed here,
# and one line in src/builtin_models.h.
# The default aerofoil tables (data/*.csv) are compiled in, so the library needs no files beside it at run
# time; cmake/embed_strings.cmake writes one std::string_view per file.
set(CYCLO_ROTOR_DATA
  naca0018_re010000=${CMAKE_CURRENT_SOURCE_DIR}/data/naca0018_re010000.csv
  naca0018_re020000=${CMAKE_CURRENT_SOURCE_DIR}/data/naca0018_re020000.csv
  naca0018_re040000=${CMAKE_CURRENT_SOURCE_DIR}/data/naca0018_re040000.csv
  naca0018_re080000=${CMAKE_CURRENT_SOURCE_DIR}/data/naca0018_re080000.csv
  naca0018_re160000=${CMAKE_CURRENT_SOURCE_DIR}/data/naca0018_re160000.csv
)
set(rotor_data_files)
foreach(pair IN LISTS CYCLO_ROTOR_DATA)
  string(REGEX REPLACE "^[^=]*=" "" f "${pair}")
  list(APPEND rotor_data_files "${f}")
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/rotor_data.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rotor_data.cc -DNAMESPACE=cyclo::rotor::data
          "-DINPUTS=${CYCLO_ROTOR_DATA}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_strings.cmake
  DEPENDS ${rotor_data_files} ${PROJECT_SOURCE_DIR}/cmake/embed_strings.cmake
  COMMENT "Embedding the default aerofoil tables"
  VERBATIM
)

add_library(cyclo_rotor
  ${CMAKE_CURRENT_BINARY_DIR}/rotor_data.cc
  src/aerofoil.cc
  src/aerofoil_io.cc
  src/blade_element.cc
  src/blade_mass.cc
  src/default_aerofoil.cc
  src/dmst.cc
  src/dynamic_stall.cc
  src/end_plates.cc
  src/flow.cc
  src/fourier.cc
  src/indicial.cc
  src/inertial_loads.cc
  src/inflow.cc
  src/kinematics.cc
  src/loads.cc
  src/model.cc
  src/options.cc
  src/pin_loads.cc
  src/registry.cc
  src/separation.cc
  src/vibration.cc
  # built-in models (src/builtin_models.h)
  src/aerodynamics/attached.cc
  src/aerodynamics/dynamic_stall.cc
  src/aerodynamics/quasi_steady_table.cc
  src/aerodynamics/vortex.cc
  src/inflow/dmst.cc
  src/inflow/none.cc
  src/inflow/uniform.cc
  src/loads/inertial.cc
  # the discrete-vortex rotor (issue 17): LDVM blades in one 2D vortex field, a tree code for the
  # vortex interactions (a small worker pool of std::threads), flow pictures
  src/vortex/ldvm.cc
  src/vortex/rotor.cc
  src/vortex/summation.cc
  src/vortex/svg.cc
)
add_library(cyclo::rotor ALIAS cyclo_rotor)
target_include_directories(cyclo_rotor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(cyclo_rotor PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)
# The vortex sums call sqrt only on non-negative arguments: without errno, and with the reductions
# marked `omp simd` (-fopenmp-simd: the pragma only, no OpenMP run time), they vectorise.
set_source_files_properties(src/vortex/ldvm.cc src/vortex/rotor.cc src/vortex/summation.cc src/vortex/svg.cc
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fopenmp-simd")

# The discrete-vortex rotor is part of cyclo_rotor since it is the aerodynamics model "vortex" (a
# built-in model's registration lives in the library); cyclo::vortex names it for its own tests.
add_library(cyclo_vortex INTERFACE)
add_library(cyclo::vortex ALIAS cyclo_vortex)
target_link_libraries(cyclo_vortex INTERFACE cyclo::rotor)

# Benchmarks (Google Benchmark). Not tests: run them by hand, figures go in the README.
find_package(benchmark REQUIRED)

function(cyclo_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cyclo::api benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

cyclo_benchmark(cyclo-bench bench_model.cc)
cyclo_benchmark(cyclo-bench-cam bench_cam.cc)
target_link_libraries(cyclo-bench-cam PRIVATE cyclo::camgen)
cyclo_benchmark(cyclo-bench-hhc bench_hhc.cc)
cyclo_benchmark(cyclo-bench-rig bench_rig.cc)
cyclo_benchmark(cyclo-bench-loads bench_loads.cc)

# How many cams: Monte Carlo of simulated HHC campaigns (a program, not a benchmark; figures in the README).
add_executable(cyclo-campaign-mc campaign_monte_carlo.cc)
target_link_libraries(cyclo-campaign-mc PRIVATE cyclo::hhc)
set_target_properties(cyclo-campaign-mc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The dynamic-stall section model on its own (core only, no api layer).
add_executable(cyclo-bench-stall bench_dynamic_stall.cc)
target_link_libraries(cyclo-bench-stall PRIVATE cyclo::rotor benchmark::benchmark)
set_target_properties(cyclo-bench-stall PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
cyclo_benchmark(cyclo-bench-vortex bench_vortex.cc)
target_link_libraries(cyclo-bench-vortex PRIVATE cyclo::vortex)
# The vortex rotor at chosen settings (a program: the README's cost and periodicity figures).
add_executable(cyclo-vortex-study vortex_study.cc)
target_link_libraries(cyclo-vortex-study PRIVATE cyclo::vortex)
set_target_properties(cyclo-vortex-study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

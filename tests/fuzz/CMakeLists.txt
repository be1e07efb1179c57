# libFuzzer targets (issue 10). Read twice:
#  - in the test build (GCC, `make test`), it declares a nested build of the same sources with clang and
#    CYCLO_FUZZ=ON in <build>/fuzz, built by the ctest fixture fuzz.build (not by `make`/`make run`), and
#    registers each target with ctest: its regression inputs once each, then a bounded run (fixed seed, a
#    time cap) from its seed corpus; any crash, sanitizer report, leak or uncaught exception fails the test.
#  - in that nested build (CYCLO_FUZZ), it defines the targets, every library instrumented for coverage
#    with address and undefined-behaviour sanitizers.
#
# A new target is one source file beside these and one line below:
#   cyclo_fuzzer(NAME fuzz_x SOURCES x.cc LIBS cyclo::api)   (+ seeds in corpus/fuzz_x/, optional regressions/fuzz_x/)
set(CYCLO_FUZZ_SECONDS 25 CACHE STRING "Seconds each fuzz target runs in the test suite")
set(CYCLO_FUZZ_RUNS 300000 CACHE STRING "Most inputs each fuzz target tries in the test suite (with a fixed seed)")

if(CYCLO_FUZZ)
  add_custom_target(cyclo_fuzzers)
  function(cyclo_fuzzer)
    cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
    add_executable(${F_NAME} ${F_SOURCES})
    target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
    target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
    add_dependencies(cyclo_fuzzers ${F_NAME})
  endfunction()
else()
  find_program(CYCLO_CLANGXX NAMES clang++ clang++-14)
  if(NOT CYCLO_CLANGXX)
    message(FATAL_ERROR "the fuzz tests need clang++ with libFuzzer (docker/install-deps.sh installs clang and libclang-rt-dev)")
  endif()
  include(ExternalProject)
  if(CMAKE_GENERATOR MATCHES "Make")
    set(fuzz_build $(MAKE) cyclo_fuzzers)  # shares the outer build's job slots
  else()
    set(fuzz_build ${CMAKE_COMMAND} --build <BINARY_DIR> --target cyclo_fuzzers)
  endif()
  ExternalProject_Add(cyclo_fuzz_build
    SOURCE_DIR ${CMAKE_SOURCE_DIR}
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CYCLO_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCYCLO_FUZZ=ON
               -DCYCLO_BUILD_TESTS=OFF -DCYCLO_BUILD_BENCHMARKS=OFF
    BUILD_COMMAND ${fuzz_build}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    EXCLUDE_FROM_ALL ON)
  include(ProcessorCount)
  ProcessorCount(cores)
  if(cores EQUAL 0)
    set(cores 2)
  endif()
  add_test(NAME fuzz.build
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target cyclo_fuzz_build --parallel ${cores})
  set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP fuzz_targets TIMEOUT 3600)
  function(cyclo_fuzzer)
    cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
    set(bin ${CMAKE_BINARY_DIR}/fuzz/bin/${F_NAME})
    set(dir ${CMAKE_CURRENT_SOURCE_DIR})
    # Each test has its own work directory (run.sh empties it first): ctest -j runs a target's two tests at once.
    if(EXISTS ${dir}/regressions/${F_NAME})
      add_test(NAME fuzz.${F_NAME}.regressions
               COMMAND ${dir}/run.sh regressions ${bin} ${dir}/regressions/${F_NAME} ${CMAKE_BINARY_DIR}/fuzz/work/${F_NAME}.regressions)
      set_tests_properties(fuzz.${F_NAME}.regressions PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED fuzz_targets)
    endif()
    add_test(NAME fuzz.${F_NAME}
             COMMAND ${dir}/run.sh explore ${bin} ${dir}/corpus/${F_NAME} ${CMAKE_BINARY_DIR}/fuzz/work/${F_NAME}
                     ${CYCLO_FUZZ_SECONDS} ${CYCLO_FUZZ_RUNS})
    set_tests_properties(fuzz.${F_NAME} PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED fuzz_targets)
  endfunction()
endif()

cyclo_fuzzer(NAME fuzz_json_requests SOURCES json_requests.cc LIBS cyclo::api)
cyclo_fuzzer(NAME fuzz_rig_record SOURCES rig_record.cc LIBS cyclo::api)
cyclo_fuzzer(NAME fuzz_aerofoil_tables SOURCES aerofoil_tables.cc LIBS cyclo::rotor)

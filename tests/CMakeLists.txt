find_package(GTest REQUIRED)
include(GoogleTest)

# cyclo_test(NAME SOURCES... LIBS ...): one gtest executable registered with ctest.
function(cyclo_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # One variable only: gtest_discover_tests splits a ;-list of ENVIRONMENT entries into separate arguments, so a
  # second one never reached the tests. Tests that read source files get the source directory as a compile
  # definition (CYCLO_SOURCE_DIR) instead.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin")
endfunction()

# One folder per area; each adds its tests with cyclo_test().
foreach(area rotor api rig hhc camgen service container)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(CYCLO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(CYCLO_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# The throw-away PostgreSQL cluster (tests/pg/cluster.sh, started and stopped by the ctest fixture pg_cluster
# in tests/pg): a test that needs it has FIXTURES_REQUIRED pg_cluster and reads the cluster's URI from the file
# named by the environment variable CYCLO_TEST_PG_URI_FILE.
set(CYCLO_TEST_PG_DIR ${CMAKE_BINARY_DIR}/pg-cluster)
set(CYCLO_TEST_PG_URI_FILE ${CYCLO_TEST_PG_DIR}/uri)

# cyclo_test(NAME [PG] SOURCES... LIBS ...): one gtest executable registered with ctest; PG: its tests use the
# PostgreSQL cluster.
function(cyclo_test name)
  cmake_parse_arguments(T "PG" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # One variable only: gtest_discover_tests splits a ;-list of ENVIRONMENT entries into separate arguments, so a
  # second one never reached the tests. Tests that read source files get the source directory as a compile
  # definition (CYCLO_SOURCE_DIR) instead; the cluster's URI file comes as an ENVIRONMENT_MODIFICATION.
  set(pg_props)
  if(T_PG)
    set(pg_props FIXTURES_REQUIRED pg_cluster ENVIRONMENT_MODIFICATION "CYCLO_TEST_PG_URI_FILE=set:${CYCLO_TEST_PG_URI_FILE}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin" ${pg_props})
endfunction()

# One folder per area; each adds its tests with cyclo_test().
foreach(area rotor api rig hhc camgen pg service container)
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

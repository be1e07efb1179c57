# HTTP service tests: unit tests (gtest), and Node's test runner against the built cyclo-service (see tests/service/*.test.mjs).
# The npm packages (ajv, ajv-formats, @redocly/cli, playwright-core, yaml) come from package-lock.json,
# installed by setup.sh as a CTest fixture; the browser is Debian's chromium (docker/install-deps.sh).
find_package(SQLite3 REQUIRED)
cyclo_test(service_tests SOURCES service_test.cc LIBS cyclo::service SQLite::SQLite3)
# The store's contract against both backends (PostgreSQL on the tests' cluster, tests/pg).
cyclo_test(store_contract_tests PG SOURCES store_contract_test.cc LIBS cyclo::service SQLite::SQLite3 Threads::Threads)

find_program(NODE node REQUIRED)
find_program(NPM npm REQUIRED)

set(svc_env "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin;CYCLO_SOURCE=${CMAKE_SOURCE_DIR}")

add_test(NAME service.npm_setup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/setup.sh)
set_tests_properties(service.npm_setup PROPERTIES FIXTURES_SETUP service_npm TIMEOUT 600)

add_test(NAME service.lint_openapi
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/@redocly/cli/bin/cli.js lint
          ${CMAKE_SOURCE_DIR}/api/openapi.yaml --config ${CMAKE_CURRENT_SOURCE_DIR}/redocly.yaml)
set_tests_properties(service.lint_openapi PROPERTIES FIXTURES_REQUIRED service_npm TIMEOUT 300
                     ENVIRONMENT "REDOCLY_TELEMETRY=off;REDOCLY_SUPPRESS_UPDATE_NOTICE=true")

# One ctest entry per file; each starts its own servers on free loopback ports.
foreach(name contract errors persistence auth concurrency browser docker campaign examples robustness limits fuzz)
  add_test(NAME service.${name}
    COMMAND ${NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.mjs
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(service.${name} PROPERTIES FIXTURES_REQUIRED service_npm TIMEOUT 600
                       ENVIRONMENT "${svc_env}")
endforeach()
# The suites that exercise the store, once more with every service on PostgreSQL (a database per data directory
# on the tests' cluster: tests/service/lib/harness.mjs, tests/pg).
foreach(name contract persistence campaign errors limits replicas)
  add_test(NAME service.pg.${name}
    COMMAND ${NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.mjs
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(service.pg.${name} PROPERTIES FIXTURES_REQUIRED "service_npm;pg_cluster" TIMEOUT 600
                       ENVIRONMENT "${svc_env};CYCLO_TEST_STORE=postgresql;CYCLO_TEST_PG_URI_FILE=${CYCLO_TEST_PG_URI_FILE}")
endforeach()
set_tests_properties(service.pg.persistence service.pg.limits PROPERTIES RUN_SERIAL TRUE)
# Two replicas and a killed one: sweeps of seconds that must not share the cores with other tests.
set_tests_properties(service.pg.replicas PROPERTIES RUN_SERIAL TRUE)
# The browser suite drives both pages at two widths: give it longer than the others.
set_tests_properties(service.browser PROPERTIES TIMEOUT 1500)
# Timing-sensitive ones do not share the two cores with other tests.
set_tests_properties(service.concurrency service.persistence service.browser service.limits PROPERTIES RUN_SERIAL TRUE)
# The HTTP fuzz run stops itself after 4000 requests or 50 s (tests/service/fuzz.test.mjs).
set_tests_properties(service.fuzz PROPERTIES TIMEOUT 180)

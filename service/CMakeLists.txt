# Command-line front end (the HTTP service joins it here).
add_executable(cyclo
  cli/commands.cc
  cli/main.cc
)
target_link_libraries(cyclo PRIVATE cyclo::api)

# HTTP service: library cyclo_service (routing, store, jobs, auth, metrics) and the cyclo-service binary.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)

# The contract, the two pages, their style sheet and their ES modules are compiled in, so the binary needs no
# files beside it; each "url=file" is served at url (service/src/server.cc, one route per entry).
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(CYCLO_SERVICE_ASSETS
  /openapi.yaml=${PROJECT_SOURCE_DIR}/api/openapi.yaml
  /=${web}/index.html
  /campaigns=${web}/campaigns.html
  /style.css=${web}/style.css
  /common.js=${web}/common.js
  /app.js=${web}/app.js
  /campaigns.js=${web}/campaigns.js
  /calibrations.js=${web}/calibrations.js
  /lib/api.js=${web}/lib/api.js
  /lib/charts.js=${web}/lib/charts.js
  /lib/contract.js=${web}/lib/contract.js
  /lib/csv.js=${web}/lib/csv.js
  /lib/files.js=${web}/lib/files.js
  /lib/format.js=${web}/lib/format.js
  /lib/forms.js=${web}/lib/forms.js
  /lib/stl.js=${web}/lib/stl.js
  /lib/view3d.js=${web}/lib/view3d.js
  /lib/yaml.js=${web}/lib/yaml.js
)
set(asset_files)
foreach(pair IN LISTS CYCLO_SERVICE_ASSETS)
  string(REGEX REPLACE "^[^=]*=" "" f "${pair}")
  list(APPEND asset_files "${f}")
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets.cc -DNAMESPACE=cyclo::service::assets
          "-DINPUTS=${CYCLO_SERVICE_ASSETS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the OpenAPI contract and the web pages"
  VERBATIM
)

# PostgreSQL client layer (libpq): the PostgreSQL store and job queue link it.
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_library(cyclo_pg src/pg.cc)
add_library(cyclo::pg ALIAS cyclo_pg)
target_include_directories(cyclo_pg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_pg PRIVATE PkgConfig::LIBPQ)

add_library(cyclo_service
  ${CMAKE_CURRENT_BINARY_DIR}/assets.cc
  src/auth.cc
  src/config.cc
  src/connections.cc
  src/http.cc
  src/ids.cc
  src/job_plan.cc
  src/jobs.cc
  src/metrics.cc
  src/open_store.cc
  src/pg_queue.cc
  src/pg_store.cc
  src/router.cc
  src/routes/aerofoils.cc
  src/routes/calibrations.cc
  src/routes/campaigns.cc
  src/routes/cams.cc
  src/routes/jobs.cc
  src/routes/model.cc
  src/server.cc
  src/sqlite_store.cc
)
add_library(cyclo::service ALIAS cyclo_service)
target_include_directories(cyclo_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_service
  PUBLIC cyclo::api cyclo::pg
  PRIVATE PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads
)

add_executable(cyclo-service main.cc)
target_link_libraries(cyclo-service PRIVATE cyclo::service)

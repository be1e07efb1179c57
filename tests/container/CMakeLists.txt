# The container test: builds docker/Dockerfile on a debian:12 base made from Debian's packages and runs
# cyclo-service from the image (image_test.sh says how, and what it caches under /var/cache/cyclo-container).
# It exits 77, a skip, only where buildah cannot be installed or neither root nor sudo is available.
# COST puts it first, so the rest of the suite runs beside its image build.
add_test(NAME container.image COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/image_test.sh ${CMAKE_SOURCE_DIR})
# It then runs the contract suites with Debian 12's nodejs inside a container from the image (their npm
# packages from the service tests' setup fixture).
set_tests_properties(container.image PROPERTIES TIMEOUT 3600 SKIP_RETURN_CODE 77 COST 10000 FIXTURES_REQUIRED service_npm
                     ENVIRONMENT "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin")

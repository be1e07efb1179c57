# The container test: builds docker/Dockerfile on a debian:12 base made from Debian's packages and runs
# cyclo-service from the image (image_test.sh says how, and what it caches under /var/cache/cyclo-container).
# It exits 77, a skip, only where buildah cannot be installed or neither root nor sudo is available.
# COST puts it first, so the rest of the suite runs beside its image build.
add_test(NAME container.image COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/image_test.sh ${CMAKE_SOURCE_DIR})
# It then runs the contract suites with Debian 12's nodejs inside a container from the image (their npm
# packages from the service tests' setup fixture).
set_tests_properties(container.image PROPERTIES TIMEOUT 3600 SKIP_RETURN_CODE 77 COST 10000 FIXTURES_REQUIRED service_npm
                     ENVIRONMENT "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin")

# The deployment files without a container runtime: docker/compose.yaml (a compose implementation's own check
# where one is installed, and a structural check), the Kubernetes manifests in docker/k8s/ and the README's
# "Scaling" section (deploy_test.py says what is checked).
find_program(PYTHON3 python3 REQUIRED)
add_test(NAME container.deploy COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(container.deploy PROPERTIES TIMEOUT 120 ENVIRONMENT "CYCLO_BIN=${CMAKE_BINARY_DIR}/bin")

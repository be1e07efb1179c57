#!/usr/bin/env bash
# Installs the Debian 12 packages cyclo needs, and only those missing. The one dependency list of the project:
# the Makefile, .ci/run and docker/Dockerfile all call it, so they build the same way.
#   docker/install-deps.sh               everything `make run` and `make test` need (build + test): the default
#   docker/install-deps.sh image-build   what compiling the two shipped binaries needs (the image's build stage:
#                                        no test tools, no browser, no Node.js, no load generator)
#   docker/install-deps.sh runtime       the shared libraries the binaries load, and curl (the image's runtime stage)
#   docker/install-deps.sh postgres-image  PostgreSQL's server (docker/postgres/Dockerfile, compose profile scaled)
#   docker/install-deps.sh lb-image      nginx and curl (docker/lb/Dockerfile, the load balancer of that profile)
# The README's dependency table says why each package is here; keep the two in step.
set -euo pipefail

# Compiling cyclo and cyclo-service.
image_build_pkgs=(
  build-essential cmake pkg-config
  libeigen3-dev            # dense linear algebra, SVD for the Moore-Penrose step
  coinor-libipopt-dev      # nonlinear HHC optimisation (interior point)
  liblapack-dev libblas-dev  # on Ipopt's pkg-config link line (-llapack -lblas); its -dev package does not pull them
  libnlopt-cxx-dev         # derivative-free, gradient and global HHC alternatives
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev  # exact-predicate cam geometry and mesh checks
  libcpp-httplib-dev       # HTTP server
  nlohmann-json3-dev       # JSON codec shared by the CLI and the service
  libdxflib-dev            # DXF R2000 writer for the cam drawing
  lib3mf-dev               # 3MF writer for the cam part (what SLS print preparation reads natively, with units)
  libssl-dev               # SHA-256 of a cam's request, written into its 3MF (also under cpp-httplib)
  libsqlite3-dev           # embedded persistence
  libpq-dev                # PostgreSQL client library (libpq): the shared store and job queue of several replicas
  ccache                   # compiler cache the container test hands the image build (tests/container)
)
# What `make test` needs beyond that (Node.js and npm are checked below).
test_pkgs=(
  libgtest-dev libgmock-dev googletest  # unit tests
  clang libclang-rt-dev    # libFuzzer and the sanitizer runtimes: the fuzz targets (tests/fuzz)
  libbenchmark-dev         # benchmarks
  admesh python3-ezdxf     # independent STL and DXF readers used by the tests
  chromium                 # the web form's browser test (driven by playwright-core)
  wrk                      # HTTP load benchmark (tests/bench/load.sh)
  python3 curl jq          # the example clients in examples/ and their test
  debootstrap debian-archive-keyring podman buildah  # the container test: debian:12 base made locally, image built
  postgresql               # the server (initdb, pg_ctl) of the tests' throw-away PostgreSQL cluster (tests/pg)
  python3-yaml docker-compose  # the deployment files' test (tests/container/deploy_test.py): YAML, compose's own check
)
# Running the binaries: every package one of whose shared libraries cyclo or cyclo-service loads (ldd; the
# before-stop check compares), except libc6, libstdc++6, libgcc-s1 and zlib1g, which every Debian 12 system
# carries. The binaries link the first group directly; the rest come in through those (apt would pull them
# anyway; they are named so that the list is what the binaries load).
runtime_pkgs=(
  coinor-libipopt1v5 libnlopt0 libgmp10 libdxflib3 libcpp-httplib0.11 libsqlite3-0
  libmumps-seq-5.5 libscotch-7.0 liblapack3 libblas3 libgfortran5 libquadmath0 libbz2-1.0 liblzma5  # under Ipopt
  lib3mf1                  # the cam's 3MF
  libzip4 libuuid1         # under lib3mf (libzip4 also loads libssl3's libcrypto and libbz2-1.0)
  libssl3 libbrotli1       # under cpp-httplib; libssl3's libcrypto also for the request hash
  libpq5                   # PostgreSQL's client library (--database postgresql://...)
  libgssapi-krb5-2 libkrb5-3 libk5crypto3 libkrb5support0 libcom-err2 libkeyutils1  # under libpq5 (Kerberos)
  libldap-2.5-0 libsasl2-2 libgnutls30 libnettle8 libhogweed6 libp11-kit0 libidn2-0 libunistring2 libtasn1-6 libffi8  # under libpq5 (LDAP lookup)
  curl                     # the container's health check
)

# The two other images of docker/compose.yaml's profile "scaled", on the same Debian 12 base.
postgres_image_pkgs=(
  postgresql-15            # the server of the PostgreSQL store (its Dockerfile stops the package making a cluster)
)
lb_image_pkgs=(
  nginx-light curl         # the load balancer in front of the replicas, and its health check
)

usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//' >&2; }
node=no
case "${1:-}" in
  "") pkgs=("${image_build_pkgs[@]}" "${test_pkgs[@]}"); node=yes ;;
  image-build) pkgs=("${image_build_pkgs[@]}") ;;
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  postgres-image) pkgs=("${postgres_image_pkgs[@]}") ;;
  lb-image) pkgs=("${lb_image_pkgs[@]}") ;;
  -h|--help) usage; exit 0 ;;
  *) echo "install-deps: unknown set '$1'" >&2; usage; exit 2 ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# Node.js and npm run the service tests; a Node.js from elsewhere that brings its own npm is fine too.
if [ "$node" = yes ] && ! command -v npm >/dev/null 2>&1; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# The container test: builds docker/Dockerfile into an image and runs cyclo-service from it.
#   tests/container/image_test.sh SOURCE_DIR
# No image registry is reachable, so the debian:12 base is made from Debian's packages (debootstrap minbase
# bookworm, imported with podman); buildah builds the Dockerfile on it (chroot isolation, nothing pulled); the
# service then runs from the image with its own entrypoint, user and volume (buildah run, chroot isolation,
# the host's network) on a free loopback port, and answers /healthz, a performance request and a cam order
# whose STL is downloaded and checked. With CYCLO_BIN set, the image's answer is compared with the host build's.
# Then the service contract suites (tests/service/contract.test.mjs and errors.test.mjs) run inside a container
# made from the image, with Debian 12's own Node.js (its nodejs package, 18.x, installed into the container by
# apt) against the image's binaries: the proof that the Node suites work with the Node a bare Debian 12 has.
# Last, two containers from the image run as replicas on one PostgreSQL (Debian's server on the host, the tests'
# throw-away cluster tests/pg/cluster.sh): a cam and a sweep written through one are read through the other
# (tests/container/replicas.sh), and neither writes into the image's file system outside /data and /tmp.
#
# Cache, kept between runs under CYCLO_CONTAINER_CACHE (default /var/cache/cyclo-container):
#   base-KEY.tar   the debootstrapped root file system; KEY hashes the debootstrap version, the mirror and this
#                  file's base recipe; remade when KEY changes or the tar is older than 30 days
#   storage/       buildah's image store: the image's layers (buildah --layers reuses a layer while the
#                  instructions up to it and the files they copy are unchanged: a new install-deps.sh redoes its
#                  stage's package layer, a new Dockerfile instruction its own layer and those after it, any
#                  source change the build layers)
#   ccache/        the compiler cache handed to the build stage, so a source change recompiles only what changed
#   apt/           apt's package lists and downloaded packages for the Node.js install in the test container
#                  (apt-get update then only asks whether the lists changed, and nodejs is not downloaded again)
# Removing the directory empties the cache; the next run makes everything again.
#
# Exit status 0 passed, 77 skipped (buildah missing and not installable, or not root and no sudo), else failed.
set -euo pipefail
export LC_ALL=C
src=$(cd "${1:?usage: image_test.sh SOURCE_DIR}" && pwd)
cache=${CYCLO_CONTAINER_CACHE:-/var/cache/cyclo-container}
mirror=${CYCLO_DEBIAN_MIRROR:-http://deb.debian.org/debian}
image=localhost/cyclo:container-test
SKIP=77

log() { printf 'container test: %s\n' "$*"; }
skip() { log "SKIPPED: $*"; exit $SKIP; }
now() { date +%s; }
t_start=$(now)

if [ "$(id -u)" -ne 0 ]; then
  # debootstrap and the image store need root; re-run under sudo where it needs no password.
  if sudo -n true 2>/dev/null; then exec sudo -n --preserve-env=CYCLO_BIN,CYCLO_CONTAINER_CACHE,CYCLO_DEBIAN_MIRROR "$0" "$src"; fi
  skip "needs root (debootstrap, the image store) or sudo without a password; the image was not built"
fi
if ! command -v buildah >/dev/null || ! command -v podman >/dev/null || ! command -v debootstrap >/dev/null; then
  log "buildah, podman or debootstrap missing: installing them with docker/install-deps.sh"
  "$src/docker/install-deps.sh" || true
  command -v buildah >/dev/null && command -v podman >/dev/null && command -v debootstrap >/dev/null ||
    skip "buildah, podman or debootstrap is not installed and docker/install-deps.sh could not install it; the image was not built"
fi

mkdir -p "$cache/ccache"
exec 9>"$cache/lock"
if ! flock -n 9; then
  log "waiting for another container test using $cache"
  flock -w 3000 9 || { log "FAILED: $cache stayed locked for 50 minutes"; exit 1; }
fi
[ -f "$cache/ccache/ccache.conf" ] || printf 'max_size = 2G\n' > "$cache/ccache/ccache.conf"
store=(--root "$cache/storage" --runroot "$cache/run" --storage-driver overlay)
bah() { buildah "${store[@]}" "$@"; }
# Working containers an interrupted run left behind (the lock makes this run the store's only user).
bah rm --all >/dev/null 2>&1 || true

work=$(mktemp -d)
ctr="" node_ctr="" svc_pid="" run_pid="" pgdir=""
declare -a rep_ctr=() rep_svc=() rep_run=()
cleanup() {
  for p in "$svc_pid" "${rep_svc[@]}"; do
    if [ -n "$p" ] && kill -0 "$p" 2>/dev/null; then kill -KILL "$p" 2>/dev/null || true; fi
  done
  for p in "$run_pid" "${rep_run[@]}"; do
    if [ -n "$p" ] && kill -0 "$p" 2>/dev/null; then kill -KILL "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; fi
  done
  for c in "$ctr" "$node_ctr" "${rep_ctr[@]}"; do [ -z "$c" ] || bah rm "$c" >/dev/null 2>&1 || true; done
  [ -z "$pgdir" ] || "$src/tests/pg/cluster.sh" stop "$pgdir" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

# ---- the debian:12 base ----
# The recipe: a minbase bookworm with the archive's three suites in its sources, as Debian's own image has.
base_recipe() {
  cat <<'EOF'
rm -f rootfs/etc/apt/sources.list
cat > rootfs/etc/apt/sources.list.d/debian.sources <<SOURCES
Types: deb
URIs: MIRROR
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
sed -i "s|MIRROR|$mirror|" rootfs/etc/apt/sources.list.d/debian.sources
chroot rootfs apt-get clean
rm -rf rootfs/var/lib/apt/lists/* rootfs/var/cache/apt/*.bin rootfs/var/log/*.log
EOF
}
key=$( { dpkg-query -W -f='${Version}' debootstrap; echo "$mirror"; base_recipe; } | sha256sum | cut -c1-16)
base_tar=$cache/base-$key.tar
t0=$(now)
if [ -f "$base_tar" ] && [ -n "$(find "$base_tar" -mtime -30)" ]; then
  log "base: cached $base_tar"
else
  log "base: debootstrap --variant=minbase bookworm from $mirror"
  rm -f "$cache"/base-*.tar
  (cd "$work" && debootstrap --variant=minbase bookworm rootfs "$mirror" > debootstrap.log 2>&1) ||
    { tail -20 "$work/debootstrap.log"; log "FAILED: debootstrap"; exit 1; }
  (cd "$work" && eval "$(base_recipe)")
  tar --numeric-owner -C "$work/rootfs" -cf "$base_tar.part" .
  mv "$base_tar.part" "$base_tar"
  rm -rf "$work/rootfs"
fi
# The imported image is named after the tar it came from (its key and time), so a remade tar is imported anew.
base_image=localhost/cyclo-base:$key-$(stat -c %Y "$base_tar")
if ! bah inspect --type image "$base_image" >/dev/null 2>&1; then
  log "base: podman import as debian:12"
  for old in $(bah images --noheading --format '{{.Name}}:{{.Tag}}' | grep '^localhost/cyclo-base:' || true); do
    bah rmi "$old" >/dev/null 2>&1 || true
  done
  podman "${store[@]}" import --change 'CMD ["bash"]' "$base_tar" "$base_image" > "$work/import.log" 2>&1 ||
    { cat "$work/import.log"; log "FAILED: podman import"; exit 1; }
fi
bah tag "$base_image" docker.io/library/debian:12
log "base: ready in $(( $(now) - t0 )) s"

# ---- the image ----
t0=$(now)
log "image: buildah bud -f docker/Dockerfile (chroot isolation, no pull, cached layers, ccache)"
# Docker's image format keeps the HEALTHCHECK (OCI's has no such field).
bud=(bud --isolation chroot --pull=never --layers --format docker -f "$src/docker/Dockerfile"
     --build-arg CMAKE_CXX_COMPILER_LAUNCHER=ccache -v "$cache/ccache:/ccache")
if ! nice buildah "${store[@]}" "${bud[@]}" -t "$image" "$src" > "$work/build.log" 2>&1; then
  tail -40 "$work/build.log"
  log "FAILED: the image did not build (the last 40 lines above)"
  exit 1
fi
steps=$(grep -cE 'STEP [0-9]+/[0-9]+:' "$work/build.log" || true)
cached=$(grep -c 'Using cache' "$work/build.log" || true)
t_build=$(( $(now) - t0 ))
log "image: built in $t_build s ($steps steps, $cached of them from the layer cache)"
# The build stage gets a name too (all cached, seconds), so that pruning keeps its layers for the next run;
# pruning then removes the layers of earlier sources, which no named image uses any more.
bah "${bud[@]}" --target build -t "$image-build-stage" "$src" > "$work/build-stage.log" 2>&1 ||
  { tail -20 "$work/build-stage.log"; log "FAILED: tagging the build stage"; exit 1; }
for _ in $(seq 1 30); do
  [ -n "$(bah images --quiet --filter dangling=true)" ] || break
  bah rmi --prune >/dev/null 2>&1 || break
done

# ---- run it ----
config=$(bah inspect --type image "$image" | jq '.Docker.config')
mapfile -t entrypoint < <(jq -r '.Entrypoint[]' <<<"$config")
user=$(jq -r '.User' <<<"$config")
[ "$user" = cyclo ] || { log "FAILED: the image runs as '$user', expected the non-root user cyclo"; exit 1; }
jq -e '.Volumes | has("/data")' <<<"$config" >/dev/null || { log "FAILED: the image declares no /data volume"; exit 1; }
jq -e '.Healthcheck.Test | join(" ") | test("/healthz")' <<<"$config" >/dev/null ||
  { log "FAILED: the image has no health check on /healthz"; exit 1; }
ctr=$(bah from --pull-never --name "cyclo-container-test-$$" "$image")
# The image's own entrypoint, user and volume; the extra flags move it onto a free loopback port (a later
# flag wins). buildah run does not pass SIGTERM on (it kills), so the stop at the end signals the service.
bah run --isolation chroot --network host "$ctr" -- "${entrypoint[@]}" --bind 127.0.0.1 --port 0 \
  2> "$work/service.log" &
run_pid=$!
port=""
for _ in $(seq 1 300); do
  port=$(grep -m1 '"message":"listening"' "$work/service.log" | jq -r .port 2>/dev/null || true)
  [ -n "$port" ] && break
  kill -0 "$run_pid" 2>/dev/null || break
  sleep 0.1
done
[ -n "$port" ] || { cat "$work/service.log"; log "FAILED: cyclo-service from the image did not start"; exit 1; }
descendants() { local c; for c in $(cat /proc/"$1"/task/*/children 2>/dev/null); do echo "$c"; descendants "$c"; done; }
for p in $(descendants "$run_pid"); do [ "$(cat /proc/"$p"/comm 2>/dev/null)" = cyclo-service ] && svc_pid=$p; done
[ -n "$svc_pid" ] || { log "FAILED: no cyclo-service process under buildah run $run_pid"; exit 1; }
[ "$(stat -c %u /proc/"$svc_pid")" = 10001 ] || { log "FAILED: cyclo-service runs as uid $(stat -c %u /proc/"$svc_pid"), expected 10001"; exit 1; }
base=http://127.0.0.1:$port
log "run: cyclo-service from the image listening on $base as $user"

fail() { log "FAILED: $*"; echo "--- service log"; tail -20 "$work/service.log"; exit 1; }
req() {  # req METHOD PATH [JSON]: the status on stdout, the body in $work/body, the headers in $work/headers
  local a=(-sS --max-time 120 -X "$1" -o "$work/body" -D "$work/headers" -w '%{http_code}')
  [ $# -lt 3 ] || a+=(-H 'Content-Type: application/json' --data-binary "$3")
  curl "${a[@]}" "$base$2"
}

[ "$(req GET /healthz)" = 200 ] || fail "GET /healthz: $(cat "$work/body")"
jq -e '.status == "ok"' "$work/body" >/dev/null || fail "GET /healthz answered $(cat "$work/body")"
log "run: GET /healthz ok, store schema $(jq .schema_version "$work/body")"

perf='{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}, "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]}'
[ "$(req POST /v1/performance "$perf")" = 200 ] || fail "POST /v1/performance: $(cat "$work/body")"
thrust=$(jq -r '.mean.thrust_n' "$work/body")
jq -e '.convergence.converged and .mean.thrust_n > 0 and (.vibration.z | length) == 16' "$work/body" >/dev/null ||
  fail "POST /v1/performance answered $(head -c 400 "$work/body")"
log "run: POST /v1/performance 200, thrust $thrust N"
if [ -n "${CYCLO_BIN:-}" ] && [ -x "$CYCLO_BIN/cyclo" ]; then
  # The same sources and compiler: the image's answer is the host build's to round-off (1e-9 relative).
  host=$(printf '%s' "$perf" | "$CYCLO_BIN/cyclo" performance - | jq -r '.mean.thrust_n')
  jq -en --argjson a "$thrust" --argjson b "$host" '(($a - $b) | fabs) <= 1e-9 * ($b | fabs)' >/dev/null ||
    fail "the image's thrust $thrust N differs from the host build's $host N"
  log "run: the host build's cyclo gives the same thrust ($host N)"
fi

cam='{"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}], "cam": {"bearing_od_mm": 10}}'
[ "$(req POST /v1/cams "$cam")" = 201 ] || fail "POST /v1/cams: $(head -c 600 "$work/body")"
id=$(jq -r .id "$work/body")
stl=$(jq -r .links.stl "$work/body")
[ "$(req GET "$stl")" = 200 ] || fail "GET $stl: $(head -c 300 "$work/body")"
grep -qi '^content-type: model/stl' "$work/headers" || fail "GET $stl: $(grep -i '^content-type' "$work/headers")"
size=$(stat -c %s "$work/body")
triangles=$(od -An -tu4 -j80 -N4 "$work/body" | tr -d ' ')
# A binary STL is an 80-byte header, a 4-byte triangle count and 50 bytes per triangle.
[ "$triangles" -gt 100 ] && [ "$size" -eq $(( 84 + 50 * triangles )) ] ||
  fail "the STL of cam $id is $size bytes for $triangles triangles"
log "run: POST /v1/cams 201 ($id), GET $stl: $size bytes, $triangles triangles"

kill -TERM "$svc_pid"
status=0; wait "$run_pid" || status=$?
svc_pid=""
[ "$status" -eq 0 ] || fail "cyclo-service exited $status on SIGTERM"
grep -q '"stopped"' "$work/service.log" || fail "cyclo-service did not log its stop"
log "run: stopped cleanly on SIGTERM"

# ---- the service contract suites with Debian 12's Node.js, in a container from the image ----
t0=$(now)
# The suites' npm packages (plain JavaScript) come from the source tree, installed as for `make test`.
"$src/tests/service/setup.sh" > "$work/npm.log" 2>&1 || { cat "$work/npm.log"; log "FAILED: tests/service/setup.sh"; exit 1; }
mkdir -p "$cache/apt/lists/partial" "$cache/apt/archives/partial"
node_ctr=$(bah from --pull-never --name "cyclo-container-node-$$" "$image")
apt_mounts=(-v "$cache/apt/lists:/var/lib/apt/lists" -v "$cache/apt/archives:/var/cache/apt/archives")
if ! bah run --isolation chroot --network host --user root "${apt_mounts[@]}" "$node_ctr" -- sh -c \
     'export DEBIAN_FRONTEND=noninteractive; apt-get update -qq && apt-get install -y -qq --no-install-recommends nodejs' \
     > "$work/node-install.log" 2>&1; then
  tail -20 "$work/node-install.log"; log "FAILED: installing Debian 12's nodejs in the test container"; exit 1
fi
node_version=$(bah run --isolation chroot "$node_ctr" -- node --version)
case "$node_version" in v18.*) ;; *) log "FAILED: the container's Debian nodejs is $node_version, expected Debian 12's 18.x"; exit 1 ;; esac
# As the image's user (cyclo), the source read-only; the suites start cyclo-service from /usr/local/bin.
if ! bah run --isolation chroot --network host --user cyclo -v "$src:/src:ro" "$node_ctr" -- \
     env CYCLO_BIN=/usr/local/bin CYCLO_SOURCE=/src HOME=/tmp \
     node --test --test-reporter=spec /src/tests/service/contract.test.mjs /src/tests/service/errors.test.mjs \
     > "$work/node-suites.log" 2>&1; then
  tail -60 "$work/node-suites.log"; log "FAILED: the contract suites with Debian 12's Node.js $node_version in the container"; exit 1
fi
passed=$(grep -E '^ℹ pass [0-9]+' "$work/node-suites.log" | awk '{print $3}')
failed=$(grep -E '^ℹ fail [0-9]+' "$work/node-suites.log" | awk '{print $3}')
[ -n "$passed" ] && [ "$passed" -gt 0 ] && [ "$failed" = 0 ] ||
  { tail -40 "$work/node-suites.log"; log "FAILED: the contract suites reported pass '$passed' fail '$failed'"; exit 1; }
log "node: contract and errors suites with Debian 12's Node.js $node_version against the image's binaries: $passed passed, 0 failed in $(( $(now) - t0 )) s"

# ---- two replicas from the image on one PostgreSQL ----
# PostgreSQL is Debian's server on the host, outside the image: the tests' throw-away cluster (tests/pg/cluster.sh,
# trust on loopback), with a database of its own. Two containers from the image run the entrypoint with
# CYCLO_DATABASE pointing at it (the host's network, so 127.0.0.1 is the host's); replicas.sh then writes through
# one and reads through the other.
t_rep=$(now)
pgdir=$(mktemp -d /tmp/cyclo-image-pg.XXXXXX)
"$src/tests/pg/cluster.sh" start "$pgdir" > "$work/cluster.log" 2>&1 ||
  { cat "$work/cluster.log"; log "FAILED: the PostgreSQL cluster did not start"; exit 1; }
admin=$(cat "$pgdir/uri")
psql -X -q -v ON_ERROR_STOP=1 -d "$admin" -c 'CREATE DATABASE cyclo_image_test' > "$work/psql.log" 2>&1 ||
  { cat "$work/psql.log"; log "FAILED: CREATE DATABASE"; exit 1; }
uri=${admin%/*}/cyclo_image_test
log "replicas: PostgreSQL $(psql -X -At -d "$uri" -c 'SHOW server_version') on the host, database cyclo_image_test"
for r in 0 1; do
  rep_ctr[$r]=$(bah from --pull-never --name "cyclo-container-test-$$-replica$r" "$image")
  bah run --isolation chroot --network host -e "CYCLO_DATABASE=$uri" "${rep_ctr[$r]}" -- \
    "${entrypoint[@]}" --bind 127.0.0.1 --port 0 2> "$work/replica$r.log" &
  rep_run[$r]=$!
done
declare -a rep_port=()
for r in 0 1; do
  for _ in $(seq 1 600); do
    rep_port[$r]=$(grep -m1 '"message":"listening"' "$work/replica$r.log" | jq -r .port 2>/dev/null || true)
    [ -n "${rep_port[$r]}" ] && break
    kill -0 "${rep_run[$r]}" 2>/dev/null || break
    sleep 0.1
  done
  [ -n "${rep_port[$r]}" ] || { cat "$work/replica$r.log"; log "FAILED: replica $r from the image did not start on PostgreSQL"; exit 1; }
  for p in $(descendants "${rep_run[$r]}"); do [ "$(cat /proc/"$p"/comm 2>/dev/null)" = cyclo-service ] && rep_svc[$r]=$p; done
  [ -n "${rep_svc[$r]}" ] || { log "FAILED: no cyclo-service process under buildah run ${rep_run[$r]}"; exit 1; }
  [ "$(stat -c %u /proc/"${rep_svc[$r]}")" = 10001 ] || { log "FAILED: replica $r runs as uid $(stat -c %u /proc/"${rep_svc[$r]}")"; exit 1; }
done
log "replicas: two containers from the image listening on 127.0.0.1:${rep_port[0]} and 127.0.0.1:${rep_port[1]} as $user, started in $(( $(now) - t_rep )) s"
"$src/tests/container/replicas.sh" "http://127.0.0.1:${rep_port[0]}" "http://127.0.0.1:${rep_port[1]}" "$work/replicas" ||
  { for r in 0 1; do echo "--- replica $r log"; tail -20 "$work/replica$r.log"; done; log "FAILED: two replicas on one PostgreSQL"; exit 1; }
# What each replica used: its peak resident memory (the Kubernetes manifest's requests and limits, README).
for r in 0 1; do
  log "replicas: replica $r peak resident memory $(awk '/^VmHWM/ {print $2 " " $3}' /proc/"${rep_svc[$r]}"/status)"
done
for r in 0 1; do kill -TERM "${rep_svc[$r]}"; done
for r in 0 1; do
  status=0; wait "${rep_run[$r]}" || status=$?
  rep_svc[$r]=""
  [ "$status" -eq 0 ] || { tail -20 "$work/replica$r.log"; log "FAILED: replica $r exited $status on SIGTERM"; exit 1; }
  grep -q '"stopped"' "$work/replica$r.log" || { log "FAILED: replica $r did not log its stop"; exit 1; }
done
# A read-only root file system (docker/k8s/deployment.yaml) needs the service to write nothing in the image's
# file system but its data directory (a volume here) and /tmp: the containers' own layers must hold nothing else
# (buildah's run keeps its own files under /run).
for r in 0 1; do
  layer=$(jq -r --arg n "cyclo-container-test-$$-replica$r" '.[] | select(.names[0] == $n) | .layer' \
          "$cache/storage/overlay-containers/containers.json")
  [ -n "$layer" ] && [ -d "$cache/storage/overlay/$layer/diff" ] || { log "FAILED: no layer for replica $r's container"; exit 1; }
  written=$(cd "$cache/storage/overlay/$layer/diff" && find . -mindepth 1 -not -path './run' -not -path './run/*' \
            -not -path './tmp' -not -path './tmp/*' | head -20)
  [ -z "$written" ] || { log "FAILED: replica $r wrote into the image's file system: $written"; exit 1; }
done
"$src/tests/pg/cluster.sh" stop "$pgdir" >/dev/null 2>&1 || { log "FAILED: stopping the PostgreSQL cluster"; exit 1; }
pgdir=""
t_rep=$(( $(now) - t_rep ))
log "replicas: both stopped cleanly on SIGTERM, nothing written outside /data and /tmp, the cluster removed ($t_rep s for the two-replica part)"
log "PASSED in $(( $(now) - t_start )) s (image build $t_build s, two replicas on PostgreSQL $t_rep s)"

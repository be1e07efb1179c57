#!/usr/bin/env bash
# Two cyclo-service replicas on one PostgreSQL store: what one writes, the other serves.
#   tests/container/replicas.sh BASE_A BASE_B WORK_DIR
# BASE_A and BASE_B are the replicas' URLs (http://127.0.0.1:PORT). The container test (image_test.sh) runs it on
# two containers from the image; it runs as well on any two replicas, e.g. two host builds on one database.
# It checks, in order:
#   1. both answer /healthz on the same store schema, and say their store is PostgreSQL;
#   2. a cam ordered through A is listed through B, its record is the same through both, and its STL and 3MF
#      downloaded through B are byte for byte those downloaded through A;
#   3. a sweep of 2,000 points submitted to A is followed through B to its end, its result read through B is
#      the one read through A, and the job's "replicas" says both worked it (each a share, 2,000 points in all).
# Exit status 0 when every check passed; the first failure is printed with the answer it got.
set -euo pipefail
export LC_ALL=C
a=${1:?usage: replicas.sh BASE_A BASE_B WORK_DIR}
b=${2:?usage: replicas.sh BASE_A BASE_B WORK_DIR}
work=${3:?usage: replicas.sh BASE_A BASE_B WORK_DIR}
mkdir -p "$work"

log() { printf 'replicas: %s\n' "$*"; }
fail() { log "FAILED: $*"; exit 1; }
now_ms() { date +%s%3N; }
req() {  # req BASE METHOD PATH OUT [JSON]: the status on stdout, the body in OUT
  local a=(-sS --max-time 120 -X "$2" -o "$4" -w '%{http_code}')
  [ $# -lt 5 ] || a+=(-H 'Content-Type: application/json' --data-binary "$5")
  curl "${a[@]}" "$1$3"
}

# ---- 1. both up, one schema, PostgreSQL ----
for which in a b; do
  if [ $which = a ]; then base=$a; else base=$b; fi
  h=$work/healthz.$which
  [ "$(req "$base" GET /healthz "$h")" = 200 ] || fail "GET $base/healthz: $(cat "$h")"
  jq -e '.status == "ok"' "$h" >/dev/null || fail "GET $base/healthz answered $(cat "$h")"
  # The store's backend, under whichever name /healthz gives it.
  backend=$(jq -r '[.store.backend?, .backend?, .database?.backend?, .store?] | map(select(type == "string")) | first // ""' "$h")
  [ "$backend" = postgresql ] || fail "GET $base/healthz does not say its store is PostgreSQL: $(cat "$h")"
done
sa=$(jq .schema_version "$work/healthz.a")
sb=$(jq .schema_version "$work/healthz.b")
[ "$sa" = "$sb" ] || fail "the replicas report store schema $sa and $sb"
log "both replicas healthy, store PostgreSQL, schema $sa"

# ---- 2. a cam through A, listed and downloaded through B ----
cam='{"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}], "cam": {"bearing_od_mm": 10}, "label": "two replicas"}'
[ "$(req "$a" POST /v1/cams "$work/cam.a" "$cam")" = 201 ] || fail "POST A/v1/cams: $(head -c 600 "$work/cam.a")"
id=$(jq -r .id "$work/cam.a")
[ "$(req "$b" GET '/v1/cams?limit=20' "$work/list.b")" = 200 ] || fail "GET B/v1/cams: $(head -c 300 "$work/list.b")"
jq -e --arg id "$id" '[.. | objects | select(.id? == $id)] | length >= 1' "$work/list.b" >/dev/null ||
  fail "cam $id ordered through A is not in B's list: $(head -c 600 "$work/list.b")"
[ "$(req "$a" GET "/v1/cams/$id" "$work/rec.a")" = 200 ] || fail "GET A/v1/cams/$id: $(head -c 300 "$work/rec.a")"
[ "$(req "$b" GET "/v1/cams/$id" "$work/rec.b")" = 200 ] || fail "GET B/v1/cams/$id: $(head -c 300 "$work/rec.b")"
cmp -s <(jq -S . "$work/rec.a") <(jq -S . "$work/rec.b") || fail "cam $id's record differs between the replicas"
for f in cam.stl cam.3mf; do
  [ "$(req "$a" GET "/v1/cams/$id/$f" "$work/$f.a")" = 200 ] || fail "GET A/v1/cams/$id/$f"
  [ "$(req "$b" GET "/v1/cams/$id/$f" "$work/$f.b")" = 200 ] || fail "GET B/v1/cams/$id/$f"
  [ -s "$work/$f.b" ] && cmp -s "$work/$f.a" "$work/$f.b" ||
    fail "cam $id's $f through B ($(stat -c %s "$work/$f.b") bytes) is not the one through A ($(stat -c %s "$work/$f.a") bytes)"
done
log "cam $id ordered through A: listed through B, record, STL ($(stat -c %s "$work/cam.stl.b") bytes) and 3MF ($(stat -c %s "$work/cam.3mf.b") bytes) byte-identical through both"

# ---- 3. a sweep submitted to A, followed and read through B ----
# 2 harmonics x 20 amplitudes x 50 phases = 2,000 points.
sweep='{"sweep": {"harmonics": [3, 4], "amplitudes_deg": {"min": 0, "max": 4, "count": 20}, "phase_count": 50}}'
t0=$(now_ms)
[ "$(req "$a" POST /v1/sweeps "$work/job.a" "$sweep")" = 202 ] || fail "POST A/v1/sweeps: $(head -c 600 "$work/job.a")"
job=$(jq -r .id "$work/job.a")
state=""
for _ in $(seq 1 1200); do
  [ "$(req "$b" GET "/v1/jobs/$job" "$work/job.b")" = 200 ] || fail "GET B/v1/jobs/$job: $(head -c 300 "$work/job.b")"
  state=$(jq -r .state "$work/job.b")
  case "$state" in succeeded|failed|cancelled) break ;; esac
  sleep 0.25
done
t_sweep=$(( $(now_ms) - t0 ))
[ "$state" = succeeded ] || fail "sweep $job read through B is $state: $(head -c 600 "$work/job.b")"
[ "$(req "$a" GET "/v1/jobs/$job" "$work/job.a")" = 200 ] || fail "GET A/v1/jobs/$job"
# The result is the same document through both (the job's metadata, e.g. its timestamps, too).
cmp -s <(jq -S .result "$work/job.a") <(jq -S .result "$work/job.b") || fail "sweep $job's result differs between the replicas"
# Each harmonic's grid: rows the amplitudes, columns the phases; every point once.
points=$(jq '[.result.harmonics[] | (.j | length) * (.j[0] | length)] | add' "$work/job.b")
[ "$points" = 2000 ] || fail "sweep $job's result holds $points grid points, expected 2000"
log "sweep $job submitted to A, followed through B: succeeded in $t_sweep ms, result identical through both, $points points"
# The shared queue's report of who worked it: [{"replica", "chunks", "points"}, ...], the points adding up to the
# grid's, two replicas each with a share.
shares=$(jq -c '.replicas // [] | map({replica, chunks, points})' "$work/job.b")
jq -e '(.replicas | length) == 2 and all(.replicas[]; .points > 0) and ([.replicas[].points] | add) == 2000' \
  "$work/job.b" >/dev/null || fail "sweep $job was not worked by both replicas, 2000 points in all: replicas $shares"
log "sweep $job worked by both replicas: $shares"
log "PASSED"

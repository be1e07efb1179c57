#!/usr/bin/env bash
# Benchmark of the job queue on PostgreSQL (not part of `make test`): the 2,000-point sweep of
# tests/service/replicas.test.mjs (harmonics 3 and 4, 20 amplitudes x 50 phases, 3600 steps per revolution)
# on one replica with one sweep thread, then on two replicas with one sweep thread each, on one throw-away
# PostgreSQL cluster (tests/pg/cluster.sh), in the same run. Prints the wall time of each (submission to
# succeeded), the speed-up, each replica's share (the job's `replicas`) and the machine.
#   tests/bench/replicas.sh [BUILD_DIR]        (default build; env RUNS=1 repeats each configuration)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
runs="${RUNS:-1}"
service="$build/bin/cyclo-service"
[ -x "$service" ] || { echo "no $service: build first" >&2; exit 2; }
for tool in curl jq psql; do command -v "$tool" >/dev/null || { echo "$tool is missing" >&2; exit 2; }; done

work="$(mktemp -d)"
chmod 755 "$work"  # the cluster may run as another user (tests/pg/cluster.sh)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  "$root/tests/pg/cluster.sh" stop "$work/pg" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
"$root/tests/pg/cluster.sh" start "$work/pg" >/dev/null
cluster="$(cat "$work/pg/uri")"

sweep='{"model": {"steps_per_revolution": 3600},
        "sweep": {"harmonics": [3, 4], "amplitudes_deg": {"min": 0, "max": 4, "count": 20}, "phase_count": 50}}'

# start NAME DATABASE_URI: a replica with one sweep thread; sets $port.
start() {
  local name=$1 uri=$2 log="$work/$1.log"
  mkdir -p "$work/$name"
  "$service" --bind 127.0.0.1 --port 0 --data-dir "$work/$name" --database "$uri" --replica-id "$name" \
    --sweep-threads 1 2>"$log" &
  pids+=($!)
  port=""
  for _ in $(seq 1 200); do
    port="$(grep -o '"message":"listening"[^}]*"port":[0-9]*' "$log" 2>/dev/null | grep -o '[0-9]*$' || true)"
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { echo "replica $name did not start"; cat "$log"; exit 1; }
}

stop_all() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  pids=()
}

# run LABEL REPLICAS...: submits the sweep to the first replica's port, waits, prints seconds and shares.
run() {
  local label=$1 submit_port=$2
  local t0 id state doc
  t0=$(date +%s.%N)
  id="$(curl -sf -X POST -H 'Content-Type: application/json' -d "$sweep" "http://127.0.0.1:$submit_port/v1/sweeps" | jq -r .id)"
  for _ in $(seq 1 12000); do
    doc="$(curl -sf "http://127.0.0.1:$submit_port/v1/jobs/$id")"
    state="$(jq -r .state <<<"$doc")"
    [ "$state" = queued ] || [ "$state" = running ] || break
    sleep 0.05
  done
  [ "$state" = succeeded ] || { echo "$label: job $state: $(jq -c .error <<<"$doc")"; exit 1; }
  local t1
  t1=$(date +%s.%N)
  seconds=$(echo "$t1 - $t0" | bc -l)
  printf '%-28s %7.2f s   points %s   shares %s\n' "$label" "$seconds" \
    "$(jq .result.statistics.points_done <<<"$doc")" "$(jq -c '[.replicas[] | {replica, chunks, points}]' <<<"$doc")"
}

database() {
  psql "$cluster" -qAtc "CREATE DATABASE \"$1\"" >/dev/null
  echo "${cluster%/*}/$1"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "command: tests/bench/replicas.sh $build"
one_total=0
two_total=0
for r in $(seq 1 "$runs"); do
  db1="$(database "bench_one_$r")"
  start one "$db1"
  run "one replica, 1 thread" "$port"
  one_total=$(echo "$one_total + $seconds" | bc -l)
  stop_all

  db2="$(database "bench_two_$r")"
  start a "$db2"
  pa=$port
  start b "$db2"
  run "two replicas, 1 thread each" "$pa"
  two_total=$(echo "$two_total + $seconds" | bc -l)
  stop_all
done
printf 'speed-up (one / two): %.2f\n' "$(echo "$one_total / $two_total" | bc -l)"

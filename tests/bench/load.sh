#!/usr/bin/env bash
# Load benchmark of cyclo-service: wrk against POST /v1/performance with the default request,
# 8 connections, 30 s (not part of `make test`). Prints throughput, p50/p99 latency, errors and the
# service's resident memory before and after.
#   tests/bench/load.sh [BUILD_DIR]        (default build; env DURATION=30s CONNECTIONS=8 THREADS=2)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
duration="${DURATION:-30s}"
connections="${CONNECTIONS:-8}"
wrk_threads="${THREADS:-2}"
command -v wrk >/dev/null || { echo "wrk is missing: docker/install-deps.sh installs it" >&2; exit 2; }

data="$(mktemp -d)"
log="$data/service.log"
"$build/bin/cyclo-service" --bind 127.0.0.1 --port 0 --data-dir "$data" 2>"$log" &
pid=$!
cleanup() { kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$data"; }
trap cleanup EXIT
port=""
for _ in $(seq 1 100); do
  port="$(grep -o '"message":"listening"[^}]*"port":[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { echo "service did not start"; cat "$log"; exit 1; }
url="http://127.0.0.1:$port/v1/performance"

rss() { awk '/VmRSS/ {print $2 " kB"}' "/proc/$pid/status"; }
script="$data/post.lua"
cat >"$script" <<'LUA'
wrk.method = "POST"
wrk.body = '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}}'
wrk.headers["Content-Type"] = "application/json"
local non2xx = 0
response = function(status, headers, body) if status ~= 200 then non2xx = non2xx + 1 end end
done = function(summary, latency, requests)
  io.write(string.format("p50_ms %.3f\np99_ms %.3f\nrequests %d\nrps %.1f\nsocket_errors %d\n",
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, summary.requests,
    summary.requests / (summary.duration / 1e6),
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout))
  io.write(string.format("non_2xx %d\n", summary.errors.status))
end
LUA
curl -fsS -X POST -H 'Content-Type: application/json' -d '{}' "$url" >/dev/null  # warm-up, and a sanity check
echo "machine: $(lscpu | grep 'Model name' | sed 's/Model name: *//'), $(nproc) cores"
echo "service: $build/bin/cyclo-service (threads = cores, defaults otherwise)"
echo "rss_before $(rss)"
wrk -t "$wrk_threads" -c "$connections" -d "$duration" --latency -s "$script" "$url"
echo "rss_after $(rss)"

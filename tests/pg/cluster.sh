#!/usr/bin/env bash
# A throw-away PostgreSQL cluster for the tests, made with Debian's initdb and pg_ctl.
#   tests/pg/cluster.sh start DIR   initdb in DIR/data, start it on a free loopback port (its unix socket in
#                                   DIR/run), write the connection URI to DIR/uri
#   tests/pg/cluster.sh stop DIR    stop it (immediate shutdown) and remove DIR
# Under root, when the server's user cannot reach DIR (a checkout under /root, mode 700), the cluster lives in a
# directory of its own under /tmp instead, named in DIR/home; DIR/uri is written all the same.
# Trust authentication, for loopback and the socket only (listen_addresses is 127.0.0.1). Durability is off
# (fsync, synchronous_commit): the cluster lives for one test run. initdb refuses to run as root, so under root
# the server runs as the unprivileged `postgres` user Debian's package creates (else `nobody`), DIR owned by it.
# Tests find the URI in the file named by CYCLO_TEST_PG_URI_FILE (tests/pg/CMakeLists.txt), and each makes its
# own database, so they run in parallel on one cluster.
set -euo pipefail

usage() { sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
dir=$2
case "$dir" in /*) ;; *) dir="$PWD/$dir" ;; esac

bindir=""
for b in $(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V -r); do
  if [ -x "$b/initdb" ] && [ -x "$b/pg_ctl" ]; then bindir=$b; break; fi
done
if [ -z "$bindir" ]; then
  if command -v initdb >/dev/null && command -v pg_ctl >/dev/null; then bindir=$(dirname "$(command -v initdb)"); fi
fi

# Runs a command as the cluster's owner: ourselves, or (as root) postgres / nobody.
owner=""
if [ "$(id -u)" -eq 0 ]; then
  if id -u postgres >/dev/null 2>&1; then owner=postgres; else owner=nobody; fi
fi
as_owner() {
  if [ -n "$owner" ]; then runuser -u "$owner" -- "$@"; else "$@"; fi
}

# Where the cluster's files are: DIR, or the directory DIR/home names.
home_of() {
  if [ -f "$dir/home" ]; then cat "$dir/home"; else echo "$dir"; fi
}

stop() {
  local home
  home=$(home_of)
  if [ -f "$home/data/postmaster.pid" ] && [ -n "$bindir" ]; then
    # Immediate: no shutdown checkpoint, the files are removed next anyway.
    as_owner "$bindir/pg_ctl" stop -D "$home/data" -m immediate -w -t 60 >/dev/null 2>&1 || true
  fi
  if [ "$home" != "$dir" ]; then
    case "$home" in /tmp/cyclo-pg.*) rm -rf "$home" ;; esac
  fi
  rm -rf "$dir"
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

start() {
  [ -n "$bindir" ] || { echo "cluster.sh: no initdb/pg_ctl (install Debian's postgresql: docker/install-deps.sh)" >&2; exit 1; }
  stop  # a cluster a killed run left behind
  mkdir -p "$dir"
  local home=$dir
  if [ -n "$owner" ]; then
    chown "$owner" "$dir"
    # The server's user must reach DIR through its parents; else the cluster goes to /tmp.
    if ! runuser -u "$owner" -- test -w "$dir"; then
      home=$(mktemp -d /tmp/cyclo-pg.XXXXXX)
      echo "$home" >"$dir/home"
    fi
    mkdir -p "$home/run"
    chown -R "$owner" "$home"
  else
    mkdir -p "$home/run"
  fi
  as_owner "$bindir/initdb" -D "$home/data" -U postgres --auth=trust --encoding=UTF8 --locale=C.UTF-8 --no-sync \
    >"$home/initdb.log" 2>&1 || { cat "$home/initdb.log" >&2; exit 1; }
  cat >"$home/data/pg_hba.conf" <<'EOF'
# The test cluster: trust, from this machine only (the socket and loopback).
local all all              trust
host  all all 127.0.0.1/32 trust
host  all all ::1/128      trust
EOF
  # A unix socket path must fit in 107 bytes; a deep build directory keeps only TCP.
  local sockdir="$home/run"
  if [ ${#sockdir} -gt 90 ]; then sockdir=""; fi
  local port tries=0
  while :; do
    port=$(free_port)
    cat >"$home/data/postgresql.auto.conf" <<EOF
listen_addresses = '127.0.0.1'
port = $port
unix_socket_directories = '$sockdir'
max_connections = 300
fsync = off
synchronous_commit = off
full_page_writes = off
shared_buffers = 32MB
max_wal_size = 64MB
min_wal_size = 32MB
log_min_messages = warning
EOF
    [ -z "$owner" ] || chown "$owner" "$home/data/postgresql.auto.conf" "$home/data/pg_hba.conf"
    if as_owner "$bindir/pg_ctl" start -D "$home/data" -l "$home/server.log" -w -t 60 >/dev/null 2>&1; then break; fi
    tries=$((tries + 1))
    if [ $tries -ge 5 ]; then
      echo "cluster.sh: the server did not start (last port $port):" >&2
      tail -20 "$home/server.log" >&2 || true
      exit 1
    fi
  done
  echo "postgresql://postgres@127.0.0.1:$port/postgres" >"$dir/uri"
  echo "cluster.sh: PostgreSQL $("$bindir/pg_ctl" --version | awk '{print $3}') on 127.0.0.1:$port, data in $home/data${owner:+ (run as $owner)}"
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac

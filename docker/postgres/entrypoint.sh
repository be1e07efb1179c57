#!/bin/sh
# The entrypoint of docker/postgres/Dockerfile (PostgreSQL 15 from Debian's package), run as user postgres.
# On first start (no PG_VERSION under PGDATA) it makes the cluster: the superuser postgres reachable only
# through the container's own socket (peer), a login role POSTGRES_USER (not a superuser) with the password
# POSTGRES_PASSWORD, and a database POSTGRES_DB that role owns; every TCP connection authenticates with
# scram-sha-256. Then, and on every later start, it runs the server on all addresses, port 5432. The variable
# names are the official image's; flags after the image name go to postgres (e.g. -c shared_buffers=256MB).
set -eu
: "${PGDATA:=/var/lib/postgresql/data}"
user=${POSTGRES_USER:-cyclo}
db=${POSTGRES_DB:-$user}
if [ ! -s "$PGDATA/PG_VERSION" ]; then
  if [ -z "${POSTGRES_PASSWORD:-}" ]; then
    echo "cyclo-postgres: POSTGRES_PASSWORD is not set (see docker/scaled.env.example); the cluster was not made" >&2
    exit 1
  fi
  case "$user$db" in
    *[!A-Za-z0-9_]*) echo "cyclo-postgres: POSTGRES_USER and POSTGRES_DB must be letters, digits and _ (given '$user', '$db')" >&2; exit 1 ;;
  esac
  initdb -D "$PGDATA" --username=postgres --auth-local=peer --auth-host=scram-sha-256 \
         --encoding=UTF8 --locale=C.UTF-8 >/dev/null
  printf '# every address, password (scram-sha-256); written by the entrypoint\nhost all all all scram-sha-256\n' \
    >> "$PGDATA/pg_hba.conf"
  # Single-user mode: no server listens while the role and the database are made. The password is a SQL
  # literal, quotes doubled; it never appears on a command line.
  password=$(printf '%s' "$POSTGRES_PASSWORD" | sed "s/'/''/g")
  # One statement a line (CREATE DATABASE cannot share a transaction); single-user mode exits 0 after an error,
  # so its output is read, and a cluster left half made is removed so that the next start makes it again.
  out=$(printf "CREATE ROLE %s LOGIN PASSWORD '%s';\nCREATE DATABASE %s OWNER %s;\n" "$user" "$password" "$db" "$user" |
        postgres --single -D "$PGDATA" postgres 2>&1) || true
  if printf '%s' "$out" | grep -qE '(ERROR|FATAL|PANIC): '; then
    printf '%s\n' "$out" | grep -E '(ERROR|FATAL|PANIC): ' | sed 's/PASSWORD .*/PASSWORD .../' >&2
    find "$PGDATA" -mindepth 1 -delete
    echo "cyclo-postgres: making role $user and database $db failed; the cluster was removed" >&2
    exit 1
  fi
  echo "cyclo-postgres: made the cluster, role $user and database $db"
fi
exec postgres -D "$PGDATA" -c listen_addresses='*' -c unix_socket_directories=/tmp "$@"

# docker compose -f docker/compose.yaml up --build
# The service on http://127.0.0.1:8080 with its SQLite store in the named volume cyclo-data.
#
# The profile "scaled" (README, "Scaling"): PostgreSQL, two cyclo-service replicas on it and a load balancer,
# on http://127.0.0.1:8081. Make its secrets file first (never committed: .gitignore and .dockerignore list it):
#   cp docker/scaled.env.example docker/scaled.env     # then set the password in both of its lines
#   docker compose -f docker/compose.yaml --profile scaled up --build cyclo-lb
# Naming cyclo-lb starts it and what it depends on (PostgreSQL, the two replicas), not the SQLite service
# above; a plain `--profile scaled up` starts that one too, beside them, on its own port and store.
# Compose before 2.34 and docker-compose 1.x read every service's env file, even one of a profile not started:
# with those, make docker/scaled.env (from the example) before the plain `up` of the default service too.
services:
  cyclo:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: cyclo:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - cyclo-data:/data
    environment:
      CYCLO_THREADS: "2"
      CYCLO_MAX_QUEUE: "16"
      CYCLO_MAX_BODY_BYTES: "16777216"
      # CYCLO_TOKENS_FILE: /run/secrets/cyclo-tokens   # one "TOKEN SCOPE" per line; see the README
      # CYCLO_OPEN_READS: "true"
    command: ["--max-steps-per-revolution", "3600"]
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped

  # ---- profile "scaled" ----
  # PostgreSQL 15 from Debian 12's own postgresql package, built here on the project's Debian 12 base
  # (docker/postgres/Dockerfile); nothing is pulled but debian:12. Its settings use the official image's
  # variable names (POSTGRES_USER, POSTGRES_PASSWORD, POSTGRES_DB, PGDATA), so a lab that prefers the official
  # image replaces build: and image: by `image: postgres:15` and changes nothing else. A lab with its own
  # PostgreSQL server drops this service, the replicas' depends_on on it, and points CYCLO_DATABASE there.
  postgres:
    profiles: ["scaled"]
    build:
      context: ..
      dockerfile: docker/postgres/Dockerfile
    image: cyclo-postgres:15
    env_file: scaled.env  # POSTGRES_PASSWORD (and CYCLO_DATABASE, which PostgreSQL ignores)
    environment:
      POSTGRES_USER: cyclo
      POSTGRES_DB: cyclo
    volumes:
      - cyclo-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-h", "127.0.0.1", "-U", "cyclo", "-d", "cyclo"]
      interval: 5s
      timeout: 5s
      retries: 12
      start_period: 30s
    stop_signal: SIGINT  # PostgreSQL's fast shutdown
    stop_grace_period: 60s
    restart: unless-stopped

  # Two replicas of the same image on the one PostgreSQL store and job queue. Neither publishes a port: the
  # balancer is the way in. They share nothing else (no volume: in PostgreSQL mode the store is the database).
  cyclo-1: &replica
    profiles: ["scaled"]
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: cyclo:latest
    env_file: scaled.env  # CYCLO_DATABASE=postgresql://cyclo:PASSWORD@postgres:5432/cyclo
    environment:
      CYCLO_THREADS: "2"
      CYCLO_MAX_QUEUE: "16"
      CYCLO_MAX_BODY_BYTES: "16777216"
      # Every connection now comes from the balancer's address: the per-client limit is the balancer's
      # (docker/lb/nginx.conf, limit_conn 16 per client address); each replica only caps the balancer's total.
      CYCLO_MAX_CONNECTIONS_PER_ADDRESS: "256"
      # CYCLO_TOKENS_FILE: /run/secrets/cyclo-tokens   # the same tokens file on every replica
    command: ["--max-steps-per-revolution", "3600"]
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 30s
    depends_on:
      postgres:
        condition: service_healthy
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped
  cyclo-2: *replica

  # The load balancer: nginx from Debian 12's nginx-light package on the same base (docker/lb/Dockerfile,
  # docker/lb/nginx.conf): round robin over the two replicas, a replica that refuses or fails a connection
  # taken out for 10 s. A lab with its own balancer (or a Kubernetes Service: docker/k8s/) puts it here.
  cyclo-lb:
    profiles: ["scaled"]
    build:
      context: ..
      dockerfile: docker/lb/Dockerfile
    image: cyclo-lb:latest
    ports:
      - "127.0.0.1:8081:8080"
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 10s
    depends_on:
      cyclo-1:
        condition: service_healthy
      cyclo-2:
        condition: service_healthy
    stop_signal: SIGQUIT  # nginx's graceful stop
    stop_grace_period: 30s
    restart: unless-stopped

volumes:
  cyclo-data:
  cyclo-pg:

# docker compose -f docker/compose.yaml up --build
# The service on http://127.0.0.1:8080 with its SQLite store in the named volume cyclo-data.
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
volumes:
  cyclo-data:

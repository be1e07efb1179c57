# cyclo-service image: Debian 12, built with the same script and commands as the Makefile and CI.
#   docker build -f docker/Dockerfile -t cyclo .
#   docker run -p 8080:8080 -v cyclo-data:/data cyclo
# Flags after the image name are passed to cyclo-service (see `cyclo-service --help`).

# ---- build stage ----
FROM debian:12 AS build
WORKDIR /src
COPY docker/install-deps.sh docker/install-deps.sh
RUN docker/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# The Makefile's build recipe with BUILD_DIR=build, JOBS=$(nproc) (tests/service/docker.test.mjs checks it).
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
RUN cmake --build build -j $(nproc)

# ---- runtime stage ----
FROM debian:12
COPY docker/install-deps.sh /usr/local/lib/cyclo/install-deps.sh
RUN /usr/local/lib/cyclo/install-deps.sh runtime \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin cyclo \
 && mkdir -p /data && chown cyclo:cyclo /data
COPY --from=build /src/build/bin/cyclo-service /src/build/bin/cyclo /usr/local/bin/
USER cyclo
VOLUME /data
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# Inside a container the service must listen on all interfaces to be reachable through the port mapping.
ENTRYPOINT ["/usr/local/bin/cyclo-service", "--bind", "0.0.0.0", "--port", "8080", "--data-dir", "/data"]
CMD []

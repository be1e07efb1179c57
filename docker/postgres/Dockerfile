# PostgreSQL 15 for docker/compose.yaml's profile "scaled": Debian 12's own postgresql-15 package on the project's
# debian:12 base (no other image is pulled). Built from the repository root:
#   docker build -f docker/postgres/Dockerfile -t cyclo-postgres:15 .
# Settings as the official image's variables: POSTGRES_PASSWORD (required on first start), POSTGRES_USER and
# POSTGRES_DB (default cyclo), PGDATA; docker/postgres/entrypoint.sh says what the first start makes. The data
# lives in the volume at /var/lib/postgresql/data; back it up with pg_dump (README, "Scaling").
FROM debian:12
COPY docker/install-deps.sh /usr/local/lib/cyclo/install-deps.sh
# Debian's package makes a cluster 15/main on install; this image makes its own in the volume instead.
RUN mkdir -p /etc/postgresql-common \
 && printf 'create_main_cluster = false\n' > /etc/postgresql-common/createcluster.conf \
 && /usr/local/lib/cyclo/install-deps.sh postgres-image \
 && rm -rf /var/lib/apt/lists/* \
 && mkdir -p /var/lib/postgresql/data && chown postgres:postgres /var/lib/postgresql/data \
 && chmod 700 /var/lib/postgresql/data
COPY docker/postgres/entrypoint.sh /usr/local/bin/cyclo-postgres-entrypoint
ENV PATH=/usr/lib/postgresql/15/bin:$PATH PGDATA=/var/lib/postgresql/data
USER postgres
VOLUME /var/lib/postgresql/data
EXPOSE 5432
STOPSIGNAL SIGINT
HEALTHCHECK --interval=10s --timeout=5s --start-period=30s --retries=3 CMD pg_isready -h 127.0.0.1 -q || exit 1
ENTRYPOINT ["/usr/local/bin/cyclo-postgres-entrypoint"]

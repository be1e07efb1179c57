# The load balancer of docker/compose.yaml's profile "scaled": nginx from Debian 12's nginx-light package on the
# project's debian:12 base, with docker/lb/nginx.conf (round robin over the replicas cyclo-1 and cyclo-2).
#   docker build -f docker/lb/Dockerfile -t cyclo-lb .
FROM debian:12
COPY docker/install-deps.sh /usr/local/lib/cyclo/install-deps.sh
RUN /usr/local/lib/cyclo/install-deps.sh lb-image && rm -rf /var/lib/apt/lists/*
COPY docker/lb/nginx.conf /etc/nginx/nginx.conf
# Runs as www-data (the package's user); every file nginx writes is under /tmp (nginx.conf). Started before
# the replicas' names resolve, nginx stops at once: compose starts it only once both replicas are healthy.
USER www-data
EXPOSE 8080
STOPSIGNAL SIGQUIT
HEALTHCHECK --interval=10s --timeout=5s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["nginx", "-e", "stderr", "-g", "daemon off;"]

# cyclo-service on Kubernetes: two replicas of the image docker/Dockerfile builds, on one PostgreSQL store and job
# queue outside the cluster's scope (README, "Scaling"). Apply with `kubectl apply -k docker/k8s` once the
# Secret "cyclo" exists (secret.yaml is its template). Push the image to the cluster's registry first and name
# it here (compose and the container test call it cyclo:latest).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cyclo
  labels:
    app.kubernetes.io/name: cyclo
    app.kubernetes.io/component: service
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: cyclo
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0  # a new pod is ready (migrated, listening) before an old one stops
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cyclo
        app.kubernetes.io/component: service
    spec:
      automountServiceAccountToken: false
      # SIGTERM first: in-flight requests finish and the job chunks the replica runs go back to the queue at
      # once (a SIGKILL's go back when their leases, --lease-s 30 s, lapse). 30 s as in compose's
      # stop_grace_period, plus the readiness probe's period.
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001   # the image's user cyclo
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: cyclo-service
          image: cyclo:latest
          imagePullPolicy: IfNotPresent
          # The image's entrypoint: cyclo-service --bind 0.0.0.0 --port 8080 --data-dir /data; these flags follow.
          args: ["--max-steps-per-revolution", "3600"]
          ports:
            - name: http
              containerPort: 8080
          env:
            - name: CYCLO_DATABASE  # postgresql://USER:PASSWORD@HOST:5432/DB: the password only in the Secret
              valueFrom:
                secretKeyRef:
                  name: cyclo
                  key: database-uri
            - name: CYCLO_TOKENS_FILE  # the Secret's key "tokens", mounted as a file below
              value: /run/secrets/cyclo/tokens
            - name: CYCLO_THREADS  # requests computed at once: the CPU limit below
              value: "2"
            - name: CYCLO_MAX_QUEUE
              value: "16"
            - name: CYCLO_MAX_BODY_BYTES
              value: "16777216"
            # Behind an ingress every connection comes from the ingress controller's few addresses; the
            # per-client limit belongs there. Each replica caps the total only.
            - name: CYCLO_MAX_CONNECTIONS_PER_ADDRESS
              value: "256"
          volumeMounts:
            - name: tokens
              mountPath: /run/secrets/cyclo
              readOnly: true
            # --data-dir: the SQLite store in SQLite mode; with CYCLO_DATABASE set nothing is kept here, but
            # the directory must exist and be writable.
            - name: data
              mountPath: /data
            - name: tmp
              mountPath: /tmp
          # Ready once it has migrated (under PostgreSQL's advisory lock, so a replica may wait for another's
          # migration) and listens; /healthz is answered even when every compute slot is busy, so a busy
          # replica is not restarted.
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 2
            failureThreshold: 60
          readinessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          # /healthz answers 503 while PostgreSQL is unreachable: the readiness probe then takes the replica out
          # of the Service. Liveness asks /livez, which never touches the store, so a database outage does not
          # restart every replica (each reconnects by itself when the server is back); it fails only when the
          # process stops answering.
          livenessProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          # The container test measured 23-26 MB peak resident memory per replica (a cam of 5,020 triangles, a
          # 2,000-point sweep); the limit leaves room for the largest cams (75,000 triangles) and sweeps, which
          # were not measured.
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
      volumes:
        - name: tokens
          secret:
            secretName: cyclo
            items:
              - key: tokens
                path: tokens
            defaultMode: 0440
        - name: data
          emptyDir:
            sizeLimit: 1Gi
        - name: tmp
          emptyDir:
            medium: Memory
            sizeLimit: 64Mi

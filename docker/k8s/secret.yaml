# TEMPLATE of the Secret the Deployment reads. Never commit it filled in: copy it outside the repository, replace
# every <...>, and `kubectl apply -f` the copy; or make the same Secret directly:
#   kubectl create secret generic cyclo --from-literal=database-uri='postgresql://...' --from-file=tokens=./tokens
# As written, the placeholders stop the service at start (a host that does not resolve, a tokens line that is not
# "TOKEN SCOPE"), so an unfilled template never serves.
apiVersion: v1
kind: Secret
metadata:
  name: cyclo
  labels:
    app.kubernetes.io/name: cyclo
type: Opaque
stringData:
  # The PostgreSQL store (README, "Scaling"): a database the user owns; percent-encode the password's characters
  # other than letters, digits and -._~. sslmode=require: the connection leaves the pod's node.
  database-uri: "postgresql://cyclo:<PASSWORD>@<POSTGRES-HOST>:5432/cyclo?sslmode=require"
  # cyclo-service's tokens file: one "TOKEN SCOPE" per line, scope read or write, tokens 16-256 printable
  # characters (README, "Access control"), e.g. from `openssl rand -hex 16`.
  tokens: |
    # cyclo-service tokens
    <WRITE-TOKEN> write
    <READ-TOKEN> read

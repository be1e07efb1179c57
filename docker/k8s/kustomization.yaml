# kubectl apply -k docker/k8s: the Deployment, its Service and disruption budget. Not the Secret: secret.yaml is a
# template to fill in outside the repository (or make it with kubectl create secret; see secret.yaml).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - pdb.yaml

# A node drain leaves at least one replica serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: cyclo
  labels:
    app.kubernetes.io/name: cyclo
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: cyclo

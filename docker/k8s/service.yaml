# The replicas behind one ClusterIP: any replica answers any request (store and job queue are in PostgreSQL), so
# no session affinity. An Ingress or the lab's own load balancer points at this Service's port 80.
apiVersion: v1
kind: Service
metadata:
  name: cyclo
  labels:
    app.kubernetes.io/name: cyclo
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: cyclo
  ports:
    - name: http
      port: 80
      targetPort: http

# The merge of cluster/kubernetes/indexed-job.yaml's shards, once that Job is complete (Kubernetes has no
# dependency between Jobs; docs/cluster.md, "Kubernetes"):
#
#   kubectl wait --for=condition=complete --timeout=24h job/surfnav-sweep
#   kubectl apply -f cluster/kubernetes/merge-job.yaml
#
# Writes summary.json, sweep.csv and the figures to /results/merged. Same image as the shards (the merge
# refuses shards of another build); it refuses, naming the folder, a shard missing, incomplete or of
# another sweep. Exit 1: some start collided (everything is written).
apiVersion: batch/v1
kind: Job
metadata:
  name: surfnav-merge
spec:
  backoffLimit: 0                 # a refused merge fails the same way again
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/surfnav:0.1.0
          command: ["sh", "-c"]
          args:
            - exec surfnav sweep merge /results/shard-* --out /results/merged
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: surfnav-results

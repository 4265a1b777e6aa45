# A sweep as a Kubernetes Indexed Job (docs/cluster.md, "Kubernetes"): pod K (JOB_COMPLETION_INDEX) runs
# shard K of 8 into /results/shard-K on a shared volume; cluster/kubernetes/merge-job.yaml merges them.
#
#   kubectl apply -f cluster/kubernetes/indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/surfnav-sweep
#   kubectl apply -f cluster/kubernetes/merge-job.yaml
#
# The image is cluster/Dockerfile's, pushed where the cluster pulls from; the merge must use the same one.
# Another number of shards: change `completions` and `--shards` together.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: surfnav-results
spec:
  accessModes: [ReadWriteMany]    # written by every pod at once: needs a shared storage class (NFS, EFS, ...)
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: surfnav-sweep
spec:
  completionMode: Indexed
  completions: 8                  # M, the number of shards (= --shards below)
  parallelism: 8                  # pods at once
  backoffLimit: 8                 # retries in all; a rerun shard first removes its old shard.json
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/surfnav:0.1.0
          env:
            # Set by the Job controller too; declared so that $(JOB_COMPLETION_INDEX) below is expanded.
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
            - name: N                 # starts of the whole sweep
              value: "100000"
            - name: SEED
              value: "1"
            - name: SCENARIO          # empty: the paper's, embedded; or e.g. /opt/surfnav/scenarios/other_target.toml
              value: ""
            - name: SWEEP_FLAGS       # e.g. "--random-targets --in-target-cell"
              value: ""
          # Exit 1 means some start collided with the shard complete (shard.json is written last): a result,
          # not a failure, so the pod succeeds and the merge reports the collisions. Exit 2 fails the pod.
          command: ["sh", "-c"]
          args:
            - |
              dir=/results/shard-$(JOB_COMPLETION_INDEX)
              surfnav sweep $SCENARIO --n "$N" --seed "$SEED" $SWEEP_FLAGS --shards 8 --threads 4 --out "$dir"
              rc=$?
              if [ "$rc" -eq 1 ] && [ -f "$dir/shard.json" ]; then rc=0; fi
              exit "$rc"
          resources:
            requests: {cpu: "4", memory: 2Gi}
            limits: {cpu: "4", memory: 2Gi}   # --threads 4: one worker per CPU
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: surfnav-results

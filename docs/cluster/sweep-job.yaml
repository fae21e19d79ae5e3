# A sweep over 8 pods with a Kubernetes Indexed Job: each pod runs one shard, its index from
# JOB_COMPLETION_INDEX (set by Kubernetes in Indexed mode, 0-based), and writes
# /results/sweep-IIII-of-0008.parquet. `--shards` must equal `completions`.
# The image needs the edrill binary (`cargo install --path crates/edrill-cli`); the sweep file
# comes from a ConfigMap (`kubectl create configmap edrill-sweep --from-file=sweep.toml`), the
# results go to a shared volume (a ReadWriteMany claim), merged with merge.sql.
apiVersion: batch/v1
kind: Job
metadata:
  name: edrill-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: edrill
          image: registry.example.com/edrill:latest
          command: ["edrill", "sweep", "/config/sweep.toml", "--shards", "8",
                    "--out", "/results", "--quiet"]
          resources:
            requests: { cpu: "2", memory: "1Gi" }
          volumeMounts:
            - { name: config, mountPath: /config }
            - { name: results, mountPath: /results }
      volumes:
        - name: config
          configMap: { name: edrill-sweep }
        - name: results
          persistentVolumeClaim: { claimName: edrill-results }

# A Kubernetes Indexed Job: one pod per shard. JOB_COMPLETION_INDEX counts from 0,
# usvbench shards from 1, hence the + 1. The results volume must be shared
# (ReadWriteMany); run `usvbench merge /results/shard_* --out /results/merged`
# as a second Job once this one has completed.
apiVersion: batch/v1
kind: Job
metadata:
  name: usvbench-mc
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: usvbench
          image: usvbench:latest
          command: ["/bin/bash", "-c"]
          args:
            - >-
              usvbench montecarlo /sweeps/paper_straight_mc.json
              --out /results/shard_$((JOB_COMPLETION_INDEX + 1))
              --shard $((JOB_COMPLETION_INDEX + 1))/8 --threads 2 --no-figures
          resources:
            requests: {cpu: "2"}
          volumeMounts:
            - {name: results, mountPath: /results}
            - {name: sweeps, mountPath: /sweeps}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: usvbench-results}
        - name: sweeps
          configMap: {name: usvbench-sweeps}

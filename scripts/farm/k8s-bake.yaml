# A sharded bake on Kubernetes (docs/baker.md, "A farm"): an Indexed Job of N pods, pod I bakes
# shard I/N (JOB_COMPLETION_INDEX, 0-based, is the shard index), then a merge Job. Kubernetes has
# no dependency between Jobs, so the merge Job starts suspended and is released once the bake
# Job is Complete:
#   kubectl apply -f scripts/farm/k8s-bake.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/meridian-bake
#   kubectl patch job meridian-merge -p '{"spec":{"suspend":false}}'
# Shared storage: every pod mounts the same ReadWriteMany volume (claim `meridian-bakes`, e.g.
# NFS or CephFS) at /bakes; the parts go to /bakes/parts/part-I.mbake. Each part is written to
# a temporary file beside it and renamed (atomic on one file system), so a pod killed and
# retried by the Job never leaves a half-written part. The image holds the `meridian` program;
# the world is generated (town) or read from /bakes (a glTF).
apiVersion: batch/v1
kind: Job
metadata:
  name: meridian-bake
spec:
  completionMode: Indexed
  completions: 4          # N, the shard count: also in --shard below
  parallelism: 4          # pods at once (M machines)
  backoffLimit: 8         # retries over all pods; a retried shard rebakes the same bytes
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: meridian:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              meridian bake --scene town --size 2000 --seed 1 --quiet
              --shard "${JOB_COMPLETION_INDEX}/4"
              --out "/bakes/parts/part-${JOB_COMPLETION_INDEX}.mbake"
          resources:
            requests: {cpu: "16", memory: "8Gi"}
            limits: {memory: "12Gi"}
          volumeMounts:
            - {name: bakes, mountPath: /bakes}
      volumes:
        - name: bakes
          persistentVolumeClaim: {claimName: meridian-bakes}
---
# The merge: run it after job/meridian-bake is Complete (see the top). It refuses, naming the
# part, when a part is missing or belongs to another bake, and then writes nothing.
apiVersion: batch/v1
kind: Job
metadata:
  name: meridian-merge
spec:
  backoffLimit: 2
  suspend: true           # released by the patch above
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: meridian:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              meridian merge /bakes/parts/part-0.mbake /bakes/parts/part-1.mbake
              /bakes/parts/part-2.mbake /bakes/parts/part-3.mbake --out /bakes/world.mbake
          resources:
            requests: {cpu: "1", memory: "2Gi"}
          volumeMounts:
            - {name: bakes, mountPath: /bakes}
      volumes:
        - name: bakes
          persistentVolumeClaim: {claimName: meridian-bakes}

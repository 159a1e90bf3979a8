# The example mobility map on Kubernetes: 4 shards as one Indexed Job, writing to a shared
# volume, then a check of the dataset.
#
#   docker build -f deploy/docker/Dockerfile -t tractive:latest .   # and push/load it
#   kubectl apply -f deploy/k8s/map-job.yaml
#   kubectl wait --for=condition=complete job/tractive-map-example-check --timeout=2h
#
# Documents in this file:
#   1. PersistentVolumeClaim tractive-map-output: the output volume, ReadWriteMany because
#      all 4 pods write into it at once (pick a storage class that offers RWX: NFS, CephFS,
#      a cloud file store...).
#   2. Job tractive-map-example: completionMode Indexed, completions 4. The pod of completion
#      index I runs `tractive map ... --shard I/4`; a failed pod is replaced by one with the
#      same index. The N of --shard must equal `completions`.
#   3. Job tractive-map-example-check: waits (init container) until the 4 shard markers exist
#      on the volume, then runs `tractive map-check`. Its exit status says whether every
#      point of the map is present exactly once.
#
# Resuming: a shard that completed leaves /output/example/shards/I-of-4.json and is skipped
# when run again, so deleting and re-applying the Jobs (`kubectl delete job
# tractive-map-example tractive-map-example-check; kubectl apply -f ...`) recomputes only
# the shards that did not finish. The PVC (and the data) survive `kubectl delete job`.
#
# $(JOB_COMPLETION_INDEX) in the command is Kubernetes' own variable reference, replaced by
# the kubelet before `sh` runs. The Job controller defines JOB_COMPLETION_INDEX in every
# container of an Indexed Job (Kubernetes >= 1.22); the explicit `env` entry below defines
# it from the pod's completion-index annotation on any version, so the reference always
# resolves.
#
# The image's /opt/tractive/data is the repository's data/ (see deploy/docker/Dockerfile).
# To run a map of your own, mount a ConfigMap or volume with it and change the path.
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: tractive-map-output
  labels:
    app.kubernetes.io/name: tractive
spec:
  accessModes:
    - ReadWriteMany
  # storageClassName: nfs-client   # a class with ReadWriteMany support on your cluster
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: tractive-map-example
  labels:
    app.kubernetes.io/name: tractive
    app.kubernetes.io/component: map
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  # Retries across all indexes before the Job is marked failed.
  backoffLimit: 8
  template:
    metadata:
      labels:
        app.kubernetes.io/name: tractive
        app.kubernetes.io/component: map
    spec:
      restartPolicy: Never
      containers:
        - name: map
          image: tractive:latest
          # A locally built image (kind, minikube, a node's cache) is used as it is.
          imagePullPolicy: IfNotPresent
          env:
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          command:
            - sh
            - -c
            - >-
              exec tractive map /opt/tractive/data/maps/example.toml
              --data /opt/tractive/data
              --shard "$(JOB_COMPLETION_INDEX)/4"
              --out /output/example
              --jobs 1
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 4Gi
          volumeMounts:
            - name: output
              mountPath: /output
      volumes:
        - name: output
          persistentVolumeClaim:
            claimName: tractive-map-output
---
apiVersion: batch/v1
kind: Job
metadata:
  name: tractive-map-example-check
  labels:
    app.kubernetes.io/name: tractive
    app.kubernetes.io/component: map-check
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 2
  # Gives up if the map has not finished within 12 hours.
  activeDeadlineSeconds: 43200
  template:
    metadata:
      labels:
        app.kubernetes.io/name: tractive
        app.kubernetes.io/component: map-check
    spec:
      restartPolicy: Never
      initContainers:
        - name: wait-for-shards
          image: tractive:latest
          imagePullPolicy: IfNotPresent
          command:
            - sh
            - -c
            - >-
              for i in 0 1 2 3; do
              until [ -f "/output/example/shards/$i-of-4.json" ]; do sleep 10; done;
              done
          resources:
            requests:
              cpu: 10m
              memory: 16Mi
          volumeMounts:
            - name: output
              mountPath: /output
              readOnly: true
      containers:
        - name: map-check
          image: tractive:latest
          imagePullPolicy: IfNotPresent
          command:
            - tractive
            - map-check
            - /output/example
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 4Gi
          volumeMounts:
            - name: output
              mountPath: /output
              readOnly: true
      volumes:
        - name: output
          persistentVolumeClaim:
            claimName: tractive-map-output

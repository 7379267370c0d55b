# `otaform sweep` on Kubernetes (docs/theory.md, "Sweeps on a cluster"): an Indexed Job of N
# pods, pod I running shard I/N of the sweep (JOB_COMPLETION_INDEX, set by Kubernetes, names I),
# each writing its part to the shared volume; then `otaform sweep merge` of the N folders gives
# the sweep.csv and heatmap.png of the whole sweep. The sweep file and its scenario in a
# ConfigMap; image: tools/image.sh, pushed to a registry the cluster pulls from.
#   kubectl create configmap otaform-sweep --from-file=sweep.json=scenarios/sweep-mu-T.json \
#       --from-file=paper.json=scenarios/paper.json
#   kubectl apply -f docs/kubernetes/sweep-job.yaml
#   kubectl wait --for=condition=complete job/otaform-sweep --timeout=2h
#   then, in a pod with the volume: otaform sweep merge /out/sweep/shard-* --out /out/sweep/all
apiVersion: batch/v1
kind: Job
metadata:
  name: otaform-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: otaform
        app.kubernetes.io/component: sweep
    spec:
      restartPolicy: Never
      containers:
        - name: otaform
          image: registry.example.com/otaform:latest
          command: ["/bin/sh", "-c"]
          args:
            - exec otaform sweep /sweep/sweep.json --shard JOB_COMPLETION_INDEX/8
              --out "/out/sweep/shard-$JOB_COMPLETION_INDEX" --no-plots
          volumeMounts:
            - {name: sweep, mountPath: /sweep, readOnly: true}
            - {name: out, mountPath: /out}
      volumes:
        - name: sweep
          configMap: {name: otaform-sweep}
        - name: out
          persistentVolumeClaim: {claimName: otaform-out}

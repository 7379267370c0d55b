# otaform on Kubernetes (docs/deployment.md, "Kubernetes"): one pod per agent from a StatefulSet
# (pod ordinal = agent id), the orchestrator and the channel service in a Job, the scenario in a
# ConfigMap, the metrics on a PersistentVolumeClaim. Pod networks rarely carry multicast, so the
# agents find the control pod by its DNS name (--peers); the control pod answers every agent that
# announces itself. Image: tools/image.sh, pushed to a registry the cluster pulls from.
#   kubectl create configmap otaform-scenario --from-file=scenario.json=scenarios/paper.json
#   kubectl apply -f docs/kubernetes/otaform.yaml
#   kubectl wait --for=condition=complete job/otaform-control --timeout=30m
#   kubectl delete statefulset otaform-agent   # the agents idle once the run is over
apiVersion: v1
kind: Service
metadata:
  name: otaform
spec:
  clusterIP: None                 # headless: a DNS name per pod, no load balancing
  publishNotReadyAddresses: true  # names resolve as soon as the pods have addresses
  selector:
    app.kubernetes.io/name: otaform
  ports:
    - name: dds-discovery
      protocol: UDP
      port: 7400
---
apiVersion: batch/v1
kind: Job
metadata:
  name: otaform-control
spec:
  backoffLimit: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: otaform
        app.kubernetes.io/component: control
    spec:
      hostname: control   # DNS: control.otaform
      subdomain: otaform
      restartPolicy: Never
      containers:
        - name: otaform
          image: registry.example.com/otaform:latest
          args: ["host", "/scenario/scenario.json", "--roles", "orchestrator,channel",
                 "--domain", "42", "--transport", "udp", "--out", "/out/run",
                 "--discovery-timeout", "120", "--no-plots"]
          volumeMounts:
            - {name: scenario, mountPath: /scenario, readOnly: true}
            - {name: out, mountPath: /out}
      volumes:
        - name: scenario
          configMap: {name: otaform-scenario}
        - name: out
          persistentVolumeClaim: {claimName: otaform-out}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: otaform-agent
spec:
  serviceName: otaform
  replicas: 6                      # the scenario's number of agents
  podManagementPolicy: Parallel    # every agent at once: the orchestrator waits for all of them
  selector:
    matchLabels:
      app.kubernetes.io/name: otaform
      app.kubernetes.io/component: agent
  template:
    metadata:
      labels:
        app.kubernetes.io/name: otaform
        app.kubernetes.io/component: agent
    spec:
      containers:
        - name: otaform
          image: registry.example.com/otaform:latest
          # Pod otaform-agent-3 runs agent 3. A failed start (the control pod's name not yet in
          # DNS) exits and the pod restarts; once the run is over the agent idles.
          command: ["/bin/sh", "-c"]
          args:
            - >-
              ORDINAL="${HOSTNAME##*-}";
              otaform host /scenario/scenario.json --roles "agents=$ORDINAL" --domain 42
              --transport udp --peers control.otaform --out /tmp/out || exit 1;
              exec sleep 2147483647
          volumeMounts:
            - {name: scenario, mountPath: /scenario, readOnly: true}
      volumes:
        - name: scenario
          configMap: {name: otaform-scenario}
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: otaform-out
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests:
      storage: 1Gi

#!/usr/bin/env python3
"""Syntax and structure of the container manifests, without an engine or a cluster.

  check_manifests.py KUBERNETES_YAML COMPOSE_YAML SERVICES SWEEP_JOB_YAML SWEEP_SBATCH

KUBERNETES_YAML (docs/kubernetes/otaform.yaml) parses as YAML, and its StatefulSet derives each
pod's agent id from its ordinal and names the headless Service; COMPOSE_YAML (written by
`otaform compose`) parses, has the services named (comma-separated), each running `otaform host`
with --roles on the one network, with the scenario folder mounted read-only, and docker-compose
(1.29, the Compose Specification's schema; no engine needed) finds it valid. SWEEP_JOB_YAML
(docs/kubernetes/sweep-job.yaml) is an Indexed Job whose N pods run `otaform sweep --shard
JOB_COMPLETION_INDEX/N` into a folder per index; SWEEP_SBATCH (docs/slurm/sweep.sbatch) is a job
array 0..N-1 running `--shard SLURM_ARRAY_TASK_ID/N`. Exit 1 naming the first field that is not
as expected.
"""
import re
import shutil
import subprocess
import sys

import yaml


def expect(condition, what):
    if not condition:
        print(f"check_manifests: {what}", file=sys.stderr)
        sys.exit(1)


def check_kubernetes(path):
    with open(path) as f:
        docs = [d for d in yaml.safe_load_all(f) if d is not None]
    kinds = {d.get("kind"): d for d in docs}
    for kind in ("Service", "Job", "StatefulSet", "PersistentVolumeClaim"):
        expect(kind in kinds, f"{path}: no {kind}, expected one")
    for d in docs:
        expect("apiVersion" in d and "metadata" in d and "name" in d["metadata"],
               f"{path}: a {d.get('kind')} without apiVersion or metadata.name")
    service = kinds["Service"]
    expect(service["spec"].get("clusterIP") == "None",
           f"{path}: Service.spec.clusterIP = {service['spec'].get('clusterIP')!r}, expected 'None' (headless)")
    sts = kinds["StatefulSet"]
    spec = sts["spec"]
    expect(spec.get("serviceName") == service["metadata"]["name"],
           f"{path}: StatefulSet.spec.serviceName = {spec.get('serviceName')!r}, expected the Service's name")
    expect(isinstance(spec.get("replicas"), int) and spec["replicas"] > 0,
           f"{path}: StatefulSet.spec.replicas = {spec.get('replicas')!r}, expected a positive integer")
    labels = spec["template"]["metadata"]["labels"]
    for key, value in spec["selector"]["matchLabels"].items():
        expect(labels.get(key) == value,
               f"{path}: StatefulSet selector {key}={value} does not select its pod template")
    container = spec["template"]["spec"]["containers"][0]
    script = " ".join(container.get("args", []))
    expect(container.get("command", [None])[0] == "/bin/sh",
           f"{path}: StatefulSet container command = {container.get('command')!r}, expected /bin/sh -c")
    expect('${HOSTNAME##*-}' in script and '--roles "agents=$ORDINAL"' in script,
           f"{path}: StatefulSet args = {script!r}, expected agents=$ORDINAL from the hostname")
    job = kinds["Job"]["spec"]["template"]["spec"]
    expect(job.get("subdomain") == service["metadata"]["name"],
           f"{path}: Job pod subdomain = {job.get('subdomain')!r}, expected the Service's name")
    expect(f"--peers {job.get('hostname')}.{job.get('subdomain')}" in script,
           f"{path}: the agents' --peers do not name the Job's pod {job.get('hostname')}.{job.get('subdomain')}")
    expect("orchestrator,channel" in job["containers"][0]["args"],
           f"{path}: the Job does not run --roles orchestrator,channel")


def check_compose(path, services):
    with open(path) as f:
        doc = yaml.safe_load(f)
    expect(sorted(doc.get("services", {})) == sorted(services),
           f"{path}: services = {sorted(doc.get('services', {}))}, expected {sorted(services)}")
    networks = list(doc.get("networks", {}))
    expect(len(networks) == 1, f"{path}: networks = {networks}, expected one")
    for name, service in doc["services"].items():
        command = service.get("command", [])
        expect(isinstance(service.get("image"), str), f"{path}: services.{name}.image missing")
        expect(command[:1] == ["host"] and "--roles" in command,
               f"{path}: services.{name}.command = {command}, expected host ... --roles ROLES")
        expect(service.get("networks") == networks,
               f"{path}: services.{name}.networks = {service.get('networks')}, expected {networks}")
        volumes = service.get("volumes", [])
        expect(any(v.endswith(":/scenario:ro") for v in volumes),
               f"{path}: services.{name}.volumes = {volumes}, expected the scenario folder read-only")
    docker_compose = shutil.which("docker-compose")
    expect(docker_compose, "docker-compose is not installed (tools/setup.sh installs it): it "
                           "validates the compose file")
    checked = subprocess.run([docker_compose, "-f", path, "config", "--quiet"],
                             capture_output=True, text=True)
    expect(checked.returncode == 0, f"{path}: docker-compose config: {checked.stderr.strip()}")


def check_sweep_job(path):
    with open(path) as f:
        docs = [d for d in yaml.safe_load_all(f) if d is not None]
    expect(len(docs) == 1 and docs[0].get("kind") == "Job", f"{path}: expected one Job")
    spec = docs[0]["spec"]
    expect(spec.get("completionMode") == "Indexed",
           f"{path}: Job.spec.completionMode = {spec.get('completionMode')!r}, expected 'Indexed'")
    n = spec.get("completions")
    expect(isinstance(n, int) and n > 0 and spec.get("parallelism") == n,
           f"{path}: completions {n!r}, parallelism {spec.get('parallelism')!r}: expected N and N")
    script = " ".join(spec["template"]["spec"]["containers"][0].get("args", []))
    expect(f"otaform sweep /sweep/sweep.json --shard JOB_COMPLETION_INDEX/{n}" in script,
           f"{path}: args = {script!r}, expected --shard JOB_COMPLETION_INDEX/{n}")
    expect("$JOB_COMPLETION_INDEX" in script.split("--out", 1)[-1],
           f"{path}: args = {script!r}, expected an --out folder per index")


def check_sbatch(path):
    with open(path) as f:
        text = f.read()
    array = re.search(r"^#SBATCH --array=0-(\d+)$", text, re.M)
    expect(array, f"{path}: no '#SBATCH --array=0-M' line (the array must count from 0)")
    n = int(array.group(1)) + 1
    expect(f"--shard SLURM_ARRAY_TASK_ID/{n}" in text,
           f"{path}: expected --shard SLURM_ARRAY_TASK_ID/{n} for the array of {n}")
    expect("${SLURM_ARRAY_TASK_ID}" in text.split("--out", 1)[-1],
           f"{path}: expected an --out folder per task")


if __name__ == "__main__":
    expect(len(sys.argv) == 6, "usage: check_manifests.py KUBERNETES_YAML COMPOSE_YAML SERVICES "
                               "SWEEP_JOB_YAML SWEEP_SBATCH")
    check_kubernetes(sys.argv[1])
    check_compose(sys.argv[2], sys.argv[3].split(","))
    check_sweep_job(sys.argv[4])
    check_sbatch(sys.argv[5])
    print("check_manifests: ok")

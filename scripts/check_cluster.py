#!/usr/bin/env python3
"""The cluster files of docs/cluster/ on a real scheduler and against the Kubernetes API schema.

Usage: check_cluster.py EDRILL   (as root: it starts munge and SLURM's daemons)

1. SLURM: a one-node cluster on this machine only (Debian's slurm-wlm and munge; slurmctld and
   slurmd on loopback ports of their own, state in a new folder, stopped at the end). The job
   script docs/cluster/sweep.slurm is submitted as written (`sbatch --wait`), with only what a
   2-core node needs changed on the command line (one CPU and 200 MB a task), on the shipped
   sweep cut to 16 cases: 8 array tasks, one shard each. docs/cluster/merge.sql then merges the
   8 Parquet files, which must equal the unsharded run row for row.
   docs/cluster/design.slurm then runs the embedded design example as 8 shards, which
   `edrill design --merge` reports as the unsharded search: the same rig, candidates and failures.
2. Kubernetes: docs/cluster/sweep-job.yaml validated, strictly (no unknown field), against the
   Kubernetes API's schema by kubernetes-validate (its schemas ship with it: nothing is fetched);
   a copy with a misspelt field and one with a wrong type must fail, which shows the check sees
   them.
Exits 1 with the reasons on failure.
"""

import json
import os
import pathlib
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import duckdb

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASES = 16


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_munge(failures):
    """munged, as its own user, unless one answers already."""
    if subprocess.run("munge -n | unmunge", shell=True, capture_output=True).returncode == 0:
        return None
    run_dir = pathlib.Path("/run/munge")
    run_dir.mkdir(parents=True, exist_ok=True)
    user = pwd.getpwnam("munge")
    os.chown(run_dir, user.pw_uid, user.pw_gid)
    subprocess.run(["su", "-s", "/bin/sh", "munge", "-c", "/usr/sbin/munged"], check=True)
    for _ in range(50):
        if subprocess.run("munge -n | unmunge", shell=True, capture_output=True).returncode == 0:
            return pathlib.Path("/run/munge/munged.pid")
        time.sleep(0.1)
    failures.append("slurm: munged did not start")
    return None


def slurm_conf(work):
    host = socket.gethostname()
    conf = work / "slurm.conf"
    conf.write_text(f"""ClusterName=edrill-check
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation={work}/state
SlurmdSpoolDir={work}/spool
SlurmctldPidFile={work}/slurmctld.pid
SlurmdPidFile={work}/slurmd.pid
SlurmctldLogFile={work}/slurmctld.log
SlurmdLogFile={work}/slurmd.log
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
NodeName={host} CPUs={os.cpu_count()} RealMemory=2000 State=UNKNOWN
PartitionName=check Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
    for d in ("state", "spool"):
        (work / d).mkdir()
    return conf


def stop(pidfile):
    try:
        os.kill(int(pidfile.read_text().strip()), signal.SIGTERM)
    except (OSError, ValueError):
        pass


def slurm(edrill, work, failures):
    conf = slurm_conf(work)
    env = {**os.environ, "SLURM_CONF": str(conf)}
    munged = start_munge(failures)
    started = []
    try:
        for daemon in ("slurmctld", "slurmd"):
            subprocess.run([daemon, "-f", str(conf)], env=env, check=True)
            started.append(work / f"{daemon}.pid")
        for _ in range(100):
            state = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True,
                                   text=True).stdout.strip()
            if state == "idle":
                break
            time.sleep(0.2)
        else:
            failures.append(f"slurm: the node is {state!r}, not idle: "
                            f"{(work / 'slurmd.log').read_text()[-800:]}")
            return
        spec = work / "sweep.toml"
        spec.write_text((ROOT / "scenarios" / "sweep.toml").read_text()
                        .replace("cases = 200", f"cases = {CASES}"))
        path = f"{pathlib.Path(edrill).resolve().parent}:{os.environ['PATH']}"
        start = time.time()
        job = subprocess.run(
            ["sbatch", "--wait", f"--chdir={work}", "--cpus-per-task=1", "--mem=200M",
             f"--export=ALL,PATH={path}", str(ROOT / "docs" / "cluster" / "sweep.slurm"),
             str(spec)],
            env=env, capture_output=True, text=True, timeout=900)
        if job.returncode != 0:
            logs = "".join(p.read_text() for p in work.glob("edrill-sweep-*.log"))
            failures.append(f"slurm: sbatch --wait failed ({job.returncode}): {job.stderr} {logs[-800:]}")
            return
        shards = sorted(work.glob("results/sweep-*-of-0008.parquet"))
        if len(shards) != 8:
            failures.append(f"slurm: {len(shards)} shards written, not 8: {shards}")
            return
        subprocess.run([edrill, "sweep", str(spec), "--quiet", "--out", str(work / "whole")],
                       check=True, stdout=subprocess.DEVNULL)
        con = duckdb.connect()
        query = (ROOT / "docs" / "cluster" / "merge.sql").read_text().replace(
            "'out/", f"'{work}/results/")
        con.sql(query).fetchall()
        merged = con.sql("SELECT * FROM sweep").fetchall()
        whole = con.sql(f"SELECT * FROM read_parquet('{work}/whole/sweep-0001-of-0001.parquet') "
                        "ORDER BY \"case\"").fetchall()
        if len(merged) != CASES or merged != whole:
            failures.append(f"slurm: the merged shards ({len(merged)} rows) differ from the "
                            f"unsharded run ({len(whole)} rows)")
        print(f"check_cluster: slurm: docs/cluster/sweep.slurm ran as an 8-task array on a "
              f"one-node SLURM in {time.time() - start:.1f} s; merge.sql's {len(merged)} rows "
              f"equal the unsharded run")
        design(edrill, work, env, path, failures)
    finally:
        for pidfile in reversed(started):
            stop(pidfile)
        if munged:
            stop(munged)


def design(edrill, work, env, path, failures):
    """docs/cluster/design.slurm as written: 8 shards of the embedded design example, merged
    by `edrill design --merge`, report the unsharded search's rigs, candidates and failures."""
    spec = work / "design.toml"
    spec.write_text(subprocess.run([edrill, "example", "design"], check=True,
                                   capture_output=True, text=True).stdout)
    start = time.time()
    job = subprocess.run(
        ["sbatch", "--wait", f"--chdir={work}", "--mem=200M", f"--export=ALL,PATH={path}",
         str(ROOT / "docs" / "cluster" / "design.slurm"), str(spec)],
        env=env, capture_output=True, text=True, timeout=900)
    if job.returncode != 0:
        logs = "".join(p.read_text() for p in work.glob("edrill-design-*.log"))
        failures.append(f"slurm: the design array failed ({job.returncode}): {job.stderr} {logs[-800:]}")
        return
    kept = sorted(work.glob("results/design-*-of-0008.json"))
    if len(kept) != 8:
        failures.append(f"slurm: {len(kept)} design shards kept, not 8")
        return
    run = lambda *a: json.loads(subprocess.run([edrill, "design", str(spec), "--json", "--quiet",
                                                *a], check=True, capture_output=True,
                                               text=True).stdout)
    merged, whole = run("--merge", str(work / "results")), run()
    for key in ("chosen", "feasible", "pruned", "failures", "candidates_run"):
        if merged[key] != whole[key]:
            failures.append(f"slurm: the merged design's {key} differs from the unsharded run's")
    print(f"check_cluster: slurm: docs/cluster/design.slurm ran as an 8-task array in "
          f"{time.time() - start:.1f} s; its shards merged report the unsharded search's rig")


def kubernetes(failures):
    validate = [str(pathlib.Path(sys.executable).parent / "kubernetes-validate"), "--strict"]
    manifest = ROOT / "docs" / "cluster" / "sweep-job.yaml"
    ok = subprocess.run(validate + [str(manifest)], capture_output=True, text=True)
    if ok.returncode != 0 or "passed" not in ok.stdout:
        failures.append(f"kubernetes: {manifest.name} fails the API schema: {ok.stdout}{ok.stderr}")
    text = manifest.read_text()
    with tempfile.TemporaryDirectory() as tmp:
        for what, broken in [("a misspelt field", text.replace("completionMode:", "completionMod:")),
                             ("a wrong type", text.replace("completions: 8", "completions: eight"))]:
            if broken == text:
                failures.append(f"kubernetes: the control with {what} changed nothing")
                continue
            bad = pathlib.Path(tmp) / "bad.yaml"
            bad.write_text(broken)
            if subprocess.run(validate + [str(bad)], capture_output=True).returncode == 0:
                failures.append(f"kubernetes: a manifest with {what} passed the validator")
    print(f"check_cluster: kubernetes: {manifest.name} passes the Kubernetes API schema, "
          f"strictly; a misspelt field and a wrong type are caught")


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    edrill = sys.argv[1]
    failures = []
    if os.geteuid() != 0:
        raise SystemExit("check_cluster: run as root (it starts munge and SLURM's daemons)")
    for tool in ("slurmctld", "slurmd", "sbatch", "munged"):
        if shutil.which(tool) is None and not pathlib.Path(f"/usr/sbin/{tool}").exists():
            raise SystemExit(f"check_cluster: no {tool}: install slurm-wlm and munge")
    with tempfile.TemporaryDirectory() as tmp:
        slurm(edrill, pathlib.Path(tmp), failures)
    kubernetes(failures)
    if failures:
        print("check_cluster: FAILED", *failures, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print("check_cluster: passed")


if __name__ == "__main__":
    main()

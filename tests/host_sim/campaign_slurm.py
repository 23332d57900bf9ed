#!/usr/bin/python3
"""The campaign on Slurm: a one-node cluster on this machine, started and stopped here.

munged (its own key and socket), slurmctld and slurmd on localhost with a slurm.conf in
WORKDIR; the job array and merge job that `stewart_campaign slurm` writes are submitted
with its submit.sh; the merged results must equal, run for run, the same campaign run by
GNU parallel. Exit 77 (ctest: skipped) with the reason when such a cluster cannot start
here (not root, daemons missing or refusing to start: their logs are printed).

    campaign_slurm.py STEWART_SIM WORKDIR
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from ports import free_port  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = [sys.executable, os.path.join(ROOT, "tools", "campaign", "stewart_campaign.py")]
SPEC = os.path.join(ROOT, "tools", "campaign", "specs", "smoke.toml")
SKIP = 77


def skip(why, logs=()):
    print(f"SKIPPED: a one-node Slurm cannot start here: {why}")
    for path in logs:
        if os.path.exists(path):
            with open(path, errors="replace") as f:
                print(f"--- {path} (last lines)\n" + "".join(f.readlines()[-15:]))
    sys.exit(SKIP)


def fail(why):
    sys.exit(f"FAIL: {why}")


def comparable(path):
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    return [{k: v for k, v in r.items() if k != "timing"} for r in lines[1:]]


def main():
    sim, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if os.geteuid() != 0:
        skip("the daemons need root (slurmd runs jobs as their user), and this test runs as "
             f"uid {os.geteuid()}")
    for prog in ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "parallel"):
        if shutil.which(prog) is None and not os.path.exists(f"/usr/sbin/{prog}"):
            skip(f"{prog} is not installed (toolchain/deps.sh installs slurm-wlm, munge and parallel)")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chmod(work, 0o755)
    node = socket.gethostname().split(".")[0]
    procs = []
    env = dict(os.environ, SLURM_CONF=os.path.join(work, "slurm.conf"))
    munge_socket = os.path.join(work, "munge", "munge.socket.2")
    logs = [os.path.join(work, n) for n in ("munged.log", "slurmctld.log", "slurmd.log")]

    def stop():
        subprocess.run(["scancel", "--user", "root"], env=env, capture_output=True)
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    try:
        # munge: its own key, socket and files, so that nothing of the machine's is used.
        os.makedirs(os.path.join(work, "munge"), mode=0o700)
        key = os.path.join(work, "munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        munged = shutil.which("munged") or "/usr/sbin/munged"
        procs.append(subprocess.Popen([munged, "--foreground", "--force", f"--key-file={key}",
                                       f"--socket={munge_socket}", f"--pid-file={work}/munge/munged.pid",
                                       f"--log-file={logs[0]}", f"--seed-file={work}/munge/munged.seed"],
                                      stdout=subprocess.DEVNULL, stderr=open(logs[0] + ".err", "w")))
        for _ in range(100):
            if os.path.exists(munge_socket):
                break
            time.sleep(0.05)
        else:
            skip("munged did not open its socket", logs + [logs[0] + ".err"])
        ctl_port, d_port = free_port(socket.SOCK_STREAM), free_port(socket.SOCK_STREAM)  # slurmctld and slurmd: TCP
        os.makedirs(os.path.join(work, "state"))
        os.makedirs(os.path.join(work, "spool"))
        with open(env["SLURM_CONF"], "w") as f:
            f.write(f"""ClusterName=stewart-test
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={ctl_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={munge_socket}
CredType=cred/munge
StateSaveLocation={work}/state
SlurmdSpoolDir={work}/spool
SlurmctldPidFile={work}/slurmctld.pid
SlurmdPidFile={work}/slurmd.pid
SlurmctldLogFile={logs[1]}
SlurmdLogFile={logs[2]}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName={node} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=stewart Nodes={node} Default=YES MaxTime=INFINITE State=UP
""")
        ctld = shutil.which("slurmctld") or "/usr/sbin/slurmctld"
        slurmd = shutil.which("slurmd") or "/usr/sbin/slurmd"
        procs.append(subprocess.Popen([ctld, "-D", "-i", "-f", env["SLURM_CONF"]], env=env,
                                      stdout=subprocess.DEVNULL, stderr=open(logs[1] + ".err", "w")))
        time.sleep(1.0)
        procs.append(subprocess.Popen([slurmd, "-D", "-N", node, "-f", env["SLURM_CONF"]], env=env,
                                      stdout=subprocess.DEVNULL, stderr=open(logs[2] + ".err", "w")))
        state = ""
        for _ in range(150):
            if any(p.poll() is not None for p in procs):
                skip("a daemon exited at start", logs + [x + ".err" for x in logs])
            p = subprocess.run(["sinfo", "-h", "-N", "-o", "%T"], env=env, capture_output=True, text=True)
            state = p.stdout.strip()
            if state == "idle":
                break
            time.sleep(0.2)
        else:
            skip(f"the node did not come up idle (sinfo says '{state}')", logs + [x + ".err" for x in logs])
        print(f"ok: one-node cluster up: node {node}, slurmctld on port {ctl_port}, slurmd on {d_port}")

        manifest = os.path.join(work, "manifest.jsonl")
        subprocess.run(TOOL + ["plan", SPEC, "--out", manifest], check=True, capture_output=True)
        # The reference: GNU parallel, four shards.
        par = os.path.join(work, "parallel")
        cmd = subprocess.run(TOOL + ["parallel", manifest, "--shards", "4", "--out", par + "/results", "--sim", sim],
                             check=True, capture_output=True, text=True).stdout
        subprocess.run(["bash", "-c", cmd], check=True, capture_output=True)
        ref = comparable(par + "/report/results.jsonl")
        # Slurm: the scripts as a user gets them, submitted with their submit.sh.
        res = os.path.join(work, "slurm", "results")
        subprocess.run(TOOL + ["slurm", manifest, "--shards", "4", "--jobs", "1", "--out", res, "--scripts",
                               work + "/slurm", "--time", "00:10:00", "--sim", sim], check=True, capture_output=True)
        p = subprocess.run(["bash", work + "/slurm/submit.sh"], env=env, capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"submit.sh: {p.stderr}")
        print(f"ok: submitted: {p.stdout.strip()}")
        array_job = p.stdout.split()[2]
        merged = os.path.join(work, "slurm", "report", "results.jsonl")
        seen_tasks = set()
        deadline = time.time() + 300
        while time.time() < deadline:
            q = subprocess.run(["squeue", "-h", "-o", "%i %j %T"], env=env, capture_output=True, text=True).stdout
            for line in q.split("\n"):
                if line.startswith(array_job + "_"):
                    seen_tasks.add(line.split()[0])
            if not q.strip():
                break
            time.sleep(0.5)
        else:
            fail("the jobs did not finish within 300 s:\n" + q)
        outs = sorted(f for f in os.listdir(work + "/slurm") if f.startswith("slurm-"))
        print(f"ok: the jobs ended; their outputs: {', '.join(outs)}")
        tasks = [f for f in outs if f.startswith(f"slurm-{array_job}_")]
        if len(tasks) != 4 or not any(f.startswith("slurm-merge-") for f in outs):
            fail(f"expected four array tasks and a merge job, got {outs}")
        with open(os.path.join(work, "slurm", [f for f in outs if f.startswith("slurm-merge-")][0])) as f:
            merge_out = f.read()
        if "runs merged" not in merge_out:
            fail(f"the merge job did not merge:\n{merge_out}")
        if sorted(os.listdir(res)) != [f"shard-{k}-of-4.jsonl" for k in range(1, 5)]:
            fail(f"the array did not write four shards: {os.listdir(res)}")
        got = comparable(merged)
        if got != ref:
            diff = [a["id"] for a, b in zip(got, ref) if a != b]
            fail(f"the Slurm campaign differs from the GNU parallel one in {len(diff)} runs: {diff[:5]}")
        print(f"ok: the Slurm job array ({len(tasks)} tasks) and its dependent merge equal the GNU parallel "
              f"campaign run for run ({len(got)} runs)")
        print("campaign_slurm: all checks passed")
    finally:
        stop()


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""stewart_campaign: Monte Carlo campaigns of stewart_sim runs, on one machine, on GNU
parallel or on Slurm.

    stewart_campaign plan SPEC.toml [--out MANIFEST] [--runs N]
    stewart_campaign run MANIFEST [--shard K/N] [--jobs J] [--out DIR] [--sim PATH] [--timeout S]
    stewart_campaign merge MANIFEST [--results DIR ...] [--out DIR] [--compare RESULTS.jsonl]
                                    [--label TEXT] [--compare-label TEXT]
    stewart_campaign slurm MANIFEST --shards N [--jobs J] [--out DIR] [--scripts DIR]
                                    [--partition P] [--time HH:MM:SS]
    stewart_campaign parallel MANIFEST --shards N [--jobs J] [--parallel-jobs P]
                                       [--sshlogin HOSTS] [--out DIR]

plan fixes every run of the spec (tools/campaign/campaign_spec.py) in a manifest. run
runs one shard, run K-1, K-1+N, ... of the manifest, J at a time, each through stewart_sim
(the SIL path), and appends one JSON line per run to DIR/shard-K-of-N.jsonl; started
again it skips the runs that file already has, so a killed shard loses nothing and counts
nothing twice. merge checks that every run is there exactly once and writes the report
(campaign_report.py). slurm writes a job array (one task per shard) with the merge as a
dependent job; parallel prints the GNU parallel command line. Exit 0 on success, 1 when a
step failed (merge: runs missing or twice), 2 for bad arguments or a bad spec.
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign_judge  # noqa: E402
import campaign_spec  # noqa: E402
from campaign_spec import SpecError  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
# Summary fields that depend on the machine, not on the run: kept apart so that the same
# run on two machines gives the same record.
TIMING_FIELDS = ("wall_s", "rtf")
INTERRUPTS = (signal.SIGINT, signal.SIGTERM, signal.SIGKILL, signal.SIGHUP)


def default_sim():
    return os.environ.get("STEWART_SIM") or os.path.join(ROOT, "build", "host", "bin", "stewart_sim")


def self_command(sim):
    """This program, as the command line that a shell on a cluster node runs."""
    return [sys.executable, os.path.abspath(__file__)], os.path.abspath(sim)


def shard_file(out_dir, k, n):
    return os.path.join(out_dir, f"shard-{k}-of-{n}.jsonl")


def read_results(path, mid, repair=False):
    """The complete records of a results file. A last line cut short by a kill is left
    out; with repair it is also cut off the file, so that appending goes on after the last
    whole line (the shard's own run does that; the merge changes no file)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        return []
    records, good_end = [], 0
    pos = 0
    while True:
        nl = data.find(b"\n", pos)
        if nl < 0:
            break
        line = data[pos:nl]
        try:
            r = json.loads(line)
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise SpecError(f"{path}: line {len(records) + 1} is not JSON: a damaged results file") from None
        if r.get("manifest") != mid:
            raise SpecError(f"{path}: has results of {r.get('manifest')}, not of this manifest ({mid}): a changed "
                            "spec plans other runs; move the old results away or give --out another directory")
        records.append(r)
        pos = good_end = nl + 1
    if good_end != len(data):
        if repair:
            with open(path, "r+b") as f:
                f.truncate(good_end)
        print(f"stewart_campaign: {path}: {'dropped' if repair else 'left out'} a last line cut short "
              f"({len(data) - good_end} bytes)", file=sys.stderr)
    return records


class Runner:
    def __init__(self, sim, timeout_s):
        self.sim = sim
        self.timeout_s = timeout_s
        self.lock = threading.Lock()
        self.children = set()
        self.stopping = False

    def stop(self):
        with self.lock:
            self.stopping = True
            for p in self.children:
                p.kill()

    def run_one(self, mid, run):
        started = time.time()
        with self.lock:
            if self.stopping:
                return None
            p = subprocess.Popen([self.sim] + run["args"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True)
            self.children.add(p)
        try:
            out, err = p.communicate(timeout=self.timeout_s)
            code = p.returncode
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
            code = None
        finally:
            with self.lock:
                self.children.discard(p)
        # Stopped from outside (Ctrl-C reaches the whole process group, Slurm's scancel sends
        # SIGTERM): not a result. The run stays to do and runs when the shard is started again.
        if self.stopping or (code is not None and code < 0 and -code in INTERRUPTS):
            return None
        summary = None
        lines = out.strip().split("\n") if out else []
        if lines:
            try:
                summary = json.loads(lines[-1])
            except json.JSONDecodeError:
                summary = None
        rec = {"manifest": mid, "id": run["id"], "index": run["index"], "exit_code": code}
        timing = {"started_at": round(started, 3), "host": socket.gethostname(),
                  "elapsed_s": round(time.time() - started, 3)}
        if summary is not None:
            for k in TIMING_FIELDS:
                if k in summary:
                    timing[k] = summary.pop(k)
        if code is None:
            rec["error"] = f"timed out after {self.timeout_s} s"
        elif summary is None:
            tail = err.strip().split("\n")[-1] if err.strip() else ""
            rec["error"] = f"stewart_sim exited {code} without a summary" + (f": {tail}" if tail else "")
        elif not summary.get("ok"):
            rec["error"] = summary.get("error", "the run did not complete")
        rec["summary"] = summary
        rec["timing"] = timing
        return rec


def cmd_plan(a):
    spec, sha = campaign_spec.load_spec(a.spec)
    if a.runs is not None:
        if not 1 <= a.runs <= campaign_spec.MAX_RUNS:
            raise SpecError(f"--runs: 1..{campaign_spec.MAX_RUNS}")
        spec["runs"] = a.runs
        sha = campaign_spec.hashlib.sha256((sha + f":runs={a.runs}").encode()).hexdigest()
    out = a.out or os.path.join("out", "campaign", spec["name"], "manifest.jsonl")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    header = campaign_spec.write_manifest(spec, sha, out)
    _, runs = campaign_spec.read_manifest(out)
    sim_s = sum(r["duration_s"] + 1.0 + (21.0 if r["calibrate"] else 0.0) for r in runs)
    faults = sum(1 for r in runs if r["fault"])
    print(f"stewart_campaign: {out}: {header['runs']} runs of '{spec['name']}' ({faults} with a fault), "
          f"about {sim_s / 3600:.2f} simulated hours")
    return 0


def cmd_run(a):
    header, runs = campaign_spec.read_manifest(a.manifest)
    mid = campaign_spec.manifest_id(header)
    k, n = campaign_spec.parse_shard(a.shard)
    if a.jobs < 1:
        raise SpecError("--jobs: at least 1")
    if not (os.path.isfile(a.sim) and os.access(a.sim, os.X_OK)):
        raise SpecError(f"--sim {a.sim}: no such program (build it: make build-host)")
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.manifest)), "results")
    os.makedirs(out, exist_ok=True)
    path = shard_file(out, k, n)
    done = {r["id"] for r in read_results(path, mid, repair=True)}
    mine = [r for r in runs if r["index"] % n == k - 1]
    todo = [r for r in mine if r["id"] not in done]
    print(f"stewart_campaign: shard {k}/{n}: {len(mine)} runs, {len(mine) - len(todo)} already in {path}, "
          f"{len(todo)} to run, {a.jobs} at a time", file=sys.stderr)
    runner = Runner(a.sim, a.timeout)

    def on_signal(signum, frame):
        runner.stop()
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    written = failed = 0
    t0 = last_report = time.time()
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs)
    try:
        futures = [pool.submit(runner.run_one, mid, r) for r in todo]
        for f in concurrent.futures.as_completed(futures):
            rec = f.result()
            if rec is None:
                continue
            # One write per record, whole: a kill leaves at most one line cut short.
            os.write(fd, (json.dumps(rec, sort_keys=True) + "\n").encode())
            os.fsync(fd)
            written += 1
            failed += 1 if "error" in rec else 0
            now = time.time()
            if now - last_report >= 30.0 or written == len(todo):
                last_report = now
                left = (now - t0) / written * (len(todo) - written)
                print(f"stewart_campaign: shard {k}/{n}: {len(mine) - len(todo) + written}/{len(mine)} runs, "
                      f"{failed} did not complete, about {left / 60:.0f} min left", file=sys.stderr, flush=True)
    except KeyboardInterrupt:
        runner.stop()
        pool.shutdown(wait=True, cancel_futures=True)
        os.close(fd)
        print(f"stewart_campaign: shard {k}/{n} stopped after {written} runs; run it again to go on",
              file=sys.stderr)
        return 1
    pool.shutdown(wait=True)
    os.close(fd)
    print(json.dumps({"shard": f"{k}/{n}", "results": path, "runs": len(mine), "ran": written,
                      "did_not_complete": failed, "wall_s": round(time.time() - t0, 3)}))
    return 0


def cmd_merge(a):
    import campaign_report
    header, runs = campaign_spec.read_manifest(a.manifest)
    mid = campaign_spec.manifest_id(header)
    dirs = a.results or [os.path.join(os.path.dirname(os.path.abspath(a.manifest)), "results")]
    by_index, twice = {}, []
    files = []
    for d in dirs:
        if not os.path.isdir(d):
            raise SpecError(f"--results {d}: no such directory")
        files += sorted(os.path.join(d, f) for f in os.listdir(d) if f.startswith("shard-") and f.endswith(".jsonl"))
    for path in files:
        for r in read_results(path, mid):
            i = r.get("index")
            if not isinstance(i, int) or not 0 <= i < len(runs) or runs[i]["id"] != r.get("id"):
                raise SpecError(f"{path}: a record ({r.get('id')}) that is not a run of this manifest")
            if i in by_index:
                twice.append((r["id"], by_index[i][0], path))
            else:
                by_index[i] = (path, r)
    missing = [r["id"] for r in runs if r["index"] not in by_index]
    if twice or missing:
        for rid, p1, p2 in twice[:10]:
            print(f"stewart_campaign: {rid} is in the results twice ({p1}, {p2})", file=sys.stderr)
        if missing:
            print(f"stewart_campaign: {len(missing)} of {len(runs)} runs have no result (first: "
                  f"{', '.join(missing[:5])}); run their shards again", file=sys.stderr)
        if twice:
            print(f"stewart_campaign: {len(twice)} runs are in the results more than once", file=sys.stderr)
        return 1
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.manifest)), "report")
    os.makedirs(out, exist_ok=True)
    spec = header["spec"]
    records = []
    for r in runs:
        rec = dict(by_index[r["index"]][1])
        rec["run"] = r
        rec["verdict"] = campaign_judge.judge(rec.get("summary"), campaign_judge.criteria_of(spec, r["scenario"]))
        rec["pass"] = campaign_judge.passed(rec["verdict"])
        records.append(rec)
    merged = os.path.join(out, "results.jsonl")
    with open(merged + ".tmp", "w") as f:
        f.write(json.dumps({"manifest": mid, "campaign": header["campaign"], "runs": len(runs)}) + "\n")
        for rec in records:
            f.write(json.dumps(rec, sort_keys=True) + "\n")
    os.replace(merged + ".tmp", merged)
    other = None
    if a.compare:
        other = campaign_report.read_merged(a.compare)
    sim = os.path.abspath(a.sim)
    page = campaign_report.write_report(out, header, records, sim, a.label or header["campaign"], other,
                                        a.compare_label or "other")
    print(f"stewart_campaign: {len(records)} runs merged into {merged}")
    print(f"stewart_campaign: report {page} (and {page[:-3]}.html)")
    return 0


def _out_dir(a):
    return os.path.abspath(a.out or os.path.join(os.path.dirname(os.path.abspath(a.manifest)), "results"))


def _check_shards(a, runs):
    if not 1 <= a.shards <= len(runs):
        raise SpecError(f"--shards: 1..{len(runs)} (the manifest's runs)")
    if a.jobs < 1:
        raise SpecError("--jobs: at least 1")


class _Launch:
    """What both launchers (slurm, parallel) start from: the manifest checked against the
    shard count, this tool and the simulator, and where results and the report go."""

    def __init__(self, a):
        self.header, runs = campaign_spec.read_manifest(a.manifest)
        _check_shards(a, runs)
        tool, self.sim = self_command(a.sim)
        self.tool = " ".join(shlex.quote(x) for x in tool)
        self.manifest = os.path.abspath(a.manifest)
        self.out = _out_dir(a)
        self.report = os.path.join(os.path.dirname(self.out), "report")

    def merge_command(self):
        return (f"{self.tool} merge {shlex.quote(self.manifest)} --results {shlex.quote(self.out)} "
                f"--out {shlex.quote(self.report)} --sim {shlex.quote(self.sim)}")


def cmd_slurm(a):
    launch = _Launch(a)
    q, manifest, out, sim, report = launch.tool, launch.manifest, launch.out, launch.sim, launch.report
    scripts = os.path.abspath(a.scripts or os.path.dirname(manifest))
    os.makedirs(scripts, exist_ok=True)
    name = launch.header["campaign"]
    extra = ""
    if a.partition:
        extra += f"#SBATCH --partition={a.partition}\n"
    array = f"""#!/bin/bash
# {name}: one Slurm array task per shard of {manifest}.
# A task that is cancelled or requeued and runs again skips the runs its shard file has.
#SBATCH --job-name={name}
#SBATCH --array=1-{a.shards}
#SBATCH --cpus-per-task={a.jobs}
#SBATCH --time={a.time}
#SBATCH --output={scripts}/slurm-%A_%a.out
{extra}set -euo pipefail
exec {q} run {shlex.quote(manifest)} --shard "$SLURM_ARRAY_TASK_ID/{a.shards}" \\
    --jobs "${{SLURM_CPUS_PER_TASK:-{a.jobs}}}" --out {shlex.quote(out)} --sim {shlex.quote(sim)}
"""
    merge = f"""#!/bin/bash
# {name}: the merge, once every shard task has ended (afterany: a task that failed shows
# in the merge as the runs it is missing).
#SBATCH --job-name={name}-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output={scripts}/slurm-merge-%j.out
{extra}set -euo pipefail
exec {launch.merge_command()}
"""
    submit = f"""#!/bin/bash
# Submits the shards of {name} as a job array and the merge as a job that depends on it.
set -euo pipefail
array=$(sbatch --parsable {shlex.quote(os.path.join(scripts, 'campaign.sbatch'))})
array=${{array%%;*}}
merge=$(sbatch --parsable --dependency=afterany:"$array" {shlex.quote(os.path.join(scripts, 'merge.sbatch'))})
echo "array job $array ({a.shards} shards), merge job ${{merge%%;*}}; report in {report}"
"""
    for fname, text in (("campaign.sbatch", array), ("merge.sbatch", merge), ("submit.sh", submit)):
        path = os.path.join(scripts, fname)
        with open(path, "w") as f:
            f.write(text)
        os.chmod(path, 0o755)
    print(f"stewart_campaign: wrote {scripts}/campaign.sbatch, merge.sbatch and submit.sh; on the cluster:\n"
          f"  bash {shlex.quote(os.path.join(scripts, 'submit.sh'))}")
    return 0


def cmd_parallel(a):
    launch = _Launch(a)
    par = ["parallel", "--halt", "never", "--line-buffer"]
    if a.sshlogin:
        # Every host sees the same paths (a shared file system), so the shards' files meet.
        par += ["--sshlogin", a.sshlogin, "--workdir", "."]
    par += ["--jobs", str(a.parallel_jobs)]
    run = (f"{launch.tool} run {shlex.quote(launch.manifest)} --shard {{}}/{a.shards} --jobs {a.jobs} "
           f"--out {shlex.quote(launch.out)} --sim {shlex.quote(launch.sim)}")
    print(" ".join(shlex.quote(x) for x in par) + f" {shlex.quote(run)} ::: $(seq 1 {a.shards})" +
          f" ; {launch.merge_command()}")
    return 0


def main(argv):
    p = argparse.ArgumentParser(prog="stewart_campaign", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("plan", help="fix every run of a spec in a manifest")
    s.add_argument("spec")
    s.add_argument("--out", help="the manifest (default out/campaign/NAME/manifest.jsonl)")
    s.add_argument("--runs", type=int, help="this many runs instead of the spec's")
    s = sub.add_parser("run", help="run one shard of a manifest")
    s.add_argument("manifest")
    s.add_argument("--shard", default="1/1", help="K/N: runs K-1, K-1+N, ... (default 1/1, all)")
    s.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    s.add_argument("--out", help="results directory (default: results/ beside the manifest)")
    s.add_argument("--timeout", type=float, default=1800.0, help="seconds before a run is killed")
    s.add_argument("--sim", default=default_sim(), help="the stewart_sim program")
    s = sub.add_parser("merge", help="check the shards and write the report")
    s.add_argument("manifest")
    s.add_argument("--results", nargs="+", help="results directories (default: results/ beside the manifest)")
    s.add_argument("--out", help="report directory (default: report/ beside the manifest)")
    s.add_argument("--compare", help="another campaign's merged results.jsonl, shown side by side")
    s.add_argument("--label", help="this campaign's name in the comparison")
    s.add_argument("--compare-label", help="the other's")
    s.add_argument("--sim", default=default_sim(), help="the stewart_sim of the reproduce commands")
    for name, what in (("slurm", "write a Slurm job array and its merge job"),
                       ("parallel", "print the GNU parallel command line")):
        s = sub.add_parser(name, help=what)
        s.add_argument("manifest")
        s.add_argument("--shards", type=int, required=True, help="how many shards")
        s.add_argument("--jobs", type=int, default=1, help="runs at a time within a shard")
        s.add_argument("--out", help="results directory (default: results/ beside the manifest)")
        s.add_argument("--sim", default=default_sim(), help="the stewart_sim program")
        if name == "slurm":
            s.add_argument("--scripts", help="where the scripts go (default: beside the manifest)")
            s.add_argument("--partition", help="the Slurm partition")
            s.add_argument("--time", default="04:00:00", help="each task's time limit")
        else:
            s.add_argument("--parallel-jobs", type=int, default=2, help="shards at a time per host")
            s.add_argument("--sshlogin", help="GNU parallel's --sshlogin list (hosts sharing the paths)")
    a = p.parse_args(argv)
    try:
        return {"plan": cmd_plan, "run": cmd_run, "merge": cmd_merge, "slurm": cmd_slurm,
                "parallel": cmd_parallel}[a.cmd](a)
    except SpecError as e:
        print(f"stewart_campaign: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

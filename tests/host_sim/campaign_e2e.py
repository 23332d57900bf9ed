#!/usr/bin/python3
"""stewart_campaign end to end, with the real stewart_sim: a small campaign planned, run
whole, run again as four shards under GNU parallel (the command line `parallel` prints),
and once more with a shard killed in the middle and started again. The three merged
results must be the same run for run (every field but the machine's timings). Then what
must fail: a merge with a run missing or twice, a damaged results file, results of another
manifest, bad specs and bad arguments.

    campaign_e2e.py STEWART_SIM WORKDIR
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = [sys.executable, os.path.join(ROOT, "tools", "campaign", "stewart_campaign.py")]
SPEC = os.path.join(ROOT, "tools", "campaign", "specs", "smoke.toml")


def sh(args, expect=0, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    if expect is not None and p.returncode != expect:
        sys.exit(f"FAIL: {args} exited {p.returncode}, expected {expect}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p


def start_and_signal(manifest, sim, results, jobs, lines, sig):
    """A shard of the whole manifest started in its own process group and, once its file has
    `lines` records, `sig` sent to the group (the runs in flight included); the process,
    with stderr still to read."""
    os.makedirs(results)
    shard = results + "/shard-1-of-1.jsonl"
    proc = subprocess.Popen(TOOL + ["run", manifest, "--jobs", str(jobs), "--out", results, "--sim", sim],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        if os.path.exists(shard) and sum(1 for _ in open(shard)) >= lines:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, sig)
    return proc, shard


def comparable(path):
    """The merged records without what depends on the machine."""
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    out = []
    for r in lines[1:]:
        r = dict(r)
        r.pop("timing", None)
        out.append(r)
    return lines[0], out


def check(cond, what):
    if not cond:
        sys.exit(f"FAIL: {what}")
    print(f"ok: {what}")


def main():
    sim, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    manifest = os.path.join(work, "manifest.jsonl")
    sh(TOOL + ["plan", SPEC, "--out", manifest])
    again = os.path.join(work, "again.jsonl")
    sh(TOOL + ["plan", SPEC, "--out", again])
    with open(manifest) as a, open(again) as b:
        check(a.read() == b.read(), "planning the same spec twice gives the same manifest")
    with open(manifest) as f:
        runs = [json.loads(line) for line in f][1:]
    check(len(runs) == 16 and len({r["seed"] for r in runs}) == 16, "16 runs, each with its own seed")

    # Whole, two at a time: the reference.
    ref = os.path.join(work, "ref")
    sh(TOOL + ["run", manifest, "--jobs", "2", "--out", ref + "/results", "--sim", sim])
    sh(TOOL + ["merge", manifest, "--results", ref + "/results", "--out", ref + "/report", "--sim", sim])
    head, ref_records = comparable(ref + "/report/results.jsonl")
    check(len(ref_records) == 16 and all(r["summary"] and r["summary"]["ok"] for r in ref_records),
          "every run of the reference completed")
    calibrated = [r for r in ref_records if r["run"]["calibrate"]]
    loaded = [r for r in calibrated if r["run"]["payload_mass_kg"] >= 2.0]
    check(loaded and all(r["summary"]["calibration"]["phase"] == "passed" and
                         r["summary"]["calibration"]["max_error_codes"] <= 2.0 for r in calibrated),
          f"every calibration passed within 2 codes, {len(loaded)} of the {len(calibrated)} with 2 kg on the platform")
    for f in ("report.md", "report.html", "figures/errors.png", "figures/holds.png", "figures/detection.png",
              "figures/pass_rates.png"):
        check(os.path.getsize(os.path.join(ref, "report", f)) > 500, f"the report has {f}")
    with open(os.path.join(ref, "report", "report.md")) as f:
        md = f.read()
    failing = [r for r in ref_records if not r["pass"]]
    lines = {line.split(" | ")[0].strip("| "): line for line in md.split("\n") if line.startswith("| smoke-")}
    check(failing and all(r["id"] in lines and f"`{sim} --scenario {r['run']['scenario']}" in lines[r["id"]]
                          for r in failing[:15]),
          f"each of the {len(failing)} failing runs is in the report with its stewart_sim command")

    # One run of the report, reproduced alone from its command, gives the same summary.
    r0 = next(r for r in ref_records if r["run"]["fault"])
    p = sh([sim] + r0["run"]["args"], expect=None)
    alone = json.loads(p.stdout.strip().split("\n")[-1])
    for k in ("wall_s", "rtf"):
        alone.pop(k, None)
    check(alone == r0["summary"], f"{r0['id']} run alone from its command gives the same summary")

    # GNU parallel, four shards, with the command line that `parallel` prints.
    par = os.path.join(work, "parallel")
    cmd = sh(TOOL + ["parallel", manifest, "--shards", "4", "--jobs", "1", "--parallel-jobs", "2",
                     "--out", par + "/results", "--sim", sim]).stdout.strip()
    check(cmd.startswith("parallel ") and "--shard {}/4" in cmd, "the GNU parallel command names the shards")
    sh(["bash", "-c", cmd])
    check(sorted(os.listdir(par + "/results")) == [f"shard-{k}-of-4.jsonl" for k in range(1, 5)],
          "GNU parallel ran four shards, one file each")
    _, par_records = comparable(par + "/report/results.jsonl")
    check(par_records == ref_records, "the GNU parallel campaign equals the reference run for run")

    # A shard killed in the middle (SIGKILL, then a line cut short as a kill mid-write
    # leaves it) and started again.
    kill = os.path.join(work, "kill")
    proc, shard = start_and_signal(manifest, sim, kill + "/results", 1, 5, signal.SIGKILL)
    proc.communicate(timeout=60)
    with open(shard) as f:
        before = sum(1 for _ in f)
    check(5 <= before < 16, f"the shard was killed with {before} of 16 runs written")
    with open(shard, "a") as f:
        f.write('{"manifest": "smoke:cut-sh')
    p = sh(TOOL + ["merge", manifest, "--results", kill + "/results", "--out", kill + "/report", "--sim", sim],
           expect=1)
    check("have no result" in p.stderr, "merging the killed shard reports the runs it is missing")
    p = sh(TOOL + ["run", manifest, "--jobs", "2", "--out", kill + "/results", "--sim", sim])
    check("cut short" in p.stderr and f"{before} already in" in p.stderr,
          "the restarted shard drops the cut line and skips the runs it has")
    with open(shard) as f:
        check(sum(1 for _ in f) == 16, "after the restart the shard has each run once")
    sh(TOOL + ["merge", manifest, "--results", kill + "/results", "--out", kill + "/report", "--sim", sim])
    _, kill_records = comparable(kill + "/report/results.jsonl")
    check(kill_records == ref_records, "the killed and resumed campaign equals the reference run for run")
    p = sh(TOOL + ["run", manifest, "--out", kill + "/results", "--sim", sim])
    check("16 already in" in p.stderr and "0 to run" in p.stderr, "a finished shard started again runs nothing")

    # Ctrl-C (SIGINT to the whole process group, the runs in flight included): the shard
    # stops, records no run that was cut off, and resumed gives the same campaign.
    intr = os.path.join(work, "interrupt")
    proc, shard = start_and_signal(manifest, sim, intr + "/results", 2, 4, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    with open(shard) as f:
        cut = [json.loads(line) for line in f]
    check(proc.returncode == 1 and "stopped after" in err and len(cut) < 16 and
          all(r["summary"] is not None and r["exit_code"] in (0, 1) for r in cut),
          f"Ctrl-C stops the shard ({len(cut)} runs kept, none of them cut off)")
    sh(TOOL + ["run", manifest, "--jobs", "2", "--out", intr + "/results", "--sim", sim])
    sh(TOOL + ["merge", manifest, "--results", intr + "/results", "--out", intr + "/report", "--sim", sim])
    _, intr_records = comparable(intr + "/report/results.jsonl")
    check(intr_records == ref_records, "the interrupted and resumed campaign equals the reference run for run")

    # Two campaigns side by side.
    cmp_dir = os.path.join(work, "compare")
    sh(TOOL + ["merge", manifest, "--results", par + "/results", "--out", cmp_dir, "--sim", sim, "--compare",
               ref + "/report/results.jsonl", "--label", "after", "--compare-label", "before"])
    with open(cmp_dir + "/report.md") as f:
        md = f.read()
    check("after: passed/applicable | before: passed/applicable" in md and "0 pass in before and fail in after" in md,
          "the comparison shows both campaigns and no run that changed")

    # What must fail, and change nothing.
    twice = os.path.join(work, "twice")
    shutil.copytree(par + "/results", twice)
    with open(twice + "/shard-1-of-4.jsonl") as f:
        first = f.readline()
    with open(twice + "/shard-2-of-4.jsonl", "a") as f:
        f.write(first)
    p = sh(TOOL + ["merge", manifest, "--results", twice, "--out", work + "/bad_report", "--sim", sim], expect=1)
    check("twice" in p.stderr and not os.path.exists(work + "/bad_report"), "a run in the results twice fails the merge")
    missing = os.path.join(work, "missing")
    shutil.copytree(par + "/results", missing)
    os.remove(missing + "/shard-3-of-4.jsonl")
    p = sh(TOOL + ["merge", manifest, "--results", missing, "--out", work + "/bad_report", "--sim", sim], expect=1)
    check("4 of 16 runs have no result" in p.stderr, "a missing shard fails the merge and says how many runs")
    damaged = os.path.join(work, "damaged")
    shutil.copytree(par + "/results", damaged)
    with open(damaged + "/shard-1-of-4.jsonl", "r+") as f:
        f.seek(5)
        f.write("\x00garbage\n")
    p = sh(TOOL + ["merge", manifest, "--results", damaged, "--out", work + "/bad_report", "--sim", sim], expect=2)
    check("not JSON" in p.stderr, "a damaged results file is refused with its line")
    other = os.path.join(work, "other.jsonl")
    sh(TOOL + ["plan", SPEC, "--out", other, "--runs", "4"])
    p = sh(TOOL + ["run", other, "--out", par + "/results", "--shard", "1/4", "--sim", sim], expect=2)
    check("not of this manifest" in p.stderr, "results of another manifest are refused")
    bad_specs = {
        "unknown key": ('name = "x"\nruns = 2\nrun = 3\n', "unknown key 'run'"),
        "range": ('name = "x"\nruns = 2\n[platform]\npayload_mass_kg = { min = 0, max = 9 }\n', "outside 0.0..5.0"),
        "NaN": ('name = "x"\nruns = 2\n[platform]\nfriction_n = nan\n', "not a number"),
        "no runs": ('name = "x"\nruns = 0\n', "runs: an integer"),
        "kind": ('name = "x"\nruns = 2\n[faults]\nfraction = 0.5\nkinds = { meteor = 1 }\n', "unknown 'meteor'"),
        "TOML": ('name = \n', "not TOML"),
        "scenario criteria": ('name = "x"\nruns = 2\n[criteria.sine]\ne_t_final = 0.1\n', "criteria.sine: unknown 'e_t_final'"),
    }
    for what, (text, msg) in bad_specs.items():
        path = os.path.join(work, "bad.toml")
        with open(path, "w") as f:
            f.write(text)
        p = sh(TOOL + ["plan", path, "--out", work + "/bad_manifest.jsonl"], expect=2)
        check(msg in p.stderr and not os.path.exists(work + "/bad_manifest.jsonl"), f"a bad spec ({what}) is refused")
    for args, msg in ((["run", manifest, "--shard", "5/4"], "K must be 1..N"),
                      (["run", manifest, "--shard", "x"], "wants K/N"),
                      (["run", os.path.join(work, "nothing.jsonl")], "No such file"),
                      (["run", SPEC], "not a campaign manifest"),
                      (["slurm", manifest, "--shards", "17"], "--shards: 1..16")):
        p = sh(TOOL + args + ["--sim", sim], expect=2)
        check(msg in p.stderr, f"{' '.join(args[:1] + args[2:])} is refused: {msg}")
    print("campaign_e2e: all checks passed")


if __name__ == "__main__":
    main()

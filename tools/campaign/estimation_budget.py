#!/usr/bin/python3
"""The estimation criterion's error budget on one slice of a campaign's manifest.

    tools/campaign/estimation_budget.py MANIFEST [--where KEY=VALUE ...] [--runs N]
                                        [--seed S] [--jobs J] [--sim PATH]

Takes the runs of MANIFEST (stewart_campaign plan) whose fields match every --where (for
example noise_scale=2, scenario=random; fields as the manifest names them), leaves out the
runs with an injected fault (their estimate is judged by the fault, not by e_l), draws N of
them (seeded), and runs each as drawn and again with parts of its imperfection switched off:

    as drawn            the run of the campaign
    gyro noise off      --ideal gyro_noise: the same run with a perfect gyro (its bias kept)
    sensor noise off    --noise-scale 0: every sensor's noise and bias bound at zero

For each it prints how many runs pass the estimation criterion (the campaign's own
e_l_final_max for the run's scenario, campaign_judge.py), the median e_l_final and the
medians of its parts (stewart_sim's e_l_final_parts: pose, linear rates, Euler rates), and
how many would pass if the Euler rates were estimated perfectly (pose + linear-rate parts
within the criterion: a sufficient condition, as e_l is at most the sum of its parts).

A slice whose runs fail as drawn and pass with the gyro's noise off is limited by the gyro;
what is left with every sensor's noise off is the motion the sensors do not see at all.
Exit 0, or 2 for bad arguments or a slice with no runs.
"""
import argparse
import concurrent.futures
import json
import os
import random
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign_judge  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

VARIANTS = (
    ("as drawn", []),
    ("gyro noise off", ["--ideal", "gyro_noise"]),
    ("sensor noise off", ["--noise-scale", "0"]),
)


def read_manifest(path):
    try:
        with open(path) as f:
            lines = [json.loads(line) for line in f if line.strip()]
    except json.JSONDecodeError:
        lines = []
    if not lines or not isinstance(lines[0], dict) or "spec" not in lines[0]:
        raise ValueError(f"{path}: not a campaign manifest (stewart_campaign plan writes one)")
    return lines[0]["spec"], lines[1:]


def matches(run, where):
    for key, want in where:
        if key not in run:
            raise ValueError(f"--where {key}: the manifest's runs have no such field "
                             f"(they have {', '.join(sorted(run))})")
        have = run[key]
        if isinstance(have, bool) or not isinstance(have, (int, float)):
            if str(have) != want:
                return False
        elif have != float(want):
            return False
    return True


def with_variant(args, extra):
    """The run's stewart_sim arguments with `extra` replacing the option it names."""
    out = list(args)
    name = extra[0]
    if name in out:
        i = out.index(name)
        del out[i:i + 2]
    return out + extra


def run_sim(sim, args):
    p = subprocess.run([sim] + args, capture_output=True, text=True)
    lines = [line for line in p.stdout.splitlines() if line.strip()]
    if not lines:
        return None
    try:
        return json.loads(lines[-1])
    except json.JSONDecodeError:
        return None


def median(values):
    return statistics.median(values) if values else float("nan")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("manifest")
    ap.add_argument("--where", action="append", default=[], help="KEY=VALUE, a manifest field")
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--sim", default=os.environ.get("STEWART_SIM")
                    or os.path.join(ROOT, "build", "host", "bin", "stewart_sim"))
    a = ap.parse_args(argv)
    where = []
    for w in a.where:
        if "=" not in w:
            print(f"estimation_budget: --where wants KEY=VALUE, not {w!r}", file=sys.stderr)
            return 2
        key, value = w.split("=", 1)
        where.append((key, value))
    if a.runs < 1:
        print("estimation_budget: --runs wants at least 1", file=sys.stderr)
        return 2
    try:
        spec, runs = read_manifest(a.manifest)
        chosen = [r for r in runs if not r.get("fault") and matches(r, where)]
    except (OSError, ValueError) as e:
        print(f"estimation_budget: {e}", file=sys.stderr)
        return 2
    if not chosen:
        print("estimation_budget: no run without an injected fault matches the slice", file=sys.stderr)
        return 2
    random.Random(a.seed).shuffle(chosen)
    chosen = chosen[:a.runs]

    jobs = [(r, name, with_variant(r["args"], extra) if extra else list(r["args"]))
            for r in chosen for name, extra in VARIANTS]
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        summaries = list(pool.map(lambda j: run_sim(a.sim, j[2]), jobs))

    slice_name = ", ".join(f"{k}={v}" for k, v in where) or "every run"
    print(f"Estimation budget of {slice_name}: {len(chosen)} runs without an injected fault "
          f"(seed {a.seed}), {os.path.basename(a.manifest)}\n")
    print("| variant | runs | estimation passed | if Euler rates were perfect | e_l_final | "
          "pose | linear rates | Euler rates |")
    print("|---|---|---|---|---|---|---|---|")
    failed_runs = 0
    for vi, (name, _) in enumerate(VARIANTS):
        rows = []
        for ri, r in enumerate(chosen):
            s = summaries[ri * len(VARIANTS) + vi]
            if s is None or not s.get("ok") or "e_l_final_parts" not in s:
                failed_runs += 1
                continue
            rows.append((s, campaign_judge.criteria_of(spec, r["scenario"])["e_l_final_max"]))
        passed = sum(1 for s, limit in rows if s["e_l_final"] <= limit)
        sufficient = sum(1 for s, limit in rows
                         if s["e_l_final_parts"]["pose"] + s["e_l_final_parts"]["linear_rate"] <= limit)
        parts = {k: median([s["e_l_final_parts"][k] for s, _ in rows])
                 for k in ("pose", "linear_rate", "angular_rate")}
        n = len(rows)
        pct = (lambda k: f"{k} ({100.0 * k / n:.0f} %)") if n else (lambda k: "-")
        print(f"| {name} | {n} | {pct(passed)} | {pct(sufficient)} | "
              f"{median([s['e_l_final'] for s, _ in rows]):.4f} | {parts['pose']:.4f} | "
              f"{parts['linear_rate']:.4f} | {parts['angular_rate']:.4f} |")
    if failed_runs:
        print(f"\n{failed_runs} runs did not complete and are left out of their row.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

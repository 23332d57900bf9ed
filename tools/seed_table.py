#!/usr/bin/python3
"""The SIL figures of docs/controllers.md and docs/estimators.md: every controller x
estimator x scenario asked for, over seeds, the medians of the tracking error e_t and the
estimation error e_l (docs/architecture.md 9), and how many runs ended without an
unexpected fault, as a Markdown table.

    tools/seed_table.py --sim build/host/bin/stewart_sim --estimators ekf,complementary \
        --scenarios step,sine,hold --seeds 1-5 [--controllers fl-lqr] [--jobs 2] [-- EXTRA...]

Arguments after `--` go to every stewart_sim run (for example --payload-mass 3).
"""
import argparse
import concurrent.futures
import json
import statistics
import subprocess
import sys


def seeds(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def run(sim, controller, estimator, scenario, seed, extra):
    p = subprocess.run([sim, "--scenario", scenario, "--controller", controller, "--estimator", estimator, "--seed",
                        str(seed), "--quiet"] + extra, capture_output=True, text=True)
    try:
        return json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        sys.exit(f"seed_table: {controller}/{estimator}/{scenario}/{seed}: no summary (exit {p.returncode}): "
                 f"{p.stderr.strip()[-300:]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--controllers", default="fl-lqr")
    ap.add_argument("--estimators", default="ekf")
    ap.add_argument("--scenarios", default="step,sine,hold")
    ap.add_argument("--seeds", type=seeds, default=seeds("1-5"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("extra", nargs="*", help="after --: arguments for every run")
    a = ap.parse_args()
    combos = [(c, e, s) for c in a.controllers.split(",") for e in a.estimators.split(",")
              for s in a.scenarios.split(",")]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = {(c, e, s, n): pool.submit(run, a.sim, c, e, s, n, a.extra) for c, e, s in combos for n in a.seeds}
        results = {k: f.result() for k, f in futures.items()}
    print(f"seeds {a.seeds[0]}-{a.seeds[-1]}, medians{' (' + ' '.join(a.extra) + ')' if a.extra else ''}")
    print("| controller | estimator | scenario | e_t rms | e_t final | e_l rms | e_l final | clean runs |")
    print("|---|---|---|---|---|---|---|---|")
    for c, e, s in combos:
        rs = [results[(c, e, s, n)] for n in a.seeds]
        med = {k: statistics.median(r[k] for r in rs) for k in ("e_t_rms", "e_t_final", "e_l_rms", "e_l_final")}
        clean = sum(1 for r in rs if r.get("ok") and not r.get("unexpected_faults"))
        print(f"| {c} | {e} | {s} | {med['e_t_rms']:.4g} | {med['e_t_final']:.4g} | {med['e_l_rms']:.4g} | "
              f"{med['e_l_final']:.4g} | {clean}/{len(rs)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

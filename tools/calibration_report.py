#!/usr/bin/python3
"""The automatic calibration against the simulated truth, and what it is worth.

    tools/calibration_report.py [--sim build/host/bin/stewart_sim] [--seeds 1-5] [--jobs 2]

For each seed, both scenarios (step, sine) run four times through stewart_sim:
    perfect       pots exactly as the firmware's nominal calibration (--pot-error off)
    perfect+cal   the same, calibrated first: the perfect platform with the calibrated run's
                  history (the same 21 s of calibration before the scenario, so the same
                  noise draws afterwards); the like-for-like reference of a single seed
    uncalibrated  pots off by up to 150 codes and 4 % of span (--pot-error on), not calibrated
    calibrated    the same pots, calibrated first (--pot-error on --calibrate)
and the report gives the largest |found - true| code of every calibration, e_t_final and
e_l_final of each run, the calibrated/perfect+cal ratios per seed, and the medians over the
seeds against the perfect run's. Exit 1 when the targets of issue 13 are missed: codes within
2 of the truth in every run, and the calibrated medians within 10 % of the perfect ones.
"""
import argparse
import concurrent.futures
import json
import statistics
import subprocess
import sys

VARIANTS = {
    "perfect": ["--pot-error", "off"],
    "perfect+cal": ["--pot-error", "off", "--calibrate"],
    "uncalibrated": ["--pot-error", "on"],
    "calibrated": ["--pot-error", "on", "--calibrate"],
}
CODE_LIMIT = 2.0
RATIO_LIMIT = 1.10


def run(sim, scenario, seed, variant):
    cmd = [sim, "--scenario", scenario, "--seed", str(seed), "--quiet"] + VARIANTS[variant]
    out = subprocess.run(cmd, capture_output=True, text=True)
    lines = out.stdout.strip().splitlines()
    if not lines:
        raise RuntimeError(" ".join(cmd) + ": no summary\n" + out.stderr)
    return json.loads(lines[-1])


def seeds_of(text):
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", default="build/host/bin/stewart_sim")
    ap.add_argument("--seeds", default="1-5")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    seeds = seeds_of(a.seeds)
    jobs = [(sc, s, v) for sc in ("step", "sine") for s in seeds for v in VARIANTS]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = dict(zip(jobs, pool.map(lambda j: run(a.sim, *j), jobs)))

    ok = True
    print("| scenario | seed | codes max error | e_t perfect | e_t perfect+cal | e_t uncalibrated "
          "| e_t calibrated | ratio | e_l perfect+cal | e_l calibrated | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for sc in ("step", "sine"):
        for s in seeds:
            p, pc, u, c = (results[(sc, s, v)] for v in VARIANTS)
            err = c.get("calibration", {}).get("max_error_codes", float("inf"))
            good = c["ok"] and pc["ok"] and err <= CODE_LIMIT
            ok = ok and good
            unc = "%.4f%s" % (u["e_t_final"], " (" + ",".join(u["faults"]) + ")" if u["faults"] else "")
            print("| %s | %d | %.2f | %.4f | %.4f | %s | %.4f | %.2f | %.4f | %.4f | %.2f |%s" % (
                sc, s, err, p["e_t_final"], pc["e_t_final"], unc, c["e_t_final"],
                c["e_t_final"] / pc["e_t_final"], pc["e_l_final"], c["e_l_final"],
                c["e_l_final"] / pc["e_l_final"], "" if good else " MISSED"))
    print("\n| scenario | figure | perfect median | calibrated median | ratio | uncalibrated median |")
    print("|---|---|---|---|---|---|")
    for sc in ("step", "sine"):
        for fig in ("e_t_final", "e_l_final"):
            med = {v: statistics.median(results[(sc, s, v)][fig] for s in seeds) for v in VARIANTS}
            ratio = med["calibrated"] / med["perfect"]
            good = ratio <= RATIO_LIMIT
            ok = ok and good
            print("| %s | %s | %.4f | %.4f | %.2f | %.4f |%s" % (sc, fig, med["perfect"], med["calibrated"], ratio,
                                                               med["uncalibrated"], "" if good else " MISSED"))
    durations = [results[(sc, s, "calibrated")]["calibration"]["duration_s"] for sc in ("step", "sine") for s in seeds]
    print("\ncalibration time: %.1f-%.1f s simulated" % (min(durations), max(durations)))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

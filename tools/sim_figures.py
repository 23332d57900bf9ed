#!/usr/bin/python3
"""The figures table of docs/simulation.md: every scenario x profile x controller over seeds 1-5.

    tools/sim_figures.py [--sim build/host/bin/stewart_sim] [--jobs 2] [--seeds 5] [--budget]

Runs stewart_sim for each combination (--quiet), and prints the markdown table of the
median (range) of e_t_final and e_l_final, the medians of e_t_rms and e_l_rms, then the
totals that page quotes (faults, heap allocations, overruns, real-time factor).

--budget prints the error budget instead: the default profile's FL-LQR on both scenarios
with simulated imperfections switched off (stewart_sim --ideal), one set per row.
"""
import argparse
import concurrent.futures
import json
import statistics
import subprocess
import sys

from sim_table import PAPER  # the paper's figures, one place for both tools


def paper_cell(combo):
    scenario, profile, controller = combo[:3]  # combo[3]: the --ideal set, "" here
    if (profile, controller) != ("default", "fl-lqr") or scenario not in PAPER:
        return ""
    return f"{PAPER[scenario]['e_t_final']} / {PAPER[scenario]['e_l_final']}"


# Rows of the error budget: what is switched off (stewart_sim --ideal), "" for nothing.
BUDGET = ["", "gyro_noise", "adc_noise", "backlash", "adc_noise,backlash",
          "adc_noise,backlash,gyro_noise",
          "adc_noise,gyro_noise,gyro_bias,euler_noise,euler_bias,backlash"]


def print_targets(results, seeds):
    """Issue 16's table: the default profile's FL-LQR against its targets, seeds 1..N.
    Hold figures over the step's last settled hold (stewart_sim's "hold"), the worst leg
    and axis of each run; "all holds" over every settled hold of the step."""
    def runs(scenario, controller="fl-lqr"):
        return [results[((scenario, "default", controller, ""), s)] for s in range(1, seeds + 1)]
    step, sine = runs("step"), runs("sine")
    med = statistics.median

    def hold(rs, key, field, scale=1.0):
        values = [r[key][field] * scale for r in rs if key in r]
        return f"{med(values):.3g} median, {max(values):.3g} worst" if values else "n/a"

    rows = [
        ("step e_t_final", f"{med(r['e_t_final'] for r in step):.4f} median, {max(r['e_t_final'] for r in step):.4f} worst",
         "at most 0.002 for every seed"),
        ("step e_l_final", f"{med(r['e_l_final'] for r in step):.4f} median", "at most 0.001 median"),
        ("sine e_t_final", f"{med(r['e_t_final'] for r in sine):.4f} median, {max(r['e_t_final'] for r in sine):.4f} worst",
         "at most 0.01"),
        ("sine e_l_final", f"{med(r['e_l_final'] for r in sine):.4f} median, {max(r['e_l_final'] for r in sine):.4f} worst",
         "at most 0.003 median; never above 0.0037"),
        ("hold: duty sign changes per second, worst leg", hold(step, "hold", "duty_sign_changes_per_s_max"),
         "at most 1"),
        ("hold: true rate rms, translation (mm/s)", hold(step, "hold", "rate_rms_m_s", 1e3), "at most 0.1"),
        ("hold: true rate rms, rotation (mrad/s)", hold(step, "hold", "rate_rms_rad_s", 1e3), "at most 0.3"),
        ("all holds: duty sign changes per second", hold(step, "holds", "duty_sign_changes_per_s_max"), "(no target)"),
        ("all holds: true rate rms, translation (mm/s)", hold(step, "holds", "rate_rms_m_s", 1e3), "(no target)"),
        ("all holds: true rate rms, rotation (mrad/s)", hold(step, "holds", "rate_rms_rad_s", 1e3), "(no target)"),
    ]
    print(f"default profile, FL-LQR, seeds 1-{seeds} (the slow step and fast tick: make pil)")
    print()
    print("| figure | now | target |")
    print("|---|---|---|")
    for name, now, target in rows:
        print(f"| {name} | {now} | {target} |")


def run(sim, scenario, profile, controller, seed, ideal=""):
    cmd = [sim, "--scenario", scenario, "--profile", profile, "--controller", controller,
           "--seed", str(seed), "--quiet"] + (["--ideal", ideal] if ideal else [])
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {out.returncode}: {out.stderr.strip()}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", default="build/host/bin/stewart_sim")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budget", action="store_true", help="the error budget table instead")
    a = ap.parse_args(argv[1:])
    if a.budget:
        combos = [(s, "default", "fl-lqr", ideal) for ideal in BUDGET for s in ("step", "sine")]
    else:
        combos = [(s, p, c, "") for s in ("step", "sine") for p in ("default", "paper")
                  for c in ("fl-lqr", "kinematic")]
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        for combo in combos:
            for seed in range(1, a.seeds + 1):
                jobs[(combo, seed)] = ex.submit(run, a.sim, *combo[:3], seed, combo[3])
        try:
            results = {k: f.result() for k, f in jobs.items()}
        except RuntimeError as e:
            print(f"sim_figures: {e}", file=sys.stderr)
            return 1

    def span(values):
        return f"{statistics.median(values):.4f} ({min(values):.4f}-{max(values):.4f})"

    if a.budget:
        print("| switched off (--ideal) | step e_t_final | step e_l_final | sine e_t_final | sine e_l_final |")
        print("|---|---|---|---|---|")
        for ideal in BUDGET:
            cells = []
            for scenario in ("step", "sine"):
                rs = [results[((scenario, "default", "fl-lqr", ideal), s)] for s in range(1, a.seeds + 1)]
                cells += [span([r["e_t_final"] for r in rs]), span([r["e_l_final"] for r in rs])]
            label = "all six" if ideal == BUDGET[-1] else ideal.replace(",", ", ") or "nothing (docs/hardware.md)"
            print(f"| {label} | {' | '.join(cells)} |")
        print()
        print("targets: step 0.002 / 0.001, sine 0.01 / 0.003 (e_t_final / e_l_final)")
        return 0

    print("| scenario | profile | controller | e_t_final | e_l_final | e_t_rms | e_l_rms | paper e_t / e_l |")
    print("|---|---|---|---|---|---|---|---|")
    for combo in combos:
        rs = [results[(combo, s)] for s in range(1, a.seeds + 1)]
        print(f"| {' | '.join(combo[:3])} | {span([r['e_t_final'] for r in rs])} | "
              f"{span([r['e_l_final'] for r in rs])} | "
              f"{statistics.median(r['e_t_rms'] for r in rs):.4f} | "
              f"{statistics.median(r['e_l_rms'] for r in rs):.4f} | {paper_cell(combo)} |")
    print()
    print_targets(results, a.seeds)
    every = list(results.values())
    print()
    print(f"runs {len(every)}: with faults {sum(1 for r in every if r['faults'])}, "
          f"firmware heap allocations {sum(r['fw_heap_allocs'] for r in every)}, "
          f"deadline overruns {sum(r['deadline_overruns'] for r in every)}, "
          f"non-finite {sum(1 for r in every if r['non_finite'])}; "
          f"real-time factor median {statistics.median(r['rtf'] for r in every):.1f} "
          f"(with {a.jobs} running at once)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

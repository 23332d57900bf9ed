#!/usr/bin/python3
"""The simulator's plant against the reference plant (two bodies per leg, every step
solved: the plant before issue 18), run for run: the step and sine scenarios over seeds
1-5, every figure side by side with its relative difference, and each run's speed.

Some figures are chaotic: the step's e_l_rms moves by up to ~15 % on the reference plant
itself when the sensor noise is scaled by 1e-6, which changes nothing physical. So each
run is also run on the reference with --noise-scale 1 +- 1e-6 and 1 +- 1e-5, and a figure
passes when the fast plant is within --limit of the reference or within the reference's
own spread under those perturbations ("own" in the table).

    tools/plant_compare.py build/host/bin/stewart_sim [--seeds 1-5] [--limit 0.10]

Exits 1 when a figure fails both.
"""
import argparse
import json
import subprocess
import sys

FIGURES = ("e_t_final", "e_l_final", "e_t_rms", "e_l_rms")


def run(sim, scenario, seed, plant, noise="1"):
    p = subprocess.run([sim, "--scenario", scenario, "--seed", str(seed), "--plant", plant, "--noise-scale", noise,
                        "--quiet"], capture_output=True, text=True)
    try:
        s = json.loads(p.stdout.strip().split("\n")[-1])
    except (json.JSONDecodeError, IndexError):
        sys.exit(f"stewart_sim --scenario {scenario} --seed {seed} --plant {plant}: no summary ({p.stderr.strip()})")
    if not s.get("ok"):
        sys.exit(f"stewart_sim --scenario {scenario} --seed {seed} --plant {plant}: {s.get('error')}")
    return s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim")
    ap.add_argument("--seeds", default="1-5")
    ap.add_argument("--limit", type=float, default=0.10)
    a = ap.parse_args()
    lo, _, hi = a.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    print("| scenario | seed | " + " | ".join(f"{f}: ref / fast (diff; own)" for f in FIGURES) + " | rtf ref / fast |")
    print("|---|---|" + "---|" * (len(FIGURES) + 1))
    worst, worst_beyond_own, failed, speed = 0.0, 0.0, [], []
    for scenario in ("step", "sine"):
        for seed in seeds:
            ref, fast = run(a.sim, scenario, seed, "reference"), run(a.sim, scenario, seed, "fast")
            nudged = [run(a.sim, scenario, seed, "reference", n) for n in ("1.000001", "1.00001", "0.999999", "0.99999")]
            cells = []
            for f in FIGURES:
                d = (fast[f] - ref[f]) / ref[f] if ref[f] else 0.0
                own = max(abs(x[f] - ref[f]) / ref[f] for x in nudged) if ref[f] else 0.0
                worst = max(worst, abs(d))
                if abs(d) > own:
                    worst_beyond_own = max(worst_beyond_own, abs(d))
                if abs(d) > a.limit and abs(d) > own:
                    failed.append(f"{scenario} {seed} {f}")
                cells.append(f"{ref[f]:.5g} / {fast[f]:.5g} ({100 * d:+.1f} %; {100 * own:.1f} %)")
            speed.append(fast["rtf"] / ref["rtf"])
            print(f"| {scenario} | {seed} | " + " | ".join(cells) + f" | {ref['rtf']:.0f} / {fast['rtf']:.0f} |")
    speed.sort()
    print(f"\nlargest relative difference {100 * worst:.1f} %; largest beyond the reference's own spread "
          f"{100 * worst_beyond_own:.1f} % (limit {100 * a.limit:.0f} %); "
          f"speed-up per run: median {speed[len(speed) // 2]:.2f}, {speed[0]:.2f}-{speed[-1]:.2f}")
    if failed:
        print("beyond both: " + ", ".join(failed))
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())

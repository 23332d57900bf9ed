#!/usr/bin/python3
"""The plant benchmark's figures (make bench-plant): the same soak on the reference plant
and on the simulator's, each line 'PLANT: {stewart_soak's JSON summary}'. Prints the
simulated hours per wall hour of each, their ratio, and how long a 24-hour soak takes on
the same number of workers.

    tools/plant_bench_ratio.py out/bench_plant.txt
"""
import json
import sys


def main(path):
    figures = {}
    with open(path) as f:
        for line in f:
            name, _, rest = line.partition(": ")
            try:
                figures[name] = json.loads(rest)
            except json.JSONDecodeError:
                sys.exit(f"{path}: '{line.strip()[:80]}' is not a stewart_soak summary")
    if set(figures) != {"reference", "fast"}:
        sys.exit(f"{path}: expected the reference and fast soaks, got {sorted(figures)}")
    for name in ("reference", "fast"):
        s = figures[name]
        rate = s["sim_hours_per_wall_hour"]
        print(f"{name:9s}: {s['sim_hours']:.2f} simulated h in {s['wall_s']:.0f} s on {s['jobs']} workers: "
              f"{rate:.0f} simulated h per wall h; a 24 h soak takes {24 * 60 / rate:.1f} min; "
              f"{s['runs']} runs, problems {s['problems']}")
    ratio = figures["fast"]["sim_hours_per_wall_hour"] / figures["reference"]["sim_hours_per_wall_hour"]
    print(f"ratio    : {ratio:.2f} times the reference plant's throughput")
    return 0 if all(s["problems"] == 0 for s in figures.values()) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

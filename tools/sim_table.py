#!/usr/bin/python3
"""Prints a stewart_sim summary next to the paper's figures.

    tools/sim_table.py SUMMARY.json
"""
import json
import sys

# The paper, section V (docs/architecture.md names it): the step converged below r_t = 0.02 with e_l about
# 0.0012; the sinusoid ended with e_t about 0.13 and e_l about 0.0037.
PAPER = {
    "step": {"e_t_final": "< 0.02", "e_l_final": "0.0012"},
    "sine": {"e_t_final": "0.13", "e_l_final": "0.0037"},
    "sine-paper": {"e_t_final": "0.13", "e_l_final": "0.0037"},
}


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        with open(argv[1]) as f:
            s = json.loads(f.read().strip().splitlines()[-1])
    except (OSError, ValueError, IndexError) as e:
        print(f"sim_table: cannot read {argv[1]}: {e}", file=sys.stderr)
        return 1
    paper = PAPER.get(s["scenario"], {})
    print(f"{s['scenario']} scenario, {s['controller']}, profile {s['profile']}, seed {s['seed']}")
    print(f"{'figure':<20}{'this run':>14}{'paper':>12}")
    for key in ("e_t_final", "e_l_final", "e_t_rms", "e_l_rms"):
        print(f"{key:<20}{s[key]:>14.5f}{paper.get(key, '-'):>12}")
    m = s["max_error"]
    print(f"{'max |error| x,y,z':<20}{m['x_m']:.4f} {m['y_m']:.4f} {m['z_m']:.4f} m")
    print(f"{'max |error| r,p,y':<20}{m['roll_rad']:.4f} {m['pitch_rad']:.4f} {m['yaw_rad']:.4f} rad")
    print(f"{'real-time factor':<20}{s['rtf']:>14.1f}")
    print(f"{'overruns / heap':<20}{s['deadline_overruns']:>7} / {s['fw_heap_allocs']}")
    if s.get("fast_tick_insns_max", -1) >= 0:  # a Zynq PIL run: the firmware's own counts
        for key, budget in (("fast_tick_insns_max", 2000), ("slow_step_insns_max", 150000)):
            print(f"{key:<20}{s[key]:>14}{'budget ' + str(budget):>20} ({s[key] / budget:.0%})")
    print(f"{'faults':<20}{', '.join(s['faults']) or 'none':>14}   final mode {s['final_mode']}")
    return 0 if s.get("ok") else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))

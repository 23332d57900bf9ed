#!/usr/bin/python3
"""The C++ offboard controller (station/examples/offboard_pd.cpp) on the real-time twin: its
PD over the link tracks the 10 mm step, no setpoint refused; it prints the round trip it
measured.

    offboard_pd_e2e.py OFFBOARD_PD STEWART_SIM
"""
import json
import subprocess
import sys


def main():
    program, sim = sys.argv[1], sys.argv[2]
    p = subprocess.run([program, "--twin-program", sim, "--seconds", "5"], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        sys.exit(f"offboard_pd failed ({p.returncode}): {p.stderr.strip()}")
    r = json.loads(p.stdout)
    print(json.dumps(r))
    problems = []
    if not r["z_settled_error_mm"] < 0.5:
        problems.append(f"settled {r['z_settled_error_mm']} mm from the step")
    if r["refused_seen"] != 0:
        problems.append(f"{r['refused_seen']} setpoints refused")
    # The round trip is the example's figure, not a bound here (a loaded machine delays a
    # setpoint past its slow step): every one applied took at least a period and a tick.
    if not r["latency_ms"]["p50"] >= 11:
        problems.append(f"round trip {r['latency_ms']}: shorter than a slow period")
    if problems:
        sys.exit("offboard_pd: " + "; ".join(problems))
    print("all passed")


if __name__ == "__main__":
    main()

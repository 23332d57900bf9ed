#!/usr/bin/python3
"""make pil: the step scenario on the zynq-pil image in QEMU, once per controller of the
firmware's table (with the EKF), once per other estimator of its table (with FL-LQR), once
with FL-LQR's weights set in IDLE (its gain redesigned before the arm), and once with FL-LQR
and every user frame set (docs/frames.md), and each one's instruction counts against the
budgets.

    tools/pil_budget.py --sim build/host/bin/stewart_sim --image build/zynq-pil/bin/stewart_fw_pil.elf --out out/pil

Each run's files go to OUT/<controller>/, OUT/<controller>+<estimator>/ or OUT/fl-lqr,redesigned/
OUT/fl-lqr,frames/ (run.csv, run.mcap,
summary.json, stdout.txt).
The counts come from QEMU's private timer, one count per 10 instructions under -icount
shift=0: a figure is good to 10 instructions, and the same image gives maxima up to three
counts apart from run to run (docs/zynq.md). Exits 1 if a run fails or a count is over
its budget.
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "campaign"))
from campaign_spec import controller_names, estimator_names  # noqa: E402

FAST_BUDGET = 2000  # instructions per 1 kHz tick (docs/zynq.md)
SLOW_BUDGET = 150000  # instructions per 100 Hz slow step
REDESIGN = ["lqr_q_x=120", "lqr_r_yaw=2.5"]  # FL-LQR's weights, set in IDLE
# Every user frame set (docs/frames.md): each step converts the reference to the platform's
# and the estimate back for telemetry.
FRAMES = ["work_yaw_rad=0.2", "tool_roll_rad=0.05", "pivot_x_m=0.1", "pivot_z_m=0.05"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True, help="the stewart_sim program")
    ap.add_argument("--image", required=True, help="the zynq-pil image")
    ap.add_argument("--out", required=True, help="a folder per controller goes here")
    ap.add_argument("--scenario", default="step")
    a = ap.parse_args()
    rows, failed = [], False
    estimators = estimator_names()
    runs = [(c, estimators[0], []) for c in controller_names()] + \
        [(controller_names()[0], e, []) for e in estimators[1:]]
    # FL-LQR with a weight set in IDLE: its gain redesigned a Riccati iteration per slow step
    # before the arm (the run's maximum covers those steps too).
    runs.append((controller_names()[0], estimators[0], REDESIGN))
    # FL-LQR with every frame set: the conversions in each step.
    runs.append((controller_names()[0], estimators[0], FRAMES))
    for controller, estimator, sets in runs:
        name = controller if estimator == estimators[0] else f"{controller}+{estimator}"
        if sets:
            name += ",redesigned" if sets is REDESIGN else ",frames"
        out = os.path.join(a.out, name)
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "stdout.txt"), "w") as log:
            r = subprocess.run([a.sim, "--scenario", a.scenario, "--controller", controller, "--estimator", estimator,
                                "--pil", a.image, "--out", out, "--quiet"] + [x for v in sets for x in ("--set", v)],
                               stdout=log, stderr=subprocess.PIPE,
                               text=True)
        try:
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
        except (OSError, ValueError):
            print(f"pil: {name}: no summary (exit {r.returncode}): {r.stderr.strip()[-300:]}", file=sys.stderr)
            failed = True
            continue
        fast, slow = s.get("fast_tick_insns_max", -1), s.get("slow_step_insns_max", -1)
        over = [] if 0 <= fast <= FAST_BUDGET and 0 <= slow <= SLOW_BUDGET else ["over budget"]
        if not s.get("ok") or r.returncode != 0:
            over.append("run failed")
        failed = failed or bool(over)
        rows.append((name, fast, slow, s.get("e_t_final", float("nan")), ", ".join(over) or "ok"))
    print(f"{a.scenario} scenario on the Zynq image in QEMU (make pil), instructions, maxima over the run")
    print(f"{'controller':<24}{'fast tick':>11}{'slow step':>12}{'e_t_final':>11}  verdict")
    print(f"{'budget':<24}{FAST_BUDGET:>11,}{SLOW_BUDGET:>12,}")
    for name, fast, slow, e_t, verdict in rows:
        print(f"{name:<24}{fast:>11,}{slow:>12,}{e_t:>11.4f}  {verdict}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

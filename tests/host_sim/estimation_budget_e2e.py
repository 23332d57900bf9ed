#!/usr/bin/python3
"""tools/campaign/estimation_budget.py end to end, with the real stewart_sim: the smoke
campaign planned, the budget of its twice-noisy slice printed, and what must be refused.

    estimation_budget_e2e.py STEWART_SIM WORKDIR

The table has one row per variant over the same runs; with every sensor's noise off the
median estimate error must fall (on the smoke runs at twice the datasheet's noise it goes
from 0.0059 to 0.0002), and each figure must be a plausible estimate error
(the parts' bounds are tested on stewart_sim itself, sil_test.cpp).
"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CAMPAIGN = [sys.executable, os.path.join(ROOT, "tools", "campaign", "stewart_campaign.py")]
BUDGET = [sys.executable, os.path.join(ROOT, "tools", "campaign", "estimation_budget.py")]
SPEC = os.path.join(ROOT, "tools", "campaign", "specs", "smoke.toml")


def sh(args, expect=0):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"FAIL: {args} exited {p.returncode}, expected {expect}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p


def table(text):
    """{variant: [cells]} of the markdown table."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and len(cells) == 8 and cells[0] not in ("variant",):
            rows[cells[0]] = cells[1:]
    return rows


def main():
    sim, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    manifest = os.path.join(work, "manifest.jsonl")
    sh(CAMPAIGN + ["plan", SPEC, "--out", manifest])

    out = sh(BUDGET + [manifest, "--where", "noise_scale=2", "--runs", "3", "--sim", sim]).stdout
    rows = table(out)
    if set(rows) != {"as drawn", "gyro noise off", "sensor noise off"}:
        sys.exit(f"FAIL: the table's rows are {sorted(rows)}\n{out}")
    for name, cells in rows.items():
        if cells[0] != "3":
            sys.exit(f"FAIL: {name}: {cells[0]} runs, not 3\n{out}")
        e_l, pose, linear, angular = (float(c) for c in cells[3:7])
        # Medians of each column, so the bounds hold within the rounding to 4 digits only
        # run by run; over three runs a part's median is still at most the largest e_l.
        if not (0.0 < e_l < 0.05 and max(pose, linear, angular) <= 0.05):
            sys.exit(f"FAIL: {name}: figures out of any reason\n{out}")
    if not float(rows["sensor noise off"][3]) < float(rows["as drawn"][3]):
        sys.exit(f"FAIL: without sensor noise the estimate is not better\n{out}")
    if not float(rows["gyro noise off"][6]) < float(rows["as drawn"][6]):
        sys.exit(f"FAIL: without gyro noise the Euler rates are not better\n{out}")

    # What must be refused, with a reason and exit 2.
    for args, says in (([manifest, "--where", "noise"], "KEY=VALUE"),
                       ([manifest, "--where", "colour=red"], "no such field"),
                       ([manifest, "--where", "scenario=none"], "no run"),
                       ([manifest, "--runs", "0"], "at least 1"),
                       ([SPEC], "not a campaign manifest")):
        p = sh(BUDGET + args + ["--sim", sim], expect=2)
        if says not in p.stderr:
            sys.exit(f"FAIL: {args}: {p.stderr!r} does not say {says!r}")
    print("estimation_budget e2e: ok")


if __name__ == "__main__":
    main()

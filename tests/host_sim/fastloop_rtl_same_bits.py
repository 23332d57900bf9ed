#!/usr/bin/env python3
"""The closed loop with the fabric fast loop's RTL in it gives the C++ run's figures, bit for bit.

    fastloop_rtl_same_bits.py STEWART_SIM [SCENARIO]

Runs the scenario (default step, its full length, seed 1) with --fastloop cpu and with
--fastloop rtl and compares every figure of the two summaries that the run computes
(errors, hold figures, faults), printed with all the digits a double has.
"""
import json
import subprocess
import sys

FIGURES = ["ok", "e_t_final", "e_l_final", "e_t_rms", "e_l_rms", "max_error", "hold", "holds", "faults",
           "final_mode", "non_finite", "fw_heap_allocs"]


def run(sim, scenario, fastloop):
    out = subprocess.run([sim, "--scenario", scenario, "--seed", "1", "--quiet", "--fastloop", fastloop],
                         check=False, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"stewart_sim --fastloop {fastloop} failed ({out.returncode}): {out.stderr.strip()}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    sim = sys.argv[1]
    scenario = sys.argv[2] if len(sys.argv) > 2 else "step"
    cpu, rtl = run(sim, scenario, "cpu"), run(sim, scenario, "rtl")
    if rtl.get("fastloop") != "rtl" or cpu.get("fastloop") != "cpu":
        sys.exit("the summaries do not say which fast loop ran")
    compared = 0
    for key in FIGURES:
        if key not in cpu:
            continue
        compared += 1
        if json.dumps(cpu[key]) != json.dumps(rtl.get(key)):
            sys.exit(f"{key}: C++ {json.dumps(cpu[key])} RTL {json.dumps(rtl.get(key))}")
    if compared < 3 or not cpu.get("ok"):
        sys.exit("the C++ run did not complete or reported no figures")
    print(f"{scenario}: e_t_final {cpu['e_t_final']!r} (C++) == {rtl['e_t_final']!r} (RTL); "
          f"{compared} figures equal; rtf {cpu.get('rtf', 0):.1f} (C++) {rtl.get('rtf', 0):.1f} (RTL)")


if __name__ == "__main__":
    main()

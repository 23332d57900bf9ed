#!/usr/bin/python3
"""A rotation about an off-centre pivot point, on the SIL, and how well the pivot stays put.

    tools/pivot_demo.py OUT.png [--pivot X,Y,Z] [--amplitude-deg A] [--period S] [--cycles N]
                        [--sim STEWART_SIM] [--dir DIR] [--seed N]

It writes a trajectory of user poses (docs/frames.md): the platform at home, then a wobble,
roll and pitch a quarter-period apart, swelling to A degrees and dying away again over N
periods, and nothing else: the translation stays zero, so every bit of the platform's
swing comes from turning about the pivot. stewart_sim streams it with the pivot set
(`--set pivot_x_m=...`), the firmware converts every point to the platform's pose, and the
plant's true pose gives the pivot's true position. The plot shows the angles, the pivot's
position error (true, and the reference's, which the conversion keeps exactly), and how far
the same point would have swung had the rotation been about the platform's centre.

One JSON line is printed: the pivot's error (RMS and largest, mm), the platform centre's
largest travel (mm), the unpivoted swing of the same point (mm), and the run's faults.
Uses Debian's python3-matplotlib and numpy.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HOME_Z_M = 0.32  # the default profile's home height (model::home_pose)
RATE_S = 0.01  # the trajectory's points, as the motion sources write them


def rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), as firmware/model/rotation.hpp."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                              math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def parse_vec3(text):
    try:
        v = [float(s) for s in text.split(",")]
    except ValueError:
        v = []
    if len(v) != 3 or not all(math.isfinite(x) and abs(x) <= 0.5 for x in v):
        raise argparse.ArgumentTypeError(f"--pivot wants X,Y,Z in metres, each within 0.5: '{text}'")
    return v


def write_trajectory(path, amplitude_rad, period_s, cycles):
    """Rest 1 s, the wobble under a raised-cosine window of `cycles` periods, rest 2 s."""
    duration = 1.0 + cycles * period_s + 2.0
    with open(path, "w") as f:
        f.write("t,x,y,z,roll,pitch,yaw\n")
        n = int(round(duration / RATE_S))
        for k in range(n + 1):
            t = k * RATE_S
            u = t - 1.0
            if 0.0 <= u <= cycles * period_s:
                w = 0.5 - 0.5 * math.cos(2 * math.pi * u / (cycles * period_s))
                phase = 2 * math.pi * u / period_s
                # Pitch leads roll by a quarter period; the window brings both in and out at rest.
                roll, pitch = amplitude_rad * w * math.sin(phase), amplitude_rad * w * math.cos(phase)
            else:
                roll = pitch = 0.0
            f.write(f"{t:.4f},0,0,{HOME_Z_M},{roll:.9f},{pitch:.9f},0\n")


def load_run(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"pivot_demo: {path} has no rows")
    cols = {}
    for k in rows[0]:
        try:
            cols[k] = np.array([float(r[k]) for r in rows])
        except ValueError:  # the mode's name
            cols[k] = np.array([r[k] for r in rows])
    return cols


def pivot_positions(cols, prefix, pivot):
    c = np.array(pivot)
    out = []
    for k in range(len(cols["t"])):
        p = np.array([cols[prefix + a][k] for a in ("x", "y", "z")])
        r = rotation(cols[prefix + "roll"][k], cols[prefix + "pitch"][k], cols[prefix + "yaw"][k])
        out.append(p + r @ c)
    return np.array(out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="the PNG to write")
    ap.add_argument("--pivot", type=parse_vec3, default=[0.1, 0.0, 0.05], help="X,Y,Z in the platform frame, m")
    ap.add_argument("--amplitude-deg", type=float, default=5.0)
    ap.add_argument("--period", type=float, default=5.0, help="seconds per wobble")
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sim", default=os.path.join(here, "..", "build", "host", "bin", "stewart_sim"))
    ap.add_argument("--dir", default=os.path.join(here, "..", "build", "docs-frames"), help="for the run's files")
    a = ap.parse_args()
    if not (0.0 < a.amplitude_deg <= 10.0):
        sys.exit("pivot_demo: --amplitude-deg wants 0 < A <= 10")
    if not (1.0 <= a.period <= 60.0) or not (1 <= a.cycles <= 20):
        sys.exit("pivot_demo: --period wants 1-60 s and --cycles 1-20")
    os.makedirs(a.dir, exist_ok=True)
    traj = os.path.join(a.dir, "pivot_wobble.csv")
    write_trajectory(traj, math.radians(a.amplitude_deg), a.period, a.cycles)
    run_dir = os.path.join(a.dir, "sim_pivot")
    names = ("pivot_x_m", "pivot_y_m", "pivot_z_m")
    cmd = [a.sim, "--trajectory", traj, "--quiet", "--seed", str(a.seed), "--out", run_dir]
    for name, v in zip(names, a.pivot):
        cmd += ["--set", f"{name}={v}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"pivot_demo: stewart_sim failed ({p.returncode}): {p.stderr.strip()}")
    cols = load_run(os.path.join(run_dir, "run.csv"))
    t = cols["t"]
    true_pivot = pivot_positions(cols, "true_", a.pivot)
    ref_pivot = pivot_positions(cols, "ref_", a.pivot)
    at_rest = np.array([0.0, 0.0, HOME_Z_M]) + np.array(a.pivot)
    true_err = np.linalg.norm(true_pivot - at_rest, axis=1)
    ref_err = np.linalg.norm(ref_pivot - at_rest, axis=1)
    centre = np.stack([cols["ref_x"], cols["ref_y"], cols["ref_z"] - HOME_Z_M], axis=1)
    # The same point, had the reference turned about the platform's centre instead.
    c = np.array(a.pivot)
    unpivoted = np.array([np.linalg.norm(rotation(cols["ref_roll"][k], cols["ref_pitch"][k], 0.0) @ c - c)
                          for k in range(len(t))])
    moving = (t >= 1.0) & (t <= 1.0 + a.cycles * a.period)
    faults = int(np.max(cols["faults"]))
    modes = sorted(set(cols["mode"]))
    figures = {
        "pivot_m": a.pivot,
        "amplitude_deg": a.amplitude_deg,
        "pivot_error_rms_mm": round(float(np.sqrt(np.mean(true_err[moving] ** 2))) * 1e3, 3),
        "pivot_error_max_mm": round(float(np.max(true_err)) * 1e3, 3),
        "reference_pivot_error_max_mm": round(float(np.max(ref_err)) * 1e3, 6),
        "centre_travel_max_mm": round(float(np.max(np.linalg.norm(centre, axis=1))) * 1e3, 2),
        "unpivoted_swing_max_mm": round(float(np.max(unpivoted)) * 1e3, 2),
        "faults": faults,
        "modes": modes,
    }

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ax1.plot(t, np.degrees(cols["true_roll"]), label="roll (true)")
    ax1.plot(t, np.degrees(cols["true_pitch"]), label="pitch (true)")
    ax1.plot(t, np.linalg.norm(centre, axis=1) * 1e3 / 10, "k:", label="platform centre's travel (cm)")
    ax1.set_ylabel("deg  /  cm")
    ax1.set_title(f"Wobble about a pivot at ({a.pivot[0] * 1e3:.0f}, {a.pivot[1] * 1e3:.0f}, "
                  f"{a.pivot[2] * 1e3:.0f}) mm in the platform frame (SIL, seed {a.seed})")
    ax1.legend(loc="upper right", fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(t, unpivoted * 1e3, color="0.6", ls="--", label="that point, turned about the centre instead")
    ax2.plot(t, true_err * 1e3, color="C3", label="pivot's true position error")
    ax2.plot(t, ref_err * 1e3, color="C2", lw=0.8, label="pivot in the reference")
    ax2.set_ylabel("mm")
    ax2.set_xlabel("t (s)")
    ax2.set_title(f"pivot error: RMS {figures['pivot_error_rms_mm']:.2f} mm, max {figures['pivot_error_max_mm']:.2f} mm"
                  f" (unpivoted swing up to {figures['unpivoted_swing_max_mm']:.1f} mm)", fontsize=10)
    ax2.legend(loc="upper right", fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""A motion source's plot: what was asked against what the platform is asked to do, and,
given a run of it, what the platform did.

    tools/motion_plot.py SERIES.csv OUT.png [--run RUN.csv] [--axis x|y|z]

SERIES.csv is what `stewartctl motion earthquake|sea|washout|live ... --series` writes. For an
earthquake: the record's acceleration and the fitted one, with the fitted displacement. For a
sea state: the ship's heave, roll and pitch, and the scaled ones. For vehicle cues: the
vehicle's specific force and yaw rate, and what a rider on the platform feels. RUN.csv is `stewart_sim
--trajectory TRAJ.csv --out DIR`'s DIR/run.csv (or `stewartctl export`'s). Its true pose is
drawn over the plan, aligned by the lag that best matches its reference to the plan. Its
tracking figures are printed as one JSON line: the RMS and the largest error of the true pose
against the plan, and for an earthquake the acceleration the platform made. Uses Debian's
python3-matplotlib and numpy; no display needed.
"""
import argparse
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    if len(rows) < 3:
        sys.exit(f"motion_plot: {path}: no rows")
    head = rows[0]
    cols = {}
    for i, h in enumerate(head):
        try:
            cols[h] = np.array([float(r[i]) for r in rows[1:]])
        except (ValueError, IndexError):
            cols[h] = None  # a column of words (a run's mode, its faults): not drawn
    if cols.get("t") is None:
        sys.exit(f"motion_plot: {path}: no numeric t column")
    return cols


def align(run_t, run_ref, plan_t, plan):
    """The run's time of the plan's start: the lag (at the plan's step) whose reference best
    matches the plan, over the plan's whole length."""
    dt = plan_t[1] - plan_t[0]
    # A second either side of the run's ends: a run that starts with the stream is as long as
    # the plan (its pads at rest), give or take a step.
    grid = np.arange(run_t[0] - 1.0, max(run_t[0] - 1.0 + dt, run_t[-1] - plan_t[-1] + 1.0), dt)
    best, best_err = grid[0], np.inf
    for start in grid:
        err = np.mean((np.interp(start + plan_t, run_t, run_ref) - plan) ** 2)
        if err < best_err:
            best, best_err = start, err
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("series")
    ap.add_argument("out")
    ap.add_argument("--run")
    ap.add_argument("--axis", default="x", choices=["x", "y", "z"])
    a = ap.parse_args()
    s = load(a.series)
    t = s["t"]
    run = load(a.run) if a.run else None
    figures = {"series": a.series}
    if "asked_m_s2" in s:
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), dpi=100, sharex=True)
        ax1.plot(t, s["asked_m_s2"], color="0.6", lw=0.8, label="the record (asked)")
        ax1.plot(t, s["done_m_s2"], color="C0", lw=1.0, label="fitted: what the platform is asked to do")
        ax1.set_ylabel(f"acceleration along {a.axis} (m/s^2)")
        ax2.plot(t, s["done_m"] * 1e3, color="C0", lw=1.0, label="fitted displacement")
        ax2.set_ylabel(f"{a.axis} from home (mm)")
        figures["peak_asked_m_s2"] = float(np.abs(s["asked_m_s2"]).max())
        figures["peak_fitted_m_s2"] = float(np.abs(s["done_m_s2"]).max())
        if run is not None:
            home = run[f"ref_{a.axis}"][0]
            start = align(run["t"], run[f"ref_{a.axis}"] - home, t, s["done_m"])
            true = np.interp(start + t, run["t"], run[f"true_{a.axis}"]) - home
            rate = np.interp(start + t, run["t"], run[f"true_{a.axis}_rate"])
            accel = np.gradient(rate, t)
            ax1.plot(t, accel, color="C3", lw=0.7, alpha=0.8, label="the platform (simulated, true)")
            ax2.plot(t, true * 1e3, color="C3", lw=0.7, alpha=0.8, label="the platform (simulated, true)")
            err = true - s["done_m"]
            figures.update({"rms_error_m": float(np.sqrt(np.mean(err ** 2))), "max_error_m": float(np.abs(err).max()),
                            "peak_platform_m_s2": float(np.abs(accel).max()),
                            "rms_platform_m_s2": float(np.sqrt(np.mean(accel ** 2))),
                            "rms_fitted_m_s2": float(np.sqrt(np.mean(s["done_m_s2"] ** 2)))})
        ax1.legend(fontsize=8, loc="upper right")
        ax2.legend(fontsize=8, loc="upper right")
        ax2.set_xlabel("t (s)")
        ax1.set_title("earthquake record: asked, fitted to the stroke" + (", and done" if run is not None else ""))
    elif "heave_m" in s:
        fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), dpi=100, sharex=True)
        names = [("heave", "z", 1e3, "mm", "heave_m", "heave_done_m"),
                 ("roll", "roll", 180 / np.pi, "deg", "roll_rad", "roll_done_rad"),
                 ("pitch", "pitch", 180 / np.pi, "deg", "pitch_rad", "pitch_done_rad")]
        start = None
        if run is not None:
            home_z = run["ref_z"][0]
            start = align(run["t"], run["ref_z"] - home_z, t, s["heave_done_m"])
        for ax, (name, col, k, unit, asked, done) in zip(axes, names):
            ax.plot(t, s[done] * k, color="C0", lw=1.0, label="the platform is asked (scaled to fit)")
            ax2 = ax.twinx()
            ax2.plot(t, s[asked] * k, color="0.6", lw=0.6, label="the ship")
            ax2.set_ylabel(f"ship {name} ({unit})", color="0.4")
            ax.set_ylabel(f"{name} ({unit})")
            if run is not None:
                home = run[f"ref_{col}"][0]
                true = np.interp(start + t, run["t"], run[f"true_{col}"]) - home
                ax.plot(t, true * k, color="C3", lw=0.7, alpha=0.8, label="the platform (simulated, true)")
                err = true - s[done]
                figures[f"rms_error_{name}"] = float(np.sqrt(np.mean(err ** 2)))
                figures[f"max_error_{name}"] = float(np.abs(err).max())
            ax.legend(fontsize=8, loc="upper left")
            ax2.legend(fontsize=8, loc="upper right")
        axes[0].set_title("sea state: the ship's motion and the platform's (left axes)")
        axes[-1].set_xlabel("t (s)")
    elif "fx_m_s2" in s:
        fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), dpi=100, sharex=True)
        felt_force = "felt on the platform: its acceleration and gravity along its tilt"
        panels = [("fx_m_s2", "felt_fx_m_s2", "surge: specific force x (m/s^2)", 1.0, felt_force),
                  ("fy_m_s2", "felt_fy_m_s2", "sway: specific force y (m/s^2)", 1.0, felt_force),
                  ("wz_rad_s", "yaw_rate_rad_s", "yaw rate (deg/s)", 180 / np.pi, "the platform's yaw rate")]
        live = "done_felt_fx_m_s2" in s
        for ax, (asked, felt, label, k, words) in zip(axes, panels):
            ax.plot(t, s[asked] * k, color="0.6", lw=1.0, label="the vehicle (asked)")
            ax.plot(t, s[felt] * k, color="C0", lw=1.0, label=words + (" (the setpoints)" if live else ""))
            if live:
                # A live session's own platform: its estimate, a period behind the setpoints,
                # twice differentiated and so smoothed over 0.1 s (a centred moving average).
                width = max(1, int(round(0.1 / (t[1] - t[0]))))
                done = np.convolve(s["done_" + felt], np.ones(width) / width, mode="same")
                ax.plot(t, done * k, color="C3", lw=0.7, alpha=0.8, label="the platform (its estimate, 0.1 s mean)")
                err = done - s[felt]
                figures[f"rms_felt_error_{felt}"] = float(np.sqrt(np.mean(err ** 2)))
            ax.set_ylabel(label, fontsize=9)
            ax.legend(fontsize=8, loc="upper right")
        if run is not None:
            # The platform's own tracking of its reference over the run: the pose's errors.
            for name in ("x", "y", "roll", "pitch", "yaw"):
                err = run[f"true_{name}"] - run[f"ref_{name}"]
                figures[f"rms_error_{name}"] = float(np.sqrt(np.mean(err ** 2)))
                figures[f"max_error_{name}"] = float(np.abs(err).max())
        axes[0].set_title("vehicle cues through the washout filter: asked and felt" +
                          (", live over UDP" if live else ""))
        axes[-1].set_xlabel("t (s)")
    else:
        sys.exit(f"motion_plot: {a.series}: not a series stewartctl motion wrote")
    fig.tight_layout()
    fig.savefig(a.out)
    figures["out"] = a.out
    print(json.dumps(figures))


if __name__ == "__main__":
    main()

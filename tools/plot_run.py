#!/usr/bin/python3
"""Paper-style figures of a stewart_sim run.

    tools/plot_run.py DIR

reads DIR/run.csv (written by stewart_sim --out DIR) and writes into DIR:
    positions.png      x, y, z: true, estimated and reference
    orientations.png   roll, pitch, yaw: the same
    velocities.png     the six pose rates, true and estimated
    forces.png         the commanded leg forces and the duties
    errors.png         e_t and e_l (docs/architecture.md 9)
Uses Debian's python3-matplotlib; no display needed.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path} has no rows")
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            try:
                cols[k].append(float(v))
            except ValueError:
                cols[k].append(v)
    return cols


def three_way(cols, names, title, out):
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 2.2 * len(names)))
    t = cols["t"]
    for ax, a in zip(axes, names):
        ax.plot(t, cols["ref_" + a], "k--", lw=1, label="reference")
        ax.plot(t, cols["true_" + a], "C0", lw=1.2, label="true")
        ax.plot(t, cols["est_" + a], "C1", lw=0.8, label="estimate")
        ax.set_ylabel(f"{a} ({UNITS[a]})")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    axes[0].set_title(title)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    d = argv[1]
    path = os.path.join(d, "run.csv")
    try:
        cols = load(path)
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_run: cannot read {path}: {e}", file=sys.stderr)
        return 1
    three_way(cols, AXES[:3], "Position", os.path.join(d, "positions.png"))
    three_way(cols, AXES[3:], "Orientation", os.path.join(d, "orientations.png"))

    t = cols["t"]
    fig, axes = plt.subplots(6, 1, sharex=True, figsize=(8, 12))
    for ax, a in zip(axes, AXES):
        ax.plot(t, cols["true_" + a + "_rate"], "C0", lw=1, label="true")
        ax.plot(t, cols["est_" + a + "_rate"], "C1", lw=0.8, label="estimate")
        ax.set_ylabel(f"d{a}/dt")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    axes[0].set_title("Velocities (Euler rates)")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "velocities.png"), dpi=110)
    plt.close(fig)

    fig, (f_ax, d_ax) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for i in range(6):
        f_ax.plot(t, cols[f"force{i}"], lw=0.8, label=f"leg {i}")
        d_ax.plot(t, cols[f"duty{i}"], lw=0.6)
    f_ax.set_ylabel("force (N)")
    f_ax.set_title("Leg forces (FL-LQR) and duties")
    f_ax.legend(ncol=3, fontsize="small")
    d_ax.set_ylabel("duty")
    d_ax.set_xlabel("t (s)")
    for ax in (f_ax, d_ax):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "forces.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, 1, figsize=(8, 3.5))
    ax.semilogy(t, cols["e_t"], label="e_t (tracking)")
    ax.semilogy(t, cols["e_l"], label="e_l (estimation)")
    ax.set_xlabel("t (s)")
    ax.set_title("Errors over the 12 states")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "errors.png"), dpi=110)
    plt.close(fig)
    print(f"plot_run: wrote 5 figures to {d}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/python3
"""The closed loop's frequency response, per axis, from a multisine run: the FRF (gain and
phase of the platform's pose against its reference) at the excited lines, its coherence,
the -3 dB bandwidth and the peak, as JSON and as Bode plots (PNG).

    tools/frf.py RUN [RUN ...] --out DIR [--period-s 20] [--signal true|est]
                 [--model [--model-controller NAME] [--model-to-hz 5]]

Each RUN is LABEL=PATH or PATH: a stewart_sim --out folder (its run.csv) or a CSV written by
`stewartctl export REC.mcap --csv FILE` from a recording (of the twin or a board). The
excitation is `stewart_sim --scenario multisine` (host_sim/scenarios/streamed_scenarios.hpp):
lines on the harmonics of 1 / period, zipped over the axes, the first period fading in.
The output is the true pose where the file has it (a simulation) and the estimate
otherwise (`--signal est` asks for the estimate in a simulation too).

Per axis, from the P whole periods after the first: U_p and Y_p, the reference's and the
output's DFT over period p at the axis's own lines (those where the reference's amplitude is
above 1 % of its largest); H = mean(Y_p) / mean(U_p); the coherence
|sum Y_p U_p*|^2 / (sum |U_p|^2 sum |Y_p|^2), 1 for an output that repeats every period.
The bandwidth is the lowest frequency at which |H| falls below -3 dB (interpolated between
lines in log frequency), absent if it never does within the lines.

--model draws beside each run the FRF of the linearised closed loop (tools/frf_model.py, on
the numbers `stewart_model loop` gives for the run's controller, profile and --set
parameters, read from the run's summary.json; a run without one, an export, takes
--model-controller) and reports how far the measured FRF is from it at the lines up to
--model-to-hz: the largest gain difference in dB and phase difference in degrees.
"""
import argparse
import csv
import json
import math
import os
import sys

import subprocess

import numpy as np

import frf_model

AXES = ("x", "y", "z", "roll", "pitch", "yaw")
LINE_THRESHOLD = 0.01  # a line is the reference's where its amplitude is above this share of the largest
MIN_PERIODS = 2
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEWART_MODEL = os.path.join(ROOT, "build", "host", "bin", "stewart_model")


class FrfError(Exception):
    pass


def load(path, signal):
    """(t, reference [n x 6], output [n x 6], which output) from run.csv or an export."""
    f = os.path.join(path, "run.csv") if os.path.isdir(path) else path
    try:
        with open(f, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as e:
        raise FrfError(f"{f}: {e.strerror}") from e
    if not rows:
        raise FrfError(f"{f}: no rows")
    cols = rows[0].keys()
    if "ref_x" not in cols or "est_x" not in cols:
        raise FrfError(f"{f}: not a run.csv or a stewartctl export (no ref_x, est_x columns)")
    which = "true" if signal == "true" and "true_x" in cols else "est"
    if signal == "true" and which != "true":
        print(f"frf: {f}: no true pose (a recording): the estimate is the output", file=sys.stderr)
    try:
        t = np.array([float(r["t"]) for r in rows])
        u = np.array([[float(r[f"ref_{a}"]) for a in AXES] for r in rows])
        y = np.array([[float(r[f"{which}_{a}"]) for a in AXES] for r in rows])
    except (KeyError, ValueError) as e:
        raise FrfError(f"{f}: a row without a number where one belongs ({e})") from e
    if not (np.isfinite(u).all() and np.isfinite(y).all()):
        raise FrfError(f"{f}: a value that is not finite")
    return t, u, y, which


def periods(t, u, period_s):
    """The sample index where the excitation starts, the samples per period and the whole
    periods after the first (the fade-in)."""
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise FrfError("the rows' times do not increase")
    moved = np.nonzero(np.abs(u - u[0]).max(axis=1) > 1e-9)[0]
    if len(moved) == 0:
        raise FrfError("the reference never moves: not a multisine run")
    # The first row that moves is one sample after the excitation's t = 0.
    start = max(0, int(moved[0]) - 1)
    n = int(round(period_s / dt))
    whole = (len(t) - start) // n - 1
    if whole < MIN_PERIODS:
        raise FrfError(f"{(len(t) - start) * dt:.1f} s of excitation: at least {MIN_PERIODS + 1} periods of "
                       f"{period_s:g} s are needed (the first fades in)")
    return start + n, n, whole, dt


def frf_axis(u, y, first, n, count, dt):
    """The FRF of one axis at its lines: f, H (complex), coherence."""
    U = np.array([np.fft.rfft(u[first + p * n: first + (p + 1) * n]) for p in range(count)])
    Y = np.array([np.fft.rfft(y[first + p * n: first + (p + 1) * n]) for p in range(count)])
    f = np.fft.rfftfreq(n, dt)
    amp = np.abs(U.mean(axis=0))
    amp[0] = 0.0  # the mean pose is no line
    if amp.max() <= 0:
        return np.array([]), np.array([]), np.array([])
    lines = np.nonzero(amp > LINE_THRESHOLD * amp.max())[0]
    h = Y.mean(axis=0)[lines] / U.mean(axis=0)[lines]
    cross = (Y[:, lines] * np.conj(U[:, lines])).sum(axis=0)
    coh = np.abs(cross) ** 2 / ((np.abs(U[:, lines]) ** 2).sum(axis=0) * (np.abs(Y[:, lines]) ** 2).sum(axis=0))
    return f[lines], h, coh


def bandwidth(f, mag_db):
    """The lowest frequency where the gain falls below -3 dB, in log frequency between lines."""
    for i in range(len(f)):
        if mag_db[i] < -3.0:
            if i == 0:
                return float(f[0])
            a, b = math.log(f[i - 1]), math.log(f[i])
            w = (-3.0 - mag_db[i - 1]) / (mag_db[i] - mag_db[i - 1])
            return float(math.exp(a + w * (b - a)))
    return None


def analyse(path, period_s, signal):
    t, u, y, which = load(path, signal)
    first, n, count, dt = periods(t, u, period_s)
    out = {"file": path, "output": which, "period_s": period_s, "periods": count, "dt_s": dt, "axes": {}}
    for k, a in enumerate(AXES):
        f, h, coh = frf_axis(u[:, k], y[:, k], first, n, count, dt)
        if len(f) == 0:
            continue
        mag = 20 * np.log10(np.abs(h))
        phase = np.degrees(np.unwrap(np.angle(h)))
        peak = int(np.argmax(mag))
        out["axes"][a] = {"f_hz": f.tolist(), "gain_db": mag.tolist(), "phase_deg": phase.tolist(),
                          "coherence": coh.tolist(), "bandwidth_hz": bandwidth(f, mag),
                          "peak_db": float(mag[peak]), "peak_hz": float(f[peak])}
    if not out["axes"]:
        raise FrfError(f"{path}: no axis is excited")
    return out


def model_of(path, controller, loops):
    """The run's controller's law and its loop's numbers: from the run's summary.json, or
    `controller` (the default profile) for a file that has none. `loops` caches
    stewart_model's answers by profile and parameters."""
    summary = os.path.join(path, "summary.json") if os.path.isdir(path) else None
    profile, sets = "default", {}
    if summary and os.path.exists(summary):
        with open(summary) as f:
            s = json.load(f)
        controller, profile, sets = s["controller"], s.get("profile", "default"), s.get("params", {})
    elif controller is None:
        raise FrfError(f"{path}: no summary.json to say which controller ran: --model-controller NAME")
    key = (profile, tuple(sorted(sets.items())))
    if key not in loops:
        cmd = [os.environ.get("STEWART_MODEL", STEWART_MODEL), "--profile", profile, "loop"]
        for name, value in sorted(sets.items()):
            cmd += ["--set", f"{name}={value!r}"]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise FrfError(f"{cmd[0]}: {e.strerror} (build it: make build-host, or set STEWART_MODEL)") from e
        if p.returncode != 0:
            raise FrfError(f"stewart_model loop: {p.stderr.strip()}")
        loops[key] = json.loads(p.stdout)
    loop = loops[key]
    if controller not in loop["controllers"]:
        raise FrfError(f"{path}: no controller '{controller}' in the firmware's table")
    law = loop["controllers"][controller]
    if law is None:
        raise FrfError(f"{path}: the controller '{controller}' offers no linear law (controller.hpp: linearised)")
    return controller, loop, law


def add_model(r, controller, loop, law, to_hz):
    """The model's FRF at the run's lines, its bandwidth, and the gaps to it up to to_hz."""
    r["model"] = {"controller": controller, "to_hz": to_hz}
    for k, a in enumerate(AXES):
        d = r["axes"].get(a)
        if d is None:
            continue
        al = frf_model.axis_law(law, k)
        f = np.array(d["f_hz"])
        try:
            h = frf_model.response(loop, al, f)
            top = float(f[-1])
            dense = np.geomspace(float(f[0]), top, 400)
            hd = frf_model.response(loop, al, dense)
            bw = frf_model.bandwidth_hz(loop, al, 2 * top)
        except frf_model.ModelError as e:
            raise FrfError(f"{r['file']}: {a}: {e}") from e
        measured = np.array([10 ** (g / 20) * np.exp(1j * math.radians(ph)) for g, ph in zip(d["gain_db"], d["phase_deg"])])
        ratio = measured / h
        near = f <= to_hz
        d["model"] = {"gain_db": (20 * np.log10(np.abs(h))).tolist(),
                      "phase_deg": np.degrees(np.unwrap(np.angle(h))).tolist(),
                      "dense_f_hz": dense.tolist(), "dense_gain_db": (20 * np.log10(np.abs(hd))).tolist(),
                      "dense_phase_deg": np.degrees(np.unwrap(np.angle(hd))).tolist(),
                      "bandwidth_hz": bw,
                      "gap_db": float(np.abs(20 * np.log10(np.abs(ratio[near]))).max()) if near.any() else None,
                      "gap_deg": float(np.abs(np.degrees(np.angle(ratio[near]))).max()) if near.any() else None}


def bode(results, out_png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 6, figsize=(24, 9), sharex=True, gridspec_kw={"height_ratios": [3, 2, 1]})
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]
    for j, (label, r) in enumerate(results):
        c = colours[j % len(colours)]
        for k, a in enumerate(AXES):
            d = r["axes"].get(a)
            if d is None:
                continue
            ax[0, k].semilogx(d["f_hz"], d["gain_db"], "o-", ms=3, color=c, label=label)
            ax[1, k].semilogx(d["f_hz"], d["phase_deg"], "o-", ms=3, color=c)
            m = d.get("model")
            if m is not None:
                ax[0, k].semilogx(m["dense_f_hz"], m["dense_gain_db"], "--", lw=1.2, color=c, label=f"{label}, model")
                # The model's phase on the measured one's branch (both unwrapped from their first line).
                shift = 360 * round((d["phase_deg"][0] - m["phase_deg"][0]) / 360)
                ax[1, k].semilogx(m["dense_f_hz"], np.array(m["dense_phase_deg"]) + shift, "--", lw=1.2, color=c)
            ax[2, k].semilogx(d["f_hz"], d["coherence"], "o", ms=3, color=c)
    for k, a in enumerate(AXES):
        ax[0, k].set_title(a)
        ax[0, k].axhline(-3, color="k", ls="--", lw=0.7)
        ax[0, k].axhline(0, color="k", lw=0.5)
        ax[2, k].set_ylim(0, 1.05)
        ax[2, k].set_xlabel("Hz")
        for row in ax[:, k]:
            row.grid(True, which="both", alpha=0.3)
    ax[0, 0].set_ylabel("gain (dB)")
    ax[1, 0].set_ylabel("phase (deg)")
    ax[2, 0].set_ylabel("coherence")
    modelled = any("model" in r for _, r in results)
    fig.suptitle("closed-loop frequency response: pose against reference, per axis" +
                 (" (dashed: the linearised loop's model)" if modelled else "") +
                 "; bandwidths and peaks in table.md")
    # One legend for the figure, under it: in the panels it would hide the curves.
    handles, labels = ax[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 8), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(out_png, dpi=90)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="LABEL=PATH or PATH: a stewart_sim --out folder or an exported CSV")
    ap.add_argument("--out", required=True, help="frf.json, bode.png and table.md go here")
    ap.add_argument("--period-s", type=float, default=20.0, help="the multisine's period (its default)")
    ap.add_argument("--signal", choices=("true", "est"), default="true")
    ap.add_argument("--model", action="store_true", help="draw the linearised loop's FRF beside each run's")
    ap.add_argument("--model-controller", help="the controller of a run without a summary.json (an export)")
    ap.add_argument("--model-to-hz", type=float, default=5.0, help="the gaps to the model up to this frequency")
    a = ap.parse_args(argv)
    if not a.period_s > 0:
        print("frf: --period-s wants positive seconds", file=sys.stderr)
        return 2
    if not a.model_to_hz > 0:
        print("frf: --model-to-hz wants a positive frequency", file=sys.stderr)
        return 2
    results = []
    loops = {}
    try:
        for spec in a.runs:
            label, _, path = spec.rpartition("=")
            r = analyse(path, a.period_s, a.signal)
            if a.model:
                add_model(r, *model_of(path, a.model_controller, loops), a.model_to_hz)
            results.append((label or os.path.basename(os.path.normpath(path)), r))
    except FrfError as e:
        print(f"frf: {e}", file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "frf.json"), "w") as f:
        json.dump({label: r for label, r in results}, f, indent=1)
    bode(results, os.path.join(a.out, "bode.png"))
    head = "| run | axis | bandwidth (Hz) | peak (dB at Hz) | gain at the lowest line (dB) | coherence min |"
    rule = "|---|---|---|---|---|---|"
    if a.model:
        head += f" model's bandwidth (Hz) | from the model to {a.model_to_hz:g} Hz (dB, deg) |"
        rule += "---|---|"
    lines = [head, rule]
    for label, r in results:
        for ax, d in r["axes"].items():
            bw = d["bandwidth_hz"]
            row = (f"| {label} | {ax} | {'%.2f' % bw if bw else '> %.2f' % d['f_hz'][-1]} | "
                   f"{d['peak_db']:+.2f} at {d['peak_hz']:.2f} | {d['gain_db'][0]:+.2f} | "
                   f"{min(d['coherence']):.3f} |")
            m = d.get("model")
            if m is not None:
                mbw = m["bandwidth_hz"]
                gaps = "-" if m["gap_db"] is None else f"{m['gap_db']:.2f}, {m['gap_deg']:.1f}"
                row += f" {'%.2f' % mbw if mbw else '> %.1f' % (2 * d['f_hz'][-1])} | {gaps} |"
            lines.append(row)
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table)
    print(table, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

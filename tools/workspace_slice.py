#!/usr/bin/python3
"""A slice of the workspace as a picture, for teaching it.

    tools/workspace_slice.py OUT.png [--model build/host/bin/stewart_model] [--profile default]
                             [--centre X Y Z ROLL PITCH YAW] [--axes x,y] [--half HA HB] [--n N]

asks `stewart_model slice` (the firmware's own check of every cell, runtime::explain_pose)
and draws each cell by the limit that refuses it: inside, a leg too short or too long, a
base or platform joint tilted too far. For an x-y slice it draws the base's joint circle
too. Prints one JSON line: the inside area (m^2, or m rad / rad^2 for planes with angles)
and the reach along each of the plane's axes through the centre (`stewart_model reach`).
Angles are shown in degrees. Uses Debian's python3-matplotlib; no display needed.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
ANGLES = {"roll", "pitch", "yaw"}
# The colour of each limit, by its name in the firmware's table (runtime::PoseLimit).
COLOURS = {
    "none": "#cfe8cf",
    "not_finite": "#000000",
    "workspace": "#7f7f7f",
    "leg_short": "#6baed6",
    "leg_long": "#2171b5",
    "base_joint": "#fdae6b",
    "platform_joint": "#e6550d",
    "leg_speed": "#9e9ac8",
    "duration": "#000000",
}
WORDS = {
    "none": "inside",
    "workspace": "no platform pose",
    "leg_short": "a leg too short",
    "leg_long": "a leg too long",
    "base_joint": "a base (universal) joint tilted too far",
    "platform_joint": "a platform (spherical) joint tilted too far",
}


def run_model(model, args):
    p = subprocess.run([model] + args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"workspace_slice: {model} {' '.join(args)}: {p.stderr.strip()}")
    return json.loads(p.stdout.splitlines()[-1])


def shown(axis, values):
    return [math.degrees(v) for v in values] if axis in ANGLES else [v * 1e3 for v in values]


def label(axis):
    return f"{axis} ({'deg' if axis in ANGLES else 'mm'})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--model", default=os.path.join(here, "..", "build", "host", "bin", "stewart_model"))
    ap.add_argument("--profile", default="default")
    ap.add_argument("--centre", nargs=6, type=float)
    ap.add_argument("--axes", default="x,y")
    ap.add_argument("--half", nargs=2, type=float)
    ap.add_argument("--n", type=int, default=161)
    a = ap.parse_args()
    common = ["--profile", a.profile]
    args = common + ["slice", "--axes", a.axes, "--n", str(a.n)]
    if a.centre:
        args += ["--centre"] + [repr(v) for v in a.centre]
    if a.half:
        args += ["--half"] + [repr(v) for v in a.half]
    s = run_model(a.model, args)
    ax_a, ax_b = s["axes"]
    names = s["limits"]
    xs, ys = shown(ax_a, s["a"]), shown(ax_b, s["b"])
    reach = {}
    for sign in ("", "-"):
        for axis in (ax_a, ax_b):
            r = run_model(a.model, common + ["reach"] + [repr(v) for v in s["centre"]] + ["--along", sign + axis])
            reach[sign + axis] = {"distance": r["distance"], "limit": r["stop"]["limit"]}

    fig, axes = plt.subplots(figsize=(7.2, 7.0), dpi=110)
    cmap = ListedColormap([COLOURS[n] for n in names])
    da, db = (xs[1] - xs[0]) / 2, (ys[1] - ys[0]) / 2
    axes.imshow(s["cells"], origin="lower", cmap=cmap, vmin=-0.5, vmax=len(names) - 0.5, interpolation="nearest",
                extent=[xs[0] - da, xs[-1] + da, ys[0] - db, ys[-1] + db], aspect="auto" if ax_a in ANGLES or ax_b in ANGLES else "equal")
    c = s["centre"]
    ia, ib = AXES.index(ax_a), AXES.index(ax_b)
    ca, cb = shown(ax_a, [c[ia]])[0], shown(ax_b, [c[ib]])[0]
    axes.plot([ca], [cb], "k+", markersize=12)
    if (ax_a, ax_b) == ("x", "y"):
        t = [2 * math.pi * k / 200 for k in range(201)]
        r = s["base_radius_m"] * 1e3
        axes.plot([r * math.cos(v) for v in t], [r * math.sin(v) for v in t], "k--", lw=0.8, label="base joints' circle")
    present = sorted({v for row in s["cells"] for v in row})
    handles = [Patch(color=COLOURS[names[k]], label=WORDS.get(names[k], names[k])) for k in present]
    if (ax_a, ax_b) == ("x", "y"):
        handles.append(plt.Line2D([], [], color="k", ls="--", lw=0.8, label="base joints' circle"))
    axes.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2, fontsize=8, frameon=False)
    axes.set_xlabel(label(ax_a))
    axes.set_ylabel(label(ax_b))
    pose = ", ".join(f"{n} {shown(n, [v])[0]:.0f}" for n, v in zip(AXES, c)
                     if n not in (ax_a, ax_b))
    area = s["inside_area"]
    if ax_a in ANGLES and ax_b in ANGLES:
        area_text, unit = f"{math.degrees(math.degrees(area)):.0f} deg^2", "rad^2"
    elif ax_a in ANGLES or ax_b in ANGLES:
        area_text, unit = f"{area * 1e3 * 180 / math.pi:.0f} mm deg", "m rad"
    else:
        area_text, unit = f"{area * 1e4:.0f} cm^2", "m^2"
    axes.set_title(f"{ax_a}-{ax_b} slice of the workspace ({s['profile']} profile)\nat {pose}; inside: {area_text}",
                   fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out)
    print(json.dumps({"out": a.out, "axes": [ax_a, ax_b], "centre": c, "inside_area": area, "area_unit": unit,
                      "inside_fraction": s["inside_fraction"], "reach": reach}))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""tools/workspace_slice.py as a user runs it: a picture of a slice, its area and the reach
along its axes, from stewart_model (the firmware's check of every cell); and its refusals.

    workspace_slice_test.py STEWART_MODEL OUT_DIR
"""
import json
import math
import os
import subprocess
import sys

TOOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "workspace_slice.py")


def run(args, ok=True):
    p = subprocess.run([sys.executable, TOOL] + args, capture_output=True, text=True)
    if ok and p.returncode != 0:
        sys.exit(f"FAIL: {args}: {p.stderr}")
    return p


def main():
    model, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    png = os.path.join(out, "xy_home.png")
    if os.path.exists(png):
        os.remove(png)
    r = json.loads(run([png, "--model", model, "--n", "81"]).stdout)
    # A PNG, of a size a person can read (a blank or failed figure is a few kB).
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert os.path.getsize(png) > 20000, os.path.getsize(png)
    # At home the base joints' tilt bounds x and y (40 deg: 240 mm along x), the legs'
    # stroke only further out; the area is a disc of about that radius: pi 0.24^2 = 0.181 m^2,
    # to the 7.5 mm cells' resolution.
    reach = r["reach"]
    for axis in ("x", "-x", "y", "-y"):
        assert reach[axis]["limit"] == "base_joint", reach
        assert 0.23 < reach[axis]["distance"] < 0.25, reach
    assert abs(r["inside_area"] - math.pi * 0.24 ** 2) < 0.01, r["inside_area"]
    # Raised and yawed, the stroke limits first and the area shrinks.
    high = json.loads(run([os.path.join(out, "xy_high.png"), "--model", model, "--n", "61",
                           "--centre", "0", "0", "0.42", "0", "0", "0.349"]).stdout)
    assert high["inside_area"] < 0.5 * r["inside_area"], high
    assert all(v["limit"] == "leg_long" for v in high["reach"].values()), high
    # A plane of angles, in degrees.
    ry = json.loads(run([os.path.join(out, "roll_yaw.png"), "--model", model, "--axes", "roll,yaw", "--n", "41"]).stdout)
    assert ry["area_unit"] == "rad^2" and ry["reach"]["yaw"]["limit"] == "platform_joint", ry
    # Refusals: the tool says why and writes nothing.
    for bad in (["--axes", "x,x"], ["--axes", "x,q"], ["--n", "1"], ["--half", "0", "1"], ["--centre", "0", "0", "nan", "0", "0", "0"]):
        target = os.path.join(out, "bad.png")
        if os.path.exists(target):
            os.remove(target)
        p = run([target, "--model", model] + bad, ok=False)
        assert p.returncode != 0 and "stewart_model" in p.stderr, (bad, p.stderr)
        assert not os.path.exists(target), bad
    print("workspace_slice: ok", json.dumps({"area_m2": r["inside_area"], "reach": reach}))


if __name__ == "__main__":
    main()

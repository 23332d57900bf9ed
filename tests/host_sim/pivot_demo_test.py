#!/usr/bin/python3
"""tools/pivot_demo.py as a user runs it (docs/frames.md): a wobble about an off-centre pivot on
the SIL, the pivot held within the tracking while the platform's centre swings, no fault, a
picture; and its refusals, each with its message and no picture.

    pivot_demo_test.py STEWART_SIM OUT_DIR
"""
import json
import os
import subprocess
import sys

TOOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "pivot_demo.py")


def run(sim, out, args):
    return subprocess.run([sys.executable, TOOL] + args + ["--sim", sim, "--dir", out], capture_output=True, text=True)


def main():
    sim, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    png = os.path.join(out, "pivot.png")
    if os.path.exists(png):
        os.remove(png)
    p = run(sim, out, [png, "--cycles", "2", "--period", "4", "--amplitude-deg", "4"])
    if p.returncode != 0:
        sys.exit(f"FAIL: pivot_demo: {p.stderr}")
    r = json.loads(p.stdout)
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert os.path.getsize(png) > 20000, os.path.getsize(png)
    assert r["faults"] == 0 and r["modes"] == ["run"], r
    # 4 degrees about a point 112 mm from the centre: the centre swings about 8 mm (|c| theta),
    # while the reference's pivot stays put to the CSV's rounding and the true pivot within the
    # tracking (0.59 mm at 5 degrees, seed 1).
    assert 5.0 < r["centre_travel_max_mm"] < 10.0, r
    assert r["reference_pivot_error_max_mm"] < 1e-3, r
    assert r["pivot_error_max_mm"] < 1.0 and r["pivot_error_rms_mm"] < 0.5, r
    assert r["unpivoted_swing_max_mm"] > 5 * r["pivot_error_max_mm"], r
    for args, words in ((["--pivot", "0.9,0,0"], "within 0.5"), (["--pivot", "a,b"], "X,Y,Z"),
                        (["--amplitude-deg", "30"], "amplitude"), (["--cycles", "0"], "cycles")):
        bad = os.path.join(out, "bad.png")
        q = run(sim, out, [bad] + args)
        assert q.returncode != 0 and words in q.stderr, (args, q.stderr)
        assert not os.path.exists(bad), args
    print("pivot_demo: ok", json.dumps(r))


if __name__ == "__main__":
    main()

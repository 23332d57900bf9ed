"""How closely a goto is followed: for seeds 1-5 and a 1 s move in z (10 mm), x (10 mm) and
yaw (0.05 rad) from where the platform holds after arming, the largest distance of the true
pose from the goto's cubic and the overshoot past its end, each as a fraction of the move
(medians and maxima over the seeds), on stewart.sim (the firmware object and the ODE plant).

    PYTHONPATH=build/host/python python3 python/benchmarks/goto_tracking.py [--controller NAME]
"""
import argparse
import json

import numpy as np

from stewart import sim

MOVES = (("z", 2, 0.01), ("x", 0, 0.01), ("yaw", 5, 0.05))
DURATION_S = 1.0
AFTER_S = 2.0


def one(seed, axis, delta):
    s = sim.Sim(seed=seed)
    s.boot()
    s.command("arm")
    s.advance(200)
    q0 = s.estimate()[:6].copy()
    q1 = q0.copy()
    q1[axis] += delta
    s.goto(q1, DURATION_S)
    t0 = s.time_s
    worst, top = 0.0, -np.inf
    for _ in range(int((DURATION_S + AFTER_S) * 100)):
        s.advance(10)
        u = min(max((s.time_s - t0) / DURATION_S, 0.0), 1.0)
        cubic = q0[axis] + delta * (3 * u * u - 2 * u ** 3)
        x = s.true_pose()[axis]
        worst = max(worst, abs(x - cubic))
        top = max(top, x)
    return worst / delta, (top - q1[axis]) / delta


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    out = {}
    for name, axis, delta in MOVES:
        r = np.array([one(seed, axis, delta) for seed in range(1, 6)])
        out[name] = {"error_median": float(np.median(r[:, 0])), "error_max": float(r[:, 0].max()),
                     "overshoot_median": float(np.median(r[:, 1])), "overshoot_max": float(r[:, 1].max())}
    if a.json:
        print(json.dumps(out))
        return
    print("a 1 s goto, seeds 1-5, as fractions of the move (negative overshoot: it stops short)")
    for name, r in out.items():
        print(f"  {name:4s} largest error {r['error_median']:.3f} median, {r['error_max']:.3f} max;"
              f" overshoot {r['overshoot_median']:+.3f} median, {r['overshoot_max']:+.3f} max")


if __name__ == "__main__":
    main()

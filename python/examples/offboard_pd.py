"""An offboard controller written in Python: a PD in task space that closes the loop over the
link at the platform's 100 Hz, answering every telemetry frame with a pose setpoint. It steps
z up 10 mm and back on the real-time twin (or a board: udp=..., serial=...), and prints how
it tracked and the round trip from each frame to the duty that answered it.

    PYTHONPATH=build/host/python python3 python/examples/offboard_pd.py [--seconds 6]
"""
import argparse
import json
import time

import numpy as np

import stewart

KP = 3.0          # 1/s: a velocity command per metre (and radian) of error
KD = 0.05         # s: against the estimated rate
V_MAX = 0.015     # m/s and rad/s: well inside a leg's 36 mm/s
LEAD_S = 0.01     # the pose sent is one period ahead of the estimate, at the commanded rate


def pd_setpoint(estimate, goal):
    q, qdot = estimate[:6], estimate[6:]
    v = np.clip(KP * (goal - q) - KD * qdot, -V_MAX, V_MAX)
    return q + v * LEAD_S, v


def run(p, seconds, step_m=0.010):
    """Steps z by step_m for half of `seconds`, then back; returns the frames' record."""
    while True:
        f = p.next_frame(5.0)
        if f is None:
            raise RuntimeError("no telemetry")
        if f["mode"] == "idle":
            break
    p.arm()
    home = p.next_frame()["estimate"][:6].copy()
    up = home.copy()
    up[2] += step_m
    log = {"t": [], "z": [], "goal_z": [], "latency_ms": [], "arrival_ms": [], "host_us": []}
    last_applied = 0
    start = None
    for f in p.frames_as_they_come(1.0):
        if start is None:
            start = f["time_ms"]
        t = (f["time_ms"] - start) * 1e-3
        if t > seconds:
            break
        goal = up if t < seconds / 2 else home
        pose, rate = pd_setpoint(f["estimate"], goal)
        p.offboard_pose(f["time_ms"], pose, rate)
        log["host_us"].append((time.monotonic() - f["host_s"]) * 1e6)  # from the frame's arrival to the send
        log["t"].append(t)
        log["z"].append(float(f["estimate"][2] - home[2]))
        log["goal_z"].append(float(goal[2] - home[2]))
        if f["offboard_frame_ms"] != last_applied and f["offboard_frame_ms"] != 0:
            last_applied = f["offboard_frame_ms"]
            log["latency_ms"].append(f["offboard_latency_ms"])
            log["arrival_ms"].append(f["offboard_arrival_ms"])
    p.hold()
    return log


def summary(log, seconds):
    t, z, goal = (np.array(log[k]) for k in ("t", "z", "goal_z"))
    lat = np.array(log["latency_ms"], dtype=float)
    arr = np.array(log["arrival_ms"], dtype=float)
    pct = lambda v: {"p50": float(np.percentile(v, 50)), "p99": float(np.percentile(v, 99)), "max": float(v.max())}
    settled = (t > seconds / 2 - 0.5) & (t < seconds / 2)  # the last half second up
    return {"frames": len(t), "setpoints_applied": len(lat),
            "z_settled_error_mm": float(np.max(np.abs(z[settled] - goal[settled])) * 1e3) if settled.any() else None,
            "latency_ms": pct(lat) if len(lat) else None,
            "arrival_ms": pct(arr) if len(arr) else None,
            "host_us": pct(np.array(log["host_us"])) if log["host_us"] else None}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--udp")
    ap.add_argument("--serial")
    a = ap.parse_args(argv)
    twin = not (a.udp or a.serial)
    with stewart.connect(udp=a.udp, serial=a.serial, twin=twin,
                         twin_args=["--pot-error", "off"] if twin else None) as p:
        log = run(p, a.seconds)
    s = summary(log, a.seconds)
    print(json.dumps(s))
    return s


if __name__ == "__main__":
    main()

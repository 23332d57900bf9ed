#!/usr/bin/python3
"""A synthetic vehicle record, in the CSV form `stewartctl motion washout` reads: a car
pulling away, changing lane, taking a bend and braking to a stop.

    tools/synthetic_drive.py OUT.csv [--duration S]

Columns t, fx, fy, fz (specific force, m/s^2, x forward, y left, z up: at rest fz = 9.81)
and wx, wy, wz (angular rate, rad/s), at 100 Hz. The events, each eased in and out:
  0-4 s    2 m/s^2 forward (pulling away)
  6-8 s    a lane change: lateral force +-2.5 m/s^2, yaw rate following it
  10-16 s  a bend: 0.25 rad/s of yaw at 15 m/s, 3.75 m/s^2 lateral
  18-21 s  braking at 4 m/s^2
A motion-simulator program's telemetry (specific force and rates from a game) written in
this form plays the same way.
"""
import argparse
import math


def eased(t, start, end, ramp=0.5):
    """1 inside [start, end], eased in and out over `ramp` at both ends, 0 outside."""
    if t <= start or t >= end:
        return 0.0
    edge = min(t - start, end - t)
    return 0.5 - 0.5 * math.cos(math.pi * edge / ramp) if edge < ramp else 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=24.0)
    a = ap.parse_args()
    with open(a.out, "w") as f:
        f.write("# synthetic drive\nt,fx,fy,fz,wx,wy,wz\n")
        for k in range(int(round(a.duration / 0.01))):
            t = k * 0.01
            fx = 2.0 * eased(t, 0, 4) - 4.0 * eased(t, 18, 21)
            lane = eased(t, 6, 8, 0.2) * math.sin(2 * math.pi * (t - 6) / 2.0)
            fy = 2.5 * lane + 3.75 * eased(t, 10, 16)
            wz = 0.17 * lane + 0.25 * eased(t, 10, 16)
            f.write(f"{t:.2f},{fx:.5f},{fy:.5f},9.81,0,0,{wz:.5f}\n")


if __name__ == "__main__":
    main()

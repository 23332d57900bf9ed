#!/usr/bin/python3
"""Start the real-time twin, move the platform 10 mm up and back, and plot what it did.

    PYTHONPATH=build/host/python /usr/bin/python3 python/examples/goto_on_the_twin.py [OUT.png]
"""
import sys
import time

import stewart

with stewart.connect(twin=True, twin_args=["--pot-error", "off"]) as p:  # udp="HOST:PORT" for a myRIO, serial="/dev/ttyUSB0" for a Zynq
    while p.status() is None or p.status()["mode"] != "idle":  # the estimator learns the gyro's bias first
        time.sleep(0.1)
    p.arm()
    home = p.frames(1)["estimate"][-1, :6]
    up = home.copy()
    up[2] += 0.010
    for target in (up, home):
        r = p.goto(target, duration_s=2.0)
        print(f"goto z {target[2] * 1e3:.1f} mm: arrived {r['arrived']}, {r['error_m'] * 1e3:.2f} mm off")
    f = p.frames()  # everything kept: the last 10 s
    p.disarm()

if len(sys.argv) > 1:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = f["t"] - f["t"][0]
    plt.plot(t, f["reference"][:, 2] * 1e3, label="reference")
    plt.plot(t, f["estimate"][:, 2] * 1e3, label="estimate")
    plt.xlabel("s")
    plt.ylabel("z (mm)")
    plt.legend()
    plt.savefig(sys.argv[1], dpi=80)

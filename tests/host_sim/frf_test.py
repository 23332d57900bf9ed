#!/usr/bin/python3
"""tools/frf.py: on a known linear system its FRF is the system's (gain, phase, bandwidth);
bad inputs are refused in words; and end to end, the multisine scenario on the SIL and the
same run's recording exported by stewartctl give each axis's response with a coherence near
one and the loop's gain near 0 dB at the slow lines.

    frf_test.py STEWART_SIM STEWARTCTL WORKDIR
"""
import cmath
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
FRF = [sys.executable, os.path.join(ROOT, "tools", "frf.py")]
AXES = ("x", "y", "z", "roll", "pitch", "yaw")


def check(cond, what):
    if not cond:
        sys.exit(f"FAIL: {what}")
    print(f"ok   {what}")


def write(path, t, u, y):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t"] + [f"ref_{a}" for a in AXES] + [f"est_{a}" for a in AXES])
        for k in range(len(t)):
            w.writerow([f"{t[k]:.3f}"] + [repr(float(v)) for v in u[k]] + [repr(float(v)) for v in y[k]])


sim, ctl, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

# A first-order lag y[k] = a y[k-1] + (1 - a) u[k] at 100 Hz on every axis, excited by lines
# on the harmonics of 1 / 20 s (a few per axis, zipped), five periods with the first faded in.
dt, period, a_lag = 0.01, 20.0, 0.95
n = int(5 * period / dt)
t = np.arange(n) * dt
harm = {ax: [1 + k + 6 * j for j in range(8)] for k, ax in enumerate(AXES)}  # each axis its own
u = np.zeros((n, 6))
fade = np.clip(t / period, 0, 1)
fade = fade * fade * (3 - 2 * fade)
for k, ax in enumerate(AXES):
    for j, h in enumerate(harm[ax]):
        u[:, k] += 0.001 * np.sin(2 * math.pi * h / period * t + 0.7 * j)
    u[:, k] *= fade
u[0] = 0.0
y = np.zeros_like(u)
for i in range(1, n):
    y[i] = a_lag * y[i - 1] + (1 - a_lag) * u[i]
write(os.path.join(work, "lag.csv"), t, u + 0.4, y + 0.4)  # about a pose, as a run is
p = subprocess.run(FRF + [f"lag={work}/lag.csv", "--out", f"{work}/lag", "--signal", "est"], capture_output=True,
                   text=True)
check(p.returncode == 0, f"frf.py analyses the lag ({p.stderr.strip()[-300:]})")
r = json.load(open(f"{work}/lag/frf.json"))["lag"]
worst_db = worst_deg = 0.0
for ax in AXES:
    d = r["axes"][ax]
    check([round(f * period) for f in d["f_hz"]] == harm[ax], f"{ax}: its own lines, found from the reference")
    for f, g, ph, c in zip(d["f_hz"], d["gain_db"], d["phase_deg"], d["coherence"]):
        h = (1 - a_lag) / (1 - a_lag * cmath.exp(-2j * math.pi * f * dt))
        worst_db = max(worst_db, abs(g - 20 * math.log10(abs(h))))
        worst_deg = max(worst_deg, abs(ph - math.degrees(cmath.phase(h))))
        check(c > 0.9999, f"{ax} {f:.2f} Hz: coherence {c:.6f} for a system that repeats")
check(worst_db < 0.01 and worst_deg < 0.1, f"gain and phase are the lag's: within {worst_db:.2g} dB, {worst_deg:.2g} deg")
# The lag's -3 dB point, from its own formula, against the estimate between lines.
fs = np.linspace(0.01, 10, 100000)
hs = np.abs((1 - a_lag) / (1 - a_lag * np.exp(-2j * np.pi * fs * dt)))
f3 = fs[np.argmax(20 * np.log10(hs) < -3)]
bw = r["axes"]["z"]["bandwidth_hz"]
check(bw is not None and abs(bw - f3) / f3 < 0.15, f"bandwidth {bw} Hz against the lag's {f3:.3f} Hz (lines interpolated)")
check(os.path.getsize(f"{work}/lag/bode.png") > 20000, "the Bode plots are drawn")

# Bad inputs: a clear error, exit 1, nothing written.
def refused(name, rows, want):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(rows)
    p = subprocess.run(FRF + [path, "--out", f"{work}/bad_{name}"], capture_output=True, text=True)
    check(p.returncode == 1 and want in p.stderr and not os.path.exists(f"{work}/bad_{name}"),
          f"{name}: refused ({p.stderr.strip()})")


head = "t," + ",".join(f"ref_{a}" for a in AXES) + "," + ",".join(f"est_{a}" for a in AXES) + "\n"
refused("short.csv", head + "".join(f"{k * dt:.2f}," + ",".join(["%g" % (0.4 + 1e-3 * math.sin(k / 9))] * 12) + "\n"
                                    for k in range(3000)), "at least 3 periods")
refused("still.csv", head + "".join(f"{k * dt:.2f}," + ",".join(["0.4"] * 12) + "\n" for k in range(500)),
        "never moves")
refused("nan.csv", head + "0.00," + ",".join(["0.4"] * 11) + ",nan\n", "not finite")
refused("other.csv", "a,b\n1,2\n", "not a run.csv")
p = subprocess.run(FRF + [f"{work}/none.csv", "--out", f"{work}/none"], capture_output=True, text=True)
check(p.returncode == 1 and "No such file" in p.stderr, "a missing file: refused")

# End to end: the multisine on the SIL, FL-LQR, and the same run's recording exported.
run = os.path.join(work, "sil")
p = subprocess.run([sim, "--scenario", "multisine", "--out", run, "--quiet"], capture_output=True, text=True)
s = json.loads(p.stdout.strip().splitlines()[-1])
check(p.returncode == 0 and s["ok"] and not s["unexpected_faults"], "the multisine runs on the SIL without a fault")
subprocess.run([ctl, "export", f"{run}/run.mcap", "--csv", f"{work}/recorded.csv"], check=True, capture_output=True)
p = subprocess.run([ctl, "export", f"{run}/run.csv", "--csv", f"{work}/not.csv"], capture_output=True, text=True)
check(p.returncode == 1 and "not an MCAP file" in p.stderr and not os.path.exists(f"{work}/not.csv"),
      f"stewartctl export refuses a file that is not a recording ({p.stderr.strip()})")
p = subprocess.run(FRF + [f"sil={run}", f"recorded={work}/recorded.csv", "--out", f"{work}/frf"], capture_output=True,
                   text=True)
check(p.returncode == 0, f"frf.py analyses the SIL run and its recording ({p.stderr.strip()[-300:]})")
res = json.load(open(f"{work}/frf/frf.json"))
check(res["sil"]["output"] == "true" and res["recorded"]["output"] == "est",
      "the SIL's true pose; the recording's estimate (it has no other)")
for ax in AXES:
    d, e = res["sil"]["axes"][ax], res["recorded"]["axes"][ax]
    low = [i for i, f in enumerate(d["f_hz"]) if f <= 1.0]
    check(len(low) >= 3 and min(d["coherence"][i] for i in low) > 0.9, f"{ax}: coherence above 0.9 to 1 Hz")
    check(abs(d["gain_db"][0]) < 1.5, f"{ax}: {d['gain_db'][0]:+.2f} dB at {d['f_hz'][0]:.2f} Hz (the loop tracks)")
    check(d["bandwidth_hz"] is not None and 1.0 < d["bandwidth_hz"] < 10.0, f"{ax}: bandwidth {d['bandwidth_hz']} Hz")
    # Below 1 Hz the estimate follows the pose: the two FRFs agree within 1 dB.
    gap = max(abs(d["gain_db"][i] - e["gain_db"][i]) for i in low)
    check(d["f_hz"] == e["f_hz"] and gap < 1.0, f"{ax}: the recording's FRF within {gap:.2f} dB of the truth's to 1 Hz")
print("all passed")

#!/usr/bin/python3
"""tools/frf.py: on a known linear system its FRF is the system's (gain, phase, bandwidth);
bad inputs are refused in words; and end to end, the multisine scenario on the SIL and the
same run's recording exported by stewartctl give each axis's response with a coherence near
one and the loop's gain near 0 dB at the slow lines; and the linearised loop's model
(--model) agrees with the SIL where the model holds (no backlash), while the default
platform's backlash holds its bandwidth far below the model's.

    frf_test.py STEWART_SIM STEWARTCTL STEWART_MODEL WORKDIR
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


sim, ctl, model, work = sys.argv[1:5]
os.environ["STEWART_MODEL"] = model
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

# The model beside the measurement. On the default platform the gearbox's backlash (0.3 mm
# a leg) is the loop's limit, which no linear model has: every axis's bandwidth is well
# below the model's.
p = subprocess.run(FRF + [f"sil={run}", "--out", f"{work}/model_default", "--model"], capture_output=True, text=True)
check(p.returncode == 0, f"frf.py --model on the default platform ({p.stderr.strip()[-300:]})")
res = json.load(open(f"{work}/model_default/frf.json"))["sil"]
check(res["model"]["controller"] == "fl-lqr", "the model is the run's controller's (its summary.json)")
for ax in AXES:
    d = res["axes"][ax]
    bw, mbw = d["bandwidth_hz"], d["model"]["bandwidth_hz"]
    check(bw is not None and mbw is not None and bw < 0.7 * mbw,
          f"{ax}: with backlash {bw:.2f} Hz, below 0.7 of the model's {mbw:.2f} Hz")
check(os.path.getsize(f"{work}/model_default/bode.png") > 20000, "the Bode plots with the model are drawn")

# Without backlash the model holds. Its tolerance: the model leaves out the estimator (it
# takes the estimate for the pose), the load's force that a controller's feed-forward does
# not meet, and the kinematics' curvature; measured, the gaps up to 5 Hz are at most 0.35 dB
# and 5 degrees for the controllers that feed the load's force forward, growing with
# frequency as an unmodelled delay of a few milliseconds would. One line an axis may stand
# out (a distortion product of the other axes' lines falling on it repeats every period, so
# its coherence is 1: yaw's at 2.25 Hz, 1.1 dB and 9 degrees), within 1.5 dB and 10 degrees.
# The kinematic baseline sends no force, and the weight it leaves to the PI slows the legs
# against it only: its gaps are larger (0.8 dB, 6.5 degrees), its own bound 1 dB and 8.
bounds = {"fl-lqr": (0.35, 5.5), "pid": (0.35, 5.5), "smc": (0.4, 5.5), "kinematic": (1.0, 8.0)}
runs = []
for c in bounds:
    out = os.path.join(work, f"ideal_{c}")
    p = subprocess.run([sim, "--scenario", "multisine", "--controller", c, "--ideal", "backlash", "--out", out,
                        "--quiet"], capture_output=True, text=True)
    check(p.returncode == 0 and json.loads(p.stdout.strip().splitlines()[-1])["ok"], f"{c}: the multisine without backlash")
    runs.append(f"{c}={out}")
p = subprocess.run(FRF + runs + ["--out", f"{work}/model_ideal", "--model", "--model-to-hz", "5"], capture_output=True,
                   text=True)
check(p.returncode == 0, f"frf.py --model without backlash ({p.stderr.strip()[-300:]})")
res = json.load(open(f"{work}/model_ideal/frf.json"))
for c, (tol_db, tol_deg) in bounds.items():
    for ax in AXES:
        d = res[c]["axes"][ax]
        m = d["model"]
        near = [i for i, f in enumerate(d["f_hz"]) if f <= 5.0]
        gap = [(abs(d["gain_db"][i] - m["gain_db"][i]),
                abs((d["phase_deg"][i] - m["phase_deg"][i] + 180) % 360 - 180)) for i in near]
        out = [g for g in gap if g[0] > tol_db or g[1] > tol_deg]
        check(len(near) >= 8 and len(out) <= 1 and all(g[0] < 1.5 and g[1] < 10 for g in out),
              f"{c} {ax}: to 5 Hz the model within {tol_db} dB and {tol_deg} deg at {len(near) - len(out)} of "
              f"{len(near)} lines (worst {max(g[0] for g in gap):.2f} dB, {max(g[1] for g in gap):.1f} deg)")
        check(abs(m["gap_db"] - max(g[0] for g in gap)) < 1e-9, f"{c} {ax}: the table's gap is the largest")
        bw, mbw = d["bandwidth_hz"], m["bandwidth_hz"]
        if bw is not None and c != "kinematic":
            check(abs(bw - mbw) / mbw < 0.05, f"{c} {ax}: bandwidth {bw:.2f} Hz, the model's {mbw:.2f} Hz")

# A file without a summary names its controller, one the table has, with a linear law.
p = subprocess.run(FRF + [f"{work}/recorded.csv", "--out", f"{work}/m_none", "--model"], capture_output=True, text=True)
check(p.returncode == 1 and "--model-controller" in p.stderr and not os.path.exists(f"{work}/m_none"),
      f"an export without --model-controller: refused ({p.stderr.strip()})")
p = subprocess.run(FRF + [f"{work}/recorded.csv", "--out", f"{work}/m_nope", "--model", "--model-controller", "nope"],
                   capture_output=True, text=True)
check(p.returncode == 1 and "no controller 'nope'" in p.stderr, f"an unknown controller: refused ({p.stderr.strip()})")
p = subprocess.run(FRF + [f"{work}/recorded.csv", "--out", f"{work}/m_rec", "--model", "--model-controller", "fl-lqr"],
                   capture_output=True, text=True)
check(p.returncode == 0 and json.load(open(f"{work}/m_rec/frf.json"))["recorded.csv"]["model"]["controller"] == "fl-lqr",
      "an export with --model-controller: modelled")
print("all passed")

#!/usr/bin/python3
"""Motion from the world, end to end, as a user runs it: `stewartctl motion earthquake`,
`motion sea` and `motion washout` make trajectory files, and the platform follows them within the
stroke without a fault. They go through the SIL (`stewart_sim --trajectory`) and, for a short
sea, through the real-time twin by `stewartctl stream`, the same stream a board gets. Then the
plot of asked against done, with the tracking figures. Bad inputs get a clear error and
leave no file.

    motion_sources_test.py STEWARTCTL STEWART_SIM OUT_DIR
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PLOT = os.path.join(HERE, "..", "..", "tools", "motion_plot.py")
QUAKE = os.path.join(HERE, "..", "..", "tools", "synthetic_quake.py")
DRIVE = os.path.join(HERE, "..", "..", "tools", "synthetic_drive.py")


def run(cmd, expect=0, timeout=120):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != expect:
        sys.exit(f"FAIL: {' '.join(cmd)}: exit {p.returncode}, wanted {expect}\n{p.stdout}\n{p.stderr}")
    return p


def last_json(p):
    return json.loads(p.stdout.strip().splitlines()[-1])


def record(path, pga_g, seed):
    run(["/usr/bin/python3", QUAKE, path, "--pga", str(pga_g), "--seed", str(seed)])


def simulate(sim, traj, out):
    s = last_json(run([sim, "--trajectory", traj, "--quiet", "--out", out], timeout=300))
    assert s["ok"] and s["faults"] == [] and s["unexpected_faults"] == [], s
    assert s["final_mode"] == "run" and not s["non_finite"], s
    return s


def main():
    ctl, sim, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(out):
        os.remove(os.path.join(out, name)) if os.path.isfile(os.path.join(out, name)) else None
    rec = os.path.join(out, "record.csv")
    record(rec, 0.3, 1)

    # An earthquake along x and along z.
    figures = {}
    for axis in ("x", "z"):
        traj = os.path.join(out, f"quake_{axis}.csv")
        series = os.path.join(out, f"quake_{axis}_series.csv")
        j = last_json(run([ctl, "--json", "motion", "earthquake", rec, "--out", traj, "--axis", axis, "--series", series]))
        assert j["check"]["ok"] and os.path.exists(traj), j
        assert 0.05 <= j["highpass_hz"] <= 2.0 and 0 < j["scale"] <= 1, j
        assert j["peak_done_m_s2"] <= j["peak_asked_m_s2"], j
        assert j["check"]["peak_leg_speed_m_s"] <= j["check"]["leg_speed_limit_m_s"], j
        s = simulate(sim, traj, os.path.join(out, f"sim_quake_{axis}"))
        png = os.path.join(out, f"quake_{axis}.png")
        p = last_json(run(["/usr/bin/python3", PLOT, series, png, "--run", os.path.join(out, f"sim_quake_{axis}", "run.csv"),
                           "--axis", axis]))
        assert os.path.getsize(png) > 20000, png
        # The platform follows its fitted displacement: within 2 mm RMS (its largest error
        # over the run, the summary's, within 6 mm: the legs' backlash and the estimate).
        assert p["rms_error_m"] < 0.002, p
        assert s["max_error"][f"{axis}_m"] < 0.006, s["max_error"]
        figures[f"quake_{axis}"] = {"highpass_hz": j["highpass_hz"], "scale": j["scale"], "rms_error_m": p["rms_error_m"]}

    # A sea state on the SIL.
    sea = os.path.join(out, "sea.csv")
    series = os.path.join(out, "sea_series.csv")
    j = last_json(run([ctl, "--json", "motion", "sea", "--hs", "0.5", "--tp", "6", "--duration", "30", "--out", sea,
                       "--series", series]))
    assert j["check"]["ok"] and 0 < j["heave_scale"] <= 1 and 0 < j["angle_scale"] <= 1, j
    simulate(sim, sea, os.path.join(out, "sim_sea"))
    p = last_json(run(["/usr/bin/python3", PLOT, series, os.path.join(out, "sea.png"), "--run",
                       os.path.join(out, "sim_sea", "run.csv")]))
    assert p["rms_error_heave"] < 0.001 and p["rms_error_roll"] < 0.002 and p["rms_error_pitch"] < 0.002, p
    figures["sea"] = p

    # A drive through the washout filter on the SIL: the cues felt, the platform following.
    drive = os.path.join(out, "drive.csv")
    run(["/usr/bin/python3", DRIVE, drive])
    wash = os.path.join(out, "wash.csv")
    series = os.path.join(out, "wash_series.csv")
    j = last_json(run([ctl, "--json", "motion", "washout", drive, "--out", wash, "--series", series]))
    assert j["check"]["ok"] and 0 < j["scale"] <= 1 and j["peak_tilt_rate_deg_s"] <= 3.0 + 1e-9, j
    s = simulate(sim, wash, os.path.join(out, "sim_wash"))
    p = last_json(run(["/usr/bin/python3", PLOT, series, os.path.join(out, "wash.png"), "--run",
                       os.path.join(out, "sim_wash", "run.csv")]))
    # Within 1 mm and 3 mrad RMS (the largest errors, at the tilt's reversals, are a few times that).
    assert p["rms_error_x"] < 0.001 and p["rms_error_y"] < 0.001, p
    assert p["rms_error_roll"] < 0.003 and p["rms_error_pitch"] < 0.003 and p["rms_error_yaw"] < 0.003, p
    figures["washout"] = {"scale": j["scale"], "rms_error_roll": p["rms_error_roll"], "rms_error_pitch": p["rms_error_pitch"]}

    # A short sea through the twin, streamed as a board is.
    short = os.path.join(out, "sea_short.csv")
    run([ctl, "motion", "sea", "--hs", "0.3", "--tp", "5", "--duration", "8", "--out", short])
    j = last_json(run([ctl, "--twin", "--yes", "--json", "stream", short], timeout=120))
    assert j["verb"] == "stream" and j["result"] == "ack", j

    # Bad inputs: a clear error, and no file.
    bad = os.path.join(out, "bad.csv")
    with open(bad, "w") as f:
        f.write("time,a\n0,1\n0.01,x\n")
    for cmd, code, says in (
            (["motion", "earthquake", bad, "--out", os.path.join(out, "no1.csv")], 1, "not a finite number"),
            (["motion", "earthquake", rec, "--out", os.path.join(out, "no2.csv"), "--axis", "yaw"], 2, "--axis"),
            (["motion", "earthquake", rec, "--out", os.path.join(out, "no3.csv"), "--units", "ft"], 2, "--units"),
            (["motion", "sea", "--hs", "-1", "--out", os.path.join(out, "no4.csv")], 1, "a sea state wants"),
            (["motion", "sea", "--spectrum", "x", "--out", os.path.join(out, "no5.csv")], 2, "--spectrum"),
            (["motion", "washout", rec, "--out", os.path.join(out, "no6.csv")], 1, "the header has no column"),
            (["motion", "washout", drive, "--tilt-hz", "0", "--out", os.path.join(out, "no7.csv")], 1, "washout wants")):
        p = run([ctl] + cmd, expect=code)
        assert says in p.stderr, (cmd, p.stderr)
        assert not os.path.exists(cmd[cmd.index("--out") + 1]), cmd
    print("motion_sources: ok", json.dumps(figures))


if __name__ == "__main__":
    main()

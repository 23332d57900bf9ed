#!/usr/bin/python3
"""Vehicle cues live over UDP on the real-time twin (docs/motion.md, "Live over UDP"): a
sender plays a drive as motion-simulator software does, garbage and a pause among it;
`stewartctl motion live` rises, follows the cues through the washout filter as offboard
setpoints, fades them out and goes home, with no fault, no refused setpoint, the garbage
counted and the pause taken as the vehicle at rest; the platform tracks its setpoints. Then
the refusals before anything moves.

    motion_live_test.py STEWARTCTL OUT_DIR   (about 30 s of real time)
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from ports import free_port  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "tools")


def main():
    ctl, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what, flush=True)
        if not cond:
            failures.append(what)

    drive = os.path.join(out, "drive.csv")
    subprocess.run(["/usr/bin/python3", os.path.join(TOOLS, "synthetic_drive.py"), drive, "--duration", "24"],
                   check=True)
    port = free_port()
    series = os.path.join(out, "live_series.csv")
    sender = subprocess.Popen(["/usr/bin/python3", os.path.join(TOOLS, "cue_sender.py"), drive, "--to",
                               f"127.0.0.1:{port}", "--garbage", "5", "--seconds", "26", "--pause-at", "12",
                               "--pause", "2"], stdout=subprocess.PIPE, text=True)
    r = subprocess.run([ctl, "--twin", "--twin-args", "--pot-error off", "--yes", "--json", "motion", "live",
                        "--listen", str(port), "--seconds", "12", "--series", series], capture_output=True, text=True,
                       timeout=120)
    sent = json.loads(sender.communicate(timeout=60)[0].strip().splitlines()[-1])
    lines = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    j = lines[-1] if lines else {}
    check(r.returncode == 0 and j.get("result") == "done", f"motion live: done, exit 0 ({r.returncode} {r.stderr[-400:]})")
    check(j.get("faults") == [] and j.get("refused") == 0, f"no fault, no setpoint refused ({j.get('faults')}, {j.get('refused')})")
    check(j.get("cue_periods") == 1200, f"12 s of cues at 100 Hz ({j.get('cue_periods')})")
    check(j.get("malformed") == sent["garbage"] == 5, f"the 5 garbage datagrams counted, none taken ({j.get('malformed')})")
    check(j.get("datagrams", 0) > 1500, f"the sender's datagrams came ({j.get('datagrams')} of {sent['sent'] + sent['garbage']})")
    # The 2 s pause lands in the cues (they start after the twin and the rise): 1.5 s of it,
    # past the 0.5 s input timeout, is the vehicle at rest.
    check(0 <= j.get("stale_periods", -1) <= 160, f"the pause taken at rest, at most 1.6 s ({j.get('stale_periods')})")
    t = j.get("tracking", {})
    # The offboard setpoints are followed by the legs' own loops; 3 mm RMS and 15 mm at most
    # cover the cues' quick tilts and the lane change's sway.
    check(t.get("rms_m", 1) < 0.003 and t.get("max_m", 1) < 0.015,
          f"the platform follows its setpoints: {t.get('rms_m', 0) * 1e3:.2f} mm RMS, {t.get('max_m', 0) * 1e3:.2f} mm max")
    check(os.path.exists(series) and open(series).readline().startswith("t,fx_m_s2,fy_m_s2,wz_rad_s,felt_fx_m_s2"),
          "the series is written")
    plot = subprocess.run(["/usr/bin/python3", os.path.join(TOOLS, "motion_plot.py"), series,
                           os.path.join(out, "live.png")], capture_output=True, text=True)
    check(plot.returncode == 0 and os.path.exists(os.path.join(out, "live.png")), f"the plot is drawn ({plot.stderr[-200:]})")
    print(plot.stdout.strip())

    # Refusals before anything moves: no link is opened for a usage error.
    for args, rc, says in (
            (["--listen", "notaport"], 1, "--listen is PORT"),
            (["--listen", str(port), "--fields", "fx,speed"], 2, "not 'speed'"),
            (["--listen", str(port), "--scale", "3"], 2, "scale is above 0"),
            (["--listen", str(port), "--accel-units", "ft"], 2, "m/s2 or g"),
            (["--listen", str(port), "--tilt-hz", "20"], 2, "washout wants"),
            (["--listen", str(port), "--input-timeout", "0"], 2, "--input-timeout")):
        p = subprocess.run([ctl, "--udp", "127.0.0.1:9", "--yes", "motion", "live", *args], capture_output=True,
                           text=True, timeout=20)
        check(p.returncode == rc and says in p.stderr, f"motion live {' '.join(args)}: exit {rc}, '{says}' ({p.returncode} {p.stderr.strip()[-200:]})")
    print("all passed" if not failures else f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

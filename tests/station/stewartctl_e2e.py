#!/usr/bin/env python3
"""stewartctl against the real-time twin, as two processes, as an operator would use them.

The twin starts without a key on loopback (a new platform); stewartctl provisions it,
calibrates the twin's miscalibrated pots, sets, saves, backs up and restores a parameter,
goes to a pose, runs the step while recording it, replays the recording, streams to a
PlotJuggler listener, serves Foxglove clients (Foxglove's own client package; one that
never reads, one that sends garbage), and loses the link on purpose. Each effect is checked in what
stewartctl prints (--json) and, for the recording, by the independent MCAP reader.

  stewartctl_e2e.py BIN_DIR NODE_CHECKER   (about 75 s of real time)
"""
import json
import math
import os
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from ports import free_port  # noqa: E402

BIN, CHECKER = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


tmp = tempfile.mkdtemp(prefix="stewartctl_e2e_")
env = dict(os.environ, XDG_CONFIG_HOME=tmp)
port = free_port()
link = f"127.0.0.1:{port}"
twin = subprocess.Popen([f"{BIN}/stewart_sim", "--realtime", "--link", f"udp:{link}",
                         "--params", f"{tmp}/params.bin", "--pot-error", "on", "--seed", "2"],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def ctl(*args, timeout=60, stdin=subprocess.DEVNULL):
    r = subprocess.run([f"{BIN}/stewartctl", "--udp", link, "--json", *args], env=env, capture_output=True,
                       text=True, timeout=timeout, stdin=stdin)
    lines = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    return r.returncode, lines, r.stderr


try:
    time.sleep(0.5)
    # No key file: stewartctl says how to make one, and sends nothing.
    rc, out, err = ctl("status")
    check(rc == 1 and "stewartctl key generate makes one" in err, f"status without a key file: exit 1, names the mend ({rc})")

    # A first run on a machine with no key: a twin that stewartctl starts answers with a key
    # of its own for the session, which goes with stewartctl; the mend named above works and
    # needs no link; a key file is never replaced.
    fresh = tempfile.mkdtemp(prefix="stewartctl_fresh_")
    fenv = dict(os.environ, XDG_CONFIG_HOME=fresh, TMPDIR=fresh)
    r = subprocess.run([f"{BIN}/stewartctl", "--twin", "status", "--json"], env=fenv, capture_output=True,
                       text=True, timeout=60, stdin=subprocess.DEVNULL)
    lines = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    check(r.returncode == 0 and lines and lines[-1]["telemetry"]["link"]["key"] is True,
          f"--twin status with no key file: answers, signed ({r.returncode} {r.stderr.strip()[-300:]})")
    check(sorted(os.listdir(fresh)) == [], f"the twin's session key went with stewartctl ({os.listdir(fresh)})")
    r = subprocess.run([f"{BIN}/stewartctl", "key", "generate", "--json"], env=fenv, capture_output=True,
                       text=True, timeout=10, stdin=subprocess.DEVNULL)
    made = f"{fresh}/stewart/key"
    check(r.returncode == 0 and json.loads(r.stdout)["key_file"] == made and
          stat.S_IMODE(os.stat(made).st_mode) == 0o600, f"key generate: a key file of mode 600, no link ({r.returncode} {r.stderr})")
    before = open(made).read()
    r = subprocess.run([f"{BIN}/stewartctl", "key", "generate"], env=fenv, capture_output=True, text=True, timeout=10)
    check(r.returncode == 1 and "--key PATH" in r.stderr and open(made).read() == before,
          f"a second key generate replaces nothing and names the mend ({r.returncode} {r.stderr})")
    # A key file the platform does not have yet: it refuses, and stewartctl says why.
    key = f"{tmp}/stewart/key"
    os.makedirs(os.path.dirname(key), mode=0o700)
    fd = os.open(key, os.O_WRONLY | os.O_CREAT, 0o644)
    os.write(fd, (os.urandom(32).hex() + "\n").encode())
    os.close(fd)
    rc, out, err = ctl("status")
    check(rc == 1 and "open to others" in err, "a key file others can read is refused")
    os.chmod(key, 0o600)
    rc, out, err = ctl("status")
    # Over UDP it answers no one whose command it did not accept: stewartctl names the causes.
    check(rc == 1 and "has none yet (provision-key)" in err, f"status before provisioning: exit 1, says why ({rc})")

    rc, out, err = ctl("provision-key")
    check(rc == 0 and out and out[-1]["result"] == "ack", f"provision-key: ack ({rc} {err.strip()[-200:]})")
    rc, out, err = ctl("provision-key")
    check(rc == 1, "a second provisioning is refused (key_present; the twin answers only its peer)")

    for _ in range(50):
        rc, out, err = ctl("status")
        if rc == 0 and out[-1]["telemetry"]["mode"] == "idle":
            break
        time.sleep(0.2)
    check(rc == 0 and out[-1]["telemetry"]["mode"] == "idle", "status: IDLE once booted")
    check(out[-1]["telemetry"]["link"]["key"] is True, "status: the key is provisioned")

    # Usage errors: exit 2, nothing sent.
    rc, out, err = ctl("arm")
    check(rc == 2 and "--yes" in err, "arm without --yes off a terminal: exit 2, asks for --yes")
    rc, out, err = ctl("goto", "0", "0", "0.4")
    check(rc == 2, "goto with three numbers: exit 2")
    rc, out, err = ctl("param", "set", "no_such_param", "1")
    check(rc == 2 and "no parameter" in err, "param set of an unknown name: exit 2")
    rc, out, err = ctl("controller", "no-such-controller")
    check(rc == 2 and "(fl-lqr, kinematic, pid" in err, "controller of an unknown name: exit 2, names the known ones")

    # The controller, by the table's name: telemetry reports it, and IDLE is where it changes.
    rc, out, err = ctl("controller", "kinematic")
    check(rc == 0, f"controller kinematic in IDLE: ack ({rc} {err[-200:]})")
    rc, out, err = ctl("status")
    check(out[-1]["telemetry"]["controller"] == "kinematic", "status: the kinematic baseline selected")
    rc, out, err = ctl("controller", "fl-lqr")
    rc, out, err = ctl("status")
    check(rc == 0 and out[-1]["telemetry"]["controller"] == "fl-lqr", "status: FL-LQR selected again")

    rc, out, err = ctl("--yes", "calibrate", timeout=90)
    check(rc == 0 and out[-1]["result"] == "passed" and out[-1]["saved"] is True,
          f"calibrate: passed and saved ({rc} {out[-1] if out else err[-200:]})")
    phases = [o["phase"] for o in out if "phase" in o and "verb" in o and "result" not in o]
    check({"retracting", "extending", "passed"} <= set(phases), f"calibrate showed each phase ({phases})")

    rc, out, err = ctl("param", "set", "link_loss_timeout_ms", "800")
    check(rc == 0 and out[-1]["value"] == 800, "param set link_loss_timeout_ms 800: ack")
    rc, out, err = ctl("param", "set", "link_loss_timeout_ms", "99999")
    check(rc == 1 and out[-1]["reason"] == "out_of_range", "param set 99999: nack out_of_range")
    rc, out, err = ctl("param", "save")
    check(rc == 0, "param save: ack")
    backup = f"{tmp}/backup.json"
    rc, out, err = ctl("param", "backup", backup)
    check(rc == 0 and json.load(open(backup))["params"]["link_loss_timeout_ms"] == 800, "param backup has 800")
    ctl("param", "set", "link_loss_timeout_ms", "600")
    bad = json.load(open(backup))
    bad["params"]["link_loss_timeout_ms"] = 7
    bad["params"]["kp_typo"] = 1
    json.dump(bad, open(f"{tmp}/bad.json", "w"))
    rc, out, err = ctl("param", "restore", f"{tmp}/bad.json")
    check(rc == 1 and "nothing was sent" in err and len(out[-1]["problems"]) == 2,
          "a bad backup is refused whole, with each problem")
    rc, out, err = ctl("param", "get", "link_loss_timeout_ms")
    check(out[-1]["value"] == 600, "... and changed nothing")
    rc, out, err = ctl("param", "restore", backup, "--save")
    check(rc == 0 and out[-1]["changed"] == 1 and out[-1]["saved"], "param restore: one value back, saved")
    rc, out, err = ctl("param", "get", "link_loss_timeout_ms")
    check(out[-1]["value"] == 800 and out[-1]["modified"], "param get: 800 again")

    rc, out, err = ctl("status")
    z = out[-1]["telemetry"]["pose"][2]
    rc, out, err = ctl("--yes", "goto", "0", "0", f"{z + 0.05:.4f}", "0", "0", "2", "--time", "4")
    check(rc == 0 and out[-1]["arrived"] is True and out[-1]["standing_still"] is True
          and out[-1]["error_m"] <= 0.002, f"goto 50 mm up, yaw 2 deg: arrived, standing still "
          f"({rc} {out[-1] if out else err[-200:]})")
    # A relative move about a pivot 100 mm off the centre (docs/frames.md), set in IDLE.
    rc, out, err = ctl("param", "set", "pivot_x_m", "0.1")
    check(rc == 0, f"param set pivot_x_m 0.1 ({err[-200:]})")
    rc, out, err = ctl("--yes", "move", "--tool", "0", "0", "0", "0", "3", "0", "--time", "3")
    check(rc == 0 and out[-1]["arrived"] is True and abs(out[-1]["target"][4] - math.radians(3)) < 0.003,
          f"move --tool 3 deg of pitch about the pivot: arrived ({rc} {out[-1] if out else err[-200:]})")
    rc, out, err = ctl("status")
    t = out[-1]["telemetry"] if rc == 0 else {}
    check(t and not t["frames"]["default"] and abs(t["frames"]["pivot"][0] - 0.1) < 1e-6
          and abs(t["pose_user"][4] - math.radians(3)) < 0.005, "status shows the pivot and the pose in the user's frames")
    rc, out, err = ctl("move", "0", "0")
    check(rc == 2, "move with two numbers: exit 2")
    ctl("param", "set", "pivot_x_m", "0")
    # From 50 mm above home, yawed 2 degrees: the legs move together, so the calibration starts from
    # anywhere in the workspace and ends at home again.
    rc, out, err = ctl("--yes", "calibrate", timeout=90)
    check(rc == 0 and out[-1]["result"] == "passed" and out[-1]["saved"],
          f"calibrate from 50 mm above home: passed and saved ({rc} {out[-1] if out else err[-200:]})")
    rc, out, err = ctl("status")
    z_home = out[-1]["telemetry"]["pose"][2] if rc == 0 else None
    check(z_home is not None and abs(z_home - z) < 0.002, f"... and left the platform at home (z {z_home} against {z})")

    rec = f"{tmp}/step.mcap"
    rc, out, err = ctl("--yes", "--record", rec, "run", "step", "--for", "3")
    check(rc == 0 and out[-1]["result"] == "ack", f"run step for 3 s, recorded: ack ({rc} {err[-200:]})")
    chk = subprocess.run(["node", CHECKER, rec], capture_output=True, text=True)
    counts = json.loads(chk.stdout) if chk.returncode == 0 else {}
    topics = counts.get("perTopic", {})
    check(chk.returncode == 0 and topics.get("/telemetry", 0) >= 250 and topics.get("/tf", 0) == topics.get("/telemetry")
          and topics.get("/legs", 0) == topics.get("/telemetry"),
          f"@mcap/core reads the recording, CRCs valid: {topics}")
    rc, out, err = ctl("replay", rec, "--speed", "20")
    check(rc == 0 and out[-1]["telemetry"] == topics.get("/telemetry"),
          f"replay at 20x: every telemetry frame ({out[-1] if out else err})")

    # PlotJuggler: one flat JSON object per datagram, under 2 KB, timestamp in seconds.
    pj = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    pj.bind(("127.0.0.1", 0))
    pj.settimeout(0.2)
    watch = subprocess.Popen([f"{BIN}/stewartctl", "--udp", link, "--json", "--plotjuggler",
                              f"127.0.0.1:{pj.getsockname()[1]}", "watch"], env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    grams, end = [], time.time() + 2.0
    while time.time() < end:
        try:
            grams.append(pj.recv(65536))
        except socket.timeout:
            pass
    watch.send_signal(signal.SIGINT)
    watch_rc = watch.wait(10)
    frames = [json.loads(g) for g in grams]
    check(watch_rc == 0, "watch ends on Ctrl-C with exit 0")
    check(len(frames) >= 100 and all(len(g) < 2048 for g in grams), f"PlotJuggler: {len(frames)} datagrams in 2 s, each < 2 KB")
    check(all(isinstance(v, (int, float)) for f in frames for v in f.values()) and "pose/z_m" in frames[-1]
          and abs(frames[-1]["timestamp"] - frames[0]["timestamp"] - 0.01 * (len(frames) - 1)) < 0.5,
          "PlotJuggler: flat numbers, a timestamp in seconds")

    # Foxglove live: stewartctl records and serves at once; two clients read for 10 s while a
    # third subscribes and never reads, and a hostile one tries everything malformed.
    ws_port = free_port(socket.SOCK_STREAM)
    fox_rec = f"{tmp}/live.mcap"
    server = subprocess.Popen([f"{BIN}/stewartctl", "--udp", link, "--json", "--foxglove", str(ws_port),
                               "record", fox_rec, "--duration", "14"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    url = f"ws://127.0.0.1:{ws_port}"
    node_dir = os.path.dirname(CHECKER)
    clients = [subprocess.Popen(["node", f"{node_dir}/foxglove_check.mjs", url, "10", "normal", f"{tmp}/ws{k}.txt"],
                                stdout=subprocess.PIPE, text=True) for k in range(2)]
    stalled = subprocess.Popen(["node", f"{node_dir}/foxglove_check.mjs", url, "10", "stall"], stdout=subprocess.PIPE, text=True)
    hostile = subprocess.run(["node", f"{node_dir}/foxglove_check.mjs", url, "0", "hostile"], capture_output=True, text=True)
    seen = [json.loads(c.communicate(timeout=30)[0]) for c in clients]
    stalled.communicate(timeout=30)
    server_err = server.communicate(timeout=30)[1]
    check(server.returncode == 0, f"record with --foxglove: exit 0 ({server_err[-300:]})")
    for k, s in enumerate(seen):
        c, a = s["counts"], s["aligned"]
        # 100 Hz less what a busy two-core machine costs the twin (slips); the four channels of a
        # frame go out together, so over the stretch all four subscriptions cover (the client
        # subscribes one at a time, and the 10 s end cuts a frame) every frame has all four.
        check(c["/telemetry"] >= 800 and len(a) == 4 and a["/telemetry"] >= 800 and
              all(a[t] == a["/telemetry"] for t in ("/tf", "/tf_reference", "/legs")),
              f"Foxglove client {k}: 100 Hz for 10 s beside a client that never reads ({c}, aligned {a}, latency {s['latency_ms']})")
    subprocess.run(["node", CHECKER, fox_rec, "/telemetry", f"{tmp}/rec.txt"], check=True, capture_output=True)
    recorded = set(open(f"{tmp}/rec.txt").read().splitlines())
    for k in range(2):
        live = [l for l in open(f"{tmp}/ws{k}.txt").read().splitlines() if l]
        check(live and all(l in recorded for l in live),
              f"Foxglove client {k}: each of its {len(live)} telemetry messages is in the recording, byte for byte")
    h = json.loads(hostile.stdout) if hostile.returncode == 0 else {}
    check(len(h.get("statuses", [])) == 5 and h.get("still_open") is True,
          f"malformed, unknown and binary client messages: an error Status each, still connected ({h.get('statuses')})")
    check(h.get("oversized_close") == 1009, "a 200 KB client message: closed with 1009 (too big)")
    check(h.get("wrong_subprotocol") == 400, "no foxglove subprotocol: HTTP 400 at the handshake")
    check(h.get("broken_frame", {}).get("close_code") == 1002, "a broken frame: closed with 1002 (protocol error)")

    # Forced link loss: armed, then nobody sends heartbeats.
    rc, out, err = ctl("--yes", "arm", "--detach")
    check(rc == 0, "arm --detach: ack")
    time.sleep(2.5)
    rc, out, err = ctl("status")
    t = out[-1]["telemetry"]
    check(t["mode"] == "fault" and "link_loss" in t["faults"], f"the link-loss failsafe stopped it ({t['mode']} {t['faults']})")
    rc, out, err = ctl("clear")
    check(rc == 0, "clear: ack once the heartbeat is back")
finally:
    twin.send_signal(signal.SIGINT)
    try:
        twin.wait(10)
    except subprocess.TimeoutExpired:
        twin.kill()

print(f"{len(failures)} failed" if failures else "all passed")
sys.exit(1 if failures else 0)

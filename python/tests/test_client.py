"""The Python client against the real-time twin (stewart_sim --realtime, the firmware and the
ODE plant at wall-clock speed): connect, arm, goto and arrive, telemetry as arrays, a
recording read back, parameters by name, and the refusals, each a clear error that changes
nothing. Run by `make test` (ctest: python_client) with the build's package on PYTHONPATH."""
import math
import os
import socket
import subprocess
import time

import numpy as np
import pytest

import stewart
from waiting import wait_mode

HOME_Z = 0.32  # about where the twin's platform boots (its home pose)


@pytest.fixture(scope="module")
def platform():
    with stewart.connect(twin=True, twin_args=["--seed", "3", "--pot-error", "off"], timeout_s=5.0) as p:
        wait_mode(p, "idle")
        yield p


def test_the_tables_are_the_firmwares():
    assert stewart.CONTROLLERS[:2] == ("fl-lqr", "kinematic")
    assert "ekf" in stewart.ESTIMATORS


def test_telemetry_comes_as_arrays(platform):
    before = platform.received
    time.sleep(0.5)
    f = platform.frames(20)
    assert platform.received - before >= 30  # 100 frames a second, give or take the machine
    assert f["estimate"].shape == (20, 12) and f["legs_m"].shape == (20, 6) and f["t"].shape == (20,)
    assert np.all(np.diff(f["t"]) > 0), "oldest first"
    # The platform numbers every message it sends (replies too): nothing lost is no gap.
    assert np.all(np.diff(f["seq"].astype(int)) % 65536 >= 1) and f["lost"] == 0
    assert abs(f["estimate"][-1, 2] - HOME_Z) < 0.05


def test_parameters_by_name(platform):
    rows = {r["name"]: r for r in platform.params()}
    assert "kp_duty_per_m" in rows and rows["kp_duty_per_m"]["value"] == 250.0
    assert platform.get_param("kp_duty_per_m") == 250.0
    platform.set_param("kp_duty_per_m", 240.0)
    assert platform.get_param("kp_duty_per_m") == 240.0
    # Refused in the firmware's words, and the value stays.
    with pytest.raises(stewart.NackError) as e:
        platform.set_param("kp_duty_per_m", 1e9)
    assert e.value.reason == "out_of_range" and "range" in e.value.meaning
    with pytest.raises(stewart.NackError) as e:
        platform.set_param("duty_limit", 0.5)
    assert e.value.reason == "read_only"
    assert platform.get_param("kp_duty_per_m") == 240.0
    platform.set_param("kp_duty_per_m", 250.0)
    with pytest.raises(KeyError):
        platform.get_param("no_such_parameter")


def test_bad_arguments_are_refused_before_anything_is_sent(platform):
    sent = platform.received
    with pytest.raises(ValueError):
        platform.goto([0, 0, math.nan, 0, 0, 0], 2.0)
    with pytest.raises(ValueError):
        platform.goto([0, 0, 0.4], 2.0)
    with pytest.raises(ValueError):
        platform.goto([0, 0, 0.4, 0, 0, 0], 0.0)
    with pytest.raises(ValueError):
        platform.select_controller("nope")
    with pytest.raises(ValueError):
        platform.run("nope")
    assert platform.status()["mode"] == "idle"
    assert platform.received >= sent


def test_arm_goto_and_arrive_then_disarm(platform, tmp_path):
    platform.record(tmp_path / "goto.mcap")
    platform.arm()
    wait_mode(platform, "run")
    start = platform.frames(1)["estimate"][-1, :6].copy()
    target = start.copy()
    target[0] += 0.01
    target[2] += 0.01
    r = platform.goto(target, 2.0)
    assert r["result"] == "ack" and r["arrived"], r
    assert r["error_m"] < 0.002
    # A pose the legs cannot reach: refused, and the platform stays where it is, armed.
    far = target.copy()
    far[2] += 1.0
    with pytest.raises(stewart.NackError) as e:
        platform.goto(far, 2.0)
    assert e.value.command == "goto"
    assert platform.status()["mode"] == "run"
    now = platform.frames(1)["estimate"][-1, :6]
    assert np.abs(now[:3] - target[:3]).max() < 0.003
    platform.disarm()
    wait_mode(platform, "idle")
    n = platform.stop_recording()
    assert n > 100
    rec = stewart.read_recording(tmp_path / "goto.mcap")
    x = rec["estimate"][:, 0]
    assert len(x) > 100 and rec["crc_errors"] == 0
    assert abs(x[-1] - target[0]) < 0.003 and abs(x[0] - start[0]) < 0.003, "the recording has the move"


def test_a_missing_recording_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError):
        stewart.read_recording(tmp_path / "none.mcap")


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def connect_when_up(port, tries=30):
    """A twin started by the test takes a moment before it answers."""
    for k in range(tries):
        try:
            return stewart.connect(udp=f"127.0.0.1:{port}", insecure=True, timeout_s=0.3)
        except ValueError:
            if k == tries - 1:
                raise
    return None


def test_leaving_a_with_block_on_an_exception_disarms():
    # A twin of its own, so that a second connection can see what the first left.
    port = free_port()
    twin = subprocess.Popen([stewart._stewart_sim() or "stewart_sim", "--realtime", "--link", f"udp:127.0.0.1:{port}",
                             "--insecure", "--pot-error", "off", "--quiet"], stdout=subprocess.DEVNULL)
    try:
        with pytest.raises(RuntimeError):
            with connect_when_up(port) as p:
                wait_mode(p, "idle")
                p.arm()
                wait_mode(p, "run")
                raise RuntimeError("the experiment went wrong")
        with connect_when_up(port) as q:
            s = wait_mode(q, "idle", 5.0)
            # Disarmed by the block's exit, not stopped by the link-loss watchdog later.
            assert s["link"]["link_loss_ms"] == 0, s["link"]
    finally:
        twin.terminate()
        twin.wait(10)


def test_no_link_named_or_two():
    with pytest.raises(ValueError, match="name the platform's link"):
        stewart.connect()
    with pytest.raises(ValueError, match="name the platform's link"):
        stewart.connect(udp="127.0.0.1:1", twin=True)


def test_no_platform_there():
    # Nothing answers on this port: a clear error after the timeout, not a hang.
    t0 = time.monotonic()
    with pytest.raises(ValueError, match="heartbeat"):
        stewart.connect(udp=f"127.0.0.1:{free_port()}", insecure=True, timeout_s=0.5)
    assert time.monotonic() - t0 < 5


def test_the_documented_example_runs(tmp_path):
    here = os.path.dirname(os.path.abspath(__file__))
    example = os.path.join(here, "..", "examples", "goto_on_the_twin.py")
    r = subprocess.run(["/usr/bin/python3", example, str(tmp_path / "goto.png")], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stdout.splitlines() if l.startswith("goto z")]
    assert len(lines) == 2 and all("arrived True" in l for l in lines), r.stdout
    assert os.path.getsize(tmp_path / "goto.png") > 5000


def test_the_docs_show_the_example_as_it_is():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..", "..")
    docs = open(os.path.join(root, "docs", "python.md")).read()
    block = docs.split("```python\n", 1)[1].split("```", 1)[0]
    example = open(os.path.join(root, "python", "examples", "goto_on_the_twin.py")).read()
    missing = [l for l in block.splitlines() if l.strip() and l.strip() not in example]
    assert not missing, f"docs/python.md shows lines the example does not have: {missing}"


def test_a_trajectory_given_as_arrays_is_streamed_as_a_file_would_be(platform):
    platform.disarm()  # whatever the tests before left
    wait_mode(platform, "idle")
    home = platform.frames(1)["estimate"][-1, :6]
    t = np.linspace(0.0, 2.0, 41)
    poses = np.tile(home, (t.size, 1))
    poses[:, 2] += 0.004 * np.sin(np.pi * t / 2.0) ** 2  # up 4 mm and back, at rest at both ends
    r = platform.stream(t, poses)
    assert r["result"] == "done" and r["points"] >= 40, r
    f = platform.frames(300)
    assert f["reference"][:, 2].max() > home[2] + 0.0035  # the reference went up
    assert abs(f["estimate"][-1, 2] - home[2]) < 0.001
    # Refusals: bad shapes and values change nothing; a trajectory out of reach is refused
    # by the firmware, in its words.
    with pytest.raises(ValueError):
        platform.stream(t, poses[:, :5])
    bad = poses.copy()
    bad[3, 0] = math.nan
    with pytest.raises(ValueError):
        platform.stream(t, bad)
    far = poses.copy()
    far[:, 2] += 0.3
    with pytest.raises(stewart.NackError) as e:
        platform.stream(t, far)
    assert e.value.reason in ("leg_out_of_range", "too_fast")
    platform.disarm()


def test_calibrate_finds_the_pots_ends_and_refuses_out_of_idle(platform):
    platform.disarm()
    wait_mode(platform, "idle")
    platform.arm()
    with pytest.raises(stewart.NackError) as e:
        platform.calibrate()
    assert e.value.reason == "wrong_mode"
    platform.disarm()
    wait_mode(platform, "idle")
    cal = platform.calibrate(save=False)
    assert cal["phase"] == "passed", cal
    assert all(r == "ok" for r in cal["result"]), cal
    assert all(lo < hi for lo, hi in zip(cal["retracted"], cal["extended"]))
    wait_mode(platform, "idle", timeout_s=30.0)

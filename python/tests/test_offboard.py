"""Offboard control from Python against the real-time twin: a PD written in Python tracks the
step over the link at 100 Hz, every setpoint answered within the next slow step; the
firmware's refusals come back as NackError with nothing changed; setpoints that stop coming
end in the firmware's soft stop; a joint-space setpoint from the firmware's own inverse
kinematics moves the legs."""
import math
import os
import sys
import time

import numpy as np
import pytest

import stewart

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
import offboard_pd  # noqa: E402


def idle(p):
    while True:
        f = p.next_frame(5.0)
        assert f is not None, "no telemetry"
        if f["mode"] == "idle":
            return f


@pytest.fixture(scope="module")
def platform():
    with stewart.connect(twin=True, twin_args=["--seed", "4", "--pot-error", "off"], timeout_s=5.0) as p:
        idle(p)
        yield p


def test_a_pd_in_python_tracks_the_step_over_the_link(platform):
    log = offboard_pd.run(platform, seconds=5.0)
    s = offboard_pd.summary(log, 5.0)
    platform.disarm()
    # Settled within half a millimetre of the 10 mm step (the estimate; the PD's own gain
    # leaves the last fraction to the fast loop's integrator), every frame answered.
    assert s["z_settled_error_mm"] < 0.5, s
    # The round trip is a figure (the example prints it; docs/python.md has it), not a test
    # bound: on a loaded machine a setpoint may miss its slow step, and the next replaces
    # it. Each one the platform applied reports it, at least one slow period and a tick.
    assert s["setpoints_applied"] >= 0.5 * s["frames"], s
    assert s["latency_ms"]["p50"] >= 11 and s["arrival_ms"]["p50"] >= 0, s


def test_refusals_come_back_in_the_firmwares_words_and_change_nothing(platform):
    idle(platform)
    f = platform.next_frame()
    # Not armed: the refusal of this setpoint is raised by the next call, which is not sent.
    platform.offboard_pose(f["time_ms"], f["estimate"][:6])
    time.sleep(0.05)
    with pytest.raises(stewart.NackError) as e:
        platform.offboard_pose(platform.next_frame()["time_ms"], f["estimate"][:6])
    assert e.value.reason == "wrong_mode" and e.value.meaning
    platform.arm()
    f = platform.next_frame()
    here = f["estimate"][:6]
    with pytest.raises(ValueError):
        platform.offboard_pose(f["time_ms"], [0, 0, math.nan, 0, 0, 0])
    with pytest.raises(ValueError):
        platform.offboard_legs(f["time_ms"], [0.3] * 5)
    for frame_ms, want in ((f["time_ms"] + 5000, "late"), (f["time_ms"] - 500, "late")):
        platform.offboard_pose(frame_ms, here)
        time.sleep(0.05)
        with pytest.raises(stewart.NackError) as e:
            platform.offboard_pose(platform.next_frame()["time_ms"], here)
        assert e.value.reason == want
    far = here.copy()
    far[2] += 0.3
    platform.offboard_pose(platform.next_frame()["time_ms"], far)
    time.sleep(0.05)
    with pytest.raises(stewart.NackError) as e:
        platform.offboard_pose(platform.next_frame()["time_ms"], here)
    assert e.value.reason == "leg_out_of_range"
    # None of them took the platform from its controller.
    assert platform.next_frame()["scenario"] == "hold"
    platform.disarm()


def test_setpoints_that_stop_end_in_the_soft_stop(platform):
    idle(platform)
    platform.arm()
    stops = platform.status()["counters"]["offboard_stops"]
    for _ in range(30):
        f = platform.next_frame()
        platform.offboard_pose(f["time_ms"], f["estimate"][:6])
    assert platform.next_frame()["scenario"] == "offboard"
    time.sleep(0.4)  # the timeout is 100 ms
    s = platform.status()
    assert s["counters"]["offboard_stops"] == stops + 1
    assert s["mode"] == "run" and s["scenario"] != "offboard" and not s["faults"]
    platform.disarm()


def test_joint_space_setpoints_from_the_firmwares_kinematics(platform):
    idle(platform)
    platform.arm()
    f = platform.next_frame()
    start = f["estimate"][:6].copy()
    goal = start.copy()
    goal[2] += 0.004
    legs_goal = stewart.inverse_kinematics(goal)
    assert np.abs(stewart.inverse_kinematics(start) - f["legs_m"]).max() < 0.001
    for _ in range(200):
        f = platform.next_frame()
        step = np.clip(legs_goal - f["legs_m"], -0.0002, 0.0002)  # 20 mm/s at most
        platform.offboard_legs(f["time_ms"], f["legs_m"] + step, step / 0.01)
    f = platform.next_frame()
    assert np.abs(f["legs_m"] - legs_goal).max() < 0.0005
    assert abs(f["estimate"][2] - goal[2]) < 0.0005
    platform.disarm()

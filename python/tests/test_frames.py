"""The user's frames and the workspace queries from Python (docs/frames.md, docs/workspace.md):
the firmware's own check and reach with no platform; and on the real-time twin a pivot and a
work frame set in IDLE, shown in telemetry, a relative move in the work frame and one in the
tool frame that turns about the pivot, and the refusals. Run by `make test` (ctest:
python_client)."""
import math
import time

import numpy as np
import pytest

import stewart
from waiting import wait_mode

HOME = [0.0, 0.0, 0.32, 0.0, 0.0, 0.0]


def test_check_and_reach_need_no_platform():
    assert stewart.check(HOME)["ok"]
    high = stewart.check([0, 0, 0.55, 0, 0, 0])
    assert not high["ok"] and high["limit"] == "leg_long" and "soft maximum" in high["text"]
    # A goto's whole path: both ends inside, the way through yaw 0 at that height is not.
    path = stewart.check([0, 0, 0.28, 0, 0, 1.2], from_pose=[0, 0, 0.28, 0, 0, -1.2], duration_s=20)
    assert not path["ok"] and 0 < path["at"] < 1, path
    assert not stewart.check([0, 0, math.nan, 0, 0, 0])["ok"]
    r = stewart.reach(HOME, "yaw")
    assert r["stop"]["limit"] == "platform_joint"
    assert 1.45 < r["distance"] < 1.55
    with pytest.raises(ValueError):
        stewart.reach(HOME, "sideways")
    with pytest.raises(ValueError):
        stewart.check([0, 0, 0.3])
    with pytest.raises(ValueError):
        stewart.check(HOME, profile="nope")


def test_check_and_reach_in_the_users_frames():
    # Home's height in a work frame raised 200 mm is the platform's 520 mm: past its reach
    # (172 mm up from home).
    raised = {"work_z_m": 0.2}
    assert stewart.check(HOME)["ok"]
    far = stewart.check(HOME, frames=raised)
    assert not far["ok"] and far["limit"] == "leg_long", far
    # The same frames in the telemetry's form answer the same.
    same = stewart.check(HOME, frames={"work": [0, 0, 0.2, 0, 0, 0], "tool": [0] * 6,
                                                         "pivot": [0, 0, 0], "default": False})
    assert same == far
    # A translation's reach is the platform's; a pitch about a pivot 100 mm off is not.
    up = stewart.reach([0, 0, 0.12, 0, 0, 0], "z", frames=raised)["distance"]
    assert abs(up - stewart.reach(HOME, "z")["distance"]) < 2e-6
    pitched = stewart.reach(HOME, "pitch", frames={"pivot_x_m": 0.1})["distance"]
    assert abs(pitched - stewart.reach(HOME, "pitch")["distance"]) > 0.1
    for bad, says in (({"lqr_q_x": 1.0}, "frames' parameters"), ({"work_x_m": 5.0}, "out_of_range"),
                      ({"work": [0, 0]}, "wants 6 values")):
        with pytest.raises(ValueError, match=says):
            stewart.check(HOME, frames=bad)


@pytest.fixture(scope="module")
def platform():
    with stewart.connect(twin=True, twin_args=["--seed", "5", "--pot-error", "off"], timeout_s=5.0) as p:
        wait_mode(p, "idle")
        yield p


def test_frames_in_telemetry_and_relative_moves_about_the_pivot(platform):
    platform.set_param("work_z_m", 0.02)
    platform.set_param("pivot_x_m", 0.1)
    platform.set_param("pivot_z_m", 0.05)
    # The frames come once a second in their own report; every frame then carries them.
    end = time.time() + 2.5
    f = platform.next_frame(1.0)
    while time.time() < end and abs(f["user_frames"]["pivot"][0] - 0.1) > 1e-6:
        f = platform.next_frame(1.0)
    assert abs(f["user_frames"]["work"][2] - 0.02) < 1e-6 and abs(f["user_frames"]["pivot"][0] - 0.1) < 1e-6
    # The estimate in the work frame is 20 mm lower than in the base.
    assert abs(f["pose_user"][2] - (f["estimate"][2] - 0.02)) < 1e-4
    platform.arm()
    wait_mode(platform, "run")
    with pytest.raises(stewart.NackError) as e:
        platform.set_param("work_z_m", 0.0)  # not while moving
    assert e.value.reason == "wrong_mode"
    start = platform.next_frame(1.0)["pose_user"].copy()
    # 10 mm along the work frame's x, arriving there in the user's frames.
    r = platform.move([0.01, 0, 0, 0, 0, 0], "work", 2.0)
    assert r["arrived"], r
    assert abs(r["target"][0] - start[0] - 0.01) < 1e-4
    # A pitch of 4 degrees about the tool frame's y (the tool is the platform here), turning
    # about the pivot: the platform's centre swings, the pivot stays within the tracking.
    before = platform.next_frame(1.0)
    pivot = np.array([0.1, 0.0, 0.05])

    def pivot_in_base(est):
        return np.array(est[:3]) + stewart.rotation(*est[3:6]) @ pivot

    p0 = pivot_in_base(before["estimate"])
    r = platform.move([0, 0, 0, 0, math.radians(4), 0], "tool", 3.0)
    assert r["arrived"], r
    after = platform.next_frame(1.0)
    assert abs(after["estimate"][4] - before["estimate"][4] - math.radians(4)) < 0.005
    centre_moved = np.linalg.norm(np.array(after["estimate"][:3]) - np.array(before["estimate"][:3]))
    assert centre_moved > 0.005, centre_moved  # 100 mm x 4 degrees, and the 50 mm height
    assert np.linalg.norm(pivot_in_base(after["estimate"]) - p0) < 0.002
    with pytest.raises(ValueError):
        platform.move([0, 0, 0], "work")
    with pytest.raises(ValueError):
        platform.move([0, 0, 0, 0, 0, 0], "sideways")
    with pytest.raises(ValueError):
        platform.move([math.inf, 0, 0, 0, 0, 0], "work")
    # Out of reach in the work frame: refused by the firmware, nothing moves.
    with pytest.raises(stewart.NackError):
        platform.move([0, 0, 0.3, 0, 0, 0], "work")
    platform.disarm()
    wait_mode(platform, "idle")
    for name in ("work_z_m", "pivot_x_m", "pivot_z_m"):
        platform.set_param(name, 0.0)

"""The stepped simulation from Python (stewart.sim): it boots, takes commands, refuses what the
firmware refuses, moves, and a seed gives the same run every time."""
import math

import numpy as np
import pytest

from stewart import sim


def booted(seed):
    s = sim.Sim(seed=seed)
    s.boot()
    assert s.mode == "idle"
    return s


def test_boot_arm_goto():
    s = booted(1)
    s.command("arm")
    assert s.mode == "run"
    q0 = s.true_pose()
    target = q0.copy()
    target[2] += 0.01
    s.goto(target, 1.0)
    s.advance(3000)
    assert abs(s.true_pose()[2] - target[2]) < 0.002
    assert abs(s.estimate()[2] - target[2]) < 0.003
    assert s.faults == 0


def test_refusals_change_nothing():
    s = booted(2)
    with pytest.raises(sim.CommandRefused) as e:
        s.command("hold")  # nothing to hold in IDLE
    assert e.value.reason and e.value.meaning
    s.command("arm")
    q = s.true_pose()
    far = q.copy()
    far[2] += 1.0
    with pytest.raises(sim.CommandRefused):
        s.goto(far, 1.0)
    with pytest.raises(ValueError):
        s.goto([0, 0, math.nan, 0, 0, 0], 1.0)
    with pytest.raises(ValueError):
        s.command("explode")
    with pytest.raises(ValueError):
        sim.Sim(profile="moon")
    s.advance(500)
    assert s.mode == "run" and np.abs(s.true_pose()[:3] - q[:3]).max() < 0.001


def test_a_seed_gives_the_same_run():
    runs = []
    for seed in (5, 5, 6):
        s = booted(seed)
        s.command("arm")
        s.advance(2000)
        runs.append((s.true_pose(), s.estimate()))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])
    assert not np.array_equal(runs[0][1], runs[2][1])

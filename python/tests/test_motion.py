"""The motion sources from Python (stewart.motion, docs/motion.md): the station's own fits as
arrays, the same as stewartctl's, their refusals, and a sea streamed to the real-time twin.
Run by `make test` (ctest: python_client)."""
import math

import numpy as np
import pytest

import stewart
from waiting import wait_mode


def drive(n=2000, dt=0.01):
    t = np.arange(n) * dt
    sf = np.zeros((n, 3))
    sf[:, 2] = 9.81
    sf[:, 0] = 2.0 * ((t > 2) & (t < 6))
    sf[:, 1] = 1.5 * np.sin(2 * math.pi * 0.3 * t) * (t > 8)
    rate = np.zeros((n, 3))
    rate[:, 2] = 0.2 * ((t > 10) & (t < 14))
    return sf, rate, dt


def inside_everywhere(m):
    return all(stewart.check(q)["ok"] for q in m["poses"][:: max(1, len(m["poses"]) // 200)])


def test_earthquake_fits_and_keeps_the_acceleration():
    dt = 0.01
    t = np.arange(3000) * dt
    accel = 2.0 * np.sin(2 * math.pi * 1.5 * t) * np.exp(-((t - 15) / 5) ** 2)
    m = stewart.motion.earthquake(accel, dt, axis="y")
    s = m["summary"]
    assert s["check"]["ok"] and s["axis"] == "y"
    assert m["poses"].shape == (len(m["t"]), 6) and m["t"][1] - m["t"][0] == pytest.approx(0.01)
    # A 1.5 Hz shake fits the stroke with most of its acceleration kept (the corner is below it).
    assert s["peak_done_m_s2"] > 0.7 * s["peak_asked_m_s2"]
    home = stewart.home_pose()
    assert np.allclose(m["poses"][0], home) and np.allclose(m["poses"][-1], home)
    assert set(m["series"]) == {"t", "asked_m_s2", "done_m_s2", "done_m"}
    assert inside_everywhere(m)


def test_sea_and_washout_match_stewartctl_fields():
    m = stewart.motion.sea(hs_m=1.0, tp_s=7.0, duration_s=30, seed=3)
    assert m["summary"]["check"]["ok"] and 0 < m["summary"]["heave_scale"] <= 1
    assert {"heave_m", "heave_done_m", "roll_done_rad"} <= set(m["series"])
    assert inside_everywhere(m)
    sf, rate, dt = drive()
    w = stewart.motion.washout(sf, rate, dt, params={"tilt_max_deg": 5.0})
    assert w["summary"]["check"]["ok"] and 0 < w["summary"]["scale"] <= 1
    assert w["summary"]["peak_tilt_rate_deg_s"] <= 3.0 + 1e-9
    # Tilt coordination: the sustained forward push pitches the platform nose up (negative).
    assert w["poses"][:, 4].min() < -0.01
    names = [p["name"] for p in stewart.motion.washout_parameters()]
    assert "tilt_max_deg" in names and "scale_translation" in names


def test_refusals_name_the_reason():
    with pytest.raises(ValueError, match="axis is x, y or z"):
        stewart.motion.earthquake(np.ones(100), 0.01, axis="roll")
    with pytest.raises(ValueError, match="fewer than 16"):
        stewart.motion.earthquake(np.ones(5), 0.01)
    with pytest.raises(ValueError, match="not a finite number"):
        stewart.motion.earthquake(np.r_[np.zeros(50), np.nan, np.zeros(50)], 0.01)
    with pytest.raises(ValueError, match="spectrum is jonswap or pm"):
        stewart.motion.sea(spectrum="x")
    sf, rate, dt = drive()
    with pytest.raises(ValueError, match="no washout parameter 'tilt'"):
        stewart.motion.washout(sf, rate, dt, params={"tilt": 1.0})
    with pytest.raises(ValueError, match="'margin' is not a finite number"):
        stewart.motion.washout(sf, rate, dt, params={"margin": float("nan")})
    with pytest.raises(ValueError, match="washout wants"):
        stewart.motion.washout(sf, rate, dt, params={"scale_translation": 2.0})
    with pytest.raises(ValueError, match="same number of rows"):
        stewart.motion.washout(sf[:, :2], rate, dt)


def test_a_sea_from_python_streams_on_the_twin():
    m = stewart.motion.sea(hs_m=0.3, tp_s=5.0, duration_s=8, seed=2)
    with stewart.connect(twin=True, twin_args=["--pot-error", "off"]) as p:
        wait_mode(p, "idle")
        r = p.stream(m["t"], m["poses"])
        assert r["result"] == "done", r
        f = p.status()
        assert f["mode"] == "run" and not f["faults"], f
        p.disarm()

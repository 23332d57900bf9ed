"""The Gymnasium environment (stewart.gym.TrackEnv) holds the contract Gymnasium's check_env
checks (spaces that hold every observation and action, reset and step with their types,
seeding that reproduces an episode), refuses bad input with a clear error and nothing
changed, ends an episode on a fault, draws its platforms from the campaign's spreads, runs
vectorised across processes with the same results, and a policy that tracks beats one that
does not. Gymnasium itself is not installed here: where it is, its own check_env runs too."""
import math

import numpy as np
import pytest

from stewart import gym as sgym
from stewart.gym import ACTION_SCALE, TrackEnv, VectorEnv


def tracking(obs):
    return np.clip((obs[12:18] - obs[24:30]) / ACTION_SCALE, -1.0, 1.0)


def rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out += [obs, r, term, trunc]
        if term or trunc:
            break
    return out


def test_the_spaces_hold_every_observation_and_action_and_the_types_are_gymnasiums():
    env = TrackEnv(episode_s=1.0)
    assert env.observation_space.shape == (36,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (6,) and env.action_space.dtype == np.float32
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    obs, info = env.reset(seed=1)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and isinstance(info, dict)
    assert env.observation_space.contains(obs)
    env.action_space.seed(2)
    steps = 0
    while True:
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs, r, term, trunc, info = env.step(a)
        steps += 1
        assert env.observation_space.contains(obs) and np.all(np.isfinite(obs))
        assert type(r) is float and type(term) is bool and type(trunc) is bool and isinstance(info, dict)
        if term or trunc:
            break
    assert trunc and not term and steps == 100  # 1 s of 10 ms steps, no fault
    # The observation is what the firmware has: the estimate near the truth, the legs near home's.
    truth_env = TrackEnv(episode_s=1.0, observe_truth=True)
    o, _ = truth_env.reset(seed=1)
    assert o.shape == (48,) and truth_env.observation_space.contains(o)
    assert np.abs(o[0:3] - o[36:39]).max() < 0.001


def test_a_seed_gives_the_same_episode_and_another_seed_another():
    actions = np.random.default_rng(5).uniform(-1, 1, (80, 6))
    a = rollout(TrackEnv(episode_s=1.0), 7, actions)
    b = rollout(TrackEnv(episode_s=1.0), 7, actions)
    c = rollout(TrackEnv(episode_s=1.0), 8, actions)
    assert all(np.array_equal(x, y) for x, y in zip(a, b)) and len(a) == len(b)
    assert not np.array_equal(a[0], c[0])
    # A reset without a seed continues the seeded generator: the same sequence of episodes.
    e1, e2 = TrackEnv(episode_s=0.2), TrackEnv(episode_s=0.2)
    for e in (e1, e2):
        e.reset(seed=3)
    assert np.array_equal(e1.reset()[0], e2.reset()[0])


def test_an_action_the_firmware_would_refuse_is_not_sent_and_costs_reward():
    env = TrackEnv(episode_s=10.0)
    env.reset(seed=2)
    up = np.array([0, 0, 1.0, 0, 0, 0])
    refused = None
    for _ in range(1000):  # 0.3 mm a step: the stroke's end is a few hundred steps away
        before = env.setpoint.copy()
        obs, r, term, trunc, info = env.step(up)
        if info["refused"]:
            refused = info["refused"]
            break
    assert refused == "leg_out_of_range"
    assert np.array_equal(env.setpoint, before) and np.array_equal(obs[24:30], before.astype(np.float32))
    assert not term and env.sim.mode == "run" and env.sim.faults == 0
    # And the platform comes back when asked.
    obs, r2, term, _, info = env.step(-up)
    assert not info["refused"] and env.setpoint[2] < before[2]


def test_bad_input_is_refused_clearly_and_changes_nothing():
    env = TrackEnv(episode_s=1.0)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(6))
    env.reset(seed=4)
    env.step(np.full(6, 0.5))
    sp, t = env.setpoint.copy(), env.sim.time_s
    with pytest.raises(ValueError, match="not finite"):
        env.step([0, 0, math.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="6"):
        env.step(np.zeros(5))
    assert np.array_equal(env.setpoint, sp) and env.sim.time_s == t
    obs, r, term, trunc, info = env.step(np.zeros(6))  # and it goes on
    assert not term and env.sim.time_s > t
    # Out of range actions are clipped to the space, as Gymnasium's environments do.
    sp = env.setpoint.copy()
    env.step([50.0, 0, 0, 0, 0, 0])
    assert np.allclose(env.setpoint - sp, [ACTION_SCALE[0], 0, 0, 0, 0, 0], rtol=1e-6, atol=1e-12)
    # Every axis at full scale at once is faster than a leg can go: refused, as the firmware would.
    sp = env.setpoint.copy()
    obs, r, term, trunc, info = env.step(np.ones(6))
    assert info["refused"] == "too_fast" and np.array_equal(env.setpoint, sp) and not term
    for bad, words in (({"payload_mass_kg": {"min": 1.0, "max": 9.0}}, "0..5 kg"),
                       ({"payload_mass_kg": {"min": 2.0, "max": 1.0}}, "min > max"),
                       ({"wings": 2.0}, "no platform option"),
                       ({"calibrate": "sometimes"}, "when_pot_error")):
        with pytest.raises(ValueError, match=words):
            TrackEnv(platform=bad).reset(seed=1)
    with pytest.raises(ValueError):
        TrackEnv(episode_s=0.0)
    with pytest.raises(ValueError):
        TrackEnv(render_mode="human")


def test_an_episode_ends_when_the_platform_leaves_run():
    env = TrackEnv(episode_s=5.0)
    env.reset(seed=5)
    env.step(np.zeros(6))
    env.sim.command("disarm")  # as a second operator would, or a fault
    obs, r, term, trunc, info = env.step(np.zeros(6))
    assert term and not trunc and info["mode"] == "idle" and info["refused"] == "wrong_mode"
    assert r <= -env.reward_weights.fault


def test_the_platforms_are_drawn_from_the_campaigns_spreads():
    spreads = sgym.campaign_platform()
    env = TrackEnv(platform="campaign", calibrate="never", episode_s=0.1)
    seen = []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        p = info["platform"]
        assert not info["calibrated"]
        assert p["payload_mass_kg"] in spreads["payload_mass_kg"]["values"]
        for k in ("pot_offset_codes", "pot_span_error", "backlash_m", "friction_n"):
            assert spreads[k]["min"] <= p[k] <= spreads[k]["max"], k
        seen.append(p["backlash_m"])
    assert len(set(seen)) == 6  # drawn, not fixed
    assert TrackEnv(platform="campaign", calibrate="never").reset(seed=3)[1]["platform"] == \
        TrackEnv(platform="campaign", calibrate="never").reset(seed=3)[1]["platform"]
    # With its pots off, a platform calibrates first, as the campaign's runs do, and tracks.
    env = TrackEnv(platform={"pot_offset_codes": 120.0, "pot_span_error": 0.03}, episode_s=1.0)
    obs, info = env.reset(seed=9)
    assert info["calibrated"]
    errors = []
    while True:
        obs, r, term, trunc, info = env.step(tracking(obs))
        errors.append(info["e_t_m"])
        if term or trunc:
            break
    # Within half the campaign's own bound on a settled error (e_t_final_max 0.01 m): the
    # calibration's codes are found to a few counts, and a span off by 3 % tracks worse than
    # the nominal platform (about 1.5 against 0.6 mm on average here).
    assert not term and max(errors) < 0.005 and np.mean(errors) < 0.002


def test_a_policy_that_tracks_beats_one_that_stays():
    env = TrackEnv(episode_s=3.0)
    returns = {}
    for name, policy in (("tracking", tracking), ("still", lambda o: np.zeros(6))):
        obs, _ = env.reset(seed=11)
        total, errors = 0.0, []
        while True:
            obs, r, term, trunc, info = env.step(policy(obs))
            total += r
            errors.append(info["e_t_m"])
            if term or trunc:
                break
        returns[name] = (total, float(np.mean(errors)))
    # The tracker follows within a millimetre on average (the setpoint one step ahead, the
    # stream's accelerations as feed-forward); staying put leaves the target's travel.
    assert returns["tracking"][1] < 0.001
    assert returns["tracking"][0] > 4 * returns["still"][0]


def test_vectorised_across_processes_it_gives_what_the_single_environments_give():
    actions = np.random.default_rng(1).uniform(-1, 1, (12, 2, 6))
    singles = [TrackEnv(episode_s=0.1) for _ in range(2)]
    with VectorEnv(2, episode_s=0.1) as venv:
        obs, infos = venv.reset(seed=20)
        want = [singles[i].reset(seed=20 + i)[0] for i in range(2)]
        assert obs.shape == (2, 36) and np.array_equal(obs[0], want[0]) and np.array_equal(obs[1], want[1])
        ended = 0
        for a in actions:
            obs, rew, term, trunc, infos = venv.step(a)
            for i in range(2):
                o, r, te, tr, _ = singles[i].step(a[i])
                assert r == rew[i] and te == term[i] and tr == trunc[i]
                if te or tr:  # same-step autoreset: the next episode's first observation
                    assert np.array_equal(infos[i]["final_observation"], o)
                    o, _ = singles[i].reset()
                    ended += 1
                assert np.array_equal(obs[i], o)
        assert ended == 2  # each ended at step 10 and started again
        with pytest.raises(ValueError):
            venv.step(np.zeros((3, 6)))


def test_the_training_example_raises_its_return():
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
    import train_linear_policy
    history = train_linear_policy.main(["--iterations", "6", "--json"])
    # From staying put (zero gains) to most of the way to a tracker: the loss more than halves.
    assert history[-1] > 0.5 * history[0], history


def test_gymnasiums_own_check_where_it_is_installed():
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    env = gymnasium.make("stewart/Track-v0", episode_s=0.5)
    check_env(env.unwrapped)


def test_the_rl_library_example_compiles_and_trains_where_the_library_is():
    import os
    import py_compile
    path = os.path.join(os.path.dirname(__file__), "..", "examples", "train_with_stable_baselines3.py")
    py_compile.compile(path, doraise=True)  # not run here: Stable-Baselines3 is not Debian's
    pytest.importorskip("stable_baselines3")
    import subprocess
    import sys
    out = subprocess.run([sys.executable, path, "--steps", "2000", "--envs", "1", "--episodes", "1", "--save",
                          os.devnull], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0 and "mean return" in out.stdout, out.stderr[-500:]

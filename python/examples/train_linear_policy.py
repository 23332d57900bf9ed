"""Trains a linear policy on stewart.gym.TrackEnv by cross-entropy search, with numpy alone:
the firmware and the plant in the loop, every candidate judged on the same seeded episodes.

The policy moves the setpoint towards the target, per axis: the action is
    clip(gain * (target - setpoint) / ACTION_SCALE + lead * target_rate * DT_S / ACTION_SCALE)
with 12 numbers (a gain and a lead per axis). It starts at zero (the platform stays where it
is) and the search's mean return rises towards the tracker's.

    PYTHONPATH=build/host/python python3 python/examples/train_linear_policy.py
"""
import argparse
import json

import numpy as np

from stewart.gym import ACTION_SCALE, DT_S, TrackEnv


def act(theta, obs):
    gain, lead = theta[:6], theta[6:]
    target, rate, setpoint = obs[12:18], obs[18:24], obs[24:30]
    return np.clip((gain * (target - setpoint) + lead * rate * DT_S) / ACTION_SCALE, -1.0, 1.0)


def episode_return(env, theta, seed):
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, r, term, trunc, _ = env.step(act(theta, obs))
        total += r
        done = term or trunc
    return total


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--population", type=int, default=32)
    ap.add_argument("--elite", type=int, default=6)
    ap.add_argument("--episodes", type=int, default=2, help="seeded episodes per candidate")
    ap.add_argument("--episode-s", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--initial-std", type=float, default=0.3)
    ap.add_argument("--json", action="store_true", help="print the returns as JSON")
    a = ap.parse_args(argv)
    if not 0 < a.elite <= a.population:
        ap.error("--elite wants 1..population")
    env = TrackEnv(episode_s=a.episode_s)
    rng = np.random.default_rng(a.seed)
    mean, std = np.zeros(12), np.full(12, a.initial_std)
    seeds = [a.seed * 1000 + k for k in range(a.episodes)]  # the same episodes for every candidate
    history = []
    for it in range(a.iterations):
        score = lambda th: float(np.mean([episode_return(env, th, s) for s in seeds]))
        history.append(score(mean))
        candidates = mean + std * rng.standard_normal((a.population, 12))
        scores = np.array([score(c) for c in candidates])
        elite = candidates[np.argsort(scores)[-a.elite:]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.02
        if not a.json:
            print(f"iteration {it:2d}: the mean policy's return {history[-1]:9.1f}, best candidate {scores.max():9.1f}")
    history.append(score(mean))
    if a.json:
        print(json.dumps({"returns": history, "theta": mean.tolist()}))
    else:
        print(f"after {a.iterations} iterations: {history[-1]:.1f} (from {history[0]:.1f});"
              f" gains {np.round(mean[:6], 2).tolist()}, leads {np.round(mean[6:], 2).tolist()}")
    return history


if __name__ == "__main__":
    main()

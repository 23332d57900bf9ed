"""How many environment steps a second stewart.gym.TrackEnv runs on one core, the firmware and
the plant in the loop: the median of --repeats runs of --episodes episodes each, for a policy
that tracks the target (the platform always moving), one of random actions and one that holds
still, with and without the resets (a reset boots a fresh firmware: ~1 s of simulated time).

    PYTHONPATH=build/host/python python3 python/benchmarks/env_steps.py
"""
import argparse
import json
import statistics
import time

import numpy as np

from stewart.gym import ACTION_SCALE, TrackEnv


def tracking(obs, rng):
    return np.clip((obs[12:18] - obs[24:30]) / ACTION_SCALE, -1.0, 1.0)


def random_actions(obs, rng):
    return rng.uniform(-1.0, 1.0, 6)


def still(obs, rng):
    return np.zeros(6)


POLICIES = {"tracking": tracking, "random": random_actions, "still": still}


def run(env, policy, episodes, seed):
    rng = np.random.default_rng(seed)
    steps, step_s, t0 = 0, 0.0, time.perf_counter()
    for e in range(episodes):
        obs, _ = env.reset(seed=seed + e)
        done = False
        t1 = time.perf_counter()
        while not done:
            obs, _, term, trunc, _ = env.step(policy(obs, rng))
            steps += 1
            done = term or trunc
        step_s += time.perf_counter() - t1
    return steps / step_s, steps / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=4)
    ap.add_argument("--episode-s", type=float, default=5.0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--platform", default=None, help="campaign: draw every episode's platform from the default campaign")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    env = TrackEnv(episode_s=a.episode_s, platform=a.platform)
    out = {}
    for name, policy in POLICIES.items():
        runs = [run(env, policy, a.episodes, 1) for _ in range(a.repeats)]
        out[name] = {"steps_per_s": statistics.median(r[0] for r in runs),
                     "with_resets_per_s": statistics.median(r[1] for r in runs)}
    if a.json:
        print(json.dumps(out))
        return
    print(f"TrackEnv steps per second, one core, median of {a.repeats} x {a.episodes} episodes of {a.episode_s:g} s"
          + (f" (platform: {a.platform})" if a.platform else ""))
    for name, r in out.items():
        print(f"  {name:9s} {r['steps_per_s']:8,.0f} steps/s   {r['with_resets_per_s']:8,.0f} with the resets")


if __name__ == "__main__":
    main()

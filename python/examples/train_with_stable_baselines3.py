"""The same environment with a standard RL library: PPO from Stable-Baselines3 on
stewart.gym.TrackEnv, the firmware and the plant in the loop, one environment per core.

Not run by the tests: neither Gymnasium nor Stable-Baselines3 (nor PyTorch, which it needs)
is among Debian's packages. On a machine that has them:

    pip install gymnasium stable-baselines3
    PYTHONPATH=build/host/python python3 python/examples/train_with_stable_baselines3.py --steps 200000

It prints the mean return of a few evaluation episodes before and after training, as
train_linear_policy.py does for its numpy-only search.
"""
import argparse

from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import SubprocVecEnv

from stewart.gym import TrackEnv


def make_env(platform):
    # A function, not an instance: each worker process builds its own firmware and plant.
    return lambda: TrackEnv(episode_s=5.0, platform=platform)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000, help="environment steps to train for")
    ap.add_argument("--envs", type=int, default=2, help="worker processes (one per core)")
    ap.add_argument("--platform", default=None, help="campaign: a platform drawn from the campaign's spreads each episode")
    ap.add_argument("--episodes", type=int, default=5, help="evaluation episodes before and after")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--save", default="ppo_stewart_track", help="where the trained policy goes")
    a = ap.parse_args()

    train = make_vec_env(make_env(a.platform), n_envs=a.envs, seed=a.seed, vec_env_cls=SubprocVecEnv)
    evaluate = TrackEnv(episode_s=5.0, platform=a.platform)
    # 500 steps an episode: a rollout of 1000 steps per worker holds two whole episodes.
    model = PPO("MlpPolicy", train, n_steps=1000, batch_size=250, gamma=0.99, seed=a.seed, verbose=1)
    before, _ = evaluate_policy(model, evaluate, n_eval_episodes=a.episodes, deterministic=True)
    model.learn(total_timesteps=a.steps)
    after, spread = evaluate_policy(model, evaluate, n_eval_episodes=a.episodes, deterministic=True)
    print(f"mean return over {a.episodes} episodes: {before:.1f} before, {after:.1f} +/- {spread:.1f} after "
          f"{a.steps} steps")
    model.save(a.save)
    train.close()


if __name__ == "__main__":
    main()

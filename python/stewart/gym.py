"""A Gymnasium environment with the real firmware in the loop: `TrackEnv`, the platform
following a moving target, commanded as a host commands a board, and stepped at the slow
loop's 100 Hz in this process (stewart.sim: the firmware object and the ODE plant).

    from stewart.gym import TrackEnv
    env = TrackEnv()
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

It is written to Gymnasium's documented API (reset, step, spaces, np_random, seeding) and is
a `gymnasium.Env`, registered as "stewart/Track-v0", where Gymnasium is installed; without
it the same class runs on its own, with stewart.spaces.Box for the spaces.

The action (6, in [-1, 1]) is an increment of the pose setpoint: times ACTION_SCALE, it moves
the setpoint (x y z m, roll pitch yaw rad) for the end of this step. It travels as a streamed
point (pose and rate), one step ahead of the stream's clock, so that the firmware's reference
is always fed; the firmware's own check judges it (stroke, soft limits, leg speed). A point
it would refuse is not sent: the setpoint stays where it was, the step says why in
info["refused"] and costs reward.refused.

The observation (float32) is what a controller on the board would see, and where the task
wants it to go:
    0:12   the firmware's estimate: pose, then its Euler rates
    12:18  the target's pose at the end of this step (where the next action's point lands)
    18:24  the target's rate there
    24:30  the setpoint (the last point streamed)
    30:36  the legs' measured lengths (m)
    36:48  with observe_truth=True only: the simulator's true pose and rates

The reward per step is minus the true tracking error (translation over reward.error_m plus
rotation over reward.error_rad), minus reward.effort times the mean squared duty, minus
reward.refused for a refused point; a fault (or any mode but RUN) ends the episode
(terminated) with minus reward.fault. An episode is truncated after episode_s.

Domain randomisation: `platform` draws the platform of every episode from spreads in the
campaign's [platform] form (tools/campaign/specs/*.toml: {min, max}, {values, weights},
{mean, sigma, min, max} or a number): payload, pot errors, sensor noise, backlash, friction.
platform="campaign" takes the default campaign's own spreads (copied into the package at
build); with pot errors the platform calibrates first, as the campaign's runs do, unless
calibrate="never".
"""
import dataclasses
import math
import multiprocessing
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _sim as _native
from . import sim as _simmod

try:  # Gymnasium where it is installed; not a dependency (Debian does not package it)
    import gymnasium as _gymnasium
    from gymnasium import spaces as _spaces
    _EnvBase: Any = _gymnasium.Env
except ImportError:  # pragma: no cover - which branch runs depends on the machine
    _gymnasium = None
    from . import spaces as _spaces
    _EnvBase = object

DT_S = 0.01  # the slow loop's period: one environment step
TICKS_PER_STEP = 10
# The action's full scale per step: 0.3 mm and 3 mrad (30 mm/s, 0.3 rad/s), above what any
# target needs (TARGET_REACH below) and near what a leg can do (36 mm/s at full duty).
ACTION_SCALE = np.array([0.0003, 0.0003, 0.0003, 0.003, 0.003, 0.003])
# The target: each axis a sum of TARGET_TONES sines about home, of amplitudes whose sum stays
# within half of TARGET_REACH (so the target stays within it) and frequencies in TARGET_HZ.
TARGET_REACH = np.array([0.02, 0.02, 0.015, math.radians(3), math.radians(3), math.radians(5)])
TARGET_TONES = 2
TARGET_HZ = (0.05, 0.3)
OBS_SIZE = 36
CAMPAIGN_SPEC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "campaign_default.toml")


@dataclasses.dataclass
class Reward:
    error_m: float = 0.005  # a translation error of this costs 1 per step
    error_rad: float = math.radians(0.5)  # and a rotation error of this
    effort: float = 0.1  # times the mean squared duty
    refused: float = 1.0  # a point the firmware would refuse
    fault: float = 100.0  # once, when the episode ends in a fault


def campaign_platform(path: str = CAMPAIGN_SPEC) -> Dict[str, Any]:
    """The [platform] table of a campaign spec (TOML)."""
    import tomllib
    with open(path, "rb") as f:
        return dict(tomllib.load(f).get("platform", {}))


def _draw(rng: np.random.Generator, name: str, d: Any) -> float:
    """One value of a campaign distribution (tools/campaign/campaign_spec.py's forms)."""
    if isinstance(d, (int, float)) and not isinstance(d, bool):
        return float(d)
    if not isinstance(d, dict):
        raise ValueError(f"platform {name}: a number or a distribution table, not {d!r}")
    if "value" in d:
        return float(d["value"])
    if "values" in d:
        w = d.get("weights")
        p = None if w is None else np.asarray(w, dtype=float) / float(np.sum(w))
        return float(rng.choice(np.asarray(d["values"], dtype=float), p=p))
    if "mean" in d:
        return float(min(d["max"], max(d["min"], rng.normal(d["mean"], d["sigma"]))))
    if "min" in d and "max" in d:
        if not d["min"] <= d["max"]:
            raise ValueError(f"platform {name}: min > max")
        return float(rng.uniform(d["min"], d["max"]))
    raise ValueError(f"platform {name}: a distribution wants value, values, mean or min and max")


def draw_platform(rng: np.random.Generator, spreads: Dict[str, Any]) -> Tuple[Dict[str, Any], bool]:
    """A platform drawn from campaign spreads, and whether it calibrates first (the spec's
    calibrate: when_pot_error, always or never)."""
    platform: Dict[str, Any] = {}
    for name, d in spreads.items():
        if name == "calibrate":
            continue
        if name not in _simmod.PLATFORM_OPTIONS:
            raise ValueError(f"no platform option '{name}' (one of {', '.join(_simmod.PLATFORM_OPTIONS)})")
        if name == "payload_offset_m":
            platform[name] = [_draw(rng, name, d) for _ in range(3)]
        else:
            platform[name] = _draw(rng, name, d)
    if platform.get("payload_mass_kg", 0.0) == 0.0:
        platform.pop("payload_offset_m", None)  # an offset means nothing without a mass
    rule = spreads.get("calibrate", "when_pot_error")
    if rule not in ("when_pot_error", "always", "never"):
        raise ValueError(f"platform calibrate: when_pot_error, always or never, not {rule!r}")
    pots_off = platform.get("pot_offset_codes", 0.0) > 0 or platform.get("pot_span_error", 0.0) > 0
    return platform, rule == "always" or (rule == "when_pot_error" and pots_off)


def draw_target(rng: np.random.Generator) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One episode's target: per axis TARGET_TONES sines about home (amplitudes, angular
    frequencies, phases, each (TARGET_TONES, 6)), zero at t = 0 (track_task.hpp evaluates it)."""
    amp = rng.uniform(0.0, 1.0, (TARGET_TONES, 6))
    amp *= (TARGET_REACH / 2.0) / np.maximum(amp.sum(axis=0), 1e-12)
    amp *= rng.uniform(0.0, 1.0, 6)  # some axes barely move, some use their reach
    omega = 2.0 * math.pi * rng.uniform(TARGET_HZ[0], TARGET_HZ[1], (TARGET_TONES, 6))
    phase = rng.uniform(0.0, 2.0 * math.pi, (TARGET_TONES, 6))
    return amp, omega, phase


class TrackEnv(_EnvBase):
    metadata: Dict[str, Any] = {"render_modes": [], "render_fps": int(1.0 / DT_S)}

    def __init__(self, profile: str = "default", platform: Union[None, str, Dict[str, Any]] = None,
                 calibrate: Optional[str] = None, episode_s: float = 5.0, observe_truth: bool = False,
                 reward: Optional[Reward] = None, render_mode: Optional[str] = None) -> None:
        if render_mode is not None:
            raise ValueError("TrackEnv renders nothing (render_mode None)")
        if not (episode_s > 0.0 and math.isfinite(episode_s)):
            raise ValueError("episode_s wants a positive number of seconds")
        self.render_mode = None
        self.profile = profile
        spreads = campaign_platform() if platform == "campaign" else dict(platform or {})
        if calibrate is not None:
            spreads["calibrate"] = calibrate
        draw_platform(np.random.default_rng(0), spreads)  # a bad spread is refused here, not at reset
        self.spreads = spreads
        self.max_steps = int(round(episode_s / DT_S))
        self.observe_truth = bool(observe_truth)
        self.reward_weights = reward or Reward()
        n = OBS_SIZE + (12 if self.observe_truth else 0)
        self.observation_space = _spaces.Box(-np.inf, np.inf, (n,), np.float32)
        self.action_space = _spaces.Box(-1.0, 1.0, (6,), np.float32)
        self.sim: Optional[_simmod.Sim] = None
        self.platform: Dict[str, Any] = {}
        self._np_random: Optional[np.random.Generator] = None

    # Gymnasium's Env has np_random; it is kept here too where Gymnasium is not installed.
    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        self._np_random = value

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[np.ndarray, Dict[str, Any]]:
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
        rng = self.np_random
        self.platform, calibrate = draw_platform(rng, self.spreads)
        sim_seed = int(rng.integers(1, 2**62))
        self.target = draw_target(rng)
        self.sim = _simmod.Sim(seed=sim_seed, profile=self.profile, **self.platform)
        self.sim.boot()
        if calibrate:
            self.sim.calibrate()
        self.sim.command("arm")
        w = self.reward_weights
        self._task = _native.Track(self.sim._s, *self.target, self.sim.home_pose(), ACTION_SCALE,
                                   [w.error_m, w.error_rad, w.effort, w.refused, w.fault], self.observe_truth)
        refused = self._task.begin()
        if refused:
            raise RuntimeError(f"the firmware refused the stream's first point: {refused}")
        self.steps = 0
        info = {"platform": dict(self.platform), "sim_seed": sim_seed, "calibrated": calibrate}
        return self._task.observe(), info

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        if self.sim is None:
            raise RuntimeError("step before reset")
        obs, reward, terminated, refused, e_t, e_r = self._task.step(action)
        self.steps += 1
        truncated = not terminated and self.steps >= self.max_steps
        info = {"e_t_m": e_t, "e_r_rad": e_r, "refused": refused}
        if terminated:
            info.update(mode=self.sim.mode, faults=self.sim.faults)
        return obs, reward, terminated, truncated, info

    @property
    def setpoint(self) -> np.ndarray:
        """The pose setpoint: the last point streamed."""
        return self._task.setpoint()

    def render(self) -> None:
        return None

    def close(self) -> None:
        self.sim = None


if _gymnasium is not None:  # pragma: no cover - only where Gymnasium is installed
    try:
        _gymnasium.register(id="stewart/Track-v0", entry_point="stewart.gym:TrackEnv")
    except Exception:  # already registered (a reload)
        pass


# ---- many environments, one process each ------------------------------------------------

def _worker(conn: Any, kwargs: Dict[str, Any]) -> None:
    env = TrackEnv(**kwargs)
    try:
        while True:
            what, arg = conn.recv()
            if what == "reset":
                conn.send(env.reset(seed=arg))
            elif what == "step":
                obs, r, term, trunc, info = env.step(arg)
                if term or trunc:  # same-step autoreset: the next episode's first observation
                    info = dict(info, final_observation=obs)
                    obs, _ = env.reset()
                conn.send((obs, r, term, trunc, info))
            elif what == "close":
                break
    except Exception as e:  # the parent raises it
        conn.send(e)
    finally:
        conn.close()


class VectorEnv:
    """n TrackEnvs, each in its own process, stepped together: reset(seed) seeds environment
    i with seed + i; step(actions) takes an (n, 6) array and returns stacked observations,
    rewards, terminated and truncated, and a tuple of each environment's info. An episode
    that ends resets in the same step (Gymnasium's same-step autoreset): its last observation
    is in that environment's info["final_observation"]. Where Gymnasium is installed, its
    own gymnasium.vector.AsyncVectorEnv([lambda: TrackEnv(...)] * n) works as well."""

    def __init__(self, n: int, **kwargs: Any) -> None:
        if n < 1:
            raise ValueError("a VectorEnv wants n >= 1")
        TrackEnv(**kwargs)  # refuse bad arguments here, not in a child
        ctx = multiprocessing.get_context("spawn")
        self.num_envs = n
        self._conns, self._procs = [], []
        for _ in range(n):
            parent, child = ctx.Pipe()
            p = ctx.Process(target=_worker, args=(child, kwargs), daemon=True)
            p.start()
            child.close()
            self._conns.append(parent)
            self._procs.append(p)
        probe = TrackEnv(**kwargs)
        self.single_observation_space = probe.observation_space
        self.single_action_space = probe.action_space

    def _gather(self) -> List[Any]:
        out = [c.recv() for c in self._conns]
        for o in out:
            if isinstance(o, Exception):
                raise o
        return out

    def reset(self, seed: Optional[int] = None) -> Tuple[np.ndarray, Tuple[Dict[str, Any], ...]]:
        for i, c in enumerate(self._conns):
            c.send(("reset", None if seed is None else seed + i))
        out = self._gather()
        return np.stack([o[0] for o in out]), tuple(o[1] for o in out)

    def step(self, actions: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Tuple[Dict[str, Any], ...]]:
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 6):
            raise ValueError(f"actions want shape ({self.num_envs}, 6), got {a.shape}")
        for c, ai in zip(self._conns, a):
            c.send(("step", ai))
        out = self._gather()
        return (np.stack([o[0] for o in out]), np.array([o[1] for o in out]), np.array([o[2] for o in out]),
                np.array([o[3] for o in out]), tuple(o[4] for o in out))

    def close(self) -> None:
        for c in self._conns:
            try:
                c.send(("close", None))
            except (BrokenPipeError, OSError):
                pass
        for p in self._procs:
            p.join(timeout=5)
        self._conns, self._procs = [], []

    def __enter__(self) -> "VectorEnv":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

"""The simulation in this process, stepped by the caller: the firmware object that runs on
the boards and the ODE plant (host_sim/sil/sil_session.hpp), as stewart_sim runs them, a
millisecond tick at a time.

    from stewart import sim
    s = sim.Sim(seed=1)
    s.boot()                  # to IDLE
    s.command("arm")
    s.advance(1000)           # one second
    print(s.estimate()[:6], s.true_pose())

A seed gives the same run every time. The Gymnasium environment (stewart.gym) is written on
it.
"""
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _sim

BOOT_LIMIT_TICKS = 10000
CALIBRATE_LIMIT_TICKS = 120000

# host_sim/sil/platform_options.hpp's fields, which judge them.
PLATFORM_OPTIONS = ("payload_mass_kg", "payload_offset_m", "pot_offset_codes", "pot_span_error", "noise_scale",
                    "backlash_m", "friction_n")

# The slices of Sim.state() (sim_module.cpp writes it in this order).
STATE_ESTIMATE = slice(0, 12)
STATE_LEGS = slice(12, 18)
STATE_DUTY = slice(18, 24)
STATE_TRUE_POSE = slice(24, 30)
STATE_TRUE_RATES = slice(30, 36)


class CommandRefused(Exception):
    def __init__(self, command: str, reason: str, meaning: str):
        super().__init__(f"{command}: refused, {reason} ({meaning})")
        self.command, self.reason, self.meaning = command, reason, meaning


class Sim:
    def __init__(self, seed: int = 1, profile: str = "default", **platform: Any) -> None:
        """`platform`: the platform as a lab built it, by the names of PLATFORM_OPTIONS (the
        campaign's [platform] spreads draw them); the simulator's nominal one without."""
        for k in platform:
            if k not in PLATFORM_OPTIONS:
                raise ValueError(f"no platform option '{k}' (one of {', '.join(PLATFORM_OPTIONS)})")
        self._s = _sim.Sim(int(seed), profile, dict(platform))

    def boot(self) -> None:
        """Ticks until the firmware is IDLE (its estimator started)."""
        if not self._s.boot(BOOT_LIMIT_TICKS):
            raise RuntimeError(f"not IDLE within {BOOT_LIMIT_TICKS} ms: {self._s.mode}")

    def advance(self, ticks: int) -> None:
        """Runs `ticks` milliseconds."""
        if ticks < 0:
            raise ValueError("advance wants ticks >= 0")
        self._s.advance(int(ticks))

    def _answered(self, name: str, seq: int) -> Dict[str, Any]:
        self._s.advance(1)  # a command is handled in the next tick
        r = self._s.reply(seq)
        if r is None:
            raise RuntimeError(f"{name}: no reply")
        if r["result"] != "ack":
            raise CommandRefused(name, r["reason"], r["meaning"])
        return r

    def command(self, verb: str) -> Dict[str, Any]:
        """arm, disarm, hold, clear_faults or calibrate (calibrate() waits for its end); raises
        CommandRefused as the firmware refuses."""
        return self._answered(verb, self._s.simple(verb))

    def goto(self, pose: Sequence[float], duration_s: float) -> Dict[str, Any]:
        return self._answered("goto", self._s.goto([float(v) for v in pose], float(duration_s)))

    def stream_step(self, t_ms: int, pose: np.ndarray, rate: np.ndarray, accel: Optional[np.ndarray] = None,
                    ticks: int = 10) -> str:
        """Streams a point (pose, Euler rates and their derivatives at t_ms since the stream's
        first point), then runs `ticks` ms: "" if the firmware took the point, else its nack
        reason. Model-based controllers track the acceleration as a feed-forward: a stream
        without it is followed with the feedback's lag alone."""
        a = np.zeros(6) if accel is None else accel
        return self._s.stream_step(int(t_ms), pose, rate, a, int(ticks))

    def state(self) -> np.ndarray:
        """Everything at once, sliced by the STATE_* above: estimate, legs, duties, truth."""
        return self._s.state()

    def check_pose(self, pose: Sequence[float]) -> str:
        """"" if the platform can be held at `pose`, else the firmware's reason."""
        return self._s.check_pose([float(v) for v in pose])

    def check_stream_point(self, pose: np.ndarray, rate: np.ndarray) -> str:
        """"" if the firmware would take a streamed point of this pose and rate, else its reason
        (the firmware's own check, runtime/command_check.hpp)."""
        return self._s.check_stream_point(pose, rate)

    def calibrate(self) -> None:
        """Finds every pot's ends and applies them (not saved), as a user does on a platform
        whose pots the firmware does not know; back in IDLE when it returns."""
        self.command("calibrate")
        if not self._s.boot(CALIBRATE_LIMIT_TICKS):
            raise RuntimeError(f"the calibration did not end within {CALIBRATE_LIMIT_TICKS} ms: {self._s.mode}")
        if self._s.faults:
            raise RuntimeError(f"the calibration left faults: {self._s.faults:#x}")

    def home_pose(self) -> np.ndarray:
        return self._s.home_pose()

    @property
    def max_leg_speed_m_s(self) -> float:
        return self._s.max_leg_speed_m_s

    @property
    def time_s(self) -> float:
        return self._s.time_s

    @property
    def mode(self) -> str:
        return self._s.mode

    @property
    def faults(self) -> int:
        return self._s.faults

    def estimate(self) -> np.ndarray:
        """The firmware's estimate: pose (m, rad) and Euler rates, 12."""
        return self._s.estimate()

    def legs_m(self) -> np.ndarray:
        return self._s.legs_m()

    def duty(self) -> np.ndarray:
        return self._s.duty()

    def true_pose(self) -> np.ndarray:
        """The simulator's truth, which a controller on the board does not see."""
        return self._s.true_pose()

"""The simulation in this process, stepped by the caller: the firmware object that runs on
the boards and the ODE plant (host_sim/sil/sil_session.hpp), as stewart_sim runs them, a
millisecond tick at a time.

    from stewart import sim
    s = sim.Sim(seed=1)
    s.boot()                  # to IDLE
    s.command("arm")
    s.advance(1000)           # one second
    print(s.estimate()[:6], s.true_pose())

A seed gives the same run every time. The Gymnasium environment of issue 33 is to be
written on it.
"""
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _sim

BOOT_LIMIT_TICKS = 10000


class CommandRefused(Exception):
    def __init__(self, command: str, reason: str, meaning: str):
        super().__init__(f"{command}: refused, {reason} ({meaning})")
        self.command, self.reason, self.meaning = command, reason, meaning


class Sim:
    def __init__(self, seed: int = 1, profile: str = "default", payload_mass_kg: float = 0.0) -> None:
        self._s = _sim.Sim(int(seed), profile, float(payload_mass_kg))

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
        """arm, disarm, hold or clear_faults; raises CommandRefused as the firmware refuses."""
        return self._answered(verb, self._s.simple(verb))

    def goto(self, pose: Sequence[float], duration_s: float) -> Dict[str, Any]:
        return self._answered("goto", self._s.goto([float(v) for v in pose], float(duration_s)))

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

"""Motion from the world, from Python: earthquake records, sea states and vehicle cues fitted
into the workspace by the station's own code (the same as `stewartctl motion`), as arrays a
platform streams (`Platform.stream(m["t"], m["poses"])`). Needs no platform.

Each function returns a dict: "t" (s) and "poses" (n x 6, in the base frame, from home up to
the motion and back), "motion_first" (the row the motion itself starts at), "summary" (the
scale, the peaks, the firmware's check of every point: what `stewartctl --json motion ...`
prints) and "series" (what was asked against what the platform is asked to do, as columns,
the ones tools/motion_plot.py draws). A motion that cannot be fitted raises ValueError with the
reason.
"""
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _stewart


def earthquake(accel_m_s2: Sequence[float], dt_s: float, axis: str = "x", profile: str = "default",
               margin: float = 0.2) -> Dict[str, Any]:
    """A ground acceleration record (m/s^2, uniform step dt_s, at least 16 samples) along
    axis x, y or z: drift removed, high-passed and scaled only as far as the stroke needs."""
    return _stewart.motion_earthquake(np.asarray(accel_m_s2, dtype=float), float(dt_s), axis, profile,
                                      float(margin))


def sea(hs_m: float = 2.0, tp_s: float = 8.0, spectrum: str = "jonswap", heading_deg: float = 45.0,
        duration_s: float = 60.0, seed: int = 1, profile: str = "default") -> Dict[str, Any]:
    """A ship's heave, roll and pitch in a sea state (JONSWAP or "pm", Pierson-Moskowitz),
    significant height hs_m and peak period tp_s, scaled to fit."""
    return _stewart.motion_sea(spectrum, float(hs_m), float(tp_s), float(heading_deg), float(duration_s), int(seed),
                               profile)


def washout(specific_force: Any, rate: Any, dt_s: float, profile: str = "default",
            params: Optional[Dict[str, float]] = None) -> Dict[str, Any]:
    """Vehicle cues through the classical washout filter: specific force (n x 3, m/s^2, x
    forward, y left, z up: at rest (0, 0, 9.81)) and angular rate (n x 3, rad/s), at dt_s.
    `params` sets any of washout_parameters() by name."""
    return _stewart.motion_washout(np.asarray(specific_force, dtype=float), np.asarray(rate, dtype=float),
                                   float(dt_s), dict(params or {}), profile)


def washout_parameters() -> Sequence[Dict[str, Any]]:
    """The washout filter's parameters: name, stewartctl's option, default and meaning."""
    return _stewart.washout_parameters()

"""The linearised closed loop's frequency response per axis, from the firmware's own numbers
(`stewart_model loop`): what tools/frf.py draws beside a measured FRF.

The small-signal model, one axis at a time (the legs' loops are alike, so the inverse
kinematics' Jacobian maps each axis's motion onto the legs and back unchanged):
- the plant: a leg is a velocity source, leg speed = speed_per_duty * duty, the duty held
  for the millisecond after the tick that formed it; the load's force is taken as met by
  the duty feed-forward (feedback linearisation's purpose; for the kinematic baseline, which
  sends none, the PI's integral meets the weight's constant part and the rest is left out);
- the fast loop at tick_hz, as step_impl.hpp runs it: the position filter
  p += alpha (s - p); the reference interpolated linearly from where it is to the posted
  target over the ticks of a slow step, adopted the tick after the slow step; the PI
  u = kp e + i + ff, then i += ki e;
- the slow step at the due tick, after that tick's fast step: the estimate is the true pose
  there (its rate the last millisecond's), and the controller's law per axis (`stewart_model
  loop` gives each controller's: `commanded`, a commanded double integrator driven by
  accel = qddot_ref - kp e - kd e_rate - ki integral(e); or `ahead`, the reference one slow
  step ahead); its target, rate and rate's duty feed-forward go to the fast loop;
- the reference r(t) = exp(j w t), its rate j w r; its acceleration -w^2 r, scaled by the
  share of a line that linear interpolation between stream points keeps (sinc^2 of f times
  the points' period), because the firmware interpolates a stream's accelerations linearly.
Left out: the estimator's own dynamics, the lead limits, the slew limit, the hold band,
quantisation, backlash and friction, and the switch of a sliding mode outside its layer.

Over a slow step the model is linear in its state and in the reference at the step's end,
X[k+1] = A X[k] + B(w) r[k+1]; for r[k] = z^k, z = exp(j w T), X = z (z I - A)^-1 B and
the output is the leg's (the axis's) position at the due tick, as run.csv logs it.
"""
import math

import numpy as np

# The state at a period's start (after the due tick's slow step, before its plant step).
S, P, I, REF, DUTY, TARGET, RATE, FF, QC, QDC, IS = range(11)
N_STATE = 11
# The reference's parts at a slow step: r, its rate, its acceleration, and one step ahead.
R, RD, RDD, RA, RDA = range(5)
N_INPUT = 5


class ModelError(Exception):
    pass


def _period(loop, law, x, u):
    """One slow period of the linear model: the state after it from the state before and the
    reference's parts at its end. Linear in (x, u), so A and B are its columns."""
    f = loop["fast"]
    dt_f = 1.0 / f["tick_hz"]
    ticks = f["ticks_per_slow_step"]
    g = f["speed_per_duty_m_s"]
    x = x.copy()
    s, p, i, ref, duty = x[S], x[P], x[I], x[REF], x[DUTY]
    s = s + dt_f * g * duty  # the due tick's duty, over its millisecond
    ref_from = ref
    s_before = s
    for j in range(1, ticks + 1):
        p = p + f["position_alpha"] * (s - p)
        ref = ref_from + (j / ticks) * (x[TARGET] - ref_from)
        e = ref - p
        duty = f["kp"] * e + i + x[FF]
        i = i + f["ki_per_tick"] * e
        if j < ticks:
            s_before = s
            s = s + dt_f * g * duty
    # The slow step at the due tick: the estimate is the pose there, its rate the last tick's.
    dt = loop["dt_s"]
    est, est_rate = s, (s - s_before) / dt_f
    x[S], x[P], x[I], x[REF], x[DUTY] = s, p, i, ref, duty
    # A state a law does not use is held at zero, not kept: a kept one would be an eigenvalue
    # of 1 that the output never sees, and the stability check below would refuse it.
    if law["kind"] == "ahead":
        target, rate = u[RA], u[RDA]
        x[QC] = x[QDC] = x[IS] = 0.0
    else:
        e, e_rate = est - u[R], est_rate - u[RD]
        x[IS] = x[IS] + e * dt if law["ki"] != 0.0 else 0.0
        accel = (u[RDD] if law["feedforward"] else 0.0) - law["kp"] * e - law["kd"] * e_rate - law["ki"] * x[IS]
        x[QC], x[QDC] = x[QC] + dt * x[QDC] + 0.5 * dt * dt * accel, x[QDC] + dt * accel
        target, rate = x[QC], x[QDC]
    x[TARGET], x[RATE], x[FF] = target, rate, loop["duty_per_m_s"] * rate
    return x


def matrices(loop, law):
    """A (N_STATE x N_STATE) and B (N_STATE x N_INPUT) of one slow period."""
    zero_x, zero_u = np.zeros(N_STATE, complex), np.zeros(N_INPUT, complex)
    A = np.column_stack([_period(loop, law, np.eye(N_STATE)[k].astype(complex), zero_u) for k in range(N_STATE)])
    B = np.column_stack([_period(loop, law, zero_x, np.eye(N_INPUT)[k].astype(complex)) for k in range(N_INPUT)])
    return A, B


def axis_law(law, axis):
    """One axis's law from a controller's entry of `stewart_model loop`."""
    return {"kind": law["kind"], "feedforward": law["feedforward"], "kp": law["kp"][axis], "kd": law["kd"][axis],
            "ki": law["ki"][axis]}


def response(loop, law, f_hz, streamed=True):
    """H(f) at each frequency: the axis's pose at the due ticks against the reference there.
    `law` is one axis's (axis_law); `streamed`: the reference is a stream's (its
    accelerations interpolated between points), not a built-in scenario's."""
    if law.get("kind") not in ("commanded", "ahead"):
        raise ModelError(f"no linear model of a controller of kind {law.get('kind')!r}")
    A, B = matrices(loop, law)
    rho = max(abs(np.linalg.eigvals(A)))
    if not rho < 1.0:
        raise ModelError(f"the linearised loop is not stable (spectral radius {rho:.4f})")
    T = loop["dt_s"]
    out = []
    for f in np.atleast_1d(f_hz):
        w = 2 * math.pi * f
        z = np.exp(1j * w * T)
        # numpy's sinc is sin(pi x) / (pi x): linear interpolation's share of a line
        keep = np.sinc(f * loop["stream_spacing_s"]) ** 2 if streamed else 1.0
        u = np.zeros(N_INPUT, complex)
        u[R], u[RD], u[RDD] = 1.0, 1j * w, -w * w * keep
        u[RA], u[RDA] = z, 1j * w * z
        X = z * np.linalg.solve(z * np.eye(N_STATE) - A, B @ u)
        out.append(X[S])
    return np.array(out)


def bandwidth_hz(loop, law, f_max_hz, streamed=True, points=2000):
    """The lowest frequency where the model's gain falls below -3 dB, None below f_max_hz."""
    f = np.geomspace(0.01, f_max_hz, points)
    mag = 20 * np.log10(np.abs(response(loop, law, f, streamed)))
    below = np.nonzero(mag < -3.0)[0]
    return float(f[below[0]]) if len(below) else None

"""The limits check every export runs over the final samples: a trajectory that fails it
is not written."""

from __future__ import annotations

import numpy as np

from ..errors import MocaptkError
from ..trajectory import JointTrajectory

DENSE = 10                # check at ten times the output rate
POSITION_TOL = 1e-9       # [rad]
VELOCITY_TOL = 1e-3       # share of the limit: rounding in the samples, not motion


class LimitsError(MocaptkError):
    """A command outside the robot's limits (or NaN): nothing was written."""


def hermite_velocities(t: np.ndarray, q: np.ndarray, v: np.ndarray, dense: int = DENSE):
    """(times (N,), velocities (N, J)) between samples at ``dense`` times the rate: the
    derivative of the cubic Hermite through the positions ``q`` and velocities ``v``
    (what a controller that interpolates commands smoothly would move at)."""
    from scipy.interpolate import CubicHermiteSpline

    td = np.linspace(t[0], t[-1], (len(t) - 1) * dense + 1)
    return td, CubicHermiteSpline(t, q, v, axis=0)(td, 1)


def hermite_peak(t: np.ndarray, q: np.ndarray, v: np.ndarray, *,
                 per_interval: bool = False, scale=None) -> np.ndarray:
    """The exact highest |velocity| (J,) of the cubic Hermite through positions ``q``
    (T, J) and velocities ``v`` at times ``t`` (T,): on each interval its derivative is
    a quadratic, whose extreme lies at an end or at its vertex (compiled:
    :func:`mocaptk.timing.kernels.hermite_peaks`). It bounds what
    :func:`hermite_velocities` samples. ``per_interval``: each interval's, (T - 1, J);
    ``scale`` (J,): each joint's multiplied by it (1 / its limit: shares of the limit)."""
    from ..timing.kernels import hermite_peaks

    f64 = np.float64
    J = q.shape[1]
    peak = hermite_peaks(np.ascontiguousarray(t, f64), np.ascontiguousarray(q, f64),
                         np.ascontiguousarray(v, f64),
                         np.ones(J) if scale is None else
                         np.ascontiguousarray(np.broadcast_to(scale, (J,)), f64))
    if per_interval:
        return peak
    return np.max(peak, axis=0) if len(t) > 1 else np.zeros(J)


def check_limits(traj: JointTrajectory, limits, *, dense: int = DENSE) -> dict:
    """Raise :class:`LimitsError` where a sample is NaN, a position leaves the range or a
    velocity its limit, at ``dense`` times the rate (velocities: the samples' own, or
    finite differences, and the cubic Hermite between samples). Returns the margins."""
    lim = limits.select(traj.joint_names)
    q, t = traj.positions, traj.time
    src = traj.source or None
    if not np.isfinite(q).all():
        i = int(np.argwhere(~np.isfinite(q))[0, 0])
        raise LimitsError(f"the final trajectory has NaN at t = {t[i]:.3f} s", path=src)
    v = traj.velocities if traj.velocities is not None else np.gradient(q, t, axis=0)
    qd, vd, td = q, v, t
    if dense > 1 and len(t) > 1:
        # velocities between the samples: the cubic through positions and velocities;
        # positions: the samples and straight lines between them, as a controller that
        # interpolates commands does (a cubic could bulge past a sample held at a limit)
        td, vd = hermite_velocities(t, q, v, dense)
        qd = np.stack([np.interp(td, t, q[:, j]) for j in range(q.shape[1])], axis=1)
    below, above = qd < lim.lower - POSITION_TOL, qd > lim.upper + POSITION_TOL
    if below.any() or above.any():
        i, j = np.argwhere(below | above)[0]
        raise LimitsError(f"{traj.joint_names[j]} at {np.degrees(qd[i, j]):.3f} deg "
                          f"leaves its range [{np.degrees(lim.lower[j]):.2f}, "
                          f"{np.degrees(lim.upper[j]):.2f}] at t = {td[i]:.3f} s", path=src)
    ratio = np.abs(vd) / lim.velocity
    if ratio.max() > 1 + VELOCITY_TOL:
        i, j = np.unravel_index(np.argmax(ratio), ratio.shape)
        raise LimitsError(f"{traj.joint_names[j]} moves at {np.degrees(abs(vd[i, j])):.1f} "
                          f"deg/s, over its limit {np.degrees(lim.velocity[j]):.1f} deg/s, at "
                          f"t = {td[i]:.3f} s", path=src)
    return {"peak_velocity_share": float(ratio.max()),
            "closest_to_range_deg": float(np.degrees(np.min(np.minimum(qd - lim.lower,
                                                                         lim.upper - qd))))}

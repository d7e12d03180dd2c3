"""Pollard velocity filter (SPEC section 5, paper 001 eq. 25-33; Pollard et al. 2002).

A critically damped tracker that follows the joint trajectory but never exceeds the
velocity limits. Per frame i and joint, velocities per frame (a limit of v rad/s is
v dt per frame), Ks a stiffness per frame^2:

    thd_i       = theta_i - theta_{i-1}
    thdd_{i+1}  = 2 sqrt(Ks) (thd_i - thd_F,i) + Ks (theta_i - theta_F,i)   [clipped at
                                                   the acceleration limit, if one is given]
    thd_F,i+1   = clip(thd_F,i + thdd_{i+1}, -v dt, v dt)
    theta_F,i+1 = theta_F,i + thd_F,i+1

The forward pass lags; the backward pass (the same recursion from the last frame) leads;
off-line their average ``(theta_F + theta_B) / 2`` has no lag and is itself within the
limits (eq. 33's minus sign is a typo). The recursion is a compiled kernel
(:func:`.kernels.pollard_step`, the real-time step too); off-line it runs the forward and
the time-reversed backward pass together, as extra columns.
"""

from __future__ import annotations

import numpy as np

from ..errors import MocaptkError
from ..trajectory import JointTrajectory
from .kernels import ACCELERATION, BRAKE, VELOCITY, pollard_loop

DIRECTIONS = ("both", "forward", "backward")
KS = 0.25  # per frame^2: critically damped, settles in a few frames, stable (< 1)


def pollard_pass(q: np.ndarray, vmax: np.ndarray, *, ks: float = KS,
                 amax: np.ndarray | None = None, v0: np.ndarray | None = None,
                 bounds=None) -> np.ndarray:
    """The forward recursion over the rows of ``q`` (T, K); ``vmax`` (K,) and ``amax``
    (K,) per frame and per frame^2. Starts on the first sample, moving at ``v0`` per frame
    (default: the data's first velocity, clipped at the limit, so that it does not begin
    with a transient; the causal filter starts at rest, ``v0 = 0``). ``bounds`` (lower,
    upper) (K,): with ``amax``, the filter brakes in time to stop at them."""
    if not 0 < ks < 1:
        raise MocaptkError(f"Ks must lie in (0, 1) per frame^2 for a stable tracker, not {ks}")
    T, K = q.shape
    q = np.ascontiguousarray(q, dtype=np.float64)
    vmax = np.broadcast_to(np.asarray(vmax, dtype=np.float64), (K,)).copy()
    if v0 is not None:
        vF = np.clip(np.broadcast_to(np.asarray(v0, dtype=float), (K,)), -vmax, vmax)
    else:
        vF = np.clip(q[1] - q[0], -vmax, vmax) if T > 1 else np.zeros(K)
    mode, a, qlo, qhi = limits_mode(amax, bounds, K)
    if T == 0:
        return q.copy()
    return pollard_loop(q, np.ascontiguousarray(vF, dtype=np.float64), 2.0 * np.sqrt(ks), ks,
                        vmax, a, qlo, qhi, mode)


def limits_mode(amax, bounds, K: int) -> tuple:
    """(:func:`~.kernels.pollard_step`'s mode, acceleration limits, lower and upper
    bounds) as arrays of K, from the optional ``amax`` and ``bounds``."""
    z = np.zeros(K)
    if amax is None:
        return VELOCITY, z, z, z
    a = np.broadcast_to(np.asarray(amax, dtype=np.float64), (K,)).copy()
    if bounds is None:
        return ACCELERATION, a, z, z
    return BRAKE, a, *(np.broadcast_to(np.asarray(b, dtype=np.float64), (K,)).copy()
                       for b in bounds)


def pollard(traj: JointTrajectory, limits, *, direction: str = "both", ks: float = KS,
            acceleration: bool = False, bounds=None) -> JointTrajectory:
    """Velocity-limit every joint of a uniformly sampled trajectory.

    Args:
        limits: The robot's :class:`~mocaptk.robot.Limits` (velocity in rad/s; with
            ``acceleration=True`` also its acceleration limits).
        direction: ``"both"`` (off-line: the average of the forward and backward
            passes, no lag), ``"forward"`` (causal, as in real time) or ``"backward"``.
        bounds: Optional (lower, upper) [rad] per joint of ``traj`` (the guard's): with
            ``acceleration``, the filter brakes in time not to run past them.
    """
    if direction not in DIRECTIONS:
        raise MocaptkError(f"direction must be one of {', '.join(DIRECTIONS)}, "
                           f"not {direction!r}")
    traj.require_finite("the Pollard filter")
    lim = limits.select(traj.joint_names)
    rate = traj.rate  # per frame as the real-time filter computes it
    v = lim.velocity / rate
    a = lim.acceleration / rate ** 2 if acceleration else None
    q = traj.positions
    b = None if bounds is None else tuple(np.asarray(x, dtype=float) for x in bounds)
    if direction == "forward":  # causal: starts at rest, as the streaming filter does
        out = pollard_pass(q, v, ks=ks, amax=a, v0=np.zeros(q.shape[1]), bounds=b)
    elif direction == "backward":
        out = pollard_pass(q[::-1], v, ks=ks, amax=a, bounds=b)[::-1]
    else:  # both passes in one loop: the backward one as extra columns, time reversed
        both = pollard_pass(np.concatenate([q, q[::-1]], axis=1), np.r_[v, v], ks=ks,
                            amax=None if a is None else np.r_[a, a],
                            bounds=None if b is None else (np.r_[b[0], b[0]],
                                                           np.r_[b[1], b[1]]))
        J = q.shape[1]
        out = 0.5 * (both[:, :J] + both[::-1, J:])
    return traj.with_stage("pollard", {"direction": direction, "ks_per_frame2": ks,
                                        "acceleration_limited": acceleration,
                                        "velocity": lim.sources["velocity"][0]},
                      positions=out)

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
limits (eq. 33's minus sign is a typo). The frame recursion is the one Python loop; it
runs the forward and the time-reversed backward pass together, vectorised over joints.
"""

from __future__ import annotations

import numpy as np

from ..errors import MocaptkError
from ..trajectory import JointTrajectory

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
    out = np.empty_like(q)
    out[0] = q[0]
    c1, c2 = 2.0 * np.sqrt(ks), ks
    lo, hi = -vmax, vmax
    alo, ahi = (None, None) if amax is None else (-amax, amax)
    if v0 is not None:
        vF = np.clip(np.broadcast_to(np.asarray(v0, dtype=float), (K,)), lo, hi)
    else:
        vF = np.clip(q[1] - q[0], lo, hi) if T > 1 else np.zeros(K)
    prev = q[0] - vF
    theta = out[0].copy()
    brake = None if bounds is None or amax is None else brake_terms(amax, *bounds)
    for i in range(T - 1):
        theta, vF = pollard_update(theta, vF, q[i], prev, c1, c2, lo, hi, alo, ahi, brake)
        out[i + 1] = theta
        prev = q[i]
    return out


def brake_terms(amax: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple:
    """The constants of :func:`pollard_update`'s braking: (lower, upper, 2a, a^2 / 4,
    a / 2) with ``a`` the acceleration limit per frame^2."""
    a = np.asarray(amax, dtype=float)
    return (np.asarray(lower, dtype=float), np.asarray(upper, dtype=float), 2.0 * a,
            0.25 * a * a, 0.5 * a)


def pollard_update(theta, vF, qi, prev, c1, c2, lo, hi, alo=None, ahi=None, brake=None):
    """One step of the recursion: (theta_F,i+1, thd_F,i+1) from the filter's state
    (``theta``, ``vF``) and the samples ``qi`` = theta_i, ``prev`` = theta_{i-1};
    ``c1 = 2 sqrt(Ks)``, ``c2 = Ks``; velocity bounds ``lo``, ``hi`` per frame and
    optional acceleration bounds ``alo``, ``ahi`` per frame^2. With ``brake``
    (:func:`brake_terms` of the position bounds) the velocity towards each bound is held
    to what can still stop there at the acceleration limit (``v (v + a) / 2a <=
    distance``): the tracker then never runs past a bound, which a clamp afterwards
    would turn into a jolt."""
    acc = c1 * (qi - prev - vF) + c2 * (qi - theta)
    if alo is not None:
        np.clip(acc, alo, ahi, out=acc)
        if brake is not None:
            qlo, qhi, two_a, a2, a_half = brake
            up = np.maximum(qhi - theta, 0.0)
            up *= two_a
            up += a2
            np.sqrt(up, out=up)
            up -= a_half
            down = np.maximum(theta - qlo, 0.0)
            down *= two_a
            down += a2
            np.sqrt(down, out=down)
            np.subtract(a_half, down, out=down)
            hi = np.minimum(hi, up)
            lo = np.maximum(lo, down)
    vF = np.clip(vF + acc, lo, hi)
    return theta + vF, vF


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

"""The zero-moment point of the moving robot (the cart-table model) and the timing that
keeps it inside the support polygon.

The cart-table model (Kajita et al. 2003) puts the whole mass at the centre of mass c:
on a flat floor, its ZMP is

    p = c_xy - c_z * c''_xy / (g + c''_z)

with c'' the centre of mass's acceleration, here in the supporting sole's frame (the
floor is its x-y plane) by finite differences over the trajectory's own timing. A
static balance (the centre of mass over the feet) is not enough once the robot moves
fast: the ZMP then leaves the polygon and the robot tips over a foot's edge. Slowing the
motion down by k divides c'' by k^2, so where the ZMP leaves the polygon,
:func:`slow_down` stretches the timing locally until it is back inside.
"""

from __future__ import annotations

import numpy as np

from ..trajectory import JointTrajectory
from . import support as sp
from .com import SIDES, Body, hull_margins, rect_margins

G = 9.81
SMOOTH_S = 0.25     # [s] a slow-down is spread over this much either side
MAX_ROUNDS = 8


def zmp_margins(traj: JointTrajectory, robot, supports: np.ndarray,
                body: Body | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(the centre of mass's margin, the ZMP's margin) [m] inside the support polygon at
    every sample (T,) of ``traj`` over ``supports`` (BOTH, LEFT or RIGHT per sample):
    positive inside, negative outside."""
    body = body or Body(robot)
    com, pos, rot = body.placements(body.angles_of(traj))
    n = traj.n_frames
    supports = np.asarray(supports)
    anchor_right = supports == sp.RIGHT
    time = traj.time
    c = np.empty((n, 3))
    acc = np.empty((n, 3))
    for s in SIDES:  # the centre of mass in each sole's frame, and its acceleration there
        cs = np.einsum("tji,tj->ti", rot[s], com - pos[s])
        a = (np.gradient(np.gradient(cs, time, axis=0), time, axis=0) if n > 2
             else np.zeros_like(cs))
        mine = anchor_right if s == "right" else ~anchor_right
        c[mine], acc[mine] = cs[mine], a[mine]
    p = c[:, :2] - c[:, 2:3] * acc[:, :2] / (G + acc[:, 2:3])
    m_com, m_zmp = np.empty(n), np.empty(n)
    for s in SIDES:
        one = supports == (sp.LEFT if s == "left" else sp.RIGHT)
        m_com[one], m_zmp[one] = rect_margins(body.rects[s], c[one, :2]), \
            rect_margins(body.rects[s], p[one])
    both = supports == sp.BOTH
    if both.any():  # the hull of both soles, the right one's corners in the left's frame
        ra, rr = rot["left"][both], rot["right"][both]
        rel_r = np.einsum("tji,tjk->tik", ra, rr)
        rel_p = np.einsum("tji,tj->ti", ra, pos["right"][both] - pos["left"][both])
        corners = np.hstack([body.rects["right"], np.zeros((4, 1))])
        other = np.einsum("tij,kj->tki", rel_r, corners)[..., :2] + rel_p[:, None, :2]
        pts = np.concatenate([np.broadcast_to(body.rects["left"], other.shape), other], axis=1)
        m_com[both], m_zmp[both] = hull_margins(pts, c[both, :2]), hull_margins(pts, p[both])
    return m_com, m_zmp


def stretch_factors(m_com: np.ndarray, m_zmp: np.ndarray, time: np.ndarray, *,
                    target: float = 0.0) -> np.ndarray:
    """How much to slow down each sample (T,) >= 1 so that the ZMP comes back ``target``
    inside: the ZMP's distance from the centre of mass scales as 1/k^2, and at most the
    centre of mass's own margin is there to spend. Spread over :data:`SMOOTH_S`."""
    need = np.ones(len(time))
    bad = m_zmp < target
    if not bad.any():
        return need
    dyn = np.maximum(m_com - m_zmp, 1e-6)      # what the acceleration moved the ZMP by
    room = np.maximum(m_com - target, 0.25 * np.maximum(m_com, 1e-3))
    need[bad] = np.sqrt(np.maximum(dyn[bad] / room[bad], 1.0)) * 1.1
    dt = float(np.median(np.diff(time))) if len(time) > 1 else 1.0
    w = max(1, int(round(SMOOTH_S / dt)))
    from scipy.ndimage import maximum_filter1d, uniform_filter1d

    need = maximum_filter1d(need, size=2 * w + 1, mode="nearest")
    return np.maximum(uniform_filter1d(need, size=w + 1, mode="nearest"), 1.0)


def warp(traj: JointTrajectory, k: np.ndarray, rate: float) -> JointTrajectory:
    """``traj`` played ``k`` (T,) times slower around each sample, re-sampled at ``rate``
    [Hz]: positions through a monotone cubic (PCHIP's slopes: it never overshoots the
    samples, so it stays inside the joints' ranges), its first and last slope the
    trajectory's own velocity there divided by ``k`` (at rest stays at rest); velocities
    and accelerations its derivatives, ``source_time`` and the flags carried along."""
    from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

    dt = np.diff(traj.time) * 0.5 * (k[1:] + k[:-1])
    tw = traj.time[0] + np.r_[0.0, np.cumsum(dt)]
    slopes = PchipInterpolator(tw, traj.positions, axis=0).derivative()(tw)
    if traj.velocities is not None:
        slopes[[0, -1]] = traj.velocities[[0, -1]] / k[[0, -1], None]
    f = CubicHermiteSpline(tw, traj.positions, slopes, axis=0)
    n = int(np.floor((tw[-1] - tw[0]) * rate + 1e-9)) + 1
    t = tw[0] + np.arange(n) / rate
    if tw[-1] - t[-1] > 1e-9:
        t = np.r_[t, tw[-1]]
    idx = np.clip(np.searchsorted(tw, t, side="right") - 1, 0, traj.n_frames - 1)
    src = None
    if traj.source_time is not None:
        src = np.interp(t, tw, traj.source_time)
    return traj.replace(positions=f(t), time=t, velocities=f(t, 1), accelerations=f(t, 2),
                        source_time=src, flags={key: np.asarray(v)[idx] for key, v in
                                                traj.flags.items()})


def slow_down(traj: JointTrajectory, robot, supports_of, *, rate: float,
              target: float = 0.0) -> tuple[JointTrajectory, dict, tuple]:
    """``traj`` slowed down where its ZMP leaves the support polygon, until it is
    ``target`` [m] inside everywhere the centre of mass allows it (at most
    :data:`MAX_ROUNDS` rounds). ``supports_of(traj)`` gives the support of each sample.
    Returns it, a report (rounds, the share of samples inside before and after, the
    duration before and after) and its :func:`zmp_margins`."""
    body = Body(robot)
    before = traj.time[-1] - traj.time[0]
    first = None
    rounds = 0
    for rounds in range(MAX_ROUNDS + 1):
        m_com, m_zmp = zmp_margins(traj, robot, supports_of(traj), body)
        first = float(np.mean(m_zmp >= target)) if first is None else first
        k = stretch_factors(m_com, m_zmp, traj.time, target=target)
        if rounds == MAX_ROUNDS or k.max() <= 1.0:
            break
        traj = warp(traj, k, rate)
    return traj, {"rounds": rounds, "inside_before": first,
                  "inside_after": float(np.mean(m_zmp >= target)),
                  "duration_before_s": float(before),
                  "duration_after_s": float(traj.time[-1] - traj.time[0])}, (m_com, m_zmp)

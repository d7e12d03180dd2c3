"""The zero-moment point of the moving robot and the timing that keeps it inside the
support polygon.

The cart-table model (Kajita et al. 2003) puts the whole mass at the centre of mass c:
on a flat floor, its ZMP is

    p = c_xy - c_z * c''_xy / (g + c''_z)

with c'' the centre of mass's acceleration, here in the supporting sole's frame (the
floor is its x-y plane) by finite differences over the trajectory's own timing. The
limbs turning about the centre of mass move it too (a leg swung fast tipped NAO over in
MuJoCo with the cart-table ZMP inside): with the rate L' of the angular momentum about
the centre of mass (Pinocchio's centroidal momentum, the standing sole held still),

    p_x -= L'_y / (m (g + c''_z)),    p_y += L'_x / (m (g + c''_z)).

A static balance (the centre of mass over the feet) is not enough once the robot moves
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
                body: Body | None = None, *, momentum: bool = True, soles: bool = False,
                angular: dict | None = None, placed: tuple | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """(the centre of mass's margin, the ZMP's margin) [m] inside the support polygon at
    every sample (T,) of ``traj`` over ``supports`` (BOTH, LEFT or RIGHT per sample):
    positive inside, negative outside. ``momentum`` False: the cart-table ZMP alone (the
    limbs' turning left out; the centre of mass's margin is the same). ``soles``: in
    the soles themselves, not in the part of them the ankles can hold the body over
    (:class:`.com.Body`). ``angular``: :func:`angular_momenta` at these samples, when
    known (:func:`slow_down` carries them along the path it re-times). ``placed``:
    :meth:`.com.Body.placements` of these samples, when known."""
    body = body or Body(robot)
    rects = body.soles_rects if soles else body.rects
    angles = body.angles_of(traj)
    com, pos, rot = placed if placed is not None else body.placements(angles)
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
    if n > 2 and momentum:  # the limbs' own turning too: the rate of angular momentum
        if angular is None:
            angular = angular_momenta(body, angles, time)
        L = np.where(anchor_right[:, None], angular["right"], angular["left"])
        dL = np.gradient(L, time, axis=0)
        mass = body.mass
        p[:, 0] -= dL[:, 1] / (mass * (G + acc[:, 2]))
        p[:, 1] += dL[:, 0] / (mass * (G + acc[:, 2]))
    m_com, m_zmp = np.empty(n), np.empty(n)
    for s in SIDES:
        one = supports == (sp.LEFT if s == "left" else sp.RIGHT)
        m_com[one], m_zmp[one] = rect_margins(rects[s], c[one, :2]), \
            rect_margins(rects[s], p[one])
    both = supports == sp.BOTH
    if both.any():  # the hull of both soles, the right one's corners in the left's frame
        ra, rr = rot["left"][both], rot["right"][both]
        rel_r = np.einsum("tji,tjk->tik", ra, rr)
        rel_p = np.einsum("tji,tj->ti", ra, pos["right"][both] - pos["left"][both])
        corners = np.hstack([rects["right"], np.zeros((4, 1))])
        other = np.einsum("tij,kj->tki", rel_r, corners)[..., :2] + rel_p[:, None, :2]
        pts = np.concatenate([np.broadcast_to(rects["left"], other.shape), other], axis=1)
        m_com[both], m_zmp[both] = hull_margins(pts, c[both, :2]), hull_margins(pts, p[both])
    return m_com, m_zmp


def momentum_maps(body: Body, angles: np.ndarray) -> dict:
    """side -> (T, 3, n): at each pose, the matrix A with the angular momentum about the
    centre of mass L = A dq/dt (dq the joint velocities), in that side's sole frame, the
    sole held still (the root moving as that requires: Pinocchio's centroidal map with
    the root's velocity -J_root^-1 J_joints dq/dt from the sole's Jacobian). The root
    is at the origin, unturned (:meth:`.com.Body.configuration`), so J_root, in the
    sole's world-aligned frame, is [[I, -[p]x], [0, I]] with p the sole's position, and
    J_root^-1 J_joints = [[J_v + [p]x J_w], [J_w]]."""
    pin, m, d = body.pin, body.model, body.data
    T = len(angles)
    Ag = np.empty((T, 3, m.nv))
    J = {s: np.empty((T, 6, m.nv)) for s in SIDES}
    R = {s: np.empty((T, 3, 3)) for s in SIDES}
    p = {s: np.empty((T, 3)) for s in SIDES}
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    soles = [(body.soles[s], J[s], R[s], p[s]) for s in SIDES]
    for t, q in enumerate(body.configurations(angles)):  # Pinocchio's, sample by sample
        pin.computeJointJacobians(m, d, q)
        Ag[t] = pin.computeCentroidalMap(m, d, q)[3:]
        for fid, Js, Rs, ps in soles:
            M = pin.updateFramePlacement(m, d, fid)
            Rs[t], ps[t] = M.rotation, M.translation
            Js[t] = pin.getFrameJacobian(m, d, fid, world)
    Ab, Aj = Ag[:, :, :6], Ag[:, :, body.iv]  # then the products, for all samples at once
    out = {}
    for s in SIDES:
        Jv, Jw = J[s][:, :3, body.iv], J[s][:, 3:, body.iv]
        root = Jv + np.cross(p[s][:, :, None], Jw, axis=1)  # J_v + [p]x J_w
        out[s] = np.matmul(R[s].transpose(0, 2, 1), Aj - Ab[:, :, :3] @ root - Ab[:, :, 3:] @ Jw)
    return out


def angular_momenta(body: Body, angles: np.ndarray, time: np.ndarray) -> dict:
    """side -> (T, 3): the robot's angular momentum about its centre of mass at each
    sample, in that side's sole frame, that sole held still (:func:`momentum_maps` times
    the joint velocities by finite differences over ``time``)."""
    maps = momentum_maps(body, angles)
    qd = np.gradient(angles, time, axis=0)
    return {s: np.einsum("tij,tj->ti", A, qd) for s, A in maps.items()}


def _along_path(time: np.ndarray, placed: tuple, angular: dict):
    """``placed`` (:meth:`.com.Body.placements`) and ``angular`` (:func:`angular_momenta`)
    at the instants ``time`` as a function of instants along the same path, through a
    cubic spline (C2: the ZMP reads the centre of mass's acceleration and the momentum's
    rate): at the instants ``at`` of that path re-timed, ``(placed, angular)``, the
    momentum scaled by the re-timing's speed (d at / dt over ``t``, the new clock). The
    rotations are not re-orthonormalised: the samples are a few degrees apart at most."""
    from scipy.interpolate import CubicSpline

    com, pos, rot = placed
    n0 = len(time)
    cols = ([com] + [pos[s] for s in SIDES] + [rot[s].reshape(n0, 9) for s in SIDES]
            + [angular[s] for s in SIDES])
    f = CubicSpline(time, np.concatenate(cols, axis=1), axis=0)

    def at(orig: np.ndarray, t: np.ndarray) -> tuple:
        v = f(orig)
        n = len(orig)
        speed = np.gradient(orig, t)[:, None] if n > 1 else np.ones((n, 1))
        return ((v[:, 0:3], {s: v[:, 3 + 3 * i:6 + 3 * i] for i, s in enumerate(SIDES)},
                 {s: v[:, 9 + 9 * i:18 + 9 * i].reshape(n, 3, 3) for i, s in enumerate(SIDES)}),
                {s: speed * v[:, 27 + 3 * i:30 + 3 * i] for i, s in enumerate(SIDES)})
    return at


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


def warped_times(time: np.ndarray, k: np.ndarray) -> np.ndarray:
    """The instants of the samples at ``time`` once played ``k`` (T,) times slower
    around each."""
    return time[0] + np.r_[0.0, np.cumsum(np.diff(time) * 0.5 * (k[1:] + k[:-1]))]


def warp_grid(tw: np.ndarray, rate: float) -> np.ndarray:
    """The samples at ``rate`` [Hz] over the warped instants ``tw``, its last one kept."""
    n = int(np.floor((tw[-1] - tw[0]) * rate + 1e-9)) + 1
    t = tw[0] + np.arange(n) / rate
    return np.r_[t, tw[-1]] if tw[-1] - t[-1] > 1e-9 else t


def warp(traj: JointTrajectory, k: np.ndarray, rate: float) -> JointTrajectory:
    """``traj`` played ``k`` (T,) times slower around each sample, re-sampled at ``rate``
    [Hz]: positions through a monotone cubic (PCHIP's slopes: it never overshoots the
    samples, so it stays inside the joints' ranges), its first and last slope the
    trajectory's own velocity there divided by ``k`` (at rest stays at rest); velocities
    and accelerations its derivatives, ``source_time`` and the flags carried along."""
    ends = traj.velocities[[0, -1]] if traj.velocities is not None else None
    out, f = _warped(traj, k, rate, ends)
    return out.replace(velocities=f(out.time, 1), accelerations=f(out.time, 2))


def _warped(traj: JointTrajectory, k: np.ndarray, rate: float, ends):
    """(:func:`warp` without velocities and accelerations, the cubic they come from),
    the first and last slope ``ends`` (2, J) (or None: PCHIP's own) divided by ``k``."""
    from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

    tw = warped_times(traj.time, k)
    slopes = PchipInterpolator(tw, traj.positions, axis=0).derivative()(tw)
    if ends is not None:
        slopes[[0, -1]] = ends / k[[0, -1], None]
    f = CubicHermiteSpline(tw, traj.positions, slopes, axis=0)
    t = warp_grid(tw, rate)
    idx = np.clip(np.searchsorted(tw, t, side="right") - 1, 0, traj.n_frames - 1)
    src = None
    if traj.source_time is not None:
        src = np.interp(t, tw, traj.source_time)
    return traj.replace(positions=f(t), time=t, velocities=None, accelerations=None,
                        source_time=src, flags={key: np.asarray(v)[idx] for key, v in
                                                traj.flags.items()}), f


def slow_down(traj: JointTrajectory, robot, supports_of, *, rate: float,
              target: float = 0.0) -> tuple[JointTrajectory, dict, tuple]:
    """``traj`` slowed down where its ZMP leaves the support polygon, until it is
    ``target`` [m] inside everywhere the centre of mass allows it (at most
    :data:`MAX_ROUNDS` rounds). ``supports_of(traj)`` gives the support of each sample.
    Returns it, a report (rounds, the share of samples inside before and after, the
    duration before and after) and (its :func:`zmp_margins`, its :func:`angular_momenta`
    or None, its :meth:`.com.Body.placements`)."""
    body = Body(robot)
    before = traj.time[-1] - traj.time[0]
    first = None
    rounds = 0
    # the momentum maps, the centre of mass and the soles' placements depend on the pose
    # only: computed once on the path, then carried along it through each re-timing
    # (``orig``: each sample's instant on the first clock), and the placements computed
    # again on the result
    time0 = traj.time.copy()
    angles0 = body.angles_of(traj)
    placed, angular = body.placements(angles0), None
    along = None
    if traj.n_frames > 3 and np.all(np.diff(time0) > 0):
        angular = angular_momenta(body, angles0, time0)
        along = _along_path(time0, placed, angular)
    orig, cubic = time0, None
    # each round's velocities only where the next one reads them (its ends): all of them,
    # and the accelerations, of the last one (the same cubic)
    ends = traj.velocities[[0, -1]] if traj.velocities is not None else None
    for rounds in range(MAX_ROUNDS + 1):
        if rounds and along is not None:
            placed, angular = along(orig, traj.time)
        m_com, m_zmp = zmp_margins(traj, robot, supports_of(traj), body, angular=angular,
                                   placed=placed)
        first = float(np.mean(m_zmp >= target)) if first is None else first
        k = stretch_factors(m_com, m_zmp, traj.time, target=target)
        if rounds == MAX_ROUNDS or k.max() <= 1.0:
            break
        tw = warped_times(traj.time, k)
        (traj, cubic), orig = _warped(traj, k, rate, ends), np.interp(warp_grid(tw, rate),
                                                                    tw, orig)
        ends = cubic(traj.time[[0, -1]], 1)
    if cubic is not None:
        traj = traj.replace(velocities=cubic(traj.time, 1), accelerations=cubic(traj.time, 2))
    if rounds > 0:  # the result's own kinematics
        placed = body.placements(body.angles_of(traj))
        m_com, m_zmp = zmp_margins(traj, robot, supports_of(traj), body, angular=angular,
                                   placed=placed)
    return traj, {"rounds": rounds, "inside_before": first,
                  "inside_after": float(np.mean(m_zmp >= target)),
                  "duration_before_s": float(before),
                  "duration_after_s": float(traj.time[-1] - traj.time[0])}, (
                      m_com, m_zmp, angular, placed)

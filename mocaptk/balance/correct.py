"""The balance correction (paper 002, eq. 6 with its sign corrected; SPEC section 8).

For each frame, the supporting sole is flat on the floor (the floor is its frame's x-y
plane). Where the centre of mass's ground projection lies less than ``margin`` inside
the support polygon, the pose moves by the smallest weighted change that brings it to a
point that far inside (on the way to the polygon's centroid):

    dth_c = W^-1 J^T (J W^-1 J^T)^-1 dX

with J the centre of mass's horizontal Jacobian, dX the required shift and W the joint
weights (the legs cheap, the arms and head dear: balance costs the legs). In double
support the other sole is held flat on the floor too (its height and tilt join J and dX
as three more rows). The step repeats, the joints kept inside their ranges, until the
centre of mass is inside (a few iterations: the Jacobian changes with the pose).
"""

from __future__ import annotations

import numpy as np

from ..trajectory import JointTrajectory
from . import support as sp
from .com import Body, anchor_of, inside_point, margin

MARGIN = 0.010     # [m] the centre of mass this far inside the support polygon
AIM = 0.003        # [m] aimed further inside than the margin (the steps are linear)
BETWEEN = 0.001    # [m] the frames' own margin above the one asked: the motion between
                   # two frames dips up to 0.5 mm below theirs
FLAT_TOL = 0.002   # [m] / [rad]: the other sole counts as flat on the floor within this
ITERATIONS = 60
MAX_STEP = 0.15    # [rad] the largest change of a joint in one step (the model is linearised)


def correct_pose(body: Body, angles: np.ndarray, support: str, *, weights: np.ndarray,
                 free: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 margin_m: float = MARGIN, other_down: bool = False
                 ) -> tuple[np.ndarray, float]:
    """(the corrected joint angles (n,), the final margin [m]) of one frame.
    ``other_down``: the other foot is on the floor too (a frame of double support where
    the weight is still on one leg): it is put flat, the centre of mass kept over the
    ``support`` leg."""
    anchor = anchor_of(support)
    q = angles.copy()
    w_inv = 1.0 / weights[free]
    m = -np.inf
    for _ in range(ITERATIONS):
        body.update(q)
        c, Jc = body.com_in_sole(anchor)
        poly = body.polygon(support, anchor)
        m = margin(poly, c[:2])
        rows, err = [], []
        if m < margin_m:
            rows.append(Jc[:2])
            err.append(inside_point(poly, c[:2], margin_m + AIM) - c[:2])
        if support == "both" or other_down:
            flat, Jf = body.other_sole(anchor)
            if np.abs(flat).max() > FLAT_TOL or rows:
                rows.append(Jf)
                err.append(-flat)
        if not rows:
            break
        J = np.vstack(rows)[:, free]
        e = np.concatenate(err)
        JW = J * w_inv
        step = np.zeros_like(q)
        step[free] = JW.T @ np.linalg.lstsq(JW @ J.T, e, rcond=None)[0]
        big = np.abs(step).max()
        if big > MAX_STEP:
            step *= MAX_STEP / big
        q = np.clip(q + step, lower, upper)
    else:  # out of iterations: the margin where it stopped
        body.update(q)
        m = body.com_margin(support)
    return q, float(m)


def balance(traj: JointTrajectory, robot, supports: np.ndarray, limits, *,
            margin_m: float = MARGIN, guard_margin: float = 0.0
            ) -> tuple[JointTrajectory, dict]:
    """``traj`` (NAO's joints) balanced frame by frame over ``supports`` (T,) (BOTH, LEFT,
    RIGHT: :mod:`.support`, one a frame); returns it and a report (frames changed, the
    largest change per joint, margins before and after). The joints stay
    ``guard_margin`` [rad] inside their ranges, as the guard keeps them."""
    from ..adapt.guard import guard_bounds
    from ..errors import DataError

    if len(supports) != traj.n_frames:
        raise DataError(f"{len(supports)} support labels for {traj.n_frames} frames")
    body = Body(robot)
    col = {n: i for i, n in enumerate(traj.joint_names)}
    lim = limits.select(list(body.names)) if all(n in limits.joint_names for n in body.names) \
        else None
    n = len(body.names)
    if lim is None:
        lower, upper = np.full(n, -np.inf), np.full(n, np.inf)
    else:
        lower, upper = guard_bounds(lim, guard_margin)
    bal = robot.retarget["balance"]
    legs = {j for side in ("left", "right") for j in robot.retarget["legs"][side]["joints"]}
    weights = np.array([bal["weights"]["legs"] if j in legs else bal["weights"]["other"]
                        for j in body.names])
    free = np.array([j in col and j not in robot.retarget.get("tied", {})
                     and j not in robot.retarget.get("zero", {}).get("joints", ())
                     for j in body.names])
    out = traj.positions.copy()
    before, after = np.empty(traj.n_frames), np.empty(traj.n_frames)
    effective = sp.held(supports)
    inp = body.angles_of(traj)
    res = inp.copy()

    target = margin_m + BETWEEN

    def solve(t, start):
        s = sp.NAMES[int(effective[t])]
        down = bool(supports[t] == sp.BOTH)
        q, m = correct_pose(body, start, s, weights=weights, free=free, lower=lower,
                            upper=upper, margin_m=target, other_down=down)
        if m < target - 1e-4 and t > 0:  # not reached: from the previous frame's pose
            q2, m2 = correct_pose(body, np.where(free, res[t - 1], start), s,
                                  weights=weights, free=free, lower=lower, upper=upper,
                                  margin_m=target, other_down=down)
            if m2 > m:
                q, m = q2, m2
        if m < target - 1e-4 and not np.array_equal(start, inp[t]):  # or from its own
            q3, m3 = correct_pose(body, inp[t], s, weights=weights, free=free, lower=lower,
                                  upper=upper, margin_m=target, other_down=down)
            if m3 > m:
                q, m = q3, m3
        res[t], after[t] = q, m

    for t in range(traj.n_frames):
        body.update(inp[t])
        before[t] = body.com_margin(sp.NAMES[int(effective[t])])
        if effective[t] != sp.BOTH:  # single support first
            solve(t, inp[t])
    # double support: the correction moves linearly between those of the single-support
    # frames around (the weight shifts across the phase, not in one frame), then each
    # frame is corrected from there as far as the hull of both soles requires
    edges = np.flatnonzero(np.diff(np.r_[0, (effective == sp.BOTH).astype(np.int8), 0]))
    for a, b in zip(edges[::2], edges[1::2]):
        da = res[a - 1] - inp[a - 1] if a > 0 else None
        db = res[b] - inp[b] if b < traj.n_frames else None
        da = db if da is None else da
        db = da if db is None else db
        for t in range(a, b):
            u = (t - a + 1) / (b - a + 1)
            delta = (1 - u) * da + u * db if da is not None else 0.0
            solve(t, np.clip(inp[t] + delta, lower, upper))
    changed = np.any(res != inp, axis=1)
    for i, j in enumerate(body.names):
        if j in col:
            out[:, col[j]] = res[:, i]
    delta = np.degrees(np.abs(out - traj.positions).max(axis=0))
    report = {
        "margin_mm": 1e3 * margin_m, "frames_changed": int(changed.sum()),
        "frames": int(traj.n_frames),
        "support_share": {name: float(np.mean(supports == k)) for k, name in
                          enumerate(sp.NAMES)},
        "margin_before_mm": {"min": 1e3 * float(before.min()),
                             "p5": 1e3 * float(np.percentile(before, 5))},
        "margin_after_mm": {"min": 1e3 * float(after.min()),
                            "p5": 1e3 * float(np.percentile(after, 5))},
        "largest_change_deg": {j: float(delta[i]) for i, j in enumerate(traj.joint_names)
                               if delta[i] > 1e-9},
    }
    return traj.with_stage("balance", report, positions=out, velocities=None,
                           accelerations=None), report


def support_flags(supports: np.ndarray) -> dict:
    """The trajectory flags ``support_left`` and ``support_right`` (T,) of BOTH, LEFT or
    RIGHT labels; :func:`support_of` reads them back."""
    return {"support_left": (supports == sp.LEFT) | (supports == sp.BOTH),
            "support_right": (supports == sp.RIGHT) | (supports == sp.BOTH)}


def support_of(traj: JointTrajectory) -> np.ndarray:
    """BOTH, LEFT or RIGHT (T,) from a trajectory's ``support_left`` and
    ``support_right`` flags."""
    left = np.asarray(traj.flags["support_left"], bool)
    right = np.asarray(traj.flags["support_right"], bool)
    return np.where(left & right, sp.BOTH, np.where(left, sp.LEFT, sp.RIGHT)).astype(np.int8)


def margins(traj: JointTrajectory, robot, supports: np.ndarray) -> np.ndarray:
    """The centre of mass's margin [m] inside the support polygon at every sample (T,)."""
    body = Body(robot)
    out = np.empty(traj.n_frames)
    for t, angles in enumerate(body.angles_of(traj)):
        body.update(angles)
        out[t] = body.com_margin(sp.NAMES[int(supports[t])])
    return out


def exported_margins(traj: JointTrajectory, robot) -> dict:
    """The margin [mm] on the samples of a trajectory with support flags: min, 5th
    percentile, and the share of samples at least :data:`MARGIN` (10 mm) inside."""
    m = margins(traj, robot, support_of(traj))
    return {"min": 1e3 * float(m.min()), "p5": 1e3 * float(np.percentile(m, 5)),
            "share_at_10mm": float(np.mean(m >= MARGIN - 1e-9))}

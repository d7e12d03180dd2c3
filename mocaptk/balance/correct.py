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

While both feet are down neither may slide (a real robot's feet do not: NAO's copying of
the person's leg directions at its own proportions, with the corrections, moved one sole
up to 275 mm over the other within one double support on cmu_135_02, and it fell). So
the other sole's place on the floor (x, y, heading) is held too, three more rows: where
it came down, from the first frame of each run of double support; the runs at either end
stand as home does (the moves from and to home then need no step); a foot that lifts
leaves its held place over :data:`RELEASE_S`, one that comes down is led into it likewise;
and the whole leg that lands (lifts) is led into (out of) the pose it stands in over
:data:`LAND_S` (:func:`_land`).
Where the person's motion cannot be followed so (a deep lunge), the foot is let go for
that frame.
"""

from __future__ import annotations

import numpy as np

from ..gaps import runs
from ..trajectory import JointTrajectory
from . import support as sp
from .com import SIDES, Body, anchor_of, planar
from .torque import leg_joints

MARGIN = 0.010     # [m] the centre of mass this far inside the support polygon
AIM = 0.003        # [m] aimed further inside than the margin (the steps are linear)
BETWEEN = 0.001    # [m] the frames' own margin above the one asked: the motion between
                   # two frames dips up to 0.5 mm below theirs
FLAT_TOL = 0.0005  # [m] / [rad]: the other sole counts as flat on the floor within this
CLEAR = 0.005      # [m] a lifted foot's lowest corner at least this far above the floor
ITERATIONS = 60
RELEASE_S = 0.1    # [s] a lifted foot leaves its held place over this much
SMOOTH_S = 0.075   # [s] the frames' corrections are averaged over this much
STEP_DEG = 1.0     # [deg] the moves from and to home: a pose per this much joint motion
HOLD_TOL = 0.001   # [m] (and 0.01 rad) a held sole counts as in its place within this
HOLD_GIVE = 0.005  # [m] a held sole further than this from its place is let go
LAND_S = 0.1       # [s] a landing leg is led into the pose it lands in over this much
MAX_STEP = 0.15    # [rad] the largest change of a joint in one step (the model is linearised)


def correct_pose(body: Body, angles: np.ndarray, support: str, *, weights: np.ndarray,
                 free: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 margin_m: float = MARGIN, other_down: bool = False,
                 hold: np.ndarray | None = None, knees: bool = True
                 ) -> tuple[np.ndarray, float]:
    """(the corrected joint angles (n,), the final margin [m]) of one frame.
    ``other_down``: the other foot is on the floor too (a frame of double support where
    the weight is still on one leg): it is put flat, the centre of mass kept over the
    ``support`` leg. Otherwise, on one leg, the lifted foot is raised where a corner of
    its sole would be less than :data:`CLEAR` above the floor (a toe or heel pushing
    into the floor tips the robot over its standing foot). ``hold``: the other sole's
    place (:func:`placement`) to keep. ``knees``: the centre of mass also within
    :attr:`.com.Body.knee_reach` of each supporting knee, along its sole."""
    from .kernels import FLAT, LIFTED, frame_step

    anchor = anchor_of(support)
    other = SIDES[1 - SIDES.index(anchor)]
    q = np.ascontiguousarray(angles, dtype=np.float64).copy()
    w_inv = 1.0 / weights[free]
    rects = np.stack([body.rects[anchor], body.rects[other], body.soles_rects[other]])
    kneed = bool(knees and body.knees)
    mode = np.array([support == "both",
                     FLAT if support == "both" or other_down else LIFTED,
                     hold is not None, kneed], dtype=np.int64)
    par = np.zeros(11)
    par[:5] = margin_m, AIM, FLAT_TOL, CLEAR, MAX_STEP
    par[8] = HOLD_TOL
    if hold is not None:  # the right sole in the left's frame, seen from the anchor
        par[5:8] = hold if anchor == "left" else planar_inverse(hold)
    if kneed:
        par[9:11] = body.knee_reach[anchor], body.knee_reach[other]
    fixed = (body.iv, rects, mode, par, free, w_inv, lower, upper)
    m = -np.inf
    for _ in range(ITERATIONS):
        body.update(q)
        q_next, m, done = frame_step(q, *body.kinematics(anchor), *fixed, True)
        if done:
            break
        q = q_next
    else:  # out of iterations: the margin where it stopped
        body.update(q)
        _, m, _ = frame_step(q, *body.kinematics(anchor), *fixed, False)
    return q, float(m)


def planar_inverse(place) -> np.ndarray:
    """(x, y, heading) of a frame on the floor as seen from it, of the one it is given
    in: the inverse planar placement."""
    x, y, yaw = place
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([-(c * x + s * y), s * x - c * y, -yaw])


def placement(body: Body) -> np.ndarray:
    """(x, y, heading) of the right sole on the left's floor, after :meth:`Body.update`."""
    return planar(body._relative("left")[1])


def blend_places(a: np.ndarray, b: np.ndarray, w: float) -> np.ndarray:
    """The placement ``w`` of the way from ``a`` to ``b`` (x, y, heading), the heading
    turned the short way round."""
    out = (1 - w) * a + w * b
    out[2] = a[2] + w * np.arctan2(np.sin(b[2] - a[2]), np.cos(b[2] - a[2]))
    return out


def body_angles(body: Body, names, values: np.ndarray) -> np.ndarray:
    """One pose ``values`` over the joints ``names`` in the body's order (0 for a body
    joint it does not hold)."""
    out = np.zeros(len(body.names))
    for j, v in zip(names, values):
        if j in body.names:
            out[body.names.index(j)] = v
    return out


def _step(q, rows, err, free, w_inv, lower, upper) -> np.ndarray:
    """One weighted least-norm step (eq. 6) toward the rows' targets, its largest joint
    change capped at :data:`MAX_STEP`, inside the range (:func:`.kernels.weighted_step`)."""
    from .kernels import weighted_step

    return weighted_step(np.asarray(q, dtype=np.float64), np.ascontiguousarray(np.vstack(rows)),
                         np.concatenate(err), free, w_inv, lower, upper, MAX_STEP)


def hold_rows(body: Body, anchor: str, hold) -> tuple[list, list]:
    """The rows (Jacobian, error) that keep the other sole at ``hold`` (the right sole's
    (x, y, heading) on the left's floor), after :meth:`Body.update`; none for None."""
    if hold is None:
        return [], []
    target = hold if anchor == "left" else planar_inverse(hold)
    place, J = body.other_place(anchor)
    err = target - place
    err[2] = np.arctan2(np.sin(err[2]), np.cos(err[2]))
    return [J], [err]


def lean(body: Body, angles: np.ndarray, side: str, *, weights: np.ndarray,
         free: np.ndarray, lower: np.ndarray, upper: np.ndarray, tol: float = 0.001,
         hold=None) -> tuple[np.ndarray, float]:
    """(``angles`` with the centre of mass over the centre of ``side``'s sole and both
    soles flat on the floor, the distance [m] left to that centre): the transient pose
    before the other foot lifts (paper 002, section 2.3: LeftLeaning and RightLeaning
    are "obtained by transferring weight from the center to the left [right] leg"), here
    of the pose at hand rather than of one stored pose."""
    q = angles.copy()
    w_inv = 1.0 / weights[free]
    centre = body.rects[side].mean(axis=0)
    dist = np.inf
    for _ in range(ITERATIONS):
        body.update(q)
        c, Jc = body.com_in_sole(side)
        flat, Jf = body.other_sole(side)
        d = centre - c[:2]
        dist = float(np.hypot(*d))
        Jh, eh = hold_rows(body, side, hold)
        if dist < tol and np.abs(flat).max() < FLAT_TOL and \
                all(np.abs(e).max() < HOLD_TOL for e in eh):
            break
        q = _step(q, [Jc[:2], Jf] + Jh, [d, -flat] + eh, free, w_inv, lower, upper)
    return q, dist


def setup(robot, joint_names, limits, guard_margin: float = 0.0):
    """(the :class:`Body`, the joint weights W, which joints the correction may move,
    their lower and upper bounds) for ``robot``'s balance over a trajectory's joints."""
    from ..adapt.guard import guard_bounds

    body = Body(robot)
    n = len(body.names)
    if all(j in limits.joint_names for j in body.names):
        lower, upper = guard_bounds(limits.select(list(body.names)), guard_margin)
    else:
        lower, upper = np.full(n, -np.inf), np.full(n, np.inf)
    bal = robot.retarget["balance"]
    legs = {j for side in ("left", "right") for j in robot.retarget["legs"][side]["joints"]}
    weights = np.array([bal["weights"]["legs"] if j in legs else bal["weights"]["other"]
                        for j in body.names])
    free = np.array([j in joint_names and j not in robot.retarget.get("tied", {})
                     and j not in robot.retarget.get("zero", {}).get("joints", ())
                     for j in body.names])
    return body, weights, free, lower, upper


def _missed(body: Body, q: np.ndarray, support: str, hold) -> float:
    """How far [m] (the heading's error counted 0.1 m a radian) the other sole is from
    its held place at ``q``."""
    body.update(q)
    (_, e), = zip(*hold_rows(body, anchor_of(support), hold))
    return float(max(np.hypot(e[0], e[1]), 0.1 * abs(e[2])))


def _holds(body: Body, res: np.ndarray, supports: np.ndarray, release: int,
           stance: np.ndarray | None = None) -> np.ndarray:
    """Per frame (T, 3), the right sole's placement on the left's floor to hold (NaN: none):
    over each run of double support, where the feet came down (the placement of the
    run's first pose in ``res``; ``stance`` for a run at either end, when given); a frame
    on one leg within ``release`` frames of such a run, that placement blended into its
    own (the nearer run's, between two)."""
    T = len(res)
    own = np.empty((T, 3))
    for t in range(T):
        body.update(res[t])
        own[t] = placement(body)
    out = np.full((T, 3), np.nan)
    both = supports == sp.BOTH
    for a, b in runs(both):
        place = own[a]  # where the foot came down
        if stance is not None and (a == 0 or b == T):  # from home, or back to it
            place = stance
        out[a:b] = place
        for d in range(1, release + 1):
            for t in (a - d, b - 1 + d):
                if 0 <= t < T and not both[t] and not np.isfinite(out[t, 0]):
                    out[t] = blend_places(place, own[t], d / (release + 1.0))
    return out


def _land(body: Body, robot, res, inp, after, supports, frames: int, target, solve, lower,
          upper) -> None:
    """Lead each landing leg into the pose it lands in, and each lifting leg out of the
    one it stood in, in ``res`` (T, n) in place: over the ``frames`` frames on one leg
    before a run of double support (after one), that leg's correction eased
    (smoothstep) into (out of) the one of the run's first (last) frame, each frame then
    balanced again from there (``solve``, the start inside [``lower``, ``upper``]); a
    frame that then keeps less margin than before (``after``) is left as it was. A sole
    is put flat on the floor from the first frame the support detector counts it down,
    which is within 35 mm of the other foot's height, heel or toe: on cmu_135_02, whose
    lunges land on the toes, NAO's copy of the foot was 90-120 mm over the floor and
    tilted 60 deg one frame before, its hip pitch moved 50-57 deg in that frame, and the
    spline the timing plays through the frames rang up to 17 mm into the floor there."""
    if frames < 1:
        return
    both = supports == sp.BOTH
    T = len(res)
    double = runs(both)
    edges = [(a, -1) for a, _ in double if a > 0]          # landings: the run's first frame
    edges += [(b - 1, 1) for _, b in double if b < T]      # lifts: its last
    legs = {side: leg_joints(robot, body, (side,)) for side in SIDES}
    for edge, way in edges:
        # the leg that lands (lifts): not the one the frame next to the run stands on
        leg = legs["right" if supports[edge + way] == sp.LEFT else "left"]
        down = res[edge, leg] - inp[edge, leg]
        span = []
        t = edge + way
        while len(span) < frames and 0 < t < T - 1 and not both[t]:
            span.append(t)
            t += way
        for d, t in enumerate(span):
            x = 1.0 - (d + 1.0) / (len(span) + 1.0)
            w = x * x * (3.0 - 2.0 * x)
            kept = res[t].copy(), after[t]
            start = res[t].copy()
            start[leg] += w * (down - (res[t, leg] - inp[t, leg]))
            solve(t, np.clip(start, lower, upper))
            if after[t] < min(kept[1], target) - 1e-4:
                res[t], after[t] = kept


def balance(traj: JointTrajectory, robot, supports: np.ndarray, limits, *,
            margin_m: float = MARGIN, guard_margin: float = 0.0, hold_feet: bool = True,
            home: np.ndarray | None = None, land_s: float | None = None
            ) -> tuple[JointTrajectory, dict]:
    """``traj`` (NAO's joints) balanced frame by frame over ``supports`` (T,) (BOTH, LEFT,
    RIGHT: :mod:`.support`, one a frame), the corrections then smoothed over
    :data:`SMOOTH_S` and applied again; returns it and a report (frames changed, the
    largest change per joint, margins before and after). The joints stay
    ``guard_margin`` [rad] inside their ranges, as the guard keeps them. ``hold_feet``:
    in double support neither sole slides (the module's docstring); ``home`` (the
    trajectory's joints, or None): the double support at either end stands as it does;
    ``land_s`` [s] (default :data:`LAND_S`, 0 off): a landing (lifting) leg is led into
    (out of) the pose it stands in over this much (:func:`_land`)."""
    from ..errors import ConfigError, DataError

    if len(supports) != traj.n_frames:
        raise DataError(f"{len(supports)} support labels for {traj.n_frames} frames")
    body, weights, free, lower, upper = setup(robot, traj.joint_names, limits, guard_margin)
    land_s = LAND_S if land_s is None else float(land_s)
    if not 0.0 <= land_s < np.inf:
        raise ConfigError(f"[balance] land_ms must be 0 (off) or a positive duration, not "
                          f"{1e3 * land_s!r} ms")
    col = {n: i for i, n in enumerate(traj.joint_names)}
    out = traj.positions.copy()
    before, after = np.empty(traj.n_frames), np.empty(traj.n_frames)
    effective = sp.held(supports)
    inp = body.angles_of(traj)
    res = inp.copy()

    target = margin_m + BETWEEN

    holds = np.full((traj.n_frames, 3), np.nan)

    def solve(t, start):
        s = sp.NAMES[int(effective[t])]
        down = bool(supports[t] == sp.BOTH)
        h = holds[t] if np.isfinite(holds[t, 0]) else None
        q, m = correct_pose(body, start, s, weights=weights, free=free, lower=lower,
                            upper=upper, margin_m=target, other_down=down, hold=h)
        if m < target - 1e-4 and t > 0:  # not reached: from the previous frame's pose
            q2, m2 = correct_pose(body, np.where(free, res[t - 1], start), s,
                                  weights=weights, free=free, lower=lower, upper=upper,
                                  margin_m=target, other_down=down, hold=h)
            if m2 > m:
                q, m = q2, m2
        if m < target - 1e-4 and not np.array_equal(start, inp[t]):  # or from its own
            q3, m3 = correct_pose(body, inp[t], s, weights=weights, free=free, lower=lower,
                                  upper=upper, margin_m=target, other_down=down, hold=h)
            if m3 > m:
                q, m = q3, m3
        if h is not None and (m < target - 1e-4 or _missed(body, q, s, h) > HOLD_GIVE):
            # the feet's hold before the knees' reach (a foot sliding tips the robot; a
            # knee past its reach strains): again without the knees' bands
            q4, m4 = correct_pose(body, start, s, weights=weights, free=free, lower=lower,
                                  upper=upper, margin_m=target, other_down=down, hold=h,
                                  knees=False)
            if m4 >= target - 1e-4 and _missed(body, q4, s, h) <= HOLD_GIVE:
                res[t], after[t] = q4, m4
                return
            # the person's motion cannot be followed with that foot held: let it slide
            holds[t] = np.nan
            solve(t, start)
            return
        res[t], after[t] = q, m

    for t in range(traj.n_frames):
        body.update(inp[t])
        before[t] = body.com_margin(sp.NAMES[int(effective[t])])
        if effective[t] != sp.BOTH:  # single support first
            solve(t, inp[t])
    # double support: the correction moves linearly between those of the single-support
    # frames around (the weight shifts across the phase, not in one frame), then each
    # frame is corrected from there as far as the hull of both soles requires
    for a, b in runs(effective == sp.BOTH):
        da = res[a - 1] - inp[a - 1] if a > 0 else None
        db = res[b] - inp[b] if b < traj.n_frames else None
        da = db if da is None else da
        db = da if db is None else db
        for t in range(a, b):
            u = (t - a + 1) / (b - a + 1)
            delta = (1 - u) * da + u * db if da is not None else 0.0
            if t == a and a > 0:  # the foot coming down: on from the frame before
                solve(t, np.clip(res[a - 1] + inp[a] - inp[a - 1], lower, upper))
            else:
                solve(t, np.clip(inp[t] + delta, lower, upper))
    # neighbouring frames can land on different corrections (the steps are linearised):
    # the corrections averaged over SMOOTH_S within each run of one support, then every
    # frame corrected again from there (only as far as it still needs)
    # both feet down: neither slides. The soles' placement held from where they came down
    # over each run of double support, and blended into the lifted foot's own over
    # RELEASE_S either side
    if hold_feet:
        stance = None
        if home is not None:  # the robot stands as at home until its first step
            body.update(body_angles(body, traj.joint_names, home))
            stance = placement(body)
        holds[:] = _holds(body, res, supports, int(round(RELEASE_S * traj.rate)), stance)
    w = max(1, int(round(SMOOTH_S * traj.rate)))
    if w > 1 or hold_feet:
        from scipy.ndimage import uniform_filter1d

        cuts = np.flatnonzero(np.diff(np.r_[-1, effective, -1]) != 0)
        smooth = res - inp
        for a, b in zip(cuts[:-1], cuts[1:]):
            if b - a >= 3:
                smooth[a:b] = uniform_filter1d(smooth[a:b], size=min(w, b - a), axis=0,
                                               mode="nearest")
        guide = inp + smooth
        for t in range(traj.n_frames):
            if t > 0 and (supports[t] != supports[t - 1] or (
                    hold_feet and np.isfinite(holds[t, 0]) and np.isfinite(holds[t - 1, 0]))):
                # a foot held in place, coming down or lifting: on from the previous
                # frame's pose (which holds it) by the person's motion since and the
                # correction's. Across a double support the correction carries the
                # weight from one leg to the other: with the person's motion alone the
                # weight stayed behind, and the frame that lifts a foot moved it at once
                # (pycgm_Movement_trial: a hip roll 18 deg in one frame)
                solve(t, np.clip(res[t - 1] + guide[t] - guide[t - 1], lower, upper))
            else:
                solve(t, np.clip(guide[t], lower, upper))
    if land_s > 0:
        _land(body, robot, res, inp, after, supports, int(round(land_s * traj.rate)),
              target, solve, lower, upper)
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


def _between(body, a, b, support: str, margin_m: float, step_deg: float, kw,
             hold=None) -> list:
    """Balanced poses between ``a`` and ``b`` (without either), one per ``step_deg`` of
    the joint that moves most: the straight line between them, each pose corrected over
    ``support`` (both feet flat for ``"both"``)."""
    n = max(2, int(np.ceil(np.degrees(np.abs(b - a).max()) / step_deg)) + 1)
    out = []
    for u in np.linspace(0.0, 1.0, n)[1:-1]:
        q, _ = correct_pose(body, (1 - u) * a + u * b, support, margin_m=margin_m,
                            hold=hold if support == "both" else None, **kw)
        out.append(q)
    return out


def approach(traj: JointTrajectory, robot, supports: np.ndarray, limits, home: np.ndarray,
             *, margin_m: float = MARGIN, guard_margin: float = 0.0,
             step_deg: float = STEP_DEG) -> tuple[np.ndarray, np.ndarray]:
    """The balanced moves from ``home`` (J,) to the first frame of ``traj`` and from its
    last frame back home, as poses sampled every ``step_deg`` of the joint that moves
    most, with the support each stands on: ``(into (K, J), its supports (K,), out_of
    (L, J), its supports (L,))`` in ``traj``'s joint order, without home or the frames
    themselves. Every pose keeps the centre of mass ``margin_m`` inside the support:
    both feet flat on the floor while the weight moves; where the frame stands on one
    leg, first home leaning on that leg (:func:`lean`, paper 002's transient pose)
    with both feet where home has them, then the other foot lifting, clear of the floor,
    as the body moves into the frame. The frames that stand on both feet at either end
    stand as home does (:func:`balance`'s ``home``): no foot slides on the way."""
    body, weights, free, lower, upper = setup(robot, traj.joint_names, limits, guard_margin)
    angles = body.angles_of(traj)
    col = np.array([body.names.index(j) if j in body.names else -1 for j in traj.joint_names])
    h = body_angles(body, traj.joint_names, home)
    kw = dict(weights=weights, free=free, lower=lower, upper=upper)
    body.update(h)
    stance = placement(body)  # the frames at either end stand as home does

    def segment(a, b, support):
        return _between(body, a, b, support, margin_m, step_deg, kw, stance)

    def path(frame, s):
        """(poses, their supports) from home to ``frame``, without either."""
        if s == sp.BOTH:
            poses = segment(h, frame, "both")
            return poses, [sp.BOTH] * len(poses)
        name = sp.NAMES[int(s)]
        # home leaning on that leg (paper 002's LeftLeaning / RightLeaning), both feet
        # where home has them; then the other foot lifts and the body moves into the frame
        leaning, _ = lean(body, h, name, hold=stance, **kw)
        down = segment(h, leaning, "both") + [leaning]
        up = segment(leaning, frame, name)
        return down + up, [sp.BOTH] * len(down) + [int(s)] * len(up)

    def as_rows(poses, frame):
        res = np.tile(traj.positions[frame], (len(poses), 1))
        for r, q in zip(res, poses):
            r[col >= 0] = q[col[col >= 0]]
        return res

    (p_in, s_in), (p_out, s_out) = path(angles[0], supports[0]), path(angles[-1], supports[-1])
    return (as_rows(p_in, 0), np.array(s_in, dtype=np.int8),
            as_rows(p_out[::-1], -1), np.array(s_out[::-1], dtype=np.int8))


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


def exported_margins(traj: JointTrajectory, robot, holdable=None) -> dict:
    """The margins [mm] on the samples of a trajectory with support flags, in the soles'
    polygon: of the centre of mass (min, 5th percentile, the share of samples at least
    :data:`MARGIN` (10 mm) inside) and of the ZMP (:mod:`.zmp`: min, 5th percentile, the
    share inside). ``holdable``: the two margins (T,) [m] in the part of the soles the
    ankles can hold the body over, the angular momenta and the placements
    (:func:`.zmp.slow_down` computes them on its result): the margins' least,
    ``holdable_min`` and ``holdable_zmp_min``."""
    from .zmp import zmp_margins

    body = Body(robot)
    if holdable is not None:  # slow_down's (margins, margins, momenta, placements)
        _, _, angular, placed = holdable
    else:  # once, for the margins and the feet
        angular, placed = None, body.placements(body.angles_of(traj))
    supports = support_of(traj)
    m, z = zmp_margins(traj, robot, supports, body, soles=True, angular=angular,
                       placed=placed)
    out = {"min": 1e3 * float(m.min()), "p5": 1e3 * float(np.percentile(m, 5)),
           "share_at_10mm": float(np.mean(m >= MARGIN - 1e-9)),
           "zmp_min": 1e3 * float(z.min()), "zmp_p5": 1e3 * float(np.percentile(z, 5)),
           "zmp_share_inside": float(np.mean(z >= 0.0))}
    if holdable is not None:
        out["holdable_min"] = 1e3 * float(holdable[0].min())
        out["holdable_zmp_min"] = 1e3 * float(holdable[1].min())
    # how far the other sole's lowest corner goes into the floor (the spline through the
    # frames can ring below it where a foot lands: NAO is pushed up on that side)
    from .path import lowest_corner

    low = lowest_corner(body, placed, supports)
    out["foot_into_floor_max"] = 1e3 * float(max(-low.min(), 0.0))
    out["foot_into_floor_share_1mm"] = float(np.mean(low < -0.001))
    return out

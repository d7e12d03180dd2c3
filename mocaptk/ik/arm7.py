"""Frame-chain analytic IK for 7-DoF arms (SPEC section 3, paper 001 eq. 4-23).

The arm's joints come as shoulder (3), elbow (1), forearm rotation (1), wrist (2). The
robot model, not the printed equations, gives every axis and sign: with all joints at
zero, joint k turns about the unit axis ``w_k`` (root axes), and the chain's rotation is
the product of exponentials ``R1(q1) ... R7(q7)``. Four link-fixed directions carry the
human segments (root axes, zero pose):

* upper arm: the shoulder's third axis, pointing from shoulder to elbow;
* forearm: the forearm-rotation axis, pointing from elbow to wrist;
* wrist bar: ``bar.sign`` times the first wrist axis (``retarget.toml``);
* hand: from the wrist centre to the hand frame named in ``retarget.toml``, or that
  frame's own axis ``hand_axis`` (iCub: its x axis, along the fingers; the frame's origin
  sits 16 mm off that line, 14 degrees seen from the wrist).

Angles follow in turn, each a Paden-Kahan subproblem, rotating the frame after each:
elbow from the angle between upper arm and forearm; the upper-arm frame from both
vectors, then shoulder angles 1-2 (subproblem 2 on the upper-arm axis) and 3
(subproblem 1); forearm rotation from the wrist bar (subproblem 1); the two wrist angles
from the hand vector (subproblem 2). Each subproblem 2 has two solutions: off-line, the
sequence of branches with the least range violation plus joint jumps over the whole
recording is kept (:mod:`.branch`); causal solving keeps, frame by frame, the one inside
(or least outside) the joint ranges. A frame that changes branch is flagged ``branch``.

Singular poses: a straight arm leaves the humeral rotation undefined, an upper arm along
the first shoulder axis leaves that angle undefined, a hand along the first wrist axis the
same for that angle. Such frames take the angle interpolated from the neighbouring
well-defined frames (continuity), the rest of the chain follows exactly from it, and the
frames are flagged.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import MocaptkError
from .branch import JUMP_DEG, choose, take
from .kernels import link_angles
from .subproblems import cross, dot, norm, rotate, sub1, sub2, sub_angle, unit, wrap_near

SINGULAR_DEG = 8.0  # below this angle a direction counts as aligned with an axis
BLEND_DEG = 12.0    # off-line, below this angle an ill-defined angle fades to its neighbours'
                    # (to the singular threshold, where it is theirs alone)


@dataclass(frozen=True)
class ArmChain:
    """A 7-DoF arm's zero-pose geometry, root axes.

    Attributes:
        joints: 7 joint names, shoulder to wrist.
        axes: Shape (7, 3), unit joint axes with every joint at zero.
        upper, fore, bar, hand: Link-fixed unit directions at zero, shape (3,).
        lower, upper_limit: Position limits, [rad], shape (7,).
        thorax_to_root: 3x3, columns the thorax axes (left, back, up) in root axes.
        lengths: Upper-arm, forearm and hand lengths of the robot, [m].
    """

    joints: tuple[str, ...]
    axes: np.ndarray
    upper: np.ndarray
    fore: np.ndarray
    bar: np.ndarray
    hand: np.ndarray
    lower: np.ndarray
    upper_limit: np.ndarray
    thorax_to_root: np.ndarray
    lengths: tuple[float, float, float]


def _meet(points: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Least-squares point nearest to lines ``points + t dirs``."""
    A, b = np.zeros((3, 3)), np.zeros(3)
    for p, d in zip(points, dirs):
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    return np.linalg.lstsq(A, b, rcond=None)[0]


_AXIS = {"x": 0, "y": 1, "z": 2}


def signed_axis(text: str, where: str) -> np.ndarray:
    """The unit vector of ``"+x"``, ``"-y"``, ``"z"``, ..."""
    s = str(text).strip().lower()
    if len(s) not in (1, 2) or s[-1] not in _AXIS or (len(s) == 2 and s[0] not in "+-"):
        raise MocaptkError(f"{where}: must be one of +x, -x, +y, -y, +z, -z, not {text!r}")
    return np.eye(3)[_AXIS[s[-1]]] * (-1.0 if s[0] == "-" else 1.0)


def axes_matrix(spec: dict, where: str) -> np.ndarray:
    """Columns from ``{x = "-y", y = "+x", z = "+z"}``: each human axis in robot axes."""
    M = np.zeros((3, 3))
    for col, key in enumerate("xyz"):
        s = str(spec.get(key, "")).strip().lower()
        if len(s) not in (1, 2) or s[-1] not in _AXIS or (len(s) == 2 and s[0] not in "+-"):
            raise MocaptkError(f"{where}: {key} must be one of +x, -x, +y, -y, +z, -z")
        M[_AXIS[s[-1]], col] = -1.0 if s[0] == "-" else 1.0
    if abs(np.linalg.det(M) - 1.0) > 1e-9:
        raise MocaptkError(f"{where}: the axes {spec} do not form a right-handed frame")
    return M


def arm_chain(robot, side: str, *, limits=None) -> ArmChain:
    """The :class:`ArmChain` of ``robot``'s ``"left"`` or ``"right"`` arm (retarget.toml),
    with the position limits of ``limits`` (default: the robot's). The geometry is
    computed once per robot."""
    key = ("arm_chain", side)
    cache = getattr(robot, "cache", None)
    chain = cache.get(key) if cache is not None else None
    if chain is None:
        chain = _arm_chain(robot, side)
        if cache is not None:
            cache[key] = chain
    lim = limits if limits is not None else robot.limits(joints=chain.joints)
    if lim.joint_names != chain.joints:
        lim = lim.select(chain.joints)
    return dataclasses.replace(chain, lower=lim.lower.copy(), upper_limit=lim.upper.copy())


def _arm_chain(robot, side: str) -> ArmChain:
    import pinocchio as pin

    from ..robot.model import joint_axis

    arms = robot.retarget.get("arms", {})
    if side not in arms:
        raise MocaptkError(f"robot {robot.name!r} has no {side} arm in its retarget map; "
                           f"arms: {', '.join(arms) or 'none'}")
    spec = arms[side]
    joints = tuple(spec["joints"])
    if len(joints) != 7:
        raise MocaptkError(f"robot {robot.name!r} {side} arm: the analytic solver needs 7 "
                           f"joints, the retarget map lists {len(joints)}")
    m = robot.pin_model
    d = m.createData()
    pin.framesForwardKinematics(m, d, pin.neutral(m))
    axes, origins = [], []
    for j in joints:
        jid = m.getJointId(j)
        if jid >= m.njoints:
            raise MocaptkError(f"robot {robot.name!r} has no joint {j!r}")
        axes.append(joint_axis(m, d, jid))
        origins.append(d.oMi[jid].translation.copy())
    axes, origins = np.array(axes), np.array(origins)
    S = _meet(origins[:3], axes[:3])
    W = _meet(origins[4:], axes[4:])
    # elbow: the point on the elbow axis nearest the upper-arm axis
    E = _meet(np.array([origins[3], S]), np.array([axes[3], axes[2]]))
    hand_frame = spec.get("hand")
    if not hand_frame or not m.existFrame(hand_frame):
        raise MocaptkError(f"robot {robot.name!r} {side} arm: hand frame {hand_frame!r} is "
                           "not in the model")
    H = d.oMf[m.getFrameId(hand_frame)].translation
    hand = unit(H - W)
    if spec.get("hand_axis"):  # the hand frame's own long axis, not the line to its origin
        hand = d.oMf[m.getFrameId(hand_frame)].rotation @ signed_axis(
            spec["hand_axis"], f"robot {robot.name!r} {side} arm hand_axis")
    up = axes[2] * np.sign(dot(axes[2], E - S) or 1.0)
    fo = axes[4] * np.sign(dot(axes[4], W - E) or 1.0)
    bar_spec = spec.get("bar", {})
    bar = axes[joints.index(bar_spec.get("axis", joints[5]))] * float(bar_spec.get("sign", 1))
    lim = robot.limits(joints=joints)
    R_tr = axes_matrix(robot.retarget.get("thorax", {}).get("axes", {}),
                       f"robot {robot.name!r} retarget.toml [thorax] axes")
    return ArmChain(joints, axes, up, fo, bar, hand, lim.lower.copy(),
                    lim.upper.copy(), R_tr,
                    (float(np.linalg.norm(E - S)), float(np.linalg.norm(W - E)),
                     float(np.linalg.norm(H - W))))


PATTERN_MIN_DEG = 10.0  # smallest angle between the axes the analytic chain pairs up


def pattern_problems(chain: ArmChain) -> list[str]:
    """Why the analytic chain does not fit this arm (empty when it does): consecutive
    shoulder axes and the two wrist axes must not be parallel, the wrist bar must not lie
    along the forearm-rotation axis, nor the hand vector along the last wrist axis."""
    w = chain.axes
    pairs = [("shoulder axes 1 and 2", w[0], w[1]), ("shoulder axes 2 and 3", w[1], w[2]),
             ("wrist bar and forearm axis", chain.bar, w[4]),
             ("wrist axes 1 and 2", w[5], w[6]), ("hand vector and last wrist axis",
                                                  chain.hand, w[6])]
    out = []
    for what, a, b in pairs:
        angle = np.degrees(np.arccos(min(1.0, abs(float(a @ b)))))
        if angle < PATTERN_MIN_DEG:
            out.append(f"{what} are {angle:.1f} degrees apart")
    return out


def _violation(q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Sum over the last axis of the distance outside [lo, hi], plus a small pull to the
    middle so that ties go to the solution nearer the range centre."""
    out = np.clip(lo - q, 0, None) + np.clip(q - hi, 0, None)
    mid = np.abs(q - 0.5 * (lo + hi)) / np.maximum(hi - lo, 1e-9)
    return out.sum(-1) + 1e-3 * mid.sum(-1)


def _fill(angle: np.ndarray, bad: np.ndarray, centre: float, *, causal: bool = False,
          prev: float | None = None, default: float | None = None) -> np.ndarray:
    """Angles at ``bad`` frames from the well-defined ones: interpolated (on the unwrapped
    angle) between the neighbours, or with ``causal`` held from the last good frame
    (``prev``, the frame before this block, where there is none); then brought back
    within pi of ``centre`` (the middle of the joint's range). Where nothing is known,
    ``default`` (the robot's neutral angle; ``centre`` when not given)."""
    default = centre if default is None else default
    if not bad.any():
        return angle
    good = ~bad & np.isfinite(angle)
    out = angle.copy()
    if causal:
        idx = np.where(good, np.arange(angle.size), -1)
        last = np.maximum.accumulate(idx)
        held = np.where(last >= 0, angle[np.maximum(last, 0)],
                        prev if prev is not None and np.isfinite(prev) else default)
        out[bad] = wrap_near(held[bad], centre)
        return out
    if not good.any():
        return np.where(bad, wrap_near(default, centre), angle)
    idx = np.arange(angle.size)
    un = np.unwrap(angle[good])
    out[bad] = wrap_near(np.interp(idx[bad], idx[good], un), centre)
    return out


def soft_fill(angle: np.ndarray, cond: np.ndarray, s_lo: float, s_hi: float, centre: float,
               default: float) -> tuple[np.ndarray, np.ndarray]:
    """Off-line: (angle, weak frames) with the angle blended, as its conditioning ``cond``
    falls from ``s_hi`` to ``s_lo``, into the one interpolated from the well-conditioned
    frames (``cond >= s_hi``; ``default`` where there are none). Below ``s_lo`` the
    angle is all interpolated, as :func:`_fill` does; in between, noise that the
    ill-conditioning amplifies is faded out instead of switched off at a threshold."""
    x = np.clip((np.nan_to_num(cond, nan=0.0) - s_lo) / (s_hi - s_lo), 0.0, 1.0)
    wgt = x * x * (3.0 - 2.0 * x)
    wgt[~np.isfinite(angle)] = 0.0
    weak = wgt < 1.0
    if not weak.any():
        return angle, weak
    base = _fill(angle, weak, centre, default=default)
    d = (np.nan_to_num(angle - base) + np.pi) % (2 * np.pi) - np.pi
    return wrap_near(base + wgt * d, centre), weak


def _perp(w: np.ndarray) -> np.ndarray:
    a = np.eye(3)[np.argmin(np.abs(w))]
    return unit(np.cross(w, a))


def _triad(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation frames (T, 3, 3) with columns a, n, a x n, n = unit(a x b)."""
    n = unit(np.cross(a, b))
    return np.stack([a, n, np.cross(a, n)], axis=-1)


def solve_arm(chain: ArmChain, upper, fore, bar, hand, *, singular_deg: float = SINGULAR_DEG,
              causal: bool = False, prev: np.ndarray | None = None):
    """Joint angles (T, 7) from segment directions (T, 3) in the thorax frame.

    ``causal=True`` (streaming): an angle undefined in a singular frame is held from the
    last well-defined frame (``prev``: the angles of the frame before this block) instead
    of interpolated between its neighbours.

    Returns:
        (q, flags): q in radians (NaN where a direction is missing), flags a dict of
        (T,) bool: ``singular`` (any angle filled for continuity), ``straight_arm``,
        ``shoulder_singular``, ``wrist_singular``, ``branch`` (a subproblem changed
        solution since the previous frame), ``input_jump`` (a segment direction turned
        by more than 30 degrees since the previous frame).
    """
    R = chain.thorax_to_root
    u, f, b, h = (unit(np.asarray(v, dtype=float) @ R.T) for v in (upper, fore, bar, hand))
    w = chain.axes
    lo, hi = chain.lower, chain.upper_limit
    mid = 0.5 * (lo + hi)
    T = u.shape[0]
    s_thr = np.sin(np.radians(singular_deg))
    valid = np.isfinite(u).all(1) & np.isfinite(f).all(1)

    s_hi = np.sin(np.radians(max(BLEND_DEG, singular_deg)))
    # an angle no frame defines takes the robot's neutral: 0, or the nearest end of the
    # range (not the range's middle: a hanging arm is iCub's zero pose)
    neutral = np.clip(0.0, lo, hi)

    def fill(a, cond, k, missing):
        """(the angle with its ill-defined frames filled, the frames filled)."""
        if causal:
            bad = cond < s_thr
            return _fill(a, bad | missing, mid[k], causal=True, default=neutral[k],
                         prev=None if prev is None else float(prev[k])), bad
        return soft_fill(np.where(missing, np.nan, a), np.where(missing, np.nan, cond),
                          s_thr, s_hi, mid[k], neutral[k])

    # elbow: the angle between upper arm and forearm (two solutions, +-; the one in
    # or nearer the elbow's range)
    q4s = wrap_near(sub_angle(w[3], chain.upper, chain.fore, dot(u, f)), mid[3])
    q4, b_elbow = _select(q4s[:, :1], q4s[:, 1:], lo[3:4], hi[3:4], causal)
    q4 = q4[:, 0]
    c_elbow = norm(np.cross(u, f))
    straight = c_elbow < s_thr
    # the upper-arm frame from both segments, then shoulder 1-2 from its long axis
    f0 = rotate(w[3], q4, np.broadcast_to(chain.fore, (T, 3)))
    Rua = _triad(u, f) @ np.swapaxes(_triad(np.broadcast_to(chain.upper, (T, 3)), f0), 1, 2)
    a3 = np.einsum("tij,j->ti", Rua, w[2])
    q1s, q2s, _ = sub2(w[0], w[1], np.broadcast_to(w[2], (T, 3)), a3)
    v = _perp(w[2])
    target = np.einsum("tij,j->ti", Rua, v)
    cands = []
    for j in range(2):
        q1, q2 = q1s[:, j], q2s[:, j]
        back = rotate(w[1], -q2, rotate(w[0], -q1, target))
        q3, _ = sub1(w[2], np.broadcast_to(v, (T, 3)), back)
        cands.append(wrap_near(np.stack([q1, q2, q3], 1), mid[:3]))
    q4c = np.clip(q4, lo[3], hi[3])

    def reach_shoulder(c):  # upper arm and forearm of the clamped shoulder and elbow
        return np.nan_to_num(link_angles(w, np.column_stack([c, q4c]),
                                         [(chain.upper, 3), (chain.fore, 4)], [u, f]),
                             nan=0.0).sum(1)

    q = np.full((T, 7), np.nan)
    q[:, :3], b_shoulder = _select(cands[0], cands[1], lo[:3], hi[:3], causal,
                                   reach_shoulder)
    q[:, 3] = q4

    # straight arm: humeral rotation from the neighbours (off-line: faded into them as
    # the elbow straightens), shoulder 1-2 from the upper arm
    weak_e = straight
    if (c_elbow < s_hi).any():
        q[:, 2], weak_e = fill(q[:, 2], c_elbow, 2, ~valid)
    if weak_e.any():
        p = rotate(w[2], q[:, 2], np.broadcast_to(chain.upper, (T, 3)))
        q1s, q2s, _ = sub2(w[0], w[1], p, u)
        q12, b12 = _pick(q1s, q2s, lo[:2], hi[:2], mid[:2], causal)
        q[weak_e, :2] = q12[weak_e]
        b_shoulder = np.where(weak_e, 2 + b12, b_shoulder)

    # shoulder singular: the upper-arm axis along the first shoulder axis
    a3 = rotate(w[0], q[:, 0], rotate(w[1], q[:, 1], np.broadcast_to(w[2], (T, 3))))
    c_sh = norm(cross(w[0], a3))
    sh_sing = c_sh < s_thr
    weak_s = sh_sing
    if (c_sh < s_hi).any():
        q[:, 0], weak_s = fill(q[:, 0], c_sh, 0, ~valid)
    if weak_s.any():
        q[weak_s] = _shoulder_given_q1(chain, q, u, f, weak_e)[weak_s]

    # forearm rotation from the wrist bar
    fr = _back(w, q, 4, b)
    q5, c5 = sub1(w[4], np.broadcast_to(chain.bar, (T, 3)), fr)
    bar_sing = c5 < s_thr
    q5 = wrap_near(q5, mid[4])
    weak_b = bar_sing | ~np.isfinite(q5)
    if weak_b.any() or (c5 < s_hi).any():
        q5, weak_b = fill(q5, c5, 4, ~np.isfinite(q5))
    q[:, 4] = q5

    # wrist from the hand vector
    hr = _back(w, q, 5, h)
    q6s, q7s, c6 = sub2(w[5], w[6], np.broadcast_to(chain.hand, (T, 3)), hr)
    def reach_wrist(c):  # the hand, after the arm's own angles, of the clamped wrist
        return np.nan_to_num(link_angles(w[5:], c, [(chain.hand, 2)], [hr])[:, 0], nan=0.0)

    q[:, 5:7], b_wrist = _pick(q6s, q7s, lo[5:], hi[5:], mid[5:], causal, reach_wrist)
    wr_sing = c6 < s_thr
    weak_w = wr_sing
    if (c6 < s_hi).any():
        q[:, 5], weak_w = fill(q[:, 5], c6, 5, ~np.isfinite(q[:, 5]))
    if weak_w.any():
        back6 = rotate(w[5], -q[:, 5], hr)
        q7, _ = sub1(w[6], np.broadcast_to(chain.hand, (T, 3)), back6)
        q[weak_w, 6] = wrap_near(q7, mid[6])[weak_w]

    q[~(valid & np.isfinite(b).all(1) & np.isfinite(h).all(1))] = np.nan
    flags = {"straight_arm": straight & valid, "shoulder_singular": sh_sing & valid,
             "wrist_singular": (wr_sing | bar_sing) & valid}
    flags["singular"] = (flags["straight_arm"] | flags["shoulder_singular"]
                         | flags["wrist_singular"] | ((weak_e | weak_s | weak_b | weak_w) & valid))
    # the input itself turning by more than a branch change's worth in one frame (a
    # marker glitch, or motion too fast for the capture rate): the angles follow it
    turn = np.zeros(T, dtype=bool)
    cos_jump = np.cos(np.radians(JUMP_DEG))
    for v in (u, f, b, h):
        with np.errstate(invalid="ignore"):
            turn[1:] |= np.einsum("ti,ti->t", v[1:], v[:-1]) < cos_jump
    flags["input_jump"] = turn & valid
    ok = np.isfinite(q).all(1)
    changed = np.zeros(T, dtype=bool)
    for branch in (b_elbow, b_shoulder, b_wrist):
        changed[1:] |= branch[1:] != branch[:-1]
    flags["branch"] = changed & ok & np.r_[False, ok[:-1]]
    return q, flags


def _select(c0, c1, lo, hi, causal: bool, reach=None):
    """(chosen (T, k), branch index (T,)) between two candidate solutions (T, k): frame
    by frame the one inside (or least outside) the ranges when ``causal``; otherwise the
    sequence of least cost plus jumps over all frames (:func:`.branch.choose`), the cost
    the range violation plus ``reach(clamped candidate)`` (T,): how far [rad] the pose
    the robot can take, the candidate clamped into its range, is from the human's."""
    v0, v1 = _violation(c0, lo, hi), _violation(c1, lo, hi)
    if causal:
        idx = (v1 < v0).astype(np.int64)
        return np.where(idx[:, None] == 1, c1, c0), idx
    if reach is not None:
        v0 = v0 + reach(np.clip(c0, lo, hi))
        v1 = v1 + reach(np.clip(c1, lo, hi))
    idx = choose(np.stack([c0, c1], 1), np.stack([v0, v1], 1))
    return take(np.stack([c0, c1], 1), idx), idx


def _pick(a1s, a2s, lo, hi, mid, causal: bool = True, reach=None):
    """(the (a1, a2) solution pair, shape (T, 2), branch index (T,)): see :func:`_select`."""
    c0 = wrap_near(np.stack([a1s[:, 0], a2s[:, 0]], 1), mid)
    c1 = wrap_near(np.stack([a1s[:, 1], a2s[:, 1]], 1), mid)
    return _select(c0, c1, lo, hi, causal, reach)


def _back(w, q, n: int, v: np.ndarray) -> np.ndarray:
    """``(R1 ... Rn)^T v``: a root-axes direction in the zero-pose frame of link n."""
    out = v
    for k in range(n):
        out = rotate(w[k], -q[:, k], out)
    return out


def _shoulder_given_q1(chain: ArmChain, q, u, f, straight):
    """Shoulder angles 2-3 (and the elbow kept) when q1 is fixed by continuity."""
    w, T = chain.axes, q.shape[0]
    out = q.copy()
    mid = 0.5 * (chain.lower + chain.upper_limit)
    ub = rotate(w[0], -q[:, 0], u)
    # upper-arm axis direction after q1: from the upper-arm vector and forearm (or q3)
    q3 = q[:, 2]
    p = rotate(w[2], q3, np.broadcast_to(chain.upper, (T, 3)))
    q2, _ = sub1(w[1], p, ub)
    out[:, 1] = wrap_near(q2, mid[1])
    if (~straight).any():
        fb = rotate(w[1], -out[:, 1], rotate(w[0], -q[:, 0], f))
        f0 = rotate(w[3], q[:, 3], np.broadcast_to(chain.fore, (T, 3)))
        q3n, _ = sub1(w[2], f0, fb)
        out[~straight, 2] = wrap_near(q3n, mid[2])[~straight]
    return out

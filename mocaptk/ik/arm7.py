"""Frame-chain analytic IK for 7-DoF arms over a recording (SPEC section 3, paper 001
eq. 4-23).

The arm's joints come as shoulder (3), elbow (1), forearm rotation (1), wrist (2); its
geometry is an :class:`~mocaptk.robot.arm_chain.ArmChain`, and every step is a compiled
kernel of :mod:`.kernels.arm7`. Angles follow in turn, each a Paden-Kahan subproblem:
the elbow, the shoulder (the upper-arm frame from both segments), the forearm rotation
from the wrist bar, the wrist from the hand. Each subproblem 2 has two solutions:
off-line, the sequence of branches with the least range violation plus joint jumps over
the whole recording is kept (:mod:`.branch`), the cost also counting how far the pose
the robot can take (the candidate clamped into its range) is from the human's; causal
solving keeps, frame by frame, the one inside (or least outside) the ranges. A frame that
changes branch is flagged ``branch``.

Singular poses: a straight arm leaves the humeral rotation undefined, an upper arm along
the first shoulder axis leaves that angle undefined, a hand along the first wrist axis the
same for that angle. Off-line, such an angle is faded into the one interpolated from the
neighbouring well-defined frames (:mod:`.fill`); causally it is held from the last frame.
The rest of the chain follows exactly from it, and the frames are flagged.
"""

from __future__ import annotations

import numpy as np

from .branch import JUMP_DEG, choose, range_costs, take
from .fill import soft_fill
from .kernels import arm7 as K
from .kernels.vec import root_units, turned

SINGULAR_DEG = 8.0  # below this angle a direction counts as aligned with an axis
BLEND_DEG = 12.0    # off-line, below this angle an ill-defined angle fades to its neighbours'
                    # (to the singular threshold, where it is theirs alone)


def solve_arm(chain, upper, fore, bar, hand, *, singular_deg: float = SINGULAR_DEG,
              causal: bool = False, prev: np.ndarray | None = None, reach: bool = True):
    """Joint angles (T, 7) from segment directions (T, 3) in the thorax frame.

    ``causal=True`` (streaming): an angle undefined in a singular frame is held from the
    last well-defined frame (``prev``: the angles of the frame before this block) instead
    of interpolated between its neighbours; frame by frame this is what the real-time
    retargeter computes. ``reach=False``: the exact solution even where it lies outside
    the ranges (no nearest pose inside them).

    Returns:
        (q, flags): q in radians (NaN where a direction is missing), flags a dict of
        (T,) bool: ``singular`` (any angle filled for continuity), ``straight_arm``,
        ``shoulder_singular``, ``wrist_singular``, ``out_of_reach`` (no exact solution
        inside the ranges: the nearest pose inside them, :func:`.kernels.arm7.reach`),
        ``branch`` (a subproblem changed solution since the previous frame, or the
        nearest pose out of reach left the one it followed),
        ``input_jump`` (a segment direction turned by more than 30 degrees since the
        previous frame).
    """
    w, L, lim, R = K.consts(chain)
    vecs = [np.ascontiguousarray(v, dtype=np.float64) for v in (upper, fore, bar, hand)]
    s_thr = float(np.sin(np.radians(singular_deg)))
    if causal:
        p = np.full(7, np.nan) if prev is None else np.asarray(prev, dtype=np.float64)
        q, bits, code = K.solve_causal(w, L, lim, R, *vecs, p, prev is not None,
                                       s_thr, reach)
        ok = np.isfinite(q).all(1)
        flags = {"straight_arm": (bits & K.STRAIGHT) > 0,
                 "shoulder_singular": (bits & K.SHOULDER) > 0,
                 "wrist_singular": (bits & (K.WRIST | K.BAR)) > 0,
                 "out_of_reach": (bits & K.REACH) > 0}
        flags["singular"] = (bits & (K.STRAIGHT | K.SHOULDER | K.WRIST | K.BAR)) > 0
        changed = np.r_[False, code[1:] != code[:-1]] | ((bits & K.SWITCH) > 0)
    else:
        q, flags, changed = _solve_offline(w, L, lim, *(root_units(R, v) for v in vecs),
                                           s_thr, np.sin(np.radians(max(BLEND_DEG,
                                                                        singular_deg))),
                                           reach)
        ok = np.isfinite(q).all(1)
    flags["branch"] = changed & ok & np.r_[False, ok[:-1]]
    # the input itself turning by more than a branch change's worth in one frame (a
    # marker glitch, or motion too fast for the capture rate): the angles follow it
    turn = np.zeros(q.shape[0], dtype=bool)
    for v in vecs:
        turned(v, float(np.cos(np.radians(JUMP_DEG))), turn)
    flags["input_jump"] = turn & np.isfinite(vecs[0]).all(1) & np.isfinite(vecs[1]).all(1)
    return q, flags


def _select(c, lim, k0: int, reach=None):
    """(chosen (T, k), branch index (T,)) between two candidate solutions (T, 2, k) of
    the joints from ``k0``: the sequence of least cost plus jumps over all frames
    (:func:`.branch.choose`), the cost the range violation plus ``reach`` (T, 2)."""
    cost = range_costs(c, lim[0], lim[1], k0)
    if reach is not None:
        cost += reach
    idx = choose(c, cost)
    return take(c, idx), idx


def _solve_offline(w, L, lim, U, F, B, H, s_thr, s_hi, reach=True):
    """The off-line chain: (q, flags, branch changed (T,))."""
    T = U.shape[0]
    mid = 0.5 * (lim[0] + lim[1])
    neutral = lim[2]
    valid = np.isfinite(U).all(1) & np.isfinite(F).all(1)

    def fill(a, cond, k, missing):
        """(the angle with its ill-defined frames faded into the neighbours', the frames
        touched)."""
        return soft_fill(np.where(missing, np.nan, a), np.where(missing, np.nan, cond),
                         s_thr, s_hi, mid[k], neutral[k])

    q4s, c_elbow = K.elbow_all(w, L, lim, U, F)
    q4, b_elbow = _select(q4s[:, :, None], lim, 3)
    q4 = np.ascontiguousarray(q4[:, 0])
    straight = c_elbow < s_thr
    cands = K.shoulder_all(w, L, lim, U, F, q4)
    q = np.full((T, 7), np.nan)
    q[:, :3], b_shoulder = _select(cands, lim, 0,
                                   K.shoulder_reach_all(w, L, lim, U, F, q4, cands))
    q[:, 3] = q4

    # straight arm: the humeral rotation from the neighbours (faded into them as the
    # elbow straightens), shoulder 1-2 from the upper arm
    weak_e = straight
    if (c_elbow < s_hi).any():
        q[:, 2], weak_e = fill(q[:, 2], c_elbow, 2, ~valid)
    if weak_e.any():
        c12 = K.shoulder_given_q3_all(w, L, lim, U, np.ascontiguousarray(q[:, 2]))
        q12, b12 = _select(c12, lim, 0)
        q[weak_e, :2] = q12[weak_e]
        b_shoulder = np.where(weak_e, 2 + b12, b_shoulder)

    # the upper-arm axis along the first shoulder axis
    c_sh = K.shoulder_cond_all(w, q)
    sh_sing = c_sh < s_thr
    weak_s = sh_sing
    if (c_sh < s_hi).any():
        q[:, 0], weak_s = fill(q[:, 0], c_sh, 0, ~valid)
    if weak_s.any():
        K.shoulder_given_q1_all(w, L, lim, U, F, q, weak_e, weak_s)

    # forearm rotation from the wrist bar
    q5, c5, H4 = K.forearm_all(w, L, lim, q, B, H)
    bar_sing = c5 < s_thr
    weak_b = bar_sing | ~np.isfinite(q5)
    if weak_b.any() or (c5 < s_hi).any():
        q5, weak_b = fill(q5, c5, 4, ~np.isfinite(q5))
    q[:, 4] = q5

    # wrist from the hand vector
    c67, c6, HR = K.wrist_all(w, L, lim, q, H4)
    q[:, 5:7], b_wrist = _select(c67, lim, 5, K.wrist_reach_all(w, L, lim, HR, c67))
    wr_sing = c6 < s_thr
    weak_w = wr_sing
    if (c6 < s_hi).any():
        q[:, 5], weak_w = fill(q[:, 5], c6, 5, ~np.isfinite(q[:, 5]))
    if weak_w.any():
        q7 = K.wrist_given_q6_all(w, L, lim, HR, np.ascontiguousarray(q[:, 5]))
        q[weak_w, 6] = q7[weak_w]

    q[~(valid & np.isfinite(B).all(1) & np.isfinite(H).all(1))] = np.nan
    # out of reach: the nearest pose inside the ranges
    fit = K.reach_all(w, L, lim, U, F, B, H, q) if reach else np.zeros(T, dtype=np.int64)
    fitted = fit > 0
    flags = {"straight_arm": straight & valid, "shoulder_singular": sh_sing & valid,
             "wrist_singular": (wr_sing | bar_sing) & valid, "out_of_reach": fitted}
    flags["singular"] = (flags["straight_arm"] | flags["shoulder_singular"]
                         | flags["wrist_singular"] | ((weak_e | weak_s | weak_b | weak_w) & valid))
    changed = np.zeros(T, dtype=bool)
    for branch in (b_elbow, b_shoulder, b_wrist):
        changed[1:] |= branch[1:] != branch[:-1]
    changed |= fit == 2  # the fit out of reach left the pose it followed
    return q, flags, changed

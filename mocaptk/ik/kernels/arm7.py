"""The frame-chain IK of a 7-DoF arm (SPEC section 3), one frame at a time, compiled.

Each step is a kernel of its own that takes the angles already found, so the off-line
solver (:func:`mocaptk.ik.arm7.solve_arm`) can replace an ill-defined angle by one
interpolated from the neighbouring frames and go on from it with the same arithmetic,
and :func:`solve_frame` (real time, and off-line ``causal=True``) chains the steps with
the frame-by-frame branch choice and the last frame's angle held where one is undefined.

The chain's constants, all in root axes with every joint at zero (see
:func:`consts`):

* ``w`` (7, 3): the joint axes;
* ``L`` (5, 3): the link-fixed directions upper arm, forearm, wrist bar and hand, and a
  fixed unit vector normal to the third shoulder axis;
* ``lim`` (3, 7): lower and upper position limits, and the neutral angle (0 clamped into
  the range) that an angle no frame defines takes;
* ``R`` (3, 3): the thorax axes in root axes (thorax-frame directions ``v`` are
  ``R v`` in root axes).

Steps, each a Paden-Kahan subproblem: the elbow from the angle between upper arm and
forearm (:func:`elbow`); the upper-arm frame from both, giving shoulder angles 1-2
(subproblem 2 on the upper-arm axis) and 3 (:func:`shoulder`); with the humeral rotation
given (a straight arm), shoulder 1-2 from the upper arm (:func:`shoulder_given_q3`); with
the first shoulder angle given (the upper arm along its axis), the other two
(:func:`shoulder_given_q1`); the forearm rotation from the wrist bar (:func:`forearm`);
the wrist from the hand (:func:`wrist`), or its second angle given the first
(:func:`wrist_given_q6`). Where that exact solution lies outside the ranges, the nearest
pose inside them (:func:`reach`, off-line :func:`reach_all`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .links import fit_links, inside, links_and_axes
from .markers import arm, thorax_axes
from .vec import (
    FAST,
    NAN,
    all_finite,
    angle_between,
    chain_back2,
    chain_link,
    clip,
    cross,
    dot,
    finite,
    held,
    mat_vec,
    mid,
    norm,
    rotate,
    row,
    sub1,
    sub2,
    sub_angle,
    unit,
    violation,
    wrap,
)

# bits of the per-frame flags :func:`solve_frame` returns
STRAIGHT, SHOULDER, WRIST, BAR, REACH, SWITCH = 1, 2, 4, 8, 16, 32
#: Out of reach (:func:`reach`): the fit's pull [1/rad^2] to the exact solution
#: clipped, and the weights of the upper arm's, forearm's, wrist bar's and hand's
#: directions.
REACH_PULL = 0.05
REACH_WEIGHTS = (1.0, 1.0, 0.25, 0.5)
#: ... and how much lower the fit from the exact solution must come than the one
#: continued from the frame before for the arm to leave the pose it follows.
REACH_SWITCH = 0.5
#: ... and, by the clipped solution's worst segment error [deg], how much of the fit is
#: taken: none below the first (a nearly straight arm on iCub's elbow, which does not
#: straighten fully, keeps the clipped pose: the robot's neutral for a person standing),
#: all above the second, smoothly between.
REACH_BLEND_DEG = (8.0, 14.0)


def consts(chain) -> tuple:
    """(w, L, lim, R) of an :class:`~mocaptk.robot.arm_chain.ArmChain`."""
    w = np.ascontiguousarray(chain.axes, dtype=np.float64)
    a = np.eye(3)[np.argmin(np.abs(w[2]))]
    perp = np.cross(w[2], a)
    perp /= np.linalg.norm(perp)
    L = np.ascontiguousarray([chain.upper, chain.fore, chain.bar, chain.hand, perp],
                             dtype=np.float64)
    lo, hi = np.asarray(chain.lower, float), np.asarray(chain.upper_limit, float)
    lim = np.ascontiguousarray([lo, hi, np.clip(0.0, lo, hi)], dtype=np.float64)
    return w, L, lim, np.ascontiguousarray(chain.thorax_to_root, dtype=np.float64)


@njit(cache=True, fastmath=FAST)
def elbow(w, L, lim, u, f):
    """(the two elbow angles, wrapped near the range's middle; conditioning: |u x f|,
    small for a straight arm) from root-axes unit directions ``u``, ``f``."""
    m = mid(lim, 3)
    e0, e1 = sub_angle(row(w, 3), row(L, 0), row(L, 1), dot(u, f))
    return wrap(e0, m), wrap(e1, m), norm(cross(u, f))


@njit(cache=True, fastmath=FAST)
def _triad(a, b):
    n = unit(cross(a, b))
    return a, n, cross(a, n)


@njit(cache=True, fastmath=FAST)
def _apply(A, B, v):
    """``triad(A) triad(B)^T v`` for triads given by their columns."""
    c0, c1, c2 = dot(B[0], v), dot(B[1], v), dot(B[2], v)
    return (A[0][0] * c0 + A[1][0] * c1 + A[2][0] * c2,
            A[0][1] * c0 + A[1][1] * c1 + A[2][1] * c2,
            A[0][2] * c0 + A[1][2] * c1 + A[2][2] * c2)


@njit(cache=True, fastmath=FAST)
def shoulder(w, L, lim, u, f, q4):
    """Both (q1, q2, q3) solutions, wrapped near their ranges' middles, given the elbow
    ``q4``: the upper-arm frame taking the robot's upper arm and forearm onto ``u`` and
    ``f``, its long axis giving q1, q2 and its rotation about that axis q3."""
    w0, w1, w2 = row(w, 0), row(w, 1), row(w, 2)
    perp = row(L, 4)
    A = _triad(u, f)
    B = _triad(row(L, 0), rotate(row(w, 3), q4, row(L, 1)))
    q1s, q2s, _ = sub2(w0, w1, w2, _apply(A, B, w2))
    target = _apply(A, B, perp)
    m0, m1, m2 = mid(lim, 0), mid(lim, 1), mid(lim, 2)
    q3a = sub1(w2, perp, rotate(w1, -q2s[0], rotate(w0, -q1s[0], target)))[0]
    q3b = sub1(w2, perp, rotate(w1, -q2s[1], rotate(w0, -q1s[1], target)))[0]
    return ((wrap(q1s[0], m0), wrap(q2s[0], m1), wrap(q3a, m2)),
            (wrap(q1s[1], m0), wrap(q2s[1], m1), wrap(q3b, m2)))


@njit(cache=True, fastmath=FAST)
def shoulder_given_q3(w, L, lim, u, q3):
    """Both (q1, q2) solutions (rows), wrapped, that put the upper arm along ``u`` with
    the humeral rotation ``q3`` given."""
    p = rotate(row(w, 2), q3, row(L, 0))
    q1s, q2s, _ = sub2(row(w, 0), row(w, 1), p, u)
    m0, m1 = mid(lim, 0), mid(lim, 1)
    return ((wrap(q1s[0], m0), wrap(q2s[0], m1)), (wrap(q1s[1], m0), wrap(q2s[1], m1)))


@njit(cache=True, fastmath=FAST)
def shoulder_cond(w, q1, q2):
    """How far the upper-arm axis is from the first shoulder axis (small: q1 undefined)."""
    a3 = rotate(row(w, 0), q1, rotate(row(w, 1), q2, row(w, 2)))
    return norm(cross(row(w, 0), a3))


@njit(cache=True, fastmath=FAST)
def shoulder_given_q1(w, L, lim, u, f, q1, q3, q4, straight):
    """(q2, q3) with the first shoulder angle ``q1`` given: q2 from the upper arm (with
    q3 as it is), then, unless the arm is ``straight``, q3 from the forearm."""
    w0, w1, w2 = row(w, 0), row(w, 1), row(w, 2)
    ub = rotate(w0, -q1, u)
    q2 = wrap(sub1(w1, rotate(w2, q3, row(L, 0)), ub)[0], mid(lim, 1))
    if not straight:
        fb = rotate(w1, -q2, rotate(w0, -q1, f))
        q3 = wrap(sub1(w2, rotate(row(w, 3), q4, row(L, 1)), fb)[0], mid(lim, 2))
    return q2, q3


@njit(cache=True, fastmath=FAST)
def forearm(w, L, lim, q, b, h):
    """(forearm rotation q5, wrapped; its conditioning; the hand ``h`` in the zero-pose
    frame of link 4, for :func:`wrist`) from the wrist bar ``b`` with ``q[0:4]``
    known."""
    b4, h4 = chain_back2(w, q, 4, b, h)
    q5, c5 = sub1(row(w, 4), row(L, 2), b4)
    return wrap(q5, mid(lim, 4)), c5, h4


@njit(cache=True, fastmath=FAST)
def wrist(w, L, lim, q5, h4):
    """(both (q6, q7) solutions (rows), wrapped; conditioning of q6; the hand in the
    zero-pose frame of link 5) from the hand ``h4`` in link 4's (:func:`forearm`) and
    the forearm rotation ``q5``."""
    hr = rotate(row(w, 4), -q5, h4)
    q6s, q7s, c6 = sub2(row(w, 5), row(w, 6), row(L, 3), hr)
    m5, m6 = mid(lim, 5), mid(lim, 6)
    return ((wrap(q6s[0], m5), wrap(q7s[0], m6)), (wrap(q6s[1], m5), wrap(q7s[1], m6))), c6, hr


@njit(cache=True, fastmath=FAST)
def wrist_given_q6(w, L, lim, hr, q6):
    """q7, wrapped, with q6 given (``hr``: the hand in link 5's zero-pose frame)."""
    return wrap(sub1(row(w, 6), row(L, 3), rotate(row(w, 5), -q6, hr))[0], mid(lim, 6))


@njit(cache=True, fastmath=FAST)
def _pick2(c, lim, k0):
    """Which of the two solutions ``c`` (each a tuple of n angles) lies inside (or least
    outside) the ranges from joint ``k0``."""
    n = len(c[0])
    return 1 if violation(c[1], lim[0], lim[1], k0, n) < violation(
        c[0], lim[0], lim[1], k0, n) else 0


@njit(cache=True)
def reach(w, L, lim, u, f, b, h, q, prev, has_prev):
    """``q`` (7,) in place: unchanged where it lies inside the ranges (the exact
    solution), else the pose inside them whose upper arm, forearm, wrist bar and hand
    point nearest the person's ``u``, ``f``, ``b``, ``h`` (root axes, unit; weighted by
    :data:`REACH_WEIGHTS`). Clipping each joint alone turns the arm away: the joints'
    freedom to share a motion is what brings it back.

    :func:`.links.fit_links` runs from the exact solution clipped and from ``prev``
    (when ``has_prev``), pulled by :data:`REACH_PULL` to the clipped solution (where the
    arm is straight, the turn about it would otherwise drift); the continuation from
    ``prev`` is kept unless the other comes below :data:`REACH_SWITCH` of its cost. Only
    part of the way from the clipped solution is taken where that is nearly right
    (:data:`REACH_BLEND_DEG`). Returns 0 (unchanged), 1 (fitted) or 2 (fitted, leaving
    the pose continued from ``prev``: a change of solution like a branch's)."""
    if not (finite(u) and finite(f) and finite(b) and finite(h) and all_finite(q)) or \
            inside(lim, q):
        return 0
    dirs, human = np.empty((4, 3)), np.empty((4, 3))
    for i in range(3):
        for li in range(4):
            dirs[li, i] = L[li, i]
        human[0, i], human[1, i], human[2, i], human[3, i] = u[i], f[i], b[i], h[i]
    depth = np.array([3, 4, 5, 7])
    wt = np.array(REACH_WEIGHTS)
    anchor = np.empty(7)
    use_prev = has_prev and all_finite(prev)
    for k in range(7):
        anchor[k] = clip(q[k], lim[0, k], lim[1, k])
    V, A = np.empty((4, 3)), np.empty((7, 3))
    links_and_axes(w, anchor, dirs, depth, V, A)
    worst = 0.0
    for li in range(4):
        if wt[li] >= 0.5:  # the segments the pose error counts: upper arm, forearm, hand
            worst = max(worst, math.degrees(angle_between(row(V, li), row(human, li))))
    share = min(max((worst - REACH_BLEND_DEG[0]) / (REACH_BLEND_DEG[1] - REACH_BLEND_DEG[0]),
                    0.0), 1.0)
    if share == 0.0:
        q[:] = anchor
        return 1
    best = q.copy()
    c = fit_links(w, lim[0], lim[1], dirs, depth, wt, human, best, anchor, REACH_PULL)
    code = 1
    if use_prev:
        # the continuation from the frame before, unless the exact solution's leads to
        # a clearly better pose: between near-equal minima the arm would hop
        other = prev.copy()
        c2 = fit_links(w, lim[0], lim[1], dirs, depth, wt, human, other, anchor, REACH_PULL)
        if c >= REACH_SWITCH * c2 - 1e-12:
            best[:] = other
        else:
            code = 2
    for k in range(7):
        q[k] = anchor[k] + share * (best[k] - anchor[k])
    return code


@njit(cache=True)
def reach_all(w, L, lim, U, F, B, H, q):
    """:func:`reach` of every frame (T, 3) each in turn, each continuing from the frame
    before: its code (T,)."""
    T = U.shape[0]
    out = np.zeros(T, dtype=np.int64)
    prev = np.full(7, NAN)
    for t in range(T):
        out[t] = reach(w, L, lim, row(U, t), row(F, t), row(B, t), row(H, t), q[t], prev,
                       all_finite(prev))
        prev[:] = q[t]
    return out


@njit(cache=True, fastmath=FAST)
def solve_frame(w, L, lim, R, upper, fore, bar, hand, prev, has_prev, s_thr, q, fit):
    """One frame, causally: the 7 angles into ``q`` from the thorax-frame directions
    (3-tuples), each subproblem's solution the one inside (or least outside) the
    ranges, an undefined angle held from ``prev`` (the last frame's angles, if
    ``has_prev``); out of reach, with ``fit``, the nearest pose inside them
    (:func:`reach`). Returns (flag bits STRAIGHT | SHOULDER | WRIST | BAR | REACH |
    SWITCH, branch code: elbow + 2 shoulder + 8 wrist). All NaN (and no flags) where a
    direction is missing."""
    for k in range(7):
        q[k] = NAN
    u, f = unit(mat_vec(R, upper)), unit(mat_vec(R, fore))
    b, h = unit(mat_vec(R, bar)), unit(mat_vec(R, hand))
    if not (finite(u) and finite(f) and finite(b) and finite(h)):
        return 0, 0
    lo, hi = lim[0], lim[1]
    bits = 0
    e0, e1, c_el = elbow(w, L, lim, u, f)
    be = 1 if violation((e1,), lo, hi, 3, 1) < violation((e0,), lo, hi, 3, 1) else 0
    q[3] = e1 if be == 1 else e0
    straight = c_el < s_thr
    cands = shoulder(w, L, lim, u, f, q[3])
    bs = _pick2(cands, lim, 0)
    q[0], q[1], q[2] = cands[bs]
    if straight:
        bits |= STRAIGHT
        q[2] = held(prev, has_prev, 2, lim, lim[2, 2])
        c12 = shoulder_given_q3(w, L, lim, u, q[2])
        b12 = _pick2(c12, lim, 0)
        q[0], q[1] = c12[b12]
        bs = 2 + b12
    if shoulder_cond(w, q[0], q[1]) < s_thr:
        bits |= SHOULDER
        q[0] = held(prev, has_prev, 0, lim, lim[2, 0])
        q[1], q[2] = shoulder_given_q1(w, L, lim, u, f, q[0], q[2], q[3], straight)
    q5, c5, h4 = forearm(w, L, lim, q, b, h)
    if c5 < s_thr:
        bits |= BAR
    q[4] = held(prev, has_prev, 4, lim, lim[2, 4]) if (
        c5 < s_thr or not math.isfinite(q5)) else q5
    c67, c6, hr = wrist(w, L, lim, q[4], h4)
    bw = _pick2(c67, lim, 5)
    q[5], q[6] = c67[bw]
    if c6 < s_thr:
        bits |= WRIST
        q[5] = held(prev, has_prev, 5, lim, lim[2, 5])
        q[6] = wrist_given_q6(w, L, lim, hr, q[5])
    if fit:
        fitted = reach(w, L, lim, u, f, b, h, q, prev, has_prev)
        if fitted:
            bits |= REACH
        if fitted == 2:
            bits |= SWITCH
    return bits, be + 2 * bs + 8 * bw


@njit(cache=True, fastmath=FAST)
def solve_causal(w, L, lim, R, U, F, B, H, prev, has_prev, s_thr, fit):
    """:func:`solve_frame` over frames (T, 3) each, the angles of every frame with all
    seven finite carried to the next: (q (T, 7), flag bits (T,), branch codes (T,))."""
    T = U.shape[0]
    q = np.empty((T, 7))
    bits = np.zeros(T, dtype=np.int64)
    code = np.zeros(T, dtype=np.int64)
    last = prev.copy()
    have = has_prev
    for t in range(T):
        bits[t], code[t] = solve_frame(w, L, lim, R, row(U, t), row(F, t), row(B, t),
                                       row(H, t), last, have, s_thr, q[t], fit)
        if all_finite(q[t]):
            last[:] = q[t]
            have = True
    return q, bits, code


# ------------------------------------------------------------ off-line: each step over frames
@njit(cache=True, fastmath=FAST)
def elbow_all(w, L, lim, U, F):
    """:func:`elbow` of every frame: (candidates (T, 2), conditioning (T,))."""
    T = U.shape[0]
    out, cond = np.empty((T, 2)), np.empty(T)
    for t in range(T):
        out[t, 0], out[t, 1], cond[t] = elbow(w, L, lim, row(U, t), row(F, t))
    return out, cond


@njit(cache=True, fastmath=FAST)
def shoulder_all(w, L, lim, U, F, q4):
    """:func:`shoulder` of every frame: (T, 2, 3)."""
    T = U.shape[0]
    out = np.empty((T, 2, 3))
    for t in range(T):
        c = shoulder(w, L, lim, row(U, t), row(F, t), q4[t])
        for j in range(2):
            out[t, j, 0], out[t, j, 1], out[t, j, 2] = c[j]
    return out


@njit(cache=True, fastmath=FAST)
def shoulder_reach_all(w, L, lim, U, F, q4, cands):
    """How far [rad] the upper arm and forearm the robot can take are from ``U``, ``F``,
    for each shoulder candidate (T, 2, 3) and the elbow ``q4``, clamped into their
    ranges: (T, 2), a NaN angle counting 0."""
    T = U.shape[0]
    out = np.empty((T, 2))
    lo, hi = lim[0], lim[1]
    for t in range(T):
        e = clip(q4[t], lo[3], hi[3])
        for j in range(2):
            c = (clip(cands[t, j, 0], lo[0], hi[0]), clip(cands[t, j, 1], lo[1], hi[1]),
                 clip(cands[t, j, 2], lo[2], hi[2]))
            a = angle_between(chain_link(w, 0, c, 3, row(L, 0)), row(U, t))
            b = angle_between(chain_link(w, 0, (c[0], c[1], c[2], e), 4, row(L, 1)),
                              row(F, t))
            out[t, j] = (a if a == a else 0.0) + (b if b == b else 0.0)
    return out


@njit(cache=True, fastmath=FAST)
def shoulder_given_q3_all(w, L, lim, U, q3):
    """:func:`shoulder_given_q3` of every frame: (T, 2, 2)."""
    T = U.shape[0]
    out = np.empty((T, 2, 2))
    for t in range(T):
        c = shoulder_given_q3(w, L, lim, row(U, t), q3[t])
        for j in range(2):
            out[t, j, 0], out[t, j, 1] = c[j]
    return out


@njit(cache=True, fastmath=FAST)
def shoulder_cond_all(w, q):
    T = q.shape[0]
    out = np.empty(T)
    for t in range(T):
        out[t] = shoulder_cond(w, q[t, 0], q[t, 1])
    return out


@njit(cache=True, fastmath=FAST)
def shoulder_given_q1_all(w, L, lim, U, F, q, straight, sel):
    """:func:`shoulder_given_q1` at the frames ``sel``: ``q`` (T, 7) updated in place."""
    for t in range(q.shape[0]):
        if sel[t]:
            q[t, 1], q[t, 2] = shoulder_given_q1(w, L, lim, row(U, t), row(F, t), q[t, 0],
                                                 q[t, 2], q[t, 3], straight[t])


@njit(cache=True, fastmath=FAST)
def forearm_all(w, L, lim, q, B, H):
    """:func:`forearm` of every frame: (q5 (T,), conditioning (T,), hands (T, 3))."""
    T = q.shape[0]
    out, cond, H4 = np.empty(T), np.empty(T), np.empty((T, 3))
    for t in range(T):
        out[t], cond[t], h4 = forearm(w, L, lim, q[t], row(B, t), row(H, t))
        H4[t, 0], H4[t, 1], H4[t, 2] = h4
    return out, cond, H4


@njit(cache=True, fastmath=FAST)
def wrist_all(w, L, lim, q, H4):
    """:func:`wrist` of every frame (``H4``: :func:`forearm_all`'s hands): (candidates
    (T, 2, 2), conditioning (T,), the hand in link 5's frame (T, 3))."""
    T = q.shape[0]
    out, cond, HR = np.empty((T, 2, 2)), np.empty(T), np.empty((T, 3))
    for t in range(T):
        c, cond[t], hr = wrist(w, L, lim, q[t, 4], row(H4, t))
        for j in range(2):
            out[t, j, 0], out[t, j, 1] = c[j]
        HR[t, 0], HR[t, 1], HR[t, 2] = hr
    return out, cond, HR


@njit(cache=True, fastmath=FAST)
def wrist_reach_all(w, L, lim, HR, cands):
    """How far [rad] the hand the robot can take is from ``HR``, for each wrist
    candidate (T, 2, 2) clamped into its range: (T, 2), a NaN angle counting 0."""
    T = HR.shape[0]
    out = np.empty((T, 2))
    lo, hi = lim[0], lim[1]
    for t in range(T):
        for j in range(2):
            c = (clip(cands[t, j, 0], lo[5], hi[5]), clip(cands[t, j, 1], lo[6], hi[6]))
            a = angle_between(chain_link(w, 5, c, 2, row(L, 3)), row(HR, t))
            out[t, j] = a if a == a else 0.0
    return out


@njit(cache=True, fastmath=FAST)
def wrist_given_q6_all(w, L, lim, HR, q6):
    T = HR.shape[0]
    out = np.empty(T)
    for t in range(T):
        out[t] = wrist_given_q6(w, L, lim, row(HR, t), q6[t])
    return out


# ------------------------------------------------------------ real time: markers in, angles out
@njit(cache=True, fastmath=FAST)
def markers_frame(X, cols, lateral, shoulder_offset, elbow_width, W, Ls, lims, Rs, prev,
                  has_prev, s_thr, out):
    """One frame of markers ``X`` (M, 3) to the angles of ``n`` arms, into ``out``
    (7 n): arm ``a`` reads the markers ``cols[a]`` (as :func:`.markers.arm_all` orders them;
    the thorax's are every arm's) and has the constants ``W[a]``, ``Ls[a]``, ``lims[a]``, ``Rs[a]``;
    its undefined angles are held from ``prev[a]`` (if ``has_prev[a]``), which takes
    the arm's angles when all seven are finite. Returns whether every angle is."""
    c = cols[0]
    x, y, z = thorax_axes(row(X, c[0]), row(X, c[1]), row(X, c[2]), row(X, c[3]))
    every = True
    for a in range(cols.shape[0]):
        c = cols[a]
        d, _ = arm(x, y, z, row(X, c[4]), row(X, c[5]), row(X, c[6]), row(X, c[7]),
                   row(X, c[8]), shoulder_offset, elbow_width, lateral[a])
        q = out[7 * a:7 * a + 7]
        solve_frame(W[a], Ls[a], lims[a], Rs[a], d[0], d[1], d[2], d[3], prev[a],
                    has_prev[a], s_thr, q, True)
        ok = all_finite(q)
        if ok:
            prev[a, :] = q
            has_prev[a] = True
        every = every and ok
    return every

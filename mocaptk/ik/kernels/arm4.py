"""The exact inverse of a pitch-roll-yaw-roll arm (Pepper's, NAO's; SPEC sections 7-8),
one frame at a time, compiled.

Constants (:func:`consts`), body axes with every joint at zero: ``w`` (4, 3) the joint
axes, ``L`` (2, 3) the upper arm (along the elbow-yaw axis) and the forearm, ``lim``
(2, 4) the position limits. The upper arm fixes shoulder pitch and roll
(:func:`shoulder`, subproblem 2), the forearm in that frame elbow yaw and roll
(:func:`elbow`); where the first angle of either pair is undefined (the upper arm along
the shoulder-pitch axis, the forearm near the elbow-yaw axis) the second follows from a
given first (:func:`shoulder_given_q0`, :func:`elbow_given_q2`). Each pair's solution is
the one inside (or least outside) the ranges.

Where no exact solution lies inside the ranges (a person's arm raised out to the side and
behind, where NAO's shoulder pitch would need 130-180 deg), clipping the exact one is not
the nearest pose NAO can take, and it jumps: as the person moves, the least-outside
branch flips (elbow yaw by 180 deg, the roll's sign with it) or the shoulder pitch wraps
through 180 deg, and a clipped angle crosses its whole range in one frame.
:func:`reach` then fits the arm's two directions inside the ranges instead (a projected
Levenberg-Marquardt from each branch's clipped solution and from the last frame's pose),
with a small pull to the last frame's pose: of near fits the one nearer the last frame.
A straight elbow's yaw keeps the value the frames around gave it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .links import inside, lm_accept, lm_step
from .vec import (
    NAN,
    all_finite,
    clip,
    cross,
    finite,
    held,
    mid,
    rotate,
    rotate_cs,
    row,
    sub1,
    sub2,
    violation,
    wrap,
)

#: the pull [1/rad^2] of an out-of-reach fit to the last frame's pose, against the squared
#: distances of the two unit directions: a branch 180 deg away must fit better by 0.1
#: (both segments some 13 deg nearer) to be taken
REACH_PULL = 0.01
REACH_ITERATIONS = 50
#: costs this close count as equal (the earlier choice kept): the fits' last bits differ
#: between the kernels as compiled and as loaded from the cache, and a choice between
#: near-equal fits must not follow them
TIE = 1e-9
#: the pull [1/rad^2] of :func:`follow` to the frame before: with REACH_PULL's the fit
#: from there slid the shoulder pitch from one end of its range to the other in a frame
FOLLOW_PULL = 1.0


def consts(axes, upper, fore, lower, upper_limit) -> tuple:
    """(w, L, lim) from an arm's geometry (:func:`~mocaptk.robot.arm_chain.arm4_geometry`)
    and its limits."""
    return (np.ascontiguousarray(axes, dtype=np.float64),
            np.ascontiguousarray([upper, fore], dtype=np.float64),
            np.ascontiguousarray([lower, upper_limit], dtype=np.float64))


@njit(cache=True)
def _pair(a1s, a2s, lim, k0):
    """The solution pair of a subproblem 2 inside (or least outside) the ranges of
    joints k0, k0 + 1, each wrapped near its range's middle."""
    m0, m1 = mid(lim, k0), mid(lim, k0 + 1)
    c0 = (wrap(a1s[0], m0), wrap(a2s[0], m1))
    c1 = (wrap(a1s[1], m0), wrap(a2s[1], m1))
    if violation(c1, lim[0], lim[1], k0, 2) < violation(c0, lim[0], lim[1], k0, 2):
        return c1
    return c0


@njit(cache=True)
def shoulder(w, L, lim, u):
    """(q0, q1, conditioning of q0) from the upper arm ``u`` (body axes, unit)."""
    q1s, q2s, c = sub2(row(w, 0), row(w, 1), row(L, 0), u)
    a, b = _pair(q1s, q2s, lim, 0)
    return a, b, c


@njit(cache=True)
def shoulder_given_q0(w, L, lim, u, q0):
    return wrap(sub1(row(w, 1), row(L, 0), rotate(row(w, 0), -q0, u))[0], mid(lim, 1))


@njit(cache=True)
def elbow(w, L, lim, q0, q1, f):
    """(q2, q3, conditioning of q2, the forearm in the upper arm's zero-pose frame)."""
    fb = rotate(row(w, 1), -q1, rotate(row(w, 0), -q0, f))
    q3s, q4s, c = sub2(row(w, 2), row(w, 3), row(L, 1), fb)
    a, b = _pair(q3s, q4s, lim, 2)
    return a, b, c, fb


@njit(cache=True)
def elbow_given_q2(w, L, lim, fb, q2):
    return wrap(sub1(row(w, 3), row(L, 1), rotate(row(w, 2), -q2, fb))[0], mid(lim, 3))


@njit(cache=True)
def solve_frame(w, L, lim, u, f, prev, has_prev, s_sh, s_el, q):
    """One frame, causally: the 4 angles into ``q`` from body-frame unit directions
    ``u``, ``f``; an undefined angle (conditioning below ``s_sh`` at the shoulder,
    ``s_el`` at the elbow) held from ``prev``; out of reach, the nearest pose inside the
    ranges (:func:`reach`). Returns (whether an angle was held, whether out of reach).
    All NaN where a direction is missing."""
    for k in range(4):
        q[k] = NAN
    if not (finite(u) and finite(f)):
        return False, False
    q[0], q[1], c1 = shoulder(w, L, lim, u)
    sing = c1 < s_sh
    if sing:
        q[0] = held(prev, has_prev, 0, lim, mid(lim, 0))
        q[1] = shoulder_given_q0(w, L, lim, u, q[0])
    q[2], q[3], c3, fb = elbow(w, L, lim, q[0], q[1], f)
    el_held = c3 < s_el
    if el_held:
        sing = True
        q[2] = held(prev, has_prev, 2, lim, mid(lim, 2))
        q[3] = elbow_given_q2(w, L, lim, fb, q[2])
    fitted = reach(w, L, lim, u, f, q, prev, has_prev and all_finite(prev), el_held)
    return sing, fitted


# ------------------------------------------------------------ out of reach: the nearest pose
@njit(cache=True)
def _chain(w, cs, n, v):
    """``R_0 ... R_{n-1} v`` with each joint's cosine and sine in ``cs`` (2, 4)."""
    for k in range(n - 1, -1, -1):
        v = rotate_cs(row(w, k), cs[0, k], cs[1, k], v)
    return v


@njit(cache=True)
def _sincos(q, cs):
    for k in range(4):
        cs[0, k], cs[1, k] = math.cos(q[k]), math.sin(q[k])
    return cs


@njit(cache=True)
def _cost(w, L, u, f, q, prev, pull, cs):
    """The squared distances of the upper arm's and forearm's directions at ``q`` from
    ``u``, ``f``, plus ``pull |q - prev|^2`` (``cs``: scratch (2, 4))."""
    _sincos(q, cs)
    U = _chain(w, cs, 2, row(L, 0))
    F = _chain(w, cs, 4, row(L, 1))
    c = 0.0
    for i in range(3):
        c += (U[i] - u[i]) ** 2 + (F[i] - f[i]) ** 2
    for k in range(4):
        c += pull * (q[k] - prev[k]) ** 2
    return c


@njit(cache=True)
def _normal(w, L, u, f, q, prev, pull, H, g, cs, J):
    """The Gauss-Newton normal equations of :func:`_cost` at ``q`` into ``H`` (4, 4) and
    ``g`` (4,) (J^T J and J^T r; a joint turns a direction v by its axis x v; ``cs``,
    ``J`` (6, 4): scratch)."""
    _sincos(q, cs)
    U = _chain(w, cs, 2, row(L, 0))
    F = _chain(w, cs, 4, row(L, 1))
    for k in range(4):
        ax = _chain(w, cs, k, row(w, k))  # joint k's axis at q
        dU, dF = cross(ax, U), cross(ax, F)
        for i in range(3):
            J[i, k] = dU[i] if k < 2 else 0.0
            J[3 + i, k] = dF[i]
    for a in range(4):
        ga = pull * (q[a] - prev[a])
        for i in range(3):
            ga += J[i, a] * (U[i] - u[i]) + J[3 + i, a] * (F[i] - f[i])
        g[a] = ga
        for b in range(4):
            h = pull if a == b else 0.0
            for i in range(6):
                h += J[i, a] * J[i, b]
            H[a, b] = h


@njit(cache=True)
def _fit(w, L, lim, q, u, f, prev, pull, fixed):
    """``q`` (4,), clipped into the ranges, then fitted there (projected
    Levenberg-Marquardt on :func:`_cost`; the ``fixed`` joints, and a joint at a bound
    that the step would push past it, are held). Returns the cost."""
    for k in range(4):
        q[k] = clip(q[k], lim[0, k], lim[1, k])
    cs, J = np.empty((2, 4)), np.empty((6, 4))
    c = _cost(w, L, u, f, q, prev, pull, cs)
    H, g, step, qn = np.empty((4, 4)), np.empty(4), np.empty(4), np.empty(4)
    H0 = np.empty((4, 4))
    mu = 1e-3
    fresh = True
    for _ in range(REACH_ITERATIONS):
        if fresh:
            _normal(w, L, u, f, q, prev, pull, H, g, cs, J)
            H0[:] = H
        moved = lm_step(H, H0, g, q, lim[0], lim[1], fixed, mu, step, qn)
        cn = _cost(w, L, u, f, qn, prev, pull, cs)
        fresh, c, mu = lm_accept(q, qn, c, cn, mu)
        if moved < 1e-12 or mu > 1e8:
            break
    return c


@njit(cache=True)
def reach(w, L, lim, u, f, q, prev, has_prev, el_held):
    """``q`` (4,) in place: unchanged where it lies inside the ranges (the exact
    solution), else the best :func:`_fit` inside them, pulled by :data:`REACH_PULL` to
    ``prev`` (when ``has_prev``; else to ``q``): from ``prev``, and from the exact branch
    that fits best once clipped where that starts below where the first ends. The elbow
    yaw of a straight arm (``el_held``: left undefined, taken from the frames around) is
    kept where that is inside its range: the fit would let noise walk it. (Not so the
    shoulder pitch of an arm along its axis: there pitch and elbow yaw turn the arm
    alike, and holding one switches between the fit's near-equal minima.) Returns whether
    it changed."""
    if not (finite(u) and finite(f) and all_finite(q)) or inside(lim, q):
        return False
    fixed = np.zeros(4, dtype=np.bool_)  # (only where that value is inside the range)
    fixed[2] = el_held and lim[0, 2] <= q[2] <= lim[1, 2]
    el_held = fixed[2]
    anchor = q.copy()
    if has_prev:
        for k in range(4):
            anchor[k] = q[k] if fixed[k] else prev[k]
    cs = np.empty((2, 4))
    best = q.copy()
    for k in range(4):
        best[k] = clip(q[k], lim[0, k], lim[1, k])
    cost = _cost(w, L, u, f, best, anchor, REACH_PULL, cs)
    q1s, q2s, _ = sub2(row(w, 0), row(w, 1), row(L, 0), u)
    start = q.copy()
    for i in range(2):
        start[0], start[1] = wrap(q1s[i], mid(lim, 0)), wrap(q2s[i], mid(lim, 1))
        fb = rotate(row(w, 1), -start[1], rotate(row(w, 0), -start[0], f))
        q3s, q4s, _ = sub2(row(w, 2), row(w, 3), row(L, 1), fb)
        for j in range(1 if el_held else 2):
            if el_held:
                start[3] = elbow_given_q2(w, L, lim, fb, start[2])
            else:
                start[2], start[3] = wrap(q3s[j], mid(lim, 2)), wrap(q4s[j], mid(lim, 3))
            for k in range(4):
                start[k] = clip(start[k], lim[0, k], lim[1, k])
            c = _cost(w, L, u, f, start, anchor, REACH_PULL, cs)
            if c < cost - TIE:
                best[:], cost = start, c
    if has_prev:
        start[:] = anchor
        c = _fit(w, L, lim, start, u, f, anchor, REACH_PULL, fixed)
        if c <= cost + TIE:
            best[:] = start
        else:
            cost = _fit(w, L, lim, best, u, f, anchor, REACH_PULL, fixed)
            if c <= cost + TIE:
                best[:] = start
    else:
        _fit(w, L, lim, best, u, f, anchor, REACH_PULL, fixed)
    q[:] = best
    return True


@njit(cache=True)
def follow(w, L, lim, u, f, q, prev):
    """``q`` (4,) in place where it lies outside the ranges: the :func:`_fit` inside them
    from ``prev`` (4,) alone, pulled to it by :data:`FOLLOW_PULL`, no other branch tried
    (nor a straight elbow's filled yaw: continuity first). Returns whether it changed."""
    if not (finite(u) and finite(f) and all_finite(q) and all_finite(prev)) or \
            inside(lim, q):
        return False
    fixed = np.zeros(4, dtype=np.bool_)
    start = prev.copy()
    _fit(w, L, lim, start, u, f, prev, FOLLOW_PULL, fixed)
    q[:] = start
    return True


@njit(cache=True)
def follow_span(w, L, lim, U, F, q, a, b):
    """:func:`follow` over frames ``a`` to ``b`` - 1 in order (``q`` (T, 4) in place),
    each from the frame before."""
    for t in range(a, b):
        follow(w, L, lim, row(U, t), row(F, t), q[t], q[t - 1])


@njit(cache=True)
def reach_all(w, L, lim, U, F, q, el_held):
    """:func:`reach` over frames in order (``q`` (T, 4) in place; ``el_held`` (T,)), each
    pulled to the frame before as the arm left it; returns which
    frames changed (T,)."""
    T = q.shape[0]
    changed = np.zeros(T, dtype=np.bool_)
    prev = np.full(4, NAN)
    have = False
    for t in range(T):
        changed[t] = reach(w, L, lim, row(U, t), row(F, t), q[t], prev, have, el_held[t])
        if all_finite(q[t]):
            prev[:] = q[t]
            have = True
        else:
            have = False
    return changed


# ------------------------------------------------------------ off-line: each step over frames
@njit(cache=True)
def shoulder_all(w, L, lim, U):
    T = U.shape[0]
    q, cond = np.empty((T, 2)), np.empty(T)
    for t in range(T):
        q[t, 0], q[t, 1], cond[t] = shoulder(w, L, lim, row(U, t))
    return q, cond


@njit(cache=True)
def given_first_all(w, L, lim, V, q, sel, at_elbow):
    """The second angle of a pair from its given first at the frames ``sel`` (``q``
    (T, 4) in place): shoulder roll from the upper arms ``V``, or, ``at_elbow``, elbow
    roll from the forearms ``V`` in the upper arm's frame (:func:`elbow_all`'s)."""
    for t in range(q.shape[0]):
        if sel[t] and at_elbow:
            q[t, 3] = elbow_given_q2(w, L, lim, row(V, t), q[t, 2])
        elif sel[t]:
            q[t, 1] = shoulder_given_q0(w, L, lim, row(V, t), q[t, 0])


@njit(cache=True)
def elbow_all(w, L, lim, q, F):
    """:func:`elbow` of every frame: q2, q3 into ``q`` (T, 4); returns (conditioning
    (T,), forearms (T, 3))."""
    T = q.shape[0]
    cond, FB = np.empty(T), np.empty((T, 3))
    for t in range(T):
        q[t, 2], q[t, 3], cond[t], fb = elbow(w, L, lim, q[t, 0], q[t, 1], row(F, t))
        FB[t, 0], FB[t, 1], FB[t, 2] = fb
    return cond, FB


@njit(cache=True)
def solve_causal(w, L, lim, U, F, prev, has_prev, s_sh, s_el):
    """:func:`solve_frame` over frames, the angles of every frame with all four finite
    carried to the next: (q (T, 4), singular (T,), out of reach (T,))."""
    T = U.shape[0]
    q = np.empty((T, 4))
    sing = np.zeros(T, dtype=np.bool_)
    fitted = np.zeros(T, dtype=np.bool_)
    last = prev.copy()
    have = has_prev
    for t in range(T):
        sing[t], fitted[t] = solve_frame(w, L, lim, row(U, t), row(F, t), last, have, s_sh,
                                         s_el, q[t])
        if all_finite(q[t]):
            last[:] = q[t]
            have = True
    return q, sing, fitted

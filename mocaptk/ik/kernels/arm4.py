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
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .vec import NAN, all_finite, finite, held, mid, rotate, row, sub1, sub2, violation, wrap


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
    ``s_el`` at the elbow) held from ``prev``. Returns whether one was. All NaN where a
    direction is missing."""
    for k in range(4):
        q[k] = NAN
    if not (finite(u) and finite(f)):
        return False
    q[0], q[1], c1 = shoulder(w, L, lim, u)
    sing = c1 < s_sh
    if sing:
        q[0] = held(prev, has_prev, 0, lim, mid(lim, 0))
        q[1] = shoulder_given_q0(w, L, lim, u, q[0])
    q[2], q[3], c3, fb = elbow(w, L, lim, q[0], q[1], f)
    if c3 < s_el:
        sing = True
        q[2] = held(prev, has_prev, 2, lim, mid(lim, 2))
        q[3] = elbow_given_q2(w, L, lim, fb, q[2])
    return sing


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
    carried to the next: (q (T, 4), singular (T,))."""
    T = U.shape[0]
    q = np.empty((T, 4))
    sing = np.zeros(T, dtype=np.bool_)
    last = prev.copy()
    have = has_prev
    for t in range(T):
        sing[t] = solve_frame(w, L, lim, row(U, t), row(F, t), last, have, s_sh, s_el, q[t])
        if all_finite(q[t]):
            last[:] = q[t]
            have = True
    return q, sing

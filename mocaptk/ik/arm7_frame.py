"""The frame-chain arm IK of :mod:`.arm7` for one frame, in plain floats (the real-time
step). numpy's per-call cost (about a microsecond) is what a single frame spends its time
on, so this is the same algorithm, step for step and in the same floating-point order, on
3-tuples: :func:`solve_arm_frame` equals ``solve_arm(..., causal=True, prev=...)`` on one
frame (tests: within 1e-9 rad frame by frame through every singular branch on random
poses, under 3e-11 seen; 1e-12 through the whole streaming pipeline on real recordings).

Vectors are 3-tuples of floats; NaN follows numpy's rules (a missing direction makes the
frame's angles NaN, an undefined angle is held from ``prev``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .arm7 import SINGULAR_DEG, ArmChain, _perp
from .frame_math import (
    _EPS,
    _NAN,
    cross,
    diff,
    dot,
    finite,
    held,
    norm,
    pick,
    range_cost,
    root_unit,
    rotate,
    sub1,
    sub1_angle,
    sub2,
    unit,
    violation,
    wrap,
)

_isnan = math.isnan


def _elbow(w, p, v):
    """The constant part of :func:`.subproblems.sub_angle` (w, p, v fixed): the angles
    with ``p . R(w, a) v = t`` are ``phi +- acos((t - C) / r)``."""
    d = dot(w, v)
    par = (d * w[0], d * w[1], d * w[2])
    C = dot(p, par)
    A = dot(p, (v[0] - par[0], v[1] - par[1], v[2] - par[2]))
    B = dot(p, cross(w, v))
    return C, math.hypot(A, B), math.atan2(B, A)


class FrameChain(NamedTuple):
    """An :class:`~.arm7.ArmChain` as plain floats, with the constants of each step."""

    w: tuple
    upper: tuple
    fore: tuple
    bar: tuple
    hand: tuple
    lo: tuple
    hi: tuple
    mid: tuple
    R: tuple  # thorax_to_root rows
    perp: tuple  # _perp(w3)
    pair01: tuple  # (c12, n, n . n) of axes 1-2
    pair56: tuple  # of axes 6-7
    joints: tuple  # per joint (lo, hi, centre, span) for the range violation
    elbow: tuple  # (C, r, phi) of sub_angle(w4, upper, fore, .)
    s_thr: float  # sin(SINGULAR_DEG)
    neutral: tuple  # an angle nothing defines: 0 clamped into the range


def frame_chain(chain: ArmChain) -> FrameChain:
    """The constants of ``chain`` for :func:`solve_arm_frame`."""
    def vec(v):
        return tuple(float(x) for x in v)

    w = tuple(vec(a) for a in chain.axes)

    def pair(a, b):
        n = cross(a, b)
        return dot(a, b), n, dot(n, n)

    lo, hi = vec(chain.lower), vec(chain.upper_limit)
    return FrameChain(w, vec(chain.upper), vec(chain.fore), vec(chain.bar), vec(chain.hand),
                      lo, hi, tuple(0.5 * (a + b) for a, b in zip(lo, hi)),
                      tuple(vec(r) for r in chain.thorax_to_root), vec(_perp(chain.axes[2])),
                      pair(w[0], w[1]), pair(w[5], w[6]),
                      tuple((a, b, 0.5 * (a + b), max(b - a, 1e-9)) for a, b in zip(lo, hi)),
                      _elbow(w[3], vec(chain.upper), vec(chain.fore)),
                      math.sin(math.radians(SINGULAR_DEG)),
                      tuple(min(max(0.0, a), b) for a, b in zip(lo, hi)))


def _triad_cols(a, b):
    """Columns a, n, a x n of ``arm7._triad``."""
    n = unit(cross(a, b))
    return a, n, cross(a, n)


def _apply(A, B, v):
    """``triad(A) triad(B)^T v`` for triads given by their columns: sum_k A_k (B_k . v)."""
    vx, vy, vz = v
    c0 = B[0][0] * vx + B[0][1] * vy + B[0][2] * vz
    c1 = B[1][0] * vx + B[1][1] * vy + B[1][2] * vz
    c2 = B[2][0] * vx + B[2][1] * vy + B[2][2] * vz
    a0, a1, a2 = A
    return (a0[0] * c0 + a1[0] * c1 + a2[0] * c2, a0[1] * c0 + a1[1] * c1 + a2[1] * c2,
            a0[2] * c0 + a1[2] * c1 + a2[2] * c2)


def solve_arm_frame(fc: FrameChain, upper, fore, bar, hand, prev=None,
                    singular_deg: float = SINGULAR_DEG):
    """Joint angles (list of 7) of one frame from its four segment directions (thorax
    frame, 3-tuples), an undefined angle held from ``prev`` (the last frame's angles) as
    ``solve_arm(causal=True)`` does; all NaN where a direction is missing."""
    R = fc.R
    u, f, b, h = (root_unit(R, upper), root_unit(R, fore), root_unit(R, bar),
                  root_unit(R, hand))
    if not (finite(u) and finite(f) and finite(b) and finite(h)):
        return [_NAN] * 7
    w, mid, jt = fc.w, fc.mid, fc.joints
    w0, w1, w2, w3 = w[0], w[1], w[2], w[3]
    s_thr = fc.s_thr if singular_deg == SINGULAR_DEG else math.sin(math.radians(singular_deg))

    # elbow: sub_angle(w3, upper, fore, u . f), its constants precomputed
    C, r, phi = fc.elbow
    x = (dot(u, f) - C) / r if r > _EPS else _NAN
    delta = _NAN if _isnan(x) else math.acos(max(-1.0, min(x, 1.0)))
    e0, e1 = wrap(phi + delta, mid[3]), wrap(phi - delta, mid[3])
    q4 = e1 if range_cost(e1, jt[3]) < range_cost(e0, jt[3]) else e0
    straight = norm(cross(u, f)) < s_thr
    # the upper-arm frame: Rua = triad(u, f) triad(upper, f0)^T
    A = _triad_cols(u, f)
    B = _triad_cols(fc.upper, rotate(w3, q4, fc.fore))
    c12, n01, nn01 = fc.pair01
    q1s, q2s, _ = sub2(w0, w1, c12, n01, nn01, w2, _apply(A, B, w2))
    target = _apply(A, B, fc.perp)
    best = best_cost = None
    for j in (0, 1):
        q1, q2 = q1s[j], q2s[j]
        q3 = sub1_angle(w2, fc.perp, rotate(w1, -q2, rotate(w0, -q1, target)))
        cand = [wrap(q1, mid[0]), wrap(q2, mid[1]), wrap(q3, mid[2]), wrap(q4, mid[3])]
        cost = violation(cand[:3], jt[:3])
        if best is None:
            best, best_cost = cand, cost
        elif cost < best_cost:
            best = cand
    q = best + [_NAN, _NAN, _NAN]

    if straight:
        q[2] = held(prev, 2, mid[2], fc.neutral[2])
        q1s, q2s, _ = sub2(w0, w1, c12, n01, nn01, rotate(w2, q[2], fc.upper), u)
        q[0], q[1] = pick(q1s, q2s, jt[:2], mid[:2])

    a3 = rotate(w0, q[0], rotate(w1, q[1], w2))
    if norm(cross(w0, a3)) < s_thr:  # shoulder singular
        q[0] = held(prev, 0, mid[0], fc.neutral[0])
        ub = rotate(w0, -q[0], u)
        q[1] = wrap(sub1_angle(w1, rotate(w2, q[2], fc.upper), ub), mid[1])
        if not straight:
            fb = rotate(w1, -q[1], rotate(w0, -q[0], f))
            q[2] = wrap(sub1_angle(w2, rotate(w3, q[3], fc.fore), fb), mid[2])

    # forearm rotation from the wrist bar
    fr = rotate(w3, -q[3], rotate(w2, -q[2], rotate(w1, -q[1], rotate(w0, -q[0], b))))
    q5, c5 = sub1(w[4], fc.bar, fr)
    q[4] = held(prev, 4, mid[4], fc.neutral[4]) if c5 < s_thr or not math.isfinite(q5) else wrap(q5, mid[4])

    # wrist from the hand vector
    hr = rotate(w[4], -q[4], rotate(w3, -q[3], rotate(w2, -q[2], rotate(
        w1, -q[1], rotate(w0, -q[0], h)))))
    c56, n56, nn56 = fc.pair56
    q6s, q7s, c6 = sub2(w[5], w[6], c56, n56, nn56, fc.hand, hr)
    q[5], q[6] = pick(q6s, q7s, jt[5:], mid[5:])
    if c6 < s_thr:
        q[5] = held(prev, 5, mid[5], fc.neutral[5])
        q[6] = wrap(sub1_angle(w[6], fc.hand, rotate(w[5], -q[5], hr)), mid[6])
    return q


# ------------------------------------------------------------ markers to directions
def _chord_centre(marker, proximal, distal, radius, lateral_sign):
    """:func:`.segments.chord_centre` for one frame."""
    if radius <= 0:
        return marker
    line = unit(diff(distal, proximal))
    t = dot(diff(marker, proximal), line)
    foot = (proximal[0] + t * line[0], proximal[1] + t * line[1], proximal[2] + t * line[2])
    d_vec = diff(marker, foot)
    d = norm(d_vec)
    if not d > 1e-12:
        return (_NAN, _NAN, _NAN)
    e1 = (d_vec[0] / d, d_vec[1] / d, d_vec[2] / d)
    e2 = cross(line, e1)
    s = radius / d
    s = max(-1.0, min(s, 1.0))
    cphi = math.sqrt(1.0 - s * s)
    best = score = None
    for sign in (1.0, -1.0):
        ss = sign * s
        c = tuple(cphi * e1[i] + ss * e2[i] for i in range(3))
        centre = tuple(foot[i] + (d * cphi) * c[i] for i in range(3))
        side = dot(diff(marker, centre), cross(diff(distal, centre),
                                                 diff(centre, proximal))) * lateral_sign
        if best is None:
            best, score = centre, side
        elif side > score:
            best = centre
    return best


def thorax_axes(mk: dict):
    """The thorax frame's axes x (left), y (back), z (up) in lab axes, as in
    :func:`.segments.thorax_frame`, from marker positions (name -> 3-tuple)."""
    x = unit(diff(mk["LSHO"], mk["RSHO"]))
    z = unit(cross(x, diff(mk["T10"], mk["STRN"])))
    return x, cross(z, x), z


def segment_frame(mk: dict, s: str, shoulder_offset: float = 0.0, elbow_width: float = 0.0,
                  axes=None):
    """:func:`.segments.segment_vectors` for one frame: the upper-arm, forearm, wrist-bar
    and hand directions of arm ``s`` (``"L"``/``"R"``) in the thorax frame, from marker
    positions ``mk`` (name -> 3-tuple, lab axes); ``axes`` the frame's
    :func:`thorax_axes` when already known."""
    x, y, z = axes or thorax_axes(mk)
    sho = mk[s + "SHO"]
    sjc = (sho[0] - shoulder_offset * z[0], sho[1] - shoulder_offset * z[1],
           sho[2] - shoulder_offset * z[2])
    wra, wrb = mk[s + "WRA"], mk[s + "WRB"]
    wjc = (0.5 * (wra[0] + wrb[0]), 0.5 * (wra[1] + wrb[1]), 0.5 * (wra[2] + wrb[2]))
    ejc = _chord_centre(mk[s + "ELB"], sjc, wjc, 0.5 * elbow_width, 1.0 if s == "L" else -1.0)
    out = []
    for v in (diff(ejc, sjc), diff(wjc, ejc), diff(wra, wrb), diff(mk[s + "FIN"], wjc)):
        v = unit(v)
        out.append((dot(x, v), dot(y, v), dot(z, v)))
    return out

"""The frame-chain arm IK of :mod:`.arm7` for one frame, in plain floats (the real-time
step). numpy's per-call cost (about a microsecond) is what a single frame spends its time
on, so this is the same algorithm, step for step and in the same floating-point order, on
3-tuples: :func:`solve_arm_frame` equals ``solve_arm(..., causal=True, prev=...)`` on one
frame (the tests hold it to 1e-12 rad on real recordings and random poses).

Vectors are 3-tuples of floats; NaN follows numpy's rules (a missing direction makes the
frame's angles NaN, an undefined angle is held from ``prev``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .arm7 import SINGULAR_DEG, ArmChain, _perp

_EPS = 1e-12
_NAN = math.nan
_cos, _sin, _atan2, _sqrt, _isnan = math.cos, math.sin, math.atan2, math.sqrt, math.isnan
_TWO_PI = 2.0 * math.pi


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(v):
    return math.sqrt(_dot(v, v))


def _unit(v):
    n = _norm(v)
    if not n > _EPS:  # zero or NaN
        return (_NAN, _NAN, _NAN)
    return (v[0] / n, v[1] / n, v[2] / n)


def _rotate(w, a, v):
    """R(w, a) v (Rodrigues), in :func:`.subproblems.rotate`'s order."""
    wx, wy, wz = w
    vx, vy, vz = v
    d = wx * vx + wy * vy + wz * vz
    c, s = _cos(a), _sin(a)
    return ((vx - d * wx) * c + d * wx + s * (wy * vz - wz * vy),
            (vy - d * wy) * c + d * wy + s * (wz * vx - wx * vz),
            (vz - d * wz) * c + d * wz + s * (wx * vy - wy * vx))


def _wrap(a, centre):
    """numpy's ``centre + (a - centre + pi) % (2 pi) - pi`` (floor modulo, as numpy)."""
    return centre + (a - centre + math.pi) % _TWO_PI - math.pi


def _sub1(w, p, q):
    """:func:`.subproblems.sub1`: (angle, conditioning)."""
    wx, wy, wz = w
    px, py, pz = p
    qx, qy, qz = q
    dp = wx * px + wy * py + wz * pz
    dq = wx * qx + wy * qy + wz * qz
    ax, ay, az = px - dp * wx, py - dp * wy, pz - dp * wz
    bx, by, bz = qx - dq * wx, qy - dq * wy, qz - dq * wz
    a = _atan2((wy * az - wz * ay) * bx + (wz * ax - wx * az) * by + (wx * ay - wy * ax) * bz,
               ax * bx + ay * by + az * bz)
    na = _sqrt(ax * ax + ay * ay + az * az)
    nb = _sqrt(bx * bx + by * by + bz * bz)
    return a, (na if na < nb or _isnan(na) else nb)


def _sub1_angle(w, p, q):
    """The angle of :func:`_sub1` alone."""
    wx, wy, wz = w
    px, py, pz = p
    qx, qy, qz = q
    dp = wx * px + wy * py + wz * pz
    dq = wx * qx + wy * qy + wz * qz
    ax, ay, az = px - dp * wx, py - dp * wy, pz - dp * wz
    bx, by, bz = qx - dq * wx, qy - dq * wy, qz - dq * wz
    return _atan2((wy * az - wz * ay) * bx + (wz * ax - wx * az) * by + (wx * ay - wy * ax) * bz,
                  ax * bx + ay * by + az * bz)


def _sub2(w1, w2, c12, n, nn, p, q):
    """Both solutions of R(w1, a1) R(w2, a2) p = q (``c12 = w1 . w2``, ``n = w1 x w2``,
    ``nn = n . n``); returns ((a1, a1'), (a2, a2'), conditioning)."""
    w1x, w1y, w1z = w1
    w2x, w2y, w2z = w2
    px, py, pz = p
    qx, qy, qz = q
    nx, ny, nz = n
    den = c12 * c12 - 1.0
    w2p = w2x * px + w2y * py + w2z * pz
    w1q = w1x * qx + w1y * qy + w1z * qz
    alpha = (c12 * w2p - w1q) / den
    beta = (c12 * w1q - w2p) / den
    g2 = ((px * px + py * py + pz * pz) - alpha ** 2 - beta ** 2 - 2 * alpha * beta * c12) / nn
    g = _sqrt(g2) if g2 > 0.0 else (_NAN if _isnan(g2) else 0.0)
    bx, by, bz = alpha * w1x + beta * w2x, alpha * w1y + beta * w2y, alpha * w1z + beta * w2z
    c = (bx + g * nx, by + g * ny, bz + g * nz)
    c_ = (bx - g * nx, by - g * ny, bz - g * nz)
    cx, cy, cz = w1y * qz - w1z * qy, w1z * qx - w1x * qz, w1x * qy - w1y * qx
    return ((_sub1_angle(w1, c, q), _sub1_angle(w1, c_, q)),
            (_sub1_angle(w2, p, c), _sub1_angle(w2, p, c_)),
            _sqrt(cx * cx + cy * cy + cz * cz))


def _elbow(w, p, v):
    """The constant part of :func:`.subproblems.sub_angle` (w, p, v fixed): the angles
    with ``p . R(w, a) v = t`` are ``phi +- acos((t - C) / r)``."""
    d = _dot(w, v)
    par = (d * w[0], d * w[1], d * w[2])
    C = _dot(p, par)
    A = _dot(p, (v[0] - par[0], v[1] - par[1], v[2] - par[2]))
    B = _dot(p, _cross(w, v))
    return C, math.hypot(A, B), math.atan2(B, A)


def _violation1(a, j):
    """:func:`.arm7._violation` of one angle; ``j`` = (lo, hi, centre, span) of its joint."""
    below = j[0] - a
    above = a - j[1]
    return ((below if below > 0.0 or _isnan(below) else 0.0)
            + (above if above > 0.0 or _isnan(above) else 0.0)), abs(a - j[2]) / j[3]


def _violation(q, joints):
    """:func:`.arm7._violation` over several joints (the same order of sums)."""
    out = mid = 0.0
    for a, j in zip(q, joints):
        o, m = _violation1(a, j)
        out += o
        mid += m
    return out + 1e-3 * mid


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


def frame_chain(chain: ArmChain) -> FrameChain:
    """The constants of ``chain`` for :func:`solve_arm_frame`."""
    def vec(v):
        return tuple(float(x) for x in v)

    w = tuple(vec(a) for a in chain.axes)

    def pair(a, b):
        n = _cross(a, b)
        return _dot(a, b), n, _dot(n, n)

    lo, hi = vec(chain.lower), vec(chain.upper_limit)
    return FrameChain(w, vec(chain.upper), vec(chain.fore), vec(chain.bar), vec(chain.hand),
                      lo, hi, tuple(0.5 * (a + b) for a, b in zip(lo, hi)),
                      tuple(vec(r) for r in chain.thorax_to_root), vec(_perp(chain.axes[2])),
                      pair(w[0], w[1]), pair(w[5], w[6]),
                      tuple((a, b, 0.5 * (a + b), max(b - a, 1e-9)) for a, b in zip(lo, hi)),
                      _elbow(w[3], vec(chain.upper), vec(chain.fore)),
                      math.sin(math.radians(SINGULAR_DEG)))


def _triad_cols(a, b):
    """Columns a, n, a x n of ``arm7._triad``."""
    n = _unit(_cross(a, b))
    return a, n, _cross(a, n)


def _pick(a1s, a2s, joints, mid):
    c0 = (_wrap(a1s[0], mid[0]), _wrap(a2s[0], mid[1]))
    c1 = (_wrap(a1s[1], mid[0]), _wrap(a2s[1], mid[1]))
    return c1 if _violation(c1, joints) < _violation(c0, joints) else c0


def _finite(v):
    return math.isfinite(v[0]) and math.isfinite(v[1]) and math.isfinite(v[2])


def _root_unit(R, v):
    """unit(R v): a thorax-frame direction in root axes."""
    x, y, z = v
    r0, r1, r2 = R
    return _unit((r0[0] * x + r0[1] * y + r0[2] * z, r1[0] * x + r1[1] * y + r1[2] * z,
                  r2[0] * x + r2[1] * y + r2[2] * z))


def _apply(A, B, v):
    """``triad(A) triad(B)^T v`` for triads given by their columns: sum_k A_k (B_k . v)."""
    vx, vy, vz = v
    c0 = B[0][0] * vx + B[0][1] * vy + B[0][2] * vz
    c1 = B[1][0] * vx + B[1][1] * vy + B[1][2] * vz
    c2 = B[2][0] * vx + B[2][1] * vy + B[2][2] * vz
    a0, a1, a2 = A
    return (a0[0] * c0 + a1[0] * c1 + a2[0] * c2, a0[1] * c0 + a1[1] * c1 + a2[1] * c2,
            a0[2] * c0 + a1[2] * c1 + a2[2] * c2)


def _held(prev, k, centre):
    """An undefined angle: the last frame's, else the range centre (``arm7._fill``)."""
    p = None if prev is None else prev[k]
    return _wrap(p if p is not None and math.isfinite(p) else centre, centre)


def _cost(a, j):
    o, m = _violation1(a, j)
    return o + 1e-3 * m


def solve_arm_frame(fc: FrameChain, upper, fore, bar, hand, prev=None,
                    singular_deg: float = SINGULAR_DEG):
    """Joint angles (list of 7) of one frame from its four segment directions (thorax
    frame, 3-tuples), an undefined angle held from ``prev`` (the last frame's angles) as
    ``solve_arm(causal=True)`` does; all NaN where a direction is missing."""
    R = fc.R
    u, f, b, h = (_root_unit(R, upper), _root_unit(R, fore), _root_unit(R, bar),
                  _root_unit(R, hand))
    if not (_finite(u) and _finite(f) and _finite(b) and _finite(h)):
        return [_NAN] * 7
    w, mid, jt = fc.w, fc.mid, fc.joints
    w0, w1, w2, w3 = w[0], w[1], w[2], w[3]
    s_thr = fc.s_thr if singular_deg == SINGULAR_DEG else math.sin(math.radians(singular_deg))

    # elbow: sub_angle(w3, upper, fore, u . f), its constants precomputed
    C, r, phi = fc.elbow
    x = (_dot(u, f) - C) / r if r > _EPS else _NAN
    delta = _NAN if _isnan(x) else math.acos(max(-1.0, min(x, 1.0)))
    e0, e1 = _wrap(phi + delta, mid[3]), _wrap(phi - delta, mid[3])
    q4 = e1 if _cost(e1, jt[3]) < _cost(e0, jt[3]) else e0
    straight = _norm(_cross(u, f)) < s_thr
    # the upper-arm frame: Rua = triad(u, f) triad(upper, f0)^T
    A = _triad_cols(u, f)
    B = _triad_cols(fc.upper, _rotate(w3, q4, fc.fore))
    c12, n01, nn01 = fc.pair01
    q1s, q2s, _ = _sub2(w0, w1, c12, n01, nn01, w2, _apply(A, B, w2))
    target = _apply(A, B, fc.perp)
    best = best_cost = None
    for j in (0, 1):
        q1, q2 = q1s[j], q2s[j]
        q3 = _sub1_angle(w2, fc.perp, _rotate(w1, -q2, _rotate(w0, -q1, target)))
        cand = [_wrap(q1, mid[0]), _wrap(q2, mid[1]), _wrap(q3, mid[2]), _wrap(q4, mid[3])]
        cost = _violation(cand[:3], jt[:3])
        if best is None:
            best, best_cost = cand, cost
        elif cost < best_cost:
            best = cand
    q = best + [_NAN, _NAN, _NAN]

    if straight:
        q[2] = _held(prev, 2, mid[2])
        q1s, q2s, _ = _sub2(w0, w1, c12, n01, nn01, _rotate(w2, q[2], fc.upper), u)
        q[0], q[1] = _pick(q1s, q2s, jt[:2], mid[:2])

    a3 = _rotate(w0, q[0], _rotate(w1, q[1], w2))
    if _norm(_cross(w0, a3)) < s_thr:  # shoulder singular
        q[0] = _held(prev, 0, mid[0])
        ub = _rotate(w0, -q[0], u)
        q[1] = _wrap(_sub1_angle(w1, _rotate(w2, q[2], fc.upper), ub), mid[1])
        if not straight:
            fb = _rotate(w1, -q[1], _rotate(w0, -q[0], f))
            q[2] = _wrap(_sub1_angle(w2, _rotate(w3, q[3], fc.fore), fb), mid[2])

    # forearm rotation from the wrist bar
    fr = _rotate(w3, -q[3], _rotate(w2, -q[2], _rotate(w1, -q[1], _rotate(w0, -q[0], b))))
    q5, c5 = _sub1(w[4], fc.bar, fr)
    q[4] = _held(prev, 4, mid[4]) if c5 < s_thr or not math.isfinite(q5) else _wrap(q5, mid[4])

    # wrist from the hand vector
    hr = _rotate(w[4], -q[4], _rotate(w3, -q[3], _rotate(w2, -q[2], _rotate(
        w1, -q[1], _rotate(w0, -q[0], h)))))
    c56, n56, nn56 = fc.pair56
    q6s, q7s, c6 = _sub2(w[5], w[6], c56, n56, nn56, fc.hand, hr)
    q[5], q[6] = _pick(q6s, q7s, jt[5:], mid[5:])
    if c6 < s_thr:
        q[5] = _held(prev, 5, mid[5])
        q[6] = _wrap(_sub1_angle(w[6], fc.hand, _rotate(w[5], -q[5], hr)), mid[6])
    return q


# ------------------------------------------------------------ markers to directions
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _chord_centre(marker, proximal, distal, radius, lateral_sign):
    """:func:`.segments.chord_centre` for one frame."""
    if radius <= 0:
        return marker
    line = _unit(_sub(distal, proximal))
    t = _dot(_sub(marker, proximal), line)
    foot = (proximal[0] + t * line[0], proximal[1] + t * line[1], proximal[2] + t * line[2])
    d_vec = _sub(marker, foot)
    d = _norm(d_vec)
    if not d > 1e-12:
        return (_NAN, _NAN, _NAN)
    e1 = (d_vec[0] / d, d_vec[1] / d, d_vec[2] / d)
    e2 = _cross(line, e1)
    s = radius / d
    s = max(-1.0, min(s, 1.0))
    cphi = math.sqrt(1.0 - s * s)
    best = score = None
    for sign in (1.0, -1.0):
        ss = sign * s
        c = tuple(cphi * e1[i] + ss * e2[i] for i in range(3))
        centre = tuple(foot[i] + (d * cphi) * c[i] for i in range(3))
        side = _dot(_sub(marker, centre), _cross(_sub(distal, centre),
                                                 _sub(centre, proximal))) * lateral_sign
        if best is None:
            best, score = centre, side
        elif side > score:
            best = centre
    return best


def thorax_axes(mk: dict):
    """The thorax frame's axes x (left), y (back), z (up) in lab axes, as in
    :func:`.segments.thorax_frame`, from marker positions (name -> 3-tuple)."""
    x = _unit(_sub(mk["LSHO"], mk["RSHO"]))
    z = _unit(_cross(x, _sub(mk["T10"], mk["STRN"])))
    return x, _cross(z, x), z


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
    for v in (_sub(ejc, sjc), _sub(wjc, ejc), _sub(wra, wrb), _sub(mk[s + "FIN"], wjc)):
        v = _unit(v)
        out.append((_dot(x, v), _dot(y, v), _dot(z, v)))
    return out

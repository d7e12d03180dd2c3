"""Paden-Kahan subproblems and the small vector algebra of :mod:`.subproblems`, for one
frame in plain floats (the real-time step: numpy's per-call cost, about a microsecond, is
what a single frame would spend its time on). Each function does the same arithmetic, in
the same order, as its vectorised counterpart, so results agree to rounding.

Vectors are 3-tuples of floats; NaN follows numpy's rules (``unit`` of a zero or NaN
vector is NaN, comparisons with NaN are false).
"""

from __future__ import annotations

import math

_EPS = 1e-12
_NAN = math.nan
_cos, _sin, _atan2, _sqrt, _isnan = math.cos, math.sin, math.atan2, math.sqrt, math.isnan
_TWO_PI = 2.0 * math.pi


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(v):
    return math.sqrt(dot(v, v))


def unit(v):
    n = norm(v)
    if not n > _EPS:  # zero or NaN
        return (_NAN, _NAN, _NAN)
    return (v[0] / n, v[1] / n, v[2] / n)


def rotate(w, a, v):
    """R(w, a) v (Rodrigues), in :func:`.subproblems.rotate`'s order."""
    wx, wy, wz = w
    vx, vy, vz = v
    d = wx * vx + wy * vy + wz * vz
    c, s = _cos(a), _sin(a)
    return ((vx - d * wx) * c + d * wx + s * (wy * vz - wz * vy),
            (vy - d * wy) * c + d * wy + s * (wz * vx - wx * vz),
            (vz - d * wz) * c + d * wz + s * (wx * vy - wy * vx))


def wrap(a, centre):
    """numpy's ``centre + (a - centre + pi) % (2 pi) - pi`` (floor modulo, as numpy)."""
    return centre + (a - centre + math.pi) % _TWO_PI - math.pi


def plane(w, v):
    """``v`` minus its component along the unit axis ``w``."""
    d = w[0] * v[0] + w[1] * v[1] + w[2] * v[2]
    return (v[0] - d * w[0], v[1] - d * w[1], v[2] - d * w[2])


def sub1(w, p, q):
    """:func:`.subproblems.sub1`: (angle, conditioning)."""
    a, b = plane(w, p), plane(w, q)
    na, nb = norm(a), norm(b)
    return _atan2(dot(cross(w, a), b), dot(a, b)), (na if na < nb or _isnan(na) else nb)


def sub1_angle(w, p, q):
    """The angle of :func:`sub1` alone."""
    a, b = plane(w, p), plane(w, q)
    return _atan2(dot(cross(w, a), b), dot(a, b))


def sub2(w1, w2, c12, n, nn, p, q):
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
    # the angles of sub1(w1, c, q) and sub1(w2, p, c) for c = base +- g n: the
    # projections of q on w1's plane and of p on w2's plane are shared by both
    dq = w1x * qx + w1y * qy + w1z * qz
    qpx, qpy, qpz = qx - dq * w1x, qy - dq * w1y, qz - dq * w1z
    dp = w2x * px + w2y * py + w2z * pz
    ppx, ppy, ppz = px - dp * w2x, py - dp * w2y, pz - dp * w2z
    kx, ky, kz = w2y * ppz - w2z * ppy, w2z * ppx - w2x * ppz, w2x * ppy - w2y * ppx
    a1, a2 = [], []
    for sg in (g, -g):
        cx, cy, cz = bx + sg * nx, by + sg * ny, bz + sg * nz
        d = w1x * cx + w1y * cy + w1z * cz
        ax, ay, az = cx - d * w1x, cy - d * w1y, cz - d * w1z
        a1.append(_atan2((w1y * az - w1z * ay) * qpx + (w1z * ax - w1x * az) * qpy
                         + (w1x * ay - w1y * ax) * qpz, ax * qpx + ay * qpy + az * qpz))
        d = w2x * cx + w2y * cy + w2z * cz
        ex, ey, ez = cx - d * w2x, cy - d * w2y, cz - d * w2z
        a2.append(_atan2(kx * ex + ky * ey + kz * ez, ppx * ex + ppy * ey + ppz * ez))
    cx, cy, cz = w1y * qz - w1z * qy, w1z * qx - w1x * qz, w1x * qy - w1y * qx
    return a1, a2, _sqrt(cx * cx + cy * cy + cz * cz)


def violation1(a, j):
    """:func:`.arm7._violation` of one angle; ``j`` = (lo, hi, centre, span) of its joint."""
    below = j[0] - a
    above = a - j[1]
    return ((below if below > 0.0 or _isnan(below) else 0.0)
            + (above if above > 0.0 or _isnan(above) else 0.0)), abs(a - j[2]) / j[3]


def violation(q, joints):
    """:func:`.arm7._violation` over several joints (the same order of sums)."""
    out = mid = 0.0
    for a, j in zip(q, joints):
        o, m = violation1(a, j)
        out += o
        mid += m
    return out + 1e-3 * mid


def pick(a1s, a2s, joints, mid):
    """``arm7._pick``: the solution pair inside (or least outside) the ranges."""
    c0 = (wrap(a1s[0], mid[0]), wrap(a2s[0], mid[1]))
    c1 = (wrap(a1s[1], mid[0]), wrap(a2s[1], mid[1]))
    return c1 if violation(c1, joints) < violation(c0, joints) else c0


def finite(v):
    return math.isfinite(v[0]) and math.isfinite(v[1]) and math.isfinite(v[2])


def mat_vec(R, v):
    """``R v`` for a 3x3 given by its rows (``v @ R.T`` row-wise in numpy)."""
    x, y, z = v
    r0, r1, r2 = R
    return (r0[0] * x + r0[1] * y + r0[2] * z, r1[0] * x + r1[1] * y + r1[2] * z,
            r2[0] * x + r2[1] * y + r2[2] * z)


def root_unit(R, v):
    """unit(R v): a thorax-frame direction in root axes."""
    return unit(mat_vec(R, v))


def in_frame(F, v):
    """``v`` in the frame whose axes (lab) are ``F`` = (x, y, z): ``to_frame`` of one row."""
    x, y, z = F
    return (x[0] * v[0] + x[1] * v[1] + x[2] * v[2], y[0] * v[0] + y[1] * v[1] + y[2] * v[2],
            z[0] * v[0] + z[1] * v[1] + z[2] * v[2])


def mean2(a, b):
    """``0.5 * (a + b)``."""
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]))


def held(prev, k, centre, default=None):
    """An undefined angle: the last frame's, else ``default`` (the range centre when not
    given) (``arm7._fill``)."""
    p = None if prev is None else prev[k]
    return wrap(p if p is not None and math.isfinite(p) else
                (centre if default is None else default), centre)


def range_cost(a, j):
    """:func:`violation` of one angle."""
    o, m = violation1(a, j)
    return o + 1e-3 * m


def diff(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])

"""Vector algebra and the Paden-Kahan rotation subproblems on one frame, compiled.

Vectors are 3-tuples of floats. NaN follows numpy's rules: a missing direction makes
everything computed from it NaN, ``unit`` of a zero vector is NaN, and a comparison
with NaN is false.

``R(w, a) v = v_par + cos a v_perp + sin a (w x v)`` (Rodrigues), ``w`` a unit axis.

* :func:`sub1`: the angle of one rotation about ``w`` taking ``p`` to ``q`` (both
  projected on the plane normal to ``w``), and how well it is defined.
* :func:`sub2`: both angle pairs of ``R(w1, a1) R(w2, a2) p = q``.
* :func:`sub_angle`: both angles ``a`` with ``p . R(w, a) v`` equal to a given value
  (the angle between two segments fixes the one joint between them).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

EPS = 1e-12
NAN = math.nan
TWO_PI = 2.0 * math.pi
#: the arithmetic the IK kernels let the compiler reorder and contract; NaN and inf keep
#: their meaning (no "nnan", "ninf"): a missing direction must still give NaN
FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}


@njit(cache=True, fastmath=FAST)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, fastmath=FAST)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True, fastmath=FAST)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True, fastmath=FAST)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=True, fastmath=FAST)
def scale(s, v):
    return (s * v[0], s * v[1], s * v[2])


@njit(cache=True, fastmath=FAST)
def mean2(a, b):
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]))


@njit(cache=True, fastmath=FAST)
def norm(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@njit(cache=True, fastmath=FAST)
def unit(v):
    """``v / |v|``; NaN for a zero or NaN vector."""
    n = norm(v)
    if not n > EPS:
        return (NAN, NAN, NAN)
    return (v[0] / n, v[1] / n, v[2] / n)


@njit(cache=True, fastmath=FAST)
def finite(v):
    return math.isfinite(v[0]) and math.isfinite(v[1]) and math.isfinite(v[2])


@njit(cache=True, fastmath=FAST)
def all_finite(a):
    """Whether every entry of the 1-D array ``a`` is finite."""
    for k in range(a.shape[0]):
        if not math.isfinite(a[k]):
            return False
    return True


@njit(cache=True, fastmath=FAST)
def row(a, i):
    """Row ``i`` of an (n, 3) array as a tuple."""
    return (a[i, 0], a[i, 1], a[i, 2])


@njit(cache=True, fastmath=FAST)
def mat_vec(R, v):
    """``R v`` for a 3x3 array."""
    return (R[0, 0] * v[0] + R[0, 1] * v[1] + R[0, 2] * v[2],
            R[1, 0] * v[0] + R[1, 1] * v[1] + R[1, 2] * v[2],
            R[2, 0] * v[0] + R[2, 1] * v[1] + R[2, 2] * v[2])


@njit(cache=True, fastmath=FAST)
def in_axes(x, y, z, v):
    """``v`` in the frame whose axes (lab) are ``x``, ``y``, ``z``."""
    return (dot(x, v), dot(y, v), dot(z, v))


@njit(cache=True, fastmath=FAST)
def plane(w, v):
    """``v`` minus its component along the unit axis ``w``."""
    d = dot(w, v)
    return (v[0] - d * w[0], v[1] - d * w[1], v[2] - d * w[2])


@njit(cache=True, fastmath=FAST)
def rotate(w, a, v):
    """``R(w, a) v``."""
    return rotate_cs(w, math.cos(a), math.sin(a), v)


@njit(cache=True, fastmath=FAST)
def rotate_cs(w, c, s, v):
    """``R(w, a) v`` given ``c = cos a``, ``s = sin a``."""
    d = dot(w, v)
    k = cross(w, v)
    return ((v[0] - d * w[0]) * c + d * w[0] + s * k[0],
            (v[1] - d * w[1]) * c + d * w[1] + s * k[1],
            (v[2] - d * w[2]) * c + d * w[2] + s * k[2])


@njit(cache=True, fastmath=FAST)
def wrap(a, centre):
    """``a`` shifted by a multiple of 2 pi to within pi of ``centre``."""
    x = a - centre + math.pi
    r = x - TWO_PI * math.floor(x / TWO_PI)
    if r >= TWO_PI:  # the floor's quotient rounded down at a multiple of 2 pi
        r -= TWO_PI
    elif r < 0.0:
        r += TWO_PI
    return centre + r - math.pi


@njit(cache=True, fastmath=FAST)
def mid(lim, k):
    """The middle of joint ``k``'s range (``lim`` rows: lower, upper)."""
    return 0.5 * (lim[0, k] + lim[1, k])


@njit(cache=True, fastmath=FAST)
def held(prev, has_prev, k, lim, default):
    """An angle a pose leaves undefined, in real time: joint ``k``'s angle in the last
    frame (``prev``, if ``has_prev`` and finite), else ``default``; wrapped near the
    middle of its range."""
    p = prev[k] if has_prev else NAN
    return wrap(p if math.isfinite(p) else default, mid(lim, k))


@njit(cache=True, fastmath=FAST)
def clip(x, lo, hi):
    """``x`` clipped into [lo, hi]; NaN stays NaN."""
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@njit(cache=True, fastmath=FAST)
def angle_between(a, b):
    """The angle [rad] between two directions of any length (NaN if either is)."""
    c = cross(a, b)
    return math.atan2(norm(c), dot(a, b))


@njit(cache=True, fastmath=FAST)
def sub1(w, p, q):
    """(angle of ``R(w, a) p = q`` on the plane normal to ``w``, conditioning: the
    shorter projection's length, near 0 where the angle is undefined)."""
    a, b = plane(w, p), plane(w, q)
    na, nb = norm(a), norm(b)
    cond = na if na < nb or na != na else nb
    return math.atan2(dot(cross(w, a), b), dot(a, b)), cond


@njit(cache=True, fastmath=FAST)
def sub2(w1, w2, p, q):
    """Both solutions of ``R(w1, a1) R(w2, a2) p = q`` (``|p| = |q|``, ``w1 != +-w2``):
    ((a1, a1'), (a2, a2'), conditioning of a1: near 0 where ``q`` lies along ``w1``).
    Without an exact solution (noise) the nearest is returned (the intermediate vector's
    out-of-plane part clamped at 0)."""
    c12 = dot(w1, w2)
    den = c12 * c12 - 1.0
    alpha = (c12 * dot(w2, p) - dot(w1, q)) / den
    beta = (c12 * dot(w1, q) - dot(w2, p)) / den
    n = cross(w1, w2)
    g2 = (dot(p, p) - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / dot(n, n)
    g = math.sqrt(g2) if g2 > 0.0 else (NAN if g2 != g2 else 0.0)
    base = add(scale(alpha, w1), scale(beta, w2))
    c = add(base, scale(g, n))
    a1p = sub1(w1, c, q)[0]
    a2p = sub1(w2, p, c)[0]
    c = add(base, scale(-g, n))
    a1m = sub1(w1, c, q)[0]
    a2m = sub1(w2, p, c)[0]
    return (a1p, a1m), (a2p, a2m), norm(cross(w1, q))


@njit(cache=True, fastmath=FAST)
def sub_angle(w, p, v, target):
    """Both angles ``a`` with ``p . R(w, a) v = target`` (the nearest where out of
    reach), NaN where ``p`` and ``v`` leave the angle undefined."""
    d = dot(w, v)
    par = (d * w[0], d * w[1], d * w[2])
    C = dot(p, par)
    A = dot(p, sub(v, par))
    B = dot(p, cross(w, v))
    r = math.hypot(A, B)
    phi = math.atan2(B, A)
    x = (target - C) / r if r > EPS else NAN
    delta = math.acos(clip(x, -1.0, 1.0))
    return phi + delta, phi - delta


@njit(cache=True, fastmath=FAST)
def violation(q, lo, hi, k0, n):
    """How far angles ``q[0:n]`` lie outside the ranges ``lo[k0:k0+n]``,
    ``hi[k0:k0+n]`` [rad], plus a small pull to each range's middle so that ties go to
    the solution nearer the centre."""
    out = 0.0
    mid = 0.0
    for i in range(n):
        a, lw, hg = q[i], lo[k0 + i], hi[k0 + i]
        below, above = lw - a, a - hg
        out += (below if below > 0.0 or below != below else 0.0)
        out += (above if above > 0.0 or above != above else 0.0)
        mid += abs(a - 0.5 * (lw + hg)) / max(hg - lw, 1e-9)
    return out + 1e-3 * mid


@njit(cache=True, fastmath=FAST)
def chain_link(w, k0, q, n, v):
    """``R_k0(q[0]) ... R_{k0+n-1}(q[n-1]) v``: a link-fixed direction carried through
    ``n`` joints (axes ``w[k0:k0+n]``, zero-pose root axes)."""
    for k in range(n - 1, -1, -1):
        v = rotate(row(w, k0 + k), q[k], v)
    return v


@njit(cache=True, fastmath=FAST)
def chain_back2(w, q, n, a, b):
    """``(R_0(q[0]) ... R_{n-1}(q[n-1]))^T`` applied to two root-axes directions ``a``,
    ``b``: both in the zero-pose frame of link ``n`` (each joint's cosine and sine
    computed once)."""
    for k in range(n):
        c, s = math.cos(-q[k]), math.sin(-q[k])
        a = rotate_cs(row(w, k), c, s, a)
        b = rotate_cs(row(w, k), c, s, b)
    return a, b


def tuple3(v) -> tuple:
    """A length-3 sequence as a tuple of floats (the kernels' vector)."""
    a = np.asarray(v, dtype=np.float64)
    return (float(a[0]), float(a[1]), float(a[2]))


@njit(cache=True, fastmath=FAST)
def root_units(R, V):
    """``unit(R v)`` of every row of ``V`` (T, 3): directions in another frame's axes."""
    T = V.shape[0]
    out = np.empty((T, 3))
    for t in range(T):
        out[t, 0], out[t, 1], out[t, 2] = unit(mat_vec(R, row(V, t)))
    return out


@njit(cache=True, fastmath=FAST)
def turned(V, cos_max, out):
    """``out[t] |= `` the direction ``V[t]`` turned by more than ``acos(cos_max)`` since
    ``V[t - 1]`` (both finite; any length)."""
    for t in range(1, V.shape[0]):
        a, b = unit(row(V, t)), unit(row(V, t - 1))
        if dot(a, b) < cos_max:
            out[t] = True

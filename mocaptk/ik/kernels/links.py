"""Forward kinematics of link directions, compiled: where a joint chain puts its links at
given angles, and how far [rad] they are from given (human) directions.

Each joint's rotation is :func:`.vec.rotate_cs` (Rodrigues), applied from the last joint
to the first: ``R1(q1) ... Rn(qn) v``. NaN angles give NaN directions.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .vec import FAST, angle_between, clip, rotate_cs, row


@njit(cache=True, fastmath=FAST)
def chain_angles(w, q, links, depth, human):  # pragma: no cover - compiled
    """Angles [rad] (T, L) between link ``l``'s direction ``R1 ... R_depth[l] links[l]``
    at ``q`` (T, n) (axes ``w`` (n, 3)) and ``human[t, l]`` (T, L, 3), any length. Each
    joint's cosine and sine are computed once a frame, for every link."""
    T, L = q.shape[0], links.shape[0]
    n = 0
    for li in range(L):
        n = max(n, depth[li])
    cs = np.empty((n, 2))
    out = np.empty((T, L))
    for t in range(T):
        for k in range(n):
            cs[k, 0], cs[k, 1] = math.cos(q[t, k]), math.sin(q[t, k])
        for li in range(L):
            v = row(links, li)
            for k in range(depth[li] - 1, -1, -1):
                v = rotate_cs(row(w, k), cs[k, 0], cs[k, 1], v)
            out[t, li] = angle_between(v, row(human[t], li))
    return out


def link_angles(w: np.ndarray, q: np.ndarray, links, human) -> np.ndarray:
    """:func:`chain_angles` from Python: ``links`` a list of (direction (3,), depth),
    ``human`` a list of (T, 3) directions, one per link."""
    dirs = np.ascontiguousarray([v for v, _ in links], dtype=np.float64)
    depth = np.array([n for _, n in links], dtype=np.int64)
    h = np.ascontiguousarray(np.stack(human, axis=1), dtype=np.float64)
    return chain_angles(np.ascontiguousarray(w, dtype=np.float64),
                        np.ascontiguousarray(q, dtype=np.float64), dirs, depth, h)


#: Iterations of :func:`fit_links` (projected Levenberg-Marquardt).
FIT_ITERATIONS = 15


@njit(cache=True)
def _rotation(a, q, M):  # pragma: no cover - compiled
    """Rodrigues' matrix of the unit axis ``a`` and angle ``q`` into ``M`` (3, 3)."""
    c, s = math.cos(q), math.sin(q)
    x, y, z = a[0], a[1], a[2]
    C = 1.0 - c
    M[0, 0], M[0, 1], M[0, 2] = c + x * x * C, x * y * C - z * s, x * z * C + y * s
    M[1, 0], M[1, 1], M[1, 2] = y * x * C + z * s, c + y * y * C, y * z * C - x * s
    M[2, 0], M[2, 1], M[2, 2] = z * x * C - y * s, z * y * C + x * s, c + z * z * C


@njit(cache=True)
def links_and_axes(w, q, dirs, depth, V, A):  # pragma: no cover - compiled
    """Link directions ``V`` (L, 3) at ``q`` and the joints' axes ``A`` (n, 3) there,
    in root axes: axis k is ``R1 ... R_{k-1} w_k``, and a link's derivative by joint k
    is ``A_k x V`` (k below its depth)."""
    n = q.shape[0]
    P = np.eye(3)
    M = np.empty((3, 3))
    Ps = np.empty((n + 1, 3, 3))
    Ps[0] = P
    for k in range(n):
        for i in range(3):
            A[k, i] = P[i, 0] * w[k, 0] + P[i, 1] * w[k, 1] + P[i, 2] * w[k, 2]
        _rotation(row(w, k), q[k], M)
        P = P @ M
        Ps[k + 1] = P
    for li in range(dirs.shape[0]):
        Pd = Ps[depth[li]]
        for i in range(3):
            V[li, i] = Pd[i, 0] * dirs[li, 0] + Pd[i, 1] * dirs[li, 1] + Pd[i, 2] * dirs[li, 2]


@njit(cache=True)
def _links_cost(w, q, dirs, depth, wt, human, prev, pull, V, A):  # pragma: no cover
    links_and_axes(w, q, dirs, depth, V, A)
    c = 0.0
    for li in range(dirs.shape[0]):
        for i in range(3):
            c += wt[li] * (V[li, i] - human[li, i]) ** 2
    for k in range(q.shape[0]):
        c += pull * (q[k] - prev[k]) ** 2
    return c


@njit(cache=True)
def solve_spd(H, g, x, n):  # pragma: no cover - compiled
    """``x`` = H^-1 g for a symmetric positive definite H (n, n) (Cholesky in place of
    H's lower triangle)."""
    for j in range(n):
        d = H[j, j]
        for k in range(j):
            d -= H[j, k] * H[j, k]
        d = math.sqrt(max(d, 1e-300))
        H[j, j] = d
        for i in range(j + 1, n):
            v = H[i, j]
            for k in range(j):
                v -= H[i, k] * H[j, k]
            H[i, j] = v / d
    for i in range(n):
        v = g[i]
        for k in range(i):
            v -= H[i, k] * x[k]
        x[i] = v / H[i, i]
    for i in range(n - 1, -1, -1):
        v = x[i]
        for k in range(i + 1, n):
            v -= H[k, i] * x[k]
        x[i] = v / H[i, i]


@njit(cache=True)
def inside(lim, q):  # pragma: no cover - compiled
    """Whether every joint of ``q`` (n,) lies inside its range (``lim`` rows: lower,
    upper)."""
    for k in range(q.shape[0]):
        if not lim[0, k] <= q[k] <= lim[1, k]:
            return False
    return True


@njit(cache=True)
def lm_step(H, H0, g, q, lo, hi, fixed, mu, step, qn):  # pragma: no cover - compiled
    """One projected Levenberg-Marquardt step from the normal equations ``H0`` (n, n),
    ``g`` (n,): a joint that is ``fixed``, or at a bound that the step would push past,
    is held (its ``g`` zeroed in place); the others are damped by ``mu``. The new point,
    clipped into [``lo``, ``hi``], goes into ``qn``; returns the largest joint change."""
    n = q.shape[0]
    H[:] = H0
    for k in range(n):
        if fixed[k] or (q[k] <= lo[k] and g[k] > 0.0) or (q[k] >= hi[k] and g[k] < 0.0):
            H[k, :] = 0.0
            H[:, k] = 0.0
            H[k, k] = 1.0
            g[k] = 0.0
        else:
            H[k, k] += mu * (1.0 + H[k, k])
    solve_spd(H, g, step, n)
    moved = 0.0
    for k in range(n):
        qn[k] = clip(q[k] - step[k], lo[k], hi[k])
        moved = max(moved, abs(qn[k] - q[k]))
    return moved


@njit(cache=True)
def lm_accept(q, qn, c, cn, mu):  # pragma: no cover - compiled
    """The step to ``qn`` (cost ``cn``) taken if it lowers the cost ``c``, with less
    damping; else more: (taken, the cost, the damping)."""
    if cn < c:
        q[:] = qn
        return True, cn, max(mu * 0.3, 1e-9)
    return False, c, mu * 10.0


@njit(cache=True)
def fit_links(w, lo, hi, dirs, depth, wt, human, q, prev, pull):  # pragma: no cover
    """``q`` (n,) in place: clipped into [``lo``, ``hi``], then fitted there so that the
    links ``dirs`` (L, 3) at ``depth`` (L,) point along ``human`` (L, 3, unit): the
    least ``sum wt_l |link_l - human_l|^2 + pull |q - prev|^2`` by projected
    Levenberg-Marquardt (a joint at a bound the step would push past it is held).
    Returns the cost."""
    n, nl = q.shape[0], dirs.shape[0]
    for k in range(n):
        q[k] = clip(q[k], lo[k], hi[k])
    V, A = np.empty((nl, 3)), np.empty((n, 3))
    # V, A: always the links and axes at the last point costed, so at q when fresh
    c = _links_cost(w, q, dirs, depth, wt, human, prev, pull, V, A)
    H, H0, g = np.empty((n, n)), np.empty((n, n)), np.empty(n)
    step, qn, J = np.empty(n), np.empty(n), np.zeros((3 * nl, n))
    free = np.zeros(n, dtype=np.bool_)
    mu = 1e-3
    fresh = True
    for _ in range(FIT_ITERATIONS):
        if fresh:
            J[:] = 0.0
            for li in range(nl):
                s = math.sqrt(wt[li])
                for k in range(depth[li]):
                    J[3 * li, k] = s * (A[k, 1] * V[li, 2] - A[k, 2] * V[li, 1])
                    J[3 * li + 1, k] = s * (A[k, 2] * V[li, 0] - A[k, 0] * V[li, 2])
                    J[3 * li + 2, k] = s * (A[k, 0] * V[li, 1] - A[k, 1] * V[li, 0])
            for a in range(n):
                ga = pull * (q[a] - prev[a])
                for li in range(nl):
                    s = math.sqrt(wt[li])
                    for i in range(3):
                        ga += J[3 * li + i, a] * s * (V[li, i] - human[li, i])
                g[a] = ga
                for b in range(n):
                    h = pull if a == b else 0.0
                    for r in range(3 * nl):
                        h += J[r, a] * J[r, b]
                    H0[a, b] = h
        moved = lm_step(H, H0, g, q, lo, hi, free, mu, step, qn)
        cn = _links_cost(w, qn, dirs, depth, wt, human, prev, pull, V, A)
        fresh, c, mu = lm_accept(q, qn, c, cn, mu)
        if moved < 1e-12 or mu > 1e8:
            break
    return c

"""Forward kinematics of link directions, compiled: where a joint chain puts its links at
given angles, and how far [rad] they are from given (human) directions.

``R(w, a) v = v cos a + (w x v) sin a + w (w . v) (1 - cos a)`` (Rodrigues), applied from
the last joint to the first: ``R1(q1) ... Rn(qn) v``. NaN angles give NaN directions.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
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
            v0, v1, v2 = links[li, 0], links[li, 1], links[li, 2]
            for k in range(depth[li] - 1, -1, -1):
                c, s = cs[k, 0], cs[k, 1]
                wx, wy, wz = w[k, 0], w[k, 1], w[k, 2]
                d = (wx * v0 + wy * v1 + wz * v2) * (1.0 - c)
                x = v0 * c + (wy * v2 - wz * v1) * s + wx * d
                y = v1 * c + (wz * v0 - wx * v2) * s + wy * d
                z = v2 * c + (wx * v1 - wy * v0) * s + wz * d
                v0, v1, v2 = x, y, z
            h0, h1, h2 = human[t, li, 0], human[t, li, 1], human[t, li, 2]
            cx, cy, cz = v1 * h2 - v2 * h1, v2 * h0 - v0 * h2, v0 * h1 - v1 * h0
            out[t, li] = math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz),
                                    v0 * h0 + v1 * h1 + v2 * h2)
    return out


def link_angles(w: np.ndarray, q: np.ndarray, links, human) -> np.ndarray:
    """:func:`chain_angles` from Python: ``links`` a list of (direction (3,), depth),
    ``human`` a list of (T, 3) directions, one per link."""
    dirs = np.ascontiguousarray([v for v, _ in links], dtype=np.float64)
    depth = np.array([n for _, n in links], dtype=np.int64)
    h = np.ascontiguousarray(np.stack(human, axis=1), dtype=np.float64)
    return chain_angles(np.ascontiguousarray(w, dtype=np.float64),
                        np.ascontiguousarray(q, dtype=np.float64), dirs, depth, h)

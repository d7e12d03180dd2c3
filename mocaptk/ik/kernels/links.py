"""Forward kinematics of link directions, compiled: where a joint chain puts its links at
given angles, and how far [rad] they are from given (human) directions.

Each joint's rotation is :func:`.vec.rotate_cs` (Rodrigues), applied from the last joint
to the first: ``R1(q1) ... Rn(qn) v``. NaN angles give NaN directions.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .vec import FAST, angle_between, rotate_cs, row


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

"""The choice between an IK subproblem's solutions (branches), frame after frame.

Each Paden-Kahan subproblem 2 (and the elbow's angle) has two solutions. Chosen frame by
frame by their distance outside the joint ranges alone, the choice flips whenever two
poor solutions trade places, and a joint jumps by up to 180 degrees between frames with
the pose hardly changed. Off-line the branch sequence is instead the one that minimises,
over the whole recording,

    sum_t  violation_t(b_t)  +  JUMP_WEIGHT * |c_t(b_t) - c_{t-1}(b_{t-1})|_1

(a two-state Viterbi pass, compiled with numba): a branch is left only where staying
would cost more range violation than the jump it takes. A frame whose chosen branch
differs from the previous frame's is flagged ``branch``. Causal solving (real time)
keeps the frame-by-frame choice; :func:`jump_flags` flags its branch changes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernels.vec import violation

JUMP_WEIGHT = 0.5   # range violation [rad] worth one radian of joint jump
JUMP_DEG = 30.0     # a jump larger than this between frames is a branch change


@njit(cache=True)
def _viterbi(cands, cost, weight):  # pragma: no cover - compiled
    """Branch index (T,) minimising the summed ``cost`` (T, B) plus ``weight`` times the
    wrapped L1 jump between consecutive frames' candidates ``cands`` (T, B, k); a NaN in
    a jump, or a NaN cost, costs nothing."""
    T, B = cost.shape
    K = cands.shape[2]
    total = np.empty((T, B))
    back = np.zeros((T, B), dtype=np.int64)
    for j in range(B):
        total[0, j] = cost[0, j] if cost[0, j] == cost[0, j] else 0.0
    for t in range(1, T):
        for j in range(B):
            best, arg = np.inf, 0
            for i in range(B):
                d = 0.0
                for k in range(K):
                    x = cands[t, j, k] - cands[t - 1, i, k]
                    x += np.pi
                    x = abs(x - 2.0 * np.pi * np.floor(x / (2.0 * np.pi)) - np.pi)
                    if x == x:  # not NaN
                        d += x
                c = total[t - 1, i] + weight * d
                if c < best:
                    best, arg = c, i
            total[t, j] = best + (cost[t, j] if cost[t, j] == cost[t, j] else 0.0)
            back[t, j] = arg
    out = np.empty(T, dtype=np.int64)
    best, arg = np.inf, 0
    for j in range(B):
        if total[T - 1, j] < best:
            best, arg = total[T - 1, j], j
    out[T - 1] = arg
    for t in range(T - 1, 0, -1):
        out[t - 1] = back[t, out[t]]
    return out


def choose(cands: np.ndarray, cost: np.ndarray, *, weight: float = JUMP_WEIGHT
           ) -> np.ndarray:
    """The branch per frame (T,) of candidates ``cands`` (T, B, k) [rad] with range
    costs ``cost`` (T, B): the sequence of least cost plus ``weight`` times the joint
    jumps. Frames with NaN candidates cost nothing to enter or leave."""
    if cost.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    return _viterbi(np.ascontiguousarray(cands, dtype=np.float64),
                    np.ascontiguousarray(cost, dtype=np.float64), float(weight))


@njit(cache=True)
def range_costs(cands, lo, hi, k0):  # pragma: no cover - compiled
    """How far each candidate (T, B, k) of joints ``k0`` on lies outside the ranges
    (:func:`.kernels.vec.violation`): (T, B), NaN where a candidate is."""
    T, B, k = cands.shape
    out = np.empty((T, B))
    for t in range(T):
        for j in range(B):
            out[t, j] = violation(cands[t, j], lo, hi, k0, k)
    return out


def take(cands: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``cands[t, idx[t]]`` for every frame: shape (T, k)."""
    return cands[np.arange(idx.size), idx]


def jump_flags(q: np.ndarray, *, degrees: float = JUMP_DEG) -> np.ndarray:
    """(T,) True where some joint moved more than ``degrees`` since the previous frame."""
    out = np.zeros(q.shape[0], dtype=bool)
    if q.shape[0] > 1:
        with np.errstate(invalid="ignore"):
            out[1:] = (np.abs(np.diff(q, axis=0)) > np.radians(degrees)).any(1)
    return out

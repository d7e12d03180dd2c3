"""The best rotation between two point sets, frame by frame, compiled (numba).

:func:`kabsch_frames` is the kernel behind :func:`mocaptk.rebuild.rigid.kabsch`, which the
rigid, kinematic and whole-body fills call on every frame of a gap and of its
cross-validation stretches. Kabsch's solution is the orthogonal polar factor of the
points' cross-covariance M (with the reflection taken out): here M plus its cofactor
matrix over its norm, which has the same singular vectors, full rank when three donors
span only a plane, and a rotation for its polar factor, found by Higham's scaled Newton
iteration (X <- (g X + X^-T / g) / 2): a few 3 x 3 inverses instead of one LAPACK SVD
call per frame. Where that fails (collinear donors, a reflected fit) the frame falls
back to the SVD, as Kabsch prescribes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _det(a):  # pragma: no cover - compiled
    return (a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
            - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
            + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]))


@njit(cache=True)
def _inv_t(a, d, out):  # pragma: no cover - compiled
    """The transposed inverse of ``a`` (determinant ``d``): its cofactors over d."""
    out[0, 0] = (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]) / d
    out[0, 1] = -(a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0]) / d
    out[0, 2] = (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]) / d
    out[1, 0] = -(a[0, 1] * a[2, 2] - a[0, 2] * a[2, 1]) / d
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) / d
    out[1, 2] = -(a[0, 0] * a[2, 1] - a[0, 1] * a[2, 0]) / d
    out[2, 0] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) / d
    out[2, 1] = -(a[0, 0] * a[1, 2] - a[0, 2] * a[1, 0]) / d
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) / d


@njit(cache=True)
def _frob(a):  # pragma: no cover - compiled
    s = 0.0
    for i in range(3):
        for j in range(3):
            s += a[i, j] * a[i, j]
    return math.sqrt(s)


@njit(cache=True)
def _rotation(H, R):  # pragma: no cover - compiled
    """Kabsch's rotation for the cross-covariance ``H`` (sum of ref_i cur_i^T) into R."""
    M = H.T.copy()
    norm = _frob(M)
    if not math.isfinite(norm):
        R[:, :] = np.nan
        return
    X = np.empty((3, 3))
    d = 0.0
    if norm > 0:
        # M plus its cofactor matrix over its norm: the same singular vectors, and a
        # third singular value where M has none (three donors span only a plane), of
        # the sign that makes the polar factor a rotation.
        Y = np.empty((3, 3))
        _inv_t(M, 1.0, Y)  # the cofactor matrix
        for i in range(3):
            for j in range(3):
                X[i, j] = M[i, j] + Y[i, j] / norm
        d = _det(X)
    if norm > 0 and d > 1e-9 * _frob(X) ** 3:
        for _ in range(40):
            _inv_t(X, d, Y)
            g = math.sqrt(_frob(Y) / _frob(X))
            change = 0.0
            for i in range(3):
                for j in range(3):
                    new = 0.5 * (g * X[i, j] + Y[i, j] / g)
                    change += (new - X[i, j]) ** 2
                    X[i, j] = new
            d = _det(X)
            if change < 1e-26:
                break
        R[:, :] = X
        return
    U, _, Vt = np.linalg.svd(H)
    V = Vt.T.copy()
    if np.linalg.det(V @ U.T) < 0:
        V[:, 2] *= -1.0
    R[:, :] = V @ U.T


@njit(cache=True)
def kabsch_frames(ref, cur, w, R, t):  # pragma: no cover - compiled
    """Per frame f, the rotation R[f] and translation t[f] with cur[f] ~ ref @ R.T + t.

    Args:
        ref: Shape (1, n, 3) (one reference for every frame) or (F, n, 3).
        cur: Shape (F, n, 3).
        w: Shape (F, n): point weights; a zero weight ignores the point (its
            coordinates may be NaN).
        R, t: Outputs, shapes (F, 3, 3) and (F, 3); NaN for a frame with no weight.
    """
    F, n = cur.shape[0], cur.shape[1]
    H = np.empty((3, 3))
    rc = np.empty(3)
    cc = np.empty(3)
    for f in range(F):
        r = ref[0] if ref.shape[0] == 1 else ref[f]
        total = 0.0
        rc[:] = 0.0
        cc[:] = 0.0
        for i in range(n):
            wi = w[f, i]
            if wi > 0:
                total += wi
                for k in range(3):
                    rc[k] += wi * r[i, k]
                    cc[k] += wi * cur[f, i, k]
        if not total > 0:
            R[f] = np.nan
            t[f] = np.nan
            continue
        for k in range(3):
            rc[k] /= total
            cc[k] /= total
        H[:, :] = 0.0
        for i in range(n):
            wi = w[f, i]
            if wi > 0:
                wi /= total
                for a in range(3):
                    ra = wi * (r[i, a] - rc[a])
                    for b in range(3):
                        H[a, b] += ra * (cur[f, i, b] - cc[b])
        _rotation(H, R[f])
        for a in range(3):
            t[f, a] = cc[a] - (R[f, a, 0] * rc[0] + R[f, a, 1] * rc[1] + R[f, a, 2] * rc[2])

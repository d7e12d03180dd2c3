"""Paden-Kahan rotation subproblems, vectorised over frames.

All vectors are free directions (rotations only): shape (T, 3) or (3,), axes unit.
``R(w, a) v = v_par + cos a v_perp + sin a (w x v)`` (Rodrigues).

* :func:`sub1`: the angle of one rotation about ``w`` taking ``p`` to ``q`` (projected on
  the plane normal to ``w``).
* :func:`sub2`: the two angle pairs of ``R(w1, a1) R(w2, a2) p = q``.
* :func:`sub_angle`: the two angles ``a`` for which ``p . R(w, a) v`` equals a given
  value (the angle between two segments fixes one joint between them).
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-12


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product (a (3,) axis against (T, 3) rows is one matrix product)."""
    if np.ndim(a) == 1 and np.ndim(b) == 2:
        return b @ a
    if np.ndim(b) == 1 and np.ndim(a) == 2:
        return a @ b
    return np.einsum("...i,...i->...", a, b)


def unit(v: np.ndarray) -> np.ndarray:
    """Row-wise unit vectors (NaN rows stay NaN; zero rows become NaN)."""
    n = norm(v)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.where(n > _EPS, n, np.nan)


def skew(w: np.ndarray) -> np.ndarray:
    """The 3x3 matrix of ``w x``."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product; a (3,) axis times (T, 3) rows is one matrix product."""
    if np.ndim(a) == 1 and np.ndim(b) == 2:
        return b @ skew(a).T
    return np.cross(a, b)


def norm(v: np.ndarray) -> np.ndarray:
    """Row-wise length."""
    return np.sqrt(dot(v, v))


def rotate(w: np.ndarray, a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``R(w, a) v`` row-wise (Rodrigues); ``a`` shape (T,)."""
    a = np.asarray(a, dtype=float)[..., None]
    par = dot(w, v)[..., None] * w
    out = v - par
    out *= np.cos(a)
    out += par
    out += np.sin(a) * cross(w, v)
    return out


def rotation(w: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Rotation matrices ``R(w, a)``, shape (T, 3, 3)."""
    a = np.asarray(a, dtype=float)
    w = np.broadcast_to(w, a.shape + (3,))
    K = np.zeros(a.shape + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    s, c = np.sin(a)[..., None, None], np.cos(a)[..., None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


def sub1(w: np.ndarray, p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angle ``a`` of ``R(w, a) p = q`` (projections on the plane normal to ``w``).

    Returns:
        (angle [rad] shape (T,), conditioning shape (T,): the smaller of the two
        projections' lengths, 0 where the angle is undefined).
    """
    pp = p - dot(w, p)[..., None] * w
    qp = q - dot(w, q)[..., None] * w
    a = np.arctan2(dot(cross(w, pp), qp), dot(pp, qp))  # w . (pp x qp) = (w x pp) . qp
    cond = np.minimum(norm(pp), norm(qp))
    return a, cond


def sub2(w1: np.ndarray, w2: np.ndarray, p: np.ndarray, q: np.ndarray):
    """Both solutions of ``R(w1, a1) R(w2, a2) p = q`` (``|p| = |q|``, ``w1 != +-w2``).

    Where no exact solution exists (noise), the nearest one is returned (the
    intermediate vector's out-of-plane component is clamped at 0).

    Returns:
        (a1, a2), each shape (T, 2): column k is solution k; and the conditioning of
        ``a1`` (T,), near 0 where ``q`` lies along ``w1`` and ``a1`` is undefined.
    """
    c12 = dot(w1, w2)
    den = c12 * c12 - 1.0
    alpha = (c12 * dot(w2, p) - dot(w1, q)) / den
    beta = (c12 * dot(w1, q) - dot(w2, p)) / den
    n = np.cross(w1, w2)
    g2 = (dot(p, p) - alpha ** 2 - beta ** 2 - 2 * alpha * beta * c12) / dot(n, n)
    g = np.sqrt(np.clip(g2, 0.0, None))
    base = alpha[..., None] * w1 + beta[..., None] * w2
    a1, a2 = [], []
    for sign in (1.0, -1.0):
        c = base + (sign * g)[..., None] * n
        t2, _ = sub1(w2, p, c)
        t1, _ = sub1(w1, c, q)
        a1.append(t1)
        a2.append(t2)
    cond = norm(cross(w1, q))
    return np.stack(a1, -1), np.stack(a2, -1), cond


def sub_angle(w: np.ndarray, p: np.ndarray, v: np.ndarray, target: np.ndarray):
    """Both angles ``a`` with ``p . R(w, a) v = target`` (clamped to the nearest where
    out of reach).

    Returns:
        Shape (T, 2).
    """
    par = dot(w, v)[..., None] * w
    C = dot(p, par)
    A = dot(p, v - par)
    B = dot(p, cross(w, v))
    r = np.hypot(A, B)
    phi = np.arctan2(B, A)
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.arccos(np.clip((target - C) / np.where(r > _EPS, r, np.nan), -1.0, 1.0))
    return np.stack([phi + delta, phi - delta], -1)


def wrap_near(a: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """``a`` shifted by multiples of 2 pi to lie within pi of ``centre``."""
    return centre + (a - centre + np.pi) % (2 * np.pi) - np.pi

"""Rigid marker clusters moving about the lab: ground truth for the rebuild tests."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from mocaptk import Markers

HEAD = ("LFHD", "RFHD", "LBHD", "RBHD")


def rigid_motion(shape, T=300, seed=0):
    """``shape`` (n, 3) carried by a smooth, noise-free rigid motion: (T, n, 3)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 3, T)[:, None]
    rot = Rotation.from_rotvec(np.hstack([np.sin(t * w) for w in rng.uniform(0.5, 2, 3)]))
    move = np.hstack([0.4 * np.cos(t * w) for w in rng.uniform(0.5, 2, 3)])
    return np.einsum("tij,nj->tni", rot.as_matrix(), shape) + move[:, None, :]


def head_parallelogram():
    """LFHD, RFHD, LBHD, RBHD: a parallelogram whose diagonals RBHD-LFHD and RFHD-LBHD
    bisect each other (paper 001 eq. 1-2)."""
    lf, rf = np.array([0.08, 0.07, 0.0]), np.array([0.08, -0.07, 0.01])
    lb = np.array([-0.1, 0.06, 0.03])
    rb = rf + lb - lf
    return np.stack([lf, rf, lb, rb])


def head(T=400, noise=0.0, seed=0) -> Markers:
    """The four head markers moving rigidly, with optional noise."""
    pos = rigid_motion(head_parallelogram(), T=T, seed=seed)
    pos = pos + np.random.default_rng(seed).normal(0, noise, pos.shape) if noise else pos
    return Markers(pos, HEAD, 100.0)

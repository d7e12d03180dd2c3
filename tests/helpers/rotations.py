"""Rotations about an axis by scipy (independent of mocaptk's kernels): the ground truth
the IK tests build their segment directions with."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def rotate(w, a, v) -> np.ndarray:
    """``R(w, a) v`` row-wise: ``a`` (T,) angles about the unit axis ``w`` (3,), ``v``
    (3,) or (T, 3)."""
    a = np.atleast_1d(np.asarray(a, dtype=float))
    rv = np.asarray(w, dtype=float)[None, :] * a[:, None]
    return Rotation.from_rotvec(rv).apply(np.array(np.broadcast_to(v, (a.size, 3))))


def wrap_near(a, centre) -> np.ndarray:
    """``a`` shifted by multiples of 2 pi to lie within pi of ``centre``."""
    return centre + (np.asarray(a) - centre + np.pi) % (2 * np.pi) - np.pi


def chain_directions(chain, q) -> list:
    """The upper arm, forearm, wrist bar and hand of an ArmChain at angles ``q`` (T, 7),
    in the thorax frame: the link directions carried through ``R1(q1) ... Rn(qn)``."""
    out = []
    for v, n in ((chain.upper, 3), (chain.fore, 4), (chain.bar, 5), (chain.hand, 7)):
        d = np.broadcast_to(v, (len(q), 3))
        for k in reversed(range(n)):
            d = rotate(chain.axes[k], q[:, k], d)
        out.append(d @ chain.thorax_to_root)
    return out

"""Synthetic recordings for the speed benchmarks: rigid clusters in smooth motion."""

from __future__ import annotations

import numpy as np

from mocaptk.markers import Markers


def rigid_clusters(T: int = 4000, clusters: int = 11, per: int = 4, *, rate: float = 100.0,
                   noise: float = 0.0005, missing: float = 0.05, mean_gap: int = 20,
                   seed: int = 0) -> tuple[Markers, np.ndarray]:
    """``clusters`` rigid bodies of ``per`` markers each, turning and drifting smoothly,
    with gaps (geometric lengths) until ``missing`` of the samples are gone.

    Returns:
        The gappy markers and the complete positions, shape (T, M, 3).
    """
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    t = np.arange(T) / rate
    M = clusters * per
    pos = np.empty((T, M, 3))
    for c in range(clusters):
        shape = rng.normal(0, 0.06, (per, 3))
        f = rng.uniform(0.2, 1.0, 3)
        rotvec = 0.8 * np.sin(2 * np.pi * f * t[:, None] + rng.uniform(0, 6, 3))
        centre = rng.uniform(-1, 1, 3) + 0.3 * np.sin(2 * np.pi * f[::-1] * t[:, None])
        R = Rotation.from_rotvec(rotvec).as_matrix()
        pos[:, c * per:(c + 1) * per] = np.einsum("tij,nj->tni", R, shape) + centre[:, None]
    truth = pos + rng.normal(0, noise, pos.shape)
    gappy = truth.copy()
    target = int(missing * T * M)
    cut = 0
    while cut < target:
        m, n = int(rng.integers(M)), int(rng.geometric(1 / mean_gap))
        s = int(rng.integers(1, max(2, T - n - 1)))
        cut += int(np.isfinite(gappy[s:s + n, m, 0]).sum())
        gappy[s:s + n, m] = np.nan
    labels = tuple(f"C{c:02d}M{k}" for c in range(clusters) for k in range(per))
    return Markers(gappy, labels, rate), truth

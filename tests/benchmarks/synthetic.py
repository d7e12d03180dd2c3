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


def swinging_arm(T: int = 3000, *, rate: float = 100.0, gap: tuple[int, int] = (1500, 1560),
                 swing: float = 1.2, flex: float = 1.0, noise: float = 2e-4,
                 seed: int = 0) -> tuple[Markers, np.ndarray]:
    """A torso (4 markers), an upper arm (shoulder, upper arm, elbow) turning about the
    shoulder and a forearm (forearm, two wrist markers) bending at the elbow, all slow,
    except that within ``gap`` the shoulder swings out by ``swing`` rad and the elbow
    bends by ``flex`` rad and back; the three forearm markers are missing over
    ``gap``. Nothing measured during the gap shows the elbow bending, and no stretch
    outside it moves as fast: the hard case of the expected error (issue 21).

    Returns:
        The gappy markers (labels T1-T4, SHO, UPA, ELB, FRM, WRA, WRB) and the complete
        positions, shape (T, 10, 3).
    """
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    t = np.arange(T) / rate
    lo, hi = gap
    bump = np.zeros(T)
    bump[lo:hi] = 0.5 * (1 - np.cos(2 * np.pi * np.arange(hi - lo) / (hi - lo)))
    Ru = Rotation.from_euler("z", (0.3 * np.sin(0.3 * t) + swing * bump)[:, None]).as_matrix()
    bend = -(0.6 + 0.2 * np.sin(0.23 * t) + flex * bump)[:, None]
    Rf = Ru @ Rotation.from_euler("y", bend).as_matrix()
    shoulder = np.array([0.0, 0.18, 0.3])
    elbow = shoulder + Ru @ np.array([0.0, 0.0, -0.28])
    pos = np.empty((T, 10, 3))
    pos[:, :4] = [[0, 0.1, 0.3], [0, -0.1, 0.3], [0.08, 0, 0.35], [-0.06, 0.02, 0.2]]
    pos[:, 4:7] = shoulder + np.einsum("tij,kj->tki", Ru, [[0, 0.03, -0.05], [0.03, 0, -0.15],
                                                           [0, 0.02, -0.28]])
    pos[:, 7:10] = elbow[:, None] + np.einsum("tij,kj->tki", Rf, [[0.02, 0, -0.1],
                                                                  [0.03, 0.02, -0.25],
                                                                  [0.03, -0.02, -0.25]])
    truth = pos + 0.002 * np.sin(0.1 * t)[:, None, None] + rng.normal(0, noise, pos.shape)
    gappy = truth.copy()
    gappy[lo:hi, 7:10] = np.nan
    labels = ("T1", "T2", "T3", "T4", "SHO", "UPA", "ELB", "FRM", "WRA", "WRB")
    return Markers(gappy, labels, rate), truth

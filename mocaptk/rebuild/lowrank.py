"""Low-rank fills from the correlations between markers (after Gløersen & Federolf 2016).

Human movement is redundant: the coordinates of neighbouring markers are strongly
correlated even where no rigid body joins them (a marker across a joint, a cluster that
deforms). For one target marker the model takes its most distance-stable neighbours,
learns the principal components of their joint coordinates over the frames where all
are seen, and reconstructs the target in a gap from whatever neighbours are visible in
each frame: a least-squares fit of the component scores to the visible coordinates,
damped (ridge) so that a poorly observed frame stays near the mean.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .rigid import donor_ranking


@dataclass(frozen=True)
class LowRankModel:
    """Principal components of one target marker and its neighbours.

    Attributes:
        target: Column of the target marker.
        columns: Columns of the markers in the model, the target first.
        mean: Shape (3 K,), metres.
        basis: Shape (3 K, r): the first r principal directions.
        sv: Shape (r,): their singular values, scaled to standard deviations in [m].
    """

    target: int
    columns: tuple[int, ...]
    mean: np.ndarray
    basis: np.ndarray
    sv: np.ndarray


def fit_lowrank(pos: np.ndarray, seen: np.ndarray, target: int, *, neighbours: int = 8,
                energy: float = 0.9999, max_frames: int = 1500,
                ranking=None) -> LowRankModel | None:
    """Learn the model for ``target`` (None when too few frames see it with neighbours).

    Args:
        pos: Shape (T, M, 3), metres, NaN where missing.
        seen: Shape (T, M).
        target: Column of the marker to model.
        neighbours: Markers besides the target, the most distance-stable first.
        energy: Fraction of the variance the kept components explain.
        max_frames: Frames (evenly sampled) used for the decomposition.
        ranking: A precomputed :func:`~mocaptk.rebuild.rigid.donor_ranking` result.
    """
    order, _ = ranking if ranking is not None else donor_ranking(pos, seen, target)
    cols = [target]
    for c in order:
        if len(cols) > neighbours:
            break
        if (seen[:, cols + [c]].all(axis=1)).sum() >= 20:
            cols.append(int(c))
    if len(cols) < 3:
        return None
    full = np.flatnonzero(seen[:, cols].all(axis=1))
    if full.size < max(20, len(cols)):
        return None
    pick = full[np.linspace(0, full.size - 1, min(full.size, max_frames)).astype(int)]
    X = pos[pick][:, cols].reshape(pick.size, -1)
    mean = X.mean(axis=0)
    # The principal directions from the (3 K x 3 K) scatter matrix: the same as an SVD
    # of the (frames x 3 K) data, at a fraction of the cost.
    Xc = X - mean
    ev, V = np.linalg.eigh(Xc.T @ Xc)
    order = np.argsort(ev)[::-1]
    var = np.maximum(ev[order], 0.0)
    s, Vt = np.sqrt(var), V[:, order].T
    r = int(np.searchsorted(np.cumsum(var) / max(var.sum(), 1e-300), energy) + 1)
    r = min(r, Vt.shape[0], 3 * (len(cols) - 1) - 1)
    sv = s[:r] / np.sqrt(max(pick.size - 1, 1))
    return LowRankModel(target, tuple(cols), mean, Vt[:r].T, sv)


def fill_lowrank(model: LowRankModel, pos: np.ndarray, seen: np.ndarray, start: int,
                 stop: int, *, noise: float = 0.001) -> np.ndarray | None:
    """Reconstruct the model's target over one gap from the visible neighbours.

    Args:
        model: From :func:`fit_lowrank`.
        pos: Shape (T, M, 3).
        seen: Shape (T, M).
        start, stop: The gap.
        noise: Measurement noise in [m]; the scores are damped by the ratio of the
            noise variance to each component's variance (probabilistic PCA).

    Returns:
        Shape (stop - start, 3), or None when a frame of the gap has fewer than two
        neighbours visible.
    """
    cols = list(model.columns)
    vis = seen[start:stop, cols[1:]]
    if (vis.sum(axis=1) < 2).any():
        return None
    n = stop - start
    out = np.empty((n, 3))
    X = pos[start:stop, cols].reshape(n, -1) - model.mean
    # Frames with the same visible neighbours share one solve.
    if vis.all():
        patterns, inverse = vis[:1], np.zeros(n, dtype=np.int64)
    elif vis.shape[1] <= 63:  # each row's pattern as the bits of one integer
        code = vis.astype(np.int64) @ (np.int64(1) << np.arange(vis.shape[1], dtype=np.int64))
        _, first, inverse = np.unique(code, return_index=True, return_inverse=True)
        patterns = vis[first]
    else:
        patterns, inverse = np.unique(vis, axis=0, return_inverse=True)
    prior = noise ** 2 / np.maximum(model.sv, 1e-9) ** 2
    for k, pattern in enumerate(patterns):
        rows = np.flatnonzero(inverse.ravel() == k)
        obs = np.flatnonzero(np.repeat(np.r_[False, pattern], 3))
        A = model.basis[obs]
        z = np.linalg.solve(A.T @ A + np.diag(prior), A.T @ X[rows][:, obs].T)
        out[rows] = (model.basis[:3] @ z).T + model.mean[:3]
    return out

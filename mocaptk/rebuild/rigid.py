"""Rigid-symmetry fills (paper 001, "Block 2", SPEC section 2 eq. 1-2).

A missing marker of a rigid cluster is placed from the cluster's other markers: the
cluster's shape is known from frames where every marker is seen, the visible donors are
fitted to it (Kabsch's SVD solution, at least three non-collinear donors) and the
missing marker follows the fitted motion. The parallelogram rule of paper 001 eq. 2 is
the special case of four markers whose diagonals bisect each other.

Donors come from the marker set's clusters; where none is declared they are chosen from
the data: the markers whose distance to the target varies least where both are seen.
"""

from __future__ import annotations

import numpy as np

from ..errors import MocaptkError
from .polar import kabsch_frames

#: Donors whose distance to the target varies more than this (standard deviation, m)
#: are not used.
MAX_DONOR_SD = 0.02
#: The donors' reference shape must span a plane: its second singular value, in [m].
MIN_SPREAD = 0.01


def kabsch(ref: np.ndarray, cur: np.ndarray,
           weights: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Best rotation and translation taking ``ref`` onto ``cur`` (least squares).

    Kabsch's solution, frame by frame, by the compiled kernel
    :func:`.polar.kabsch_frames`.

    Args:
        ref: Reference points, shape (n, 3) or (T, n, 3), metres.
        cur: Current points, shape (T, n, 3).
        weights: Optional (T, n) point weights; a zero weight ignores the point in that
            frame (its coordinates may then be NaN).

    Returns:
        ``R`` shape (T, 3, 3) and ``t`` shape (T, 3) with ``cur ≈ ref @ R.T + t``.
    """
    cur = np.ascontiguousarray(cur, dtype=np.float64)
    T, n = cur.shape[0], cur.shape[1]
    ref = np.ascontiguousarray(ref, dtype=np.float64)
    if ref.ndim == 2:
        ref = ref[None]
    w = (np.ones((T, n)) if weights is None
         else np.ascontiguousarray(np.broadcast_to(weights, (T, n)), dtype=np.float64))
    R, t = np.empty((T, 3, 3)), np.empty((T, 3))
    if T:
        kabsch_frames(ref, cur, w, R, t)
    return R, t


def place(ref_donors: np.ndarray, ref_target: np.ndarray, cur_donors: np.ndarray,
          weights: np.ndarray | None = None) -> np.ndarray:
    """Where the target is when the donors move from their reference to ``cur_donors``.

    Args:
        ref_donors: Shape (n, 3): the donors in the reference shape.
        ref_target: Shape (3,): the target in the same reference.
        cur_donors: Shape (T, n, 3).
        weights: Optional (T, n): which donors count in each frame (see :func:`kabsch`).

    Returns:
        Shape (T, 3).
    """
    R, t = kabsch(ref_donors, cur_donors, weights)
    return np.einsum("tij,j->ti", R, ref_target) + t


def spread(points: np.ndarray) -> float:
    """Second singular value of centred points, shape (n, 3): zero when collinear."""
    if points.shape[0] < 3:
        return 0.0
    return float(np.linalg.svd(points - points.mean(axis=0), compute_uv=False)[1])


def donor_ranking(pos: np.ndarray, seen: np.ndarray, target: int, *,
                  max_frames: int = 1500) -> tuple[np.ndarray, np.ndarray]:
    """Other markers ordered by how constant their distance to ``target`` stays.

    Args:
        pos: Shape (T, M, 3), metres, NaN where missing.
        seen: Shape (T, M).
        target: Column of the marker to fill.
        max_frames: Frames sampled (evenly) for the statistics.

    Returns:
        Columns, best first, and the standard deviation of each one's distance in [m];
        markers seen with the target in fewer than 10 frames are left out.
    """
    T = pos.shape[0]
    sub = np.unique(np.linspace(0, T - 1, min(T, max_frames)).astype(int)) if T else []
    d = np.linalg.norm(pos[sub] - pos[sub, target][:, None, :], axis=-1)
    both = seen[sub] & seen[sub, target][:, None]
    n = both.sum(axis=0)
    d = np.where(both, d, 0.0)
    mean = d.sum(axis=0) / np.maximum(n, 1)
    sd = np.sqrt(np.where(both, (d - mean) ** 2, 0.0).sum(axis=0) / np.maximum(n - 1, 1))
    ok = n >= 10
    ok[target] = False
    cols = np.flatnonzero(ok)
    order = cols[np.argsort(sd[cols], kind="stable")]
    return order, sd[order]


def mean_shape(points: np.ndarray, *, iterations: int = 3) -> np.ndarray:
    """The average shape of a cluster over frames (generalised Procrustes).

    Args:
        points: Shape (F, n, 3), every marker seen in every frame.

    Returns:
        Shape (n, 3), in the pose of the first frame.
    """
    shape = points[0]
    for _ in range(iterations):
        R, t = kabsch(points, np.broadcast_to(shape, points.shape))
        aligned = np.einsum("tij,tnj->tni", R, points) + t[:, None, :]
        shape = aligned.mean(axis=0)
    return shape


def fill_rigid(pos: np.ndarray, seen: np.ndarray, target: int, donors, start: int,
               stop: int, *, reference: str = "ends", shape: np.ndarray | None = None
               ) -> np.ndarray | None:
    """Fill one gap of ``target`` from rigid donors.

    Each frame uses the donors seen in it; a frame with fewer than three is left NaN.

    Args:
        pos: Shape (T, M, 3), metres.
        seen: Shape (T, M).
        target: Column of the marker to fill.
        donors: Columns of the donors.
        start, stop: The gap, frames ``start .. stop - 1``.
        reference: ``"ends"``: the shape is taken at the measured frames just before and
            just after the gap, and the two placements are blended linearly in time
            (exact at both ends, so the fill joins the measurement without a step);
            ``"mean"``: one average shape from every frame where all are seen.
        shape: For ``"mean"``, a precomputed :func:`mean_shape` of ``[target, *donors]``.

    Returns:
        Shape (stop - start, 3), NaN in frames with too few donors; None when no frame
        can be filled or there is no frame to learn the shape from.
    """
    donors = list(donors)
    T = pos.shape[0]
    if len(donors) < 3:
        return None
    cur = pos[start:stop, donors]
    vis = seen[start:stop, donors]
    members = [target, *donors]
    if reference == "mean":
        if shape is None:
            shape = cluster_shape(pos, seen, members)
        if shape is None or spread(shape[1:]) < MIN_SPREAD:
            return None
        return _masked(place(shape[1:], shape[0], cur, vis.astype(float)), vis)
    if reference != "ends":
        raise MocaptkError(f"reference must be 'ends' or 'mean', not {reference!r}")
    refs = [f for f in (start - 1, stop)
            if 0 <= f < T and seen[f, target] and seen[f, donors].sum() >= 3]
    if not refs:
        return None
    if spread(pos[refs[0], donors][seen[refs[0], donors]]) < MIN_SPREAD:
        return None  # (nearly) collinear donors leave the rotation undetermined
    n = stop - start
    # Both references in one batched fit: rows 0..n-1 from the first, n.. the second.
    ok = seen[refs][:, donors]  # (R, n_donors)
    ref = np.repeat(np.where(ok[:, :, None], pos[refs][:, donors], 0.0), n, axis=0)
    w = (np.tile(vis, (len(refs), 1)) & np.repeat(ok, n, axis=0)).astype(float)
    R, t = kabsch(ref, np.tile(cur, (len(refs), 1, 1)), w)
    tgt = np.repeat(pos[refs, target], n, axis=0)
    fit = np.einsum("tij,tj->ti", R, tgt) + t
    fit[w.sum(axis=1) < 3] = np.nan
    fits = [fit[k * n:(k + 1) * n] for k in range(len(refs))]
    if np.isnan(fit).all():
        return None
    if len(fits) == 1:
        return fits[0]
    lam = (np.arange(1, n + 1) / (n + 1))[:, None]
    both = (1 - lam) * fits[0] + lam * fits[1]
    # Where only one side's donors are visible, that side alone.
    return np.where(np.isnan(both), np.where(np.isnan(fits[0]), fits[1], fits[0]), both)


def _masked(values: np.ndarray, vis: np.ndarray) -> np.ndarray | None:
    """NaN in frames with fewer than three donors; None if that is every frame."""
    few = vis.sum(axis=1) < 3
    if few.all():
        return None
    values[few] = np.nan
    return values


def cluster_shape(pos: np.ndarray, seen: np.ndarray, members) -> np.ndarray | None:
    """:func:`mean_shape` over (up to 200 of) the frames where all ``members`` are seen."""
    full = np.flatnonzero(seen[:, list(members)].all(axis=1))
    if full.size == 0:
        return None
    pick = full[np.linspace(0, full.size - 1, min(full.size, 200)).astype(int)]
    return mean_shape(pos[pick][:, list(members)])


def fill_parallelogram(pos: np.ndarray, seen: np.ndarray, target: int, diagonals,
                       start: int, stop: int) -> np.ndarray | None:
    """Paper 001 eq. 2: the fourth corner of a parallelogram from the other three.

    Args:
        pos: Shape (T, M, 3).
        seen: Shape (T, M).
        target: Column of the missing corner.
        diagonals: ``((a, b), (c, d))`` columns: the two diagonals, which bisect each
            other, so ``a + b = c + d``; ``target`` is one of the four.
        start, stop: The gap.

    Returns:
        Shape (stop - start, 3), or None if another corner is missing in the gap.
    """
    (a, b), (c, d) = diagonals
    if target in (a, b):
        same, other = (b if target == a else a), (c, d)
        p, q, r = other[0], other[1], same
    else:
        same, other = (d if target == c else c), (a, b)
        p, q, r = other[0], other[1], same
    cols = [p, q, r]
    if not seen[start:stop, cols].all():
        return None
    return pos[start:stop, p] + pos[start:stop, q] - pos[start:stop, r]

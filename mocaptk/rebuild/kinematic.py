"""Fills that survive a whole-limb occlusion: the marker in the frame of a visible segment.

When the wrist, elbow and finger of one arm are gone together, no rigid donor of their
own segment is left, and a spline in the room's coordinates must also bridge the body's
own travel and turning. Both fills here first express the marker in a *reference frame*
built from markers that stay visible throughout the gap (the nearest, most
distance-stable ones: the upper arm, else the thorax), so what is left to bridge is the
limb's motion relative to its parent:

- :func:`fill_kinematic`: the frame is built on a chain of three markers, each the most
  distance-stable to the one before (the wrist bar, its forearm, the elbow), so it
  follows the anchor's own segment however the joints above it turn; the relative
  trajectory is bridged by a spline and its distance to the anchor (the segment length)
  is held, interpolated linearly between the ends; Vicon Nexus's kinematic fill and Tits
  et al. 2018's soft skeleton constraints in their simplest form;
- :func:`fill_body`: the relative position is predicted from every other marker that
  is visible, in the same frame, by a ridge regression learned on the trial's complete
  frames (the whole-body intercorrelations of Gløersen & Federolf 2016), with the ridge
  chosen by generalised cross-validation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .continuity import fill_spline
from .rigid import MIN_SPREAD, kabsch, spread

#: Measured frames used on each side of a gap by the kinematic fill.
CONTEXT = 60


def to_local(pos: np.ndarray, donors, ref: np.ndarray, frames: np.ndarray):
    """Rotation and translation (shapes (F, 3, 3), (F, 3)) of the reference frame at
    ``frames``: the donors' reference shape ``ref`` fitted onto their positions."""
    return kabsch(ref, pos[frames][:, list(donors)])


def chain_frames(pos: np.ndarray, chain, frames: np.ndarray):
    """Rotation and translation (shapes (F, 3, 3), (F, 3)) of the frame on three markers
    ``chain`` = (a, b, c) at ``frames``: origin at a, x from b to a, z normal to the
    plane of the three; NaN rows where they are collinear.

    It turns with the segment b-a exactly, its roll set by the plane with c; a frame
    fitted to all three (Kabsch) would turn halfway with c whenever the joint between b
    and c bends.
    """
    p = pos[frames][:, list(chain)]
    with np.errstate(invalid="ignore", divide="ignore"):
        x = p[:, 0] - p[:, 1]
        x /= np.linalg.norm(x, axis=1, keepdims=True)
        z = np.cross(x, p[:, 2] - p[:, 1])
        z /= np.linalg.norm(z, axis=1, keepdims=True)
    return np.stack([x, np.cross(z, x), z], axis=2), p[:, 0]


def fill_kinematic(pos: np.ndarray, seen: np.ndarray, target: int, chain, start: int,
                   stop: int) -> np.ndarray | None:
    """Bridge one gap in the frame of ``chain`` (see the module docstring).

    Args:
        pos: Shape (T, M, 3), metres.
        seen: Shape (T, M).
        target: Column of the marker to fill.
        chain: Three columns measured throughout ``[start - 1, stop]``, see
            :func:`chain_frames`; the first is the anchor whose distance to the target
            is held.
        start, stop: The gap.

    Returns:
        Shape (stop - start, 3), or None when there is no measured context on both
        sides or the chain is (nearly) collinear.
    """
    chain = list(chain)[:3]
    T = pos.shape[0]
    if len(chain) < 3 or start == 0 or stop >= T:
        return None
    if spread(pos[start - 1, chain]) < MIN_SPREAD:
        return None
    lo, hi = max(start - CONTEXT, 0), min(stop + CONTEXT, T)
    frames = np.arange(lo, hi)
    ok = seen[lo:hi, chain].all(axis=1)
    ok[start - lo:stop - lo] = True  # guaranteed by the caller
    R, t = chain_frames(pos, chain, frames[ok])
    good = np.isfinite(R).all(axis=(1, 2))
    rows = np.flatnonzero(ok)
    if not good[(rows >= start - lo) & (rows < stop - lo)].all():
        return None
    ok[rows[~good]] = False  # collinear context frames are not used
    if not ok[stop - lo]:
        return None
    R, t = R[good], t[good]
    local = np.full((hi - lo, 3), np.nan)
    local[ok] = _local(pos[frames[ok], target][:, None], R, t)[:, 0]
    have = ok & seen[lo:hi, target]
    f = fill_spline(local, have, start - lo, stop - lo, degree=3, smooth=True)
    if f is None:
        return None
    a, b = local[start - lo - 1], local[stop - lo]  # from the anchor, the origin
    n = stop - start
    lam = np.arange(1, n + 1) / (n + 1)
    length = (1 - lam) * np.linalg.norm(a) + lam * np.linalg.norm(b)
    norm = np.linalg.norm(f, axis=1, keepdims=True)
    f = np.where(norm > 1e-9, f / np.maximum(norm, 1e-12) * length[:, None], f)
    pick = np.searchsorted(np.flatnonzero(ok), np.arange(start - lo, stop - lo))
    return _scene(f, R[pick], t[pick])  # rows of R, t for the gap's frames


@dataclass(frozen=True)
class BodyModel:
    """A ridge regression of one marker on the visible others, in a reference frame.

    Attributes:
        target: Column of the predicted marker.
        predictors: Columns of the markers it is predicted from.
        donors: Columns whose shape ``ref`` defines the reference frame.
        ref: Shape (len(donors), 3): the donors' mean shape.
        x_mean, y_mean: Means of the predictors' (3 P,) and the target's (3,) local
            coordinates.
        coef: Shape (3 P, 3).
    """

    target: int
    predictors: tuple[int, ...]
    donors: tuple[int, ...]
    ref: np.ndarray
    x_mean: np.ndarray
    y_mean: np.ndarray
    coef: np.ndarray


def fit_body(pos: np.ndarray, seen: np.ndarray, target: int, predictors, donors, *,
             exclude: slice | None = None, max_frames: int = 600) -> BodyModel | None:
    """Learn :class:`BodyModel` on the frames where every marker involved is measured.

    Args:
        pos, seen: The recording, shapes (T, M, 3) and (T, M).
        target: The marker to predict.
        predictors: The markers it is predicted from.
        donors: At least three of them, defining the reference frame.
        exclude: Frames not used for training (cross-validation).
        max_frames: Frames (evenly sampled) used for the fit.
    """
    from .rigid import mean_shape

    predictors, donors = list(predictors), list(donors)
    use = seen[:, [target, *predictors]].all(axis=1)
    if exclude is not None:
        use = use.copy()
        use[exclude] = False
    full = np.flatnonzero(use)
    if full.size < max(30, len(predictors)):
        return None
    pick = full[np.linspace(0, full.size - 1, min(full.size, max_frames)).astype(int)]
    ref = mean_shape(pos[pick[::max(1, pick.size // 20)]][:, donors], iterations=2)
    if spread(ref) < MIN_SPREAD:
        return None
    R, t = to_local(pos, donors, ref, pick)
    X = _local(pos[pick][:, predictors], R, t).reshape(pick.size, -1)
    Y = _local(pos[pick, target][:, None], R, t).reshape(pick.size, 3)
    xm, ym = X.mean(axis=0), Y.mean(axis=0)
    coef = ridge_gcv(X - xm, Y - ym)
    return BodyModel(target, tuple(predictors), tuple(donors), ref, xm, ym, coef)


def fill_body(model: BodyModel, pos: np.ndarray, seen: np.ndarray, start: int,
              stop: int) -> np.ndarray | None:
    """The model's prediction over frames ``[start, stop)`` (None if a predictor is
    missing in one of them)."""
    if not seen[start:stop, list(model.predictors)].all():
        return None
    return predict(model, pos, np.arange(start, stop))


def predict(model: BodyModel, pos: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """The model's prediction at ``frames``, where every predictor is measured."""
    R, t = to_local(pos, model.donors, model.ref, frames)
    X = _local(pos[frames][:, list(model.predictors)], R, t).reshape(frames.size, -1)
    y = (X - model.x_mean) @ model.coef + model.y_mean
    return _scene(y, R, t)


def _local(points: np.ndarray, R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points (F, K, 3) in the frames (R, t) of each row."""
    return np.einsum("fji,fkj->fki", R, points - t[:, None, :])


def _scene(points: np.ndarray, R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points (F, 3) given in the frames (R, t) of each row, back in the scene."""
    return np.einsum("fij,fj->fi", R, points) + t


def ridge_gcv(X: np.ndarray, Y: np.ndarray, grid: int = 25) -> np.ndarray:
    """Ridge coefficients, shape (p, q), of centred ``Y`` (n, q) on centred ``X`` (n, p),
    the penalty chosen by generalised cross-validation (Golub, Heath & Wahba 1979) over a
    log grid, from one eigendecomposition of ``X.T @ X``."""
    n = X.shape[0]
    ev, V = np.linalg.eigh(X.T @ X)
    # Directions of (numerically) no variance carry no information: below 1 um RMS,
    # or 1e-12 of the largest variance.
    keep = ev > max(float(ev.max(initial=0.0)) * 1e-12, n * 1e-12)
    if not keep.any():
        return np.zeros((X.shape[1], Y.shape[1]))
    ev, V = ev[keep], V[:, keep]
    XtY = V.T @ (X.T @ Y)  # = diag(s) U^T Y
    UtY2 = XtY ** 2 / ev[:, None]
    resid0 = float(np.sum(Y ** 2) - np.sum(UtY2))  # outside the span of X
    lams = ev.max() * np.logspace(-9, 0, grid)
    f = ev[None, :] / (ev[None, :] + lams[:, None])  # (grid, r)
    rss = resid0 + ((1 - f) ** 2 * UtY2.sum(axis=1)[None, :]).sum(axis=1)
    score = rss / np.maximum(n - f.sum(axis=1), 1e-9) ** 2
    lam = lams[int(np.argmin(score))]
    return V @ (XtY / (ev + lam)[:, None])

"""Distance constraint (paper 001 eq. 3, SPEC section 2.3).

A marker that turns about a point at a known radius (the finger marker about the wrist
centre) is pulled back onto the shell ``r0 ± eps`` around that point when it leaves it:

    o = mean(centre markers),  r = |x - o|
    x <- o + (r0 + eps) unit(x - o)   if r >= r0 + eps
    x <- o + (r0 - eps) unit(x - o)   if r <= r0 - eps
    x unchanged                        otherwise

``r0`` is measured on the frames where the marker and its centre markers are all seen.
The paper takes it as one constant; real hands flex (in btk_shd01 the finger-to-wrist
radius ranges from 12 to 73 mm), so for a filled frame mocaptk uses the radius measured
nearest in time on either side of it, interpolated linearly: the constant of the paper
wherever the radius is constant, and no damage where it is not.
"""

from __future__ import annotations

import numpy as np


def reference_radius(pos: np.ndarray, seen: np.ndarray, marker: int, centre,
                     frames: np.ndarray | None = None):
    """The reference radius ``r0``, in [m].

    Args:
        pos: Shape (T, M, 3), metres.
        seen: Shape (T, M), True where measured (not filled).
        marker: Column of the constrained marker.
        centre: Columns whose mean is the centre.
        frames: Frame indices to give ``r0`` for (interpolated in time between the
            measured radii); None for the median over all measured frames.

    Returns:
        A float (``frames`` None), an array shaped like ``frames``, or None when the
        marker and its centre are never seen together.
    """
    centre = list(centre)
    both = np.flatnonzero(seen[:, [marker, *centre]].all(axis=1))
    if not both.size:
        return None
    o = pos[both][:, centre].mean(axis=1)
    r = np.linalg.norm(pos[both, marker] - o, axis=1)
    if frames is None:
        return float(np.median(r))
    return np.interp(frames, both, r)


def constrain_distance(x: np.ndarray, o: np.ndarray, r0, eps: float) -> np.ndarray:
    """Eq. 3 over frames: ``x`` and ``o`` shape (T, 3), ``r0`` a float or shape (T,),
    metres; returns the new ``x``.

    Frames where ``x`` or ``o`` is NaN, or ``x`` sits on the centre, are returned as
    they came.
    """
    v = x - o
    r = np.linalg.norm(v, axis=1)
    target = np.where(r >= r0 + eps, r0 + eps, np.where(r <= r0 - eps, r0 - eps, r))
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(r > 0, target / r, 1.0)
    scale = np.where(np.isfinite(scale), scale, 1.0)
    return o + v * scale[:, None]

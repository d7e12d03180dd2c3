"""Continuity fills (paper 001, "Block 1"): a marker's gap bridged from its own trajectory.

Off-line the gap is bridged from both sides by a smoothing spline fitted to the measured
samples around it, in the manner of Woltring's GCVSPL that Vicon Nexus uses: the spline
may stay within the measurement noise of the samples (estimated from their second
differences) instead of threading every noisy sample, then an end correction makes it
meet the measured samples beside the gap exactly, so the filled trajectory has no step.
A trajectory that is a polynomial of the spline's degree is reproduced exactly. The
real-time (causal) variant is :class:`mocaptk.rebuild.causal.CausalFiller`.

Every function here takes one gap ``[start, stop)`` of one marker and returns the filled
samples, shape (stop - start, 3) in metres, or None when it cannot fill it.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.interpolate import CubicSpline, make_interp_spline, splev, splrep

from ..errors import MocaptkError


def context(seen: np.ndarray, start: int, stop: int, n: int) -> np.ndarray:
    """Frame indices of up to ``n`` measured samples on each side of a gap.

    Args:
        seen: Shape (T,), True where the marker is measured.
        start, stop: The gap, frames ``start .. stop - 1``.
        n: Samples wanted per side; the run stops at the next gap.
    """
    before = seen[max(start - n, 0):start][::-1]
    after = seen[stop:stop + n]
    lo = start - (int(np.argmin(before)) if not before.all() else before.size)
    hi = stop + (int(np.argmin(after)) if not after.all() else after.size)
    return np.r_[lo:start, stop:hi]


def noise_sd(y: np.ndarray) -> float:
    """Measurement noise of evenly sampled values, from their second differences.

    White noise of variance s2 gives second differences of variance 6 s2; the median
    absolute deviation keeps real accelerations from inflating the estimate.
    """
    if y.shape[0] < 5:
        return 0.0
    d2 = y[2:] - 2 * y[1:-1] + y[:-2]
    mad = _median(np.abs(d2 - _median(d2)))
    return float(np.mean(1.4826 * mad) / np.sqrt(6.0))


def _median(x: np.ndarray) -> np.ndarray:
    """Median along the first axis (``np.median``'s result, with less overhead)."""
    n = x.shape[0]
    k = n // 2
    if n % 2:
        return np.partition(x, k, axis=0)[k]
    p = np.partition(x, (k - 1, k), axis=0)
    return 0.5 * (p[k - 1] + p[k])


def fill_spline(pos: np.ndarray, seen: np.ndarray, start: int, stop: int, *,
                degree: int = 3, smooth: bool = True, n_context: int | None = None,
                extrapolate: bool = False) -> np.ndarray | None:
    """Bridge one gap with a smoothing spline of ``degree`` (3 or 5).

    Args:
        pos: One marker's trajectory, shape (T, 3), metres.
        seen: Shape (T,), True where measured.
        start, stop: The gap.
        degree: 3 (cubic) or 5 (quintic).
        smooth: Let the spline stay within the noise of the samples (a smoothing
            spline); False threads every sample (interpolation), better on data that
            was already filtered.
        n_context: Measured samples used per side (default: the gap's length, at least
            ``2 * degree`` and at most 60; ``degree + 1`` when interpolating).
        extrapolate: Allow a gap at the start or end of the trial (one side only).

    Returns:
        Shape (stop - start, 3), or None when too few samples surround the gap.
    """
    if degree not in (3, 5):
        raise MocaptkError(f"the spline degree must be 3 or 5, not {degree}")
    if n_context is None:
        n_context = int(np.clip(stop - start, 2 * degree, 60)) if smooth else degree + 1
    n = n_context
    idx = context(seen, start, stop, n)
    left, right = idx[idx < start], idx[idx >= stop]
    two_sided = left.size and right.size
    if not two_sided and not extrapolate:
        return None
    if idx.size < degree + 1 or (two_sided and min(left.size, right.size) < 2):
        return None
    y = pos[idx]
    if not smooth:
        # An interpolating spline is linear in the samples: one cached matrix per layout.
        W = _bridge(int(left.size), int(right.size), stop - start, degree)
        return W @ y
    # Frames are the abscissa: knots, noise and smoothing are then in per-frame terms.
    s = idx.size * noise_sd(y) ** 2 if smooth else 0.0
    gap = np.arange(start, stop)
    out = np.empty((gap.size, 3))
    ends = np.r_[start - 1, stop]
    fit_ends = np.empty((2, 3))
    for c in range(3):
        tck = splrep(idx, y[:, c], k=degree, s=s)
        out[:, c] = splev(gap, tck, ext=0)
        fit_ends[:, c] = splev(ends, tck, ext=0)
    return out + end_correction(pos, seen, start, stop, fit_ends)


@functools.lru_cache(maxsize=4096)
def _bridge(n_left: int, n_right: int, n: int, degree: int) -> np.ndarray:
    """Weights, shape (n, n_left + n_right), of the interpolating spline (not-a-knot)
    through ``n_left`` samples before and ``n_right`` after a gap of ``n`` frames,
    evaluated in the gap."""
    x = np.r_[np.arange(-n_left, 0), np.arange(n, n + n_right)].astype(float)
    W = make_interp_spline(x, np.eye(x.size), k=degree)(np.arange(n, dtype=float))
    W.flags.writeable = False
    return W


def end_correction(pos: np.ndarray, seen: np.ndarray, start: int, stop: int,
                   fit_ends: np.ndarray) -> np.ndarray:
    """Offsets that make a fill meet the measured samples on both sides of its gap.

    ``fit_ends`` is the fill's own value at frames ``start - 1`` and ``stop``
    (shape (2, 3)); the offset is linear across the gap, and constant when the gap
    touches an end of the trial.

    Returns:
        Shape (stop - start, 3), to add to the fill.
    """
    T = pos.shape[0]
    d0 = pos[start - 1] - fit_ends[0] if start > 0 and seen[start - 1] else None
    d1 = pos[stop] - fit_ends[1] if stop < T and seen[stop] else None
    n = stop - start
    if d0 is None and d1 is None:
        return np.zeros((n, 3))
    if d0 is None or d1 is None:  # a trial end: keep the measured side's offset throughout
        return np.broadcast_to(d1 if d0 is None else d0, (n, 3)).copy()
    w = (np.arange(1, n + 1) / (n + 1))[:, None]
    return (1 - w) * d0 + w * d1


def fill_linear(pos: np.ndarray, seen: np.ndarray, start: int, stop: int) -> np.ndarray | None:
    """Straight line between the samples on either side (the simplest baseline)."""
    T = pos.shape[0]
    if start == 0 or stop >= T or not (seen[start - 1] and seen[stop]):
        return None
    w = (np.arange(1, stop - start + 1) / (stop - start + 1))[:, None]
    return (1 - w) * pos[start - 1] + w * pos[stop]


def fill_cubic_global(pos: np.ndarray, seen: np.ndarray, start: int,
                      stop: int) -> np.ndarray | None:
    """Interpolating cubic spline through every measured sample of the marker.

    The classic "spline fill" baseline (``scipy.interpolate.CubicSpline``, not-a-knot).
    """
    T = pos.shape[0]
    if start == 0 or stop >= T or seen.sum() < 4:
        return None
    frames = np.flatnonzero(seen)
    return CubicSpline(frames, pos[frames], axis=0)(np.arange(start, stop))

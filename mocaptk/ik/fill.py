"""Angles where a pose leaves them undefined (singular poses), from the frames around.

Off-line, such an angle is interpolated (on the unwrapped angle) between the
neighbouring well-defined frames, and :func:`soft_fill` fades into that interpolation as
the angle's conditioning falls, so that noise the ill-conditioning amplifies is faded
out instead of switched off at a threshold. Causally (real time) the last well-defined
frame's angle is held. Either way the result is brought back within pi of the joint's
range centre; where no frame defines the angle, it takes a default (the robot's neutral
angle).
"""

from __future__ import annotations

import numpy as np


def wrap_near(a, centre):
    """``a`` shifted by multiples of 2 pi to lie within pi of ``centre``."""
    return centre + (a - centre + np.pi) % (2 * np.pi) - np.pi


def fill(angle: np.ndarray, bad: np.ndarray, centre: float, *, causal: bool = False,
         prev: float | None = None, default: float | None = None) -> np.ndarray:
    """``angle`` (T,) with its ``bad`` frames taken from the well-defined ones:
    interpolated between the neighbours, or with ``causal`` held from the last good frame
    (``prev``, the frame before this block, where there is none). ``default``: where
    nothing is known (``centre`` when not given)."""
    default = centre if default is None else default
    if not bad.any():
        return angle
    good = ~bad & np.isfinite(angle)
    out = angle.copy()
    if causal:
        idx = np.where(good, np.arange(angle.size), -1)
        last = np.maximum.accumulate(idx)
        held = np.where(last >= 0, angle[np.maximum(last, 0)],
                        prev if prev is not None and np.isfinite(prev) else default)
        out[bad] = wrap_near(held[bad], centre)
        return out
    if not good.any():
        return np.where(bad, wrap_near(default, centre), angle)
    idx = np.arange(angle.size)
    un = np.unwrap(angle[good])
    out[bad] = wrap_near(np.interp(idx[bad], idx[good], un), centre)
    return out


def soft_fill(angle: np.ndarray, cond: np.ndarray, s_lo: float, s_hi: float, centre: float,
              default: float) -> tuple[np.ndarray, np.ndarray]:
    """Off-line: (angle, weak frames) with the angle blended, as its conditioning ``cond``
    falls from ``s_hi`` to ``s_lo``, into the one interpolated from the well-conditioned
    frames (``cond >= s_hi``; ``default`` where there are none). Below ``s_lo`` the
    angle is all interpolated, as :func:`fill` does."""
    x = np.clip((np.nan_to_num(cond, nan=0.0) - s_lo) / (s_hi - s_lo), 0.0, 1.0)
    wgt = x * x * (3.0 - 2.0 * x)
    wgt[~np.isfinite(angle)] = 0.0
    weak = wgt < 1.0
    if not weak.any():
        return angle, weak
    base = fill(angle, weak, centre, default=default)
    d = (np.nan_to_num(angle - base) + np.pi) % (2 * np.pi) - np.pi
    return wrap_near(base + wgt * d, centre), weak

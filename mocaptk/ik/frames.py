"""The human body frames the IK reads segments in, and the initial-pose template.

* Thorax frame (Plug-in Gait markers; :func:`thorax_frame`): x = unit(LSHO - RSHO) to
  the subject's left, z = unit(x cross (T10 - STRN)) up, y = z cross x backward.
* Body frame (:func:`body_frame`; Pepper's and NAO's torso axes): y = unit(left shoulder -
  right shoulder), z an upward torso direction made normal to y, x = y cross z forward.
* MediaPipe world landmarks (x to the subject's left, y down, z away from the camera)
  come into body-like axes by :data:`WORLD_TO_BODY`.
* :func:`initial_pose`: what a measure is read against, its median over the first
  :data:`TEMPLATE_SECONDS` of frames that have it (paper 000 III-B).
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError
from .kernels.markers import thorax_all

TEMPLATE_SECONDS = 0.5   # the initial pose is measured over the first half second
_EPS = 1e-12

# world-landmark axes -> body axes (x forward, y left, z up)
WORLD_TO_BODY = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product."""
    return np.einsum("...i,...i->...", a, b)


def unit(v: np.ndarray) -> np.ndarray:
    """Row-wise unit vectors (NaN rows stay NaN; zero rows become NaN: a division by NaN
    is quiet, so no floating-point state needs changing)."""
    n = np.sqrt(dot(v, v))[..., None]
    return v / np.where(n > _EPS, n, np.nan)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (..., 3) arrays (``np.cross`` costs tens of microseconds
    in argument handling, which a single frame in real time would spend its time on)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def to_frame(F: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors ``v`` (T, 3), lab axes, in the frames ``F`` (T, 3, 3) (columns the axes)."""
    return np.einsum("tji,tj->ti", F, v)


def thorax_frame(lsho, rsho, t10, strn) -> np.ndarray:
    """The thorax frame per frame, (T, 3, 3): columns x (left), y (back), z (up)."""
    P = np.ascontiguousarray(np.stack([lsho, rsho, t10, strn], axis=1), dtype=np.float64)
    return thorax_all(P)


def body_frame(left_sh, right_sh, up) -> np.ndarray:
    """Frames (T, 3, 3), columns x (forward), y (left), z (up), from the shoulders and an
    upward torso direction."""
    y = unit(left_sh - right_sh)
    z = unit(up - dot(up, y)[:, None] * y)
    return np.stack([cross(y, z), y, z], axis=-1)


def template_frames(rate: float) -> int:
    """How many frames the initial pose is measured over at ``rate`` [Hz]."""
    return max(1, round(TEMPLATE_SECONDS * rate))


def initial_pose(x: np.ndarray, rate: float) -> np.ndarray:
    """Median over the first :func:`template_frames` frames where ``x`` (T, ...) is
    finite."""
    n = template_frames(rate)
    finite = np.isfinite(x).all(axis=tuple(range(1, x.ndim)))
    idx = np.flatnonzero(finite)[:n]
    if idx.size == 0:
        raise DataError("no frame with the initial pose: every landmark is missing at the "
                        "start")
    return np.median(x[idx], axis=0)

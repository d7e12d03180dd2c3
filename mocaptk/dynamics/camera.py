"""The camera (SPEC section 9): a pinhole with known intrinsics, its orientation fixed
(the camera frame is the world frame: x right, y down, z forward), and the shoulder's
position in it fitted per frame by least squares on the 2D reprojection, with a
smoothness term on its velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.optimize import least_squares

from ..errors import ConfigError, DataError

MIN_DEPTH = 0.05  # [m] a point nearer than this (or behind the camera) cannot be imaged
SMOOTH_M = 0.02   # [m] expected change of the shoulder's position between frames


@dataclass(frozen=True)
class Camera:
    """Pinhole intrinsics in [px]: ``u = fx X / Z + cx``, ``v = fy Y / Z + cy``; image
    ``width`` x ``height`` [px]."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: float
    height: float

    @classmethod
    def from_fov(cls, fov_deg: float, width: float, height: float) -> Camera:
        """The camera with horizontal field of view ``fov_deg`` [deg], square pixels and
        the principal point at the image centre."""
        if not 1.0 < fov_deg < 179.0:
            raise ConfigError(f"field of view {fov_deg:g} deg must lie between 1 and 179")
        f = 0.5 * width / math.tan(math.radians(fov_deg) / 2.0)
        return cls(f, f, width / 2.0, height / 2.0, float(width), float(height))

    def __post_init__(self):
        vals = (self.fx, self.fy, self.cx, self.cy, self.width, self.height)
        if not all(np.isfinite(v) and v > 0 for v in vals):
            raise ConfigError(f"camera intrinsics and image size must be positive, not "
                              f"fx {self.fx:g} fy {self.fy:g} cx {self.cx:g} cy {self.cy:g} "
                              f"size {self.width:g} x {self.height:g}")

    @property
    def diagonal(self) -> float:
        """The image diagonal, in [px]."""
        return math.hypot(self.width, self.height)

    def project(self, P: np.ndarray) -> np.ndarray:
        """Pixels (..., 2) of camera-frame points ``P`` (..., 3)."""
        return np.stack([self.fx * P[..., 0] / P[..., 2] + self.cx,
                         self.fy * P[..., 1] / P[..., 2] + self.cy], axis=-1)

    def project_jacobian(self, P: np.ndarray) -> np.ndarray:
        """d pixels / d point, (..., 2, 3)."""
        X, Y, Z = P[..., 0], P[..., 1], P[..., 2]
        J = np.zeros(P.shape[:-1] + (2, 3))
        J[..., 0, 0] = self.fx / Z
        J[..., 0, 2] = -self.fx * X / Z ** 2
        J[..., 1, 1] = self.fy / Z
        J[..., 1, 2] = -self.fy * Y / Z ** 2
        return J


def _linear(cam: Camera, rel: np.ndarray, uv: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """Per frame, the translation T (3,) that makes ``(u - cx) Z = fx X`` and
    ``(v - cy) Z = fy Y`` hold best for the points ``T + rel`` (linear in T)."""
    T = np.full((len(rel), 3), np.nan)
    for t in range(len(rel)):
        rows, rhs = [], []
        for k in np.flatnonzero(seen[t]):
            (X, Y, Z), (u, v) = rel[t, k], uv[t, k]
            rows += [[-cam.fx, 0.0, u - cam.cx], [0.0, -cam.fy, v - cam.cy]]
            rhs += [cam.fx * X - (u - cam.cx) * Z, cam.fy * Y - (v - cam.cy) * Z]
        if len(rows) >= 4:
            T[t] = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)[0]
    return T


def fit_shoulder(cam: Camera, rel: np.ndarray, uv: np.ndarray, *, sigma_px: float = 2.0,
                 smooth_m: float = SMOOTH_M, path=None, first_frame: int = 0) -> np.ndarray:
    """The shoulder's position in the camera frame, (T, 3) [m].

    Args:
        rel: The arm's points relative to the shoulder (T, K, 3) [m] (the shoulder itself
            is ``0``), in camera axes.
        uv: Their pixels (T, K, 2); NaN where not seen.
        sigma_px: The landmarks' pixel noise: the reprojection residual's scale.
        smooth_m: The expected change of the position between frames.
        first_frame: The file's number of the first frame, for errors.
    """
    seen = np.isfinite(uv).all(-1) & np.isfinite(rel).all(-1)
    T0 = _linear(cam, rel, uv, seen)
    ok = np.isfinite(T0).all(1)
    if ok.sum() < 2:
        raise DataError("fewer than two frames show the arm's landmarks in the image",
                        path=path)
    near = T0[ok, 2] - np.nanmax(np.abs(rel[ok, :, 2]), axis=1)
    if np.any(near < MIN_DEPTH):
        bad = int(np.flatnonzero(ok)[np.argmax(near < MIN_DEPTH)])
        raise DataError(f"the camera puts the arm behind it (frame {first_frame + bad}): check the "
                        "intrinsics and the image size", path=path)
    frames = np.arange(len(T0))
    T0 = np.column_stack([np.interp(frames, frames[ok], T0[ok, k]) for k in range(3)])
    n = len(rel)
    idx = np.argwhere(seen)
    ft, fk = idx[:, 0], idx[:, 1]
    target = uv[ft, fk]

    def fun(x):
        Tr = x.reshape(n, 3)
        r = (cam.project(Tr[ft] + rel[ft, fk]) - target) / sigma_px
        return np.r_[r.ravel(), (np.diff(Tr, axis=0) / smooth_m).ravel()]

    m = 2 * len(ft)
    rows = np.repeat(np.arange(m), 3)
    cols = (3 * np.repeat(ft, 2)[:, None] + np.arange(3)).ravel()
    d = np.arange(3 * (n - 1))
    srows = np.r_[m + d, m + d]
    scols = np.r_[d, d + 3]
    sval = np.r_[-np.ones(d.size), np.ones(d.size)] / smooth_m

    def jac(x):
        Tr = x.reshape(n, 3)
        J = cam.project_jacobian(Tr[ft] + rel[ft, fk]) / sigma_px  # (m/2, 2, 3)
        return sparse.csr_matrix((np.r_[J.ravel(), sval], (np.r_[rows, srows],
                                                            np.r_[cols, scols])),
                                 shape=(m + 3 * (n - 1), 3 * n))

    sol = least_squares(fun, T0.ravel(), jac=jac, method="trf", x_scale="jac")
    return sol.x.reshape(n, 3)

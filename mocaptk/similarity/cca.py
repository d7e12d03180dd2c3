"""The linear baseline: canonical correlation analysis on the same anchor features, in
the same API as :class:`~.gplvm.SharedGPLVM`, so that users can see what the GP-LVM's
nonlinear shared space buys. Ridge-regularised (with N = 50 anchors and some 20-40
features per space, plain CCA finds perfect and meaningless correlations)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gplvm import _standardise

RIDGE = 0.1  # added to each space's covariance, in units of its mean variance


def _inv_sqrt(C: np.ndarray) -> np.ndarray:
    w, V = np.linalg.eigh(C)
    return (V / np.sqrt(np.maximum(w, 1e-12))) @ V.T


@dataclass
class LinearShared:
    """Shared space of the first ``n_shared`` canonical directions of the two spaces."""

    n_shared: int
    mean_h: np.ndarray
    mean_n: np.ndarray
    Wh: np.ndarray  # (D_H, q)
    Wn: np.ndarray  # (D_N, q)
    correlations: np.ndarray

    @classmethod
    def fit(cls, H: np.ndarray, N: np.ndarray, *, n_shared: int = 10) -> LinearShared:
        H, N = np.asarray(H, float), np.asarray(N, float)
        mh, sh = _standardise(H)
        mn, sn = _standardise(N)
        A, B = (H - mh) / sh, (N - mn) / sn
        n = len(A)
        Caa, Cbb, Cab = A.T @ A / n, B.T @ B / n, A.T @ B / n
        Caa += RIDGE * np.trace(Caa) / len(Caa) * np.eye(len(Caa))
        Cbb += RIDGE * np.trace(Cbb) / len(Cbb) * np.eye(len(Cbb))
        Ia, Ib = _inv_sqrt(Caa), _inv_sqrt(Cbb)
        U, s, Vt = np.linalg.svd(Ia @ Cab @ Ib)
        q = min(n_shared, len(s))
        return cls(q, mh, mn, Ia @ U[:, :q] / sh, Ib @ Vt[:q].T / sn, s[:q])

    def shared_human(self, H: np.ndarray) -> np.ndarray:
        return (np.atleast_2d(H) - self.mean_h) @ self.Wh

    def shared_robot(self, N: np.ndarray) -> np.ndarray:
        return (np.atleast_2d(N) - self.mean_n) @ self.Wn

    def distance(self, H: np.ndarray, N: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.shared_human(H) - self.shared_robot(N), axis=1) \
            / self.n_shared

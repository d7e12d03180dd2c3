"""The fit's analytic Jacobian (Pinocchio's RNEA derivatives, the manifold's, the
projection's) against central differences of its own residuals."""

from __future__ import annotations

import numpy as np
from helpers import arm_sim as S

from mocaptk.dynamics import arm as A
from mocaptk.dynamics.fit import Fit
from mocaptk.io import read_markers


def test_jacobian_equals_finite_differences(tmp_path, monkeypatch):
    mo = S.free_fall(duration=0.2)
    world, img = S.landmarks(mo, rng=np.random.default_rng(1))
    m = read_markers(S.write_mediapipe(tmp_path / "a.json", mo.time, world, img))
    seen = {}

    def capture(p, **kw):
        seen["p"] = p
        raise RuntimeError("captured")

    monkeypatch.setattr(A, "solve", capture)
    try:
        A.arm_dynamics(m, camera=S.CAMERA, substeps=2)
    except RuntimeError:
        pass
    f = Fit(seen["p"])
    x = np.random.default_rng(0).normal(0, 0.05, f.n)
    r, J = f._evaluate(x)
    assert np.array_equal(r, f.fun(x))
    J = J.toarray()
    eps = 1e-6
    num = np.column_stack([(f.fun(x + eps * e) - f.fun(x - eps * e)) / (2 * eps)
                           for e in np.eye(f.n)])
    assert np.abs(num - J).max() < 1e-7 * np.abs(J).max()

"""The single fills against exact answers: rigid motion, polynomials, eq. 1-3."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.rigid import head_parallelogram, rigid_motion
from scipy.spatial.transform import Rotation

from mocaptk.rebuild import constrain_distance, fill_parallelogram, fill_rigid, fill_spline, kabsch
from mocaptk.rebuild.continuity import fill_cubic_global, fill_linear


def test_kabsch_recovers_a_known_rotation():
    rng = np.random.default_rng(1)
    ref = rng.normal(size=(5, 3))
    R = Rotation.random(4, random_state=2).as_matrix()
    t = rng.normal(size=(4, 3))
    cur = np.einsum("tij,nj->tni", R, ref) + t[:, None]
    R_, t_ = kabsch(ref, cur)
    np.testing.assert_allclose(R_, R, atol=1e-12)
    np.testing.assert_allclose(t_, t, atol=1e-12)


def test_parallelogram_rule_is_exact_on_rigid_motion():
    pos = rigid_motion(head_parallelogram())
    seen = np.ones(pos.shape[:2], dtype=bool)
    seen[100:160, 2] = False  # LBHD
    # eq. 2: LBHD = RBHD + LFHD - RFHD; diagonals (RBHD, LFHD), (RFHD, LBHD)
    f = fill_parallelogram(pos, seen, 2, ((3, 0), (1, 2)), 100, 160)
    assert np.abs(f - pos[100:160, 2]).max() < 1e-9


def test_parallelogram_refuses_when_another_corner_is_missing():
    pos = rigid_motion(head_parallelogram())
    seen = np.ones(pos.shape[:2], dtype=bool)
    seen[100:160, 2] = False
    seen[150, 0] = False
    assert fill_parallelogram(pos, seen, 2, ((3, 0), (1, 2)), 100, 160) is None


@pytest.mark.parametrize("reference", ["ends", "mean"])
def test_rigid_fill_is_exact_on_rigid_motion(reference):
    rng = np.random.default_rng(3)
    pos = rigid_motion(rng.normal(0, 0.08, (5, 3)), seed=4)
    seen = np.ones(pos.shape[:2], dtype=bool)
    seen[40:200, 0] = False
    f = fill_rigid(pos, seen, 0, [1, 2, 3, 4], 40, 200, reference=reference)
    assert np.abs(f - pos[40:200, 0]).max() < 1e-9


def test_rigid_fill_uses_the_donors_each_frame_has():
    rng = np.random.default_rng(5)
    pos = rigid_motion(rng.normal(0, 0.08, (5, 3)), seed=6)
    seen = np.ones(pos.shape[:2], dtype=bool)
    seen[40:100, 0] = False
    seen[50:70, 1] = False  # one donor drops out: three remain
    seen[80:90, 1:3] = False  # two drop out: too few there
    f = fill_rigid(pos, seen, 0, [1, 2, 3, 4], 40, 100)
    ok = np.isfinite(f).all(axis=1)
    np.testing.assert_array_equal(~ok, np.isin(np.arange(40, 100), np.arange(80, 90)))
    assert np.abs(f[ok] - pos[40:100, 0][ok]).max() < 1e-9


def test_rigid_fill_refuses_collinear_or_too_few_donors():
    line = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [0.05, 0.1, 0]], float)
    pos = rigid_motion(line)
    seen = np.ones(pos.shape[:2], dtype=bool)
    seen[10:20, 4] = False
    assert fill_rigid(pos, seen, 4, [0, 1, 2, 3], 10, 20) is None
    assert fill_rigid(pos, seen, 4, [0, 1], 10, 20) is None


def polynomial(T, degree, seed=0):
    rng = np.random.default_rng(seed)
    t = np.linspace(-1, 1, T)[:, None]
    coef = rng.normal(size=(degree + 1, 3))
    return sum(coef[k] * t ** k for k in range(degree + 1))


@pytest.mark.parametrize("degree", [3, 5])
@pytest.mark.parametrize("smooth", [True, False])
def test_spline_is_exact_on_polynomials_of_its_degree(degree, smooth):
    y = polynomial(200, degree)
    seen = np.ones(200, dtype=bool)
    for s, e in ((20, 25), (60, 100), (130, 190)):
        seen[s:e] = False
    for s, e in ((20, 25), (60, 100), (130, 190)):
        f = fill_spline(y, seen, s, e, degree=degree, smooth=smooth)
        assert np.abs(f - y[s:e]).max() < 1e-9, (s, e)


def test_spline_does_not_extrapolate_unless_asked():
    y = polynomial(100, 3)
    seen = np.ones(100, dtype=bool)
    seen[:10] = False
    assert fill_spline(y, seen, 0, 10) is None
    f = fill_spline(y, seen, 0, 10, extrapolate=True)
    assert np.abs(f - y[:10]).max() < 1e-6


def test_spline_fill_meets_noisy_samples_without_a_step():
    rng = np.random.default_rng(0)
    y = polynomial(300, 3) + rng.normal(0, 0.001, (300, 3))
    seen = np.ones(300, dtype=bool)
    seen[100:140] = False
    f = fill_spline(y, seen, 100, 140)
    # the first and last filled samples continue from the measured neighbours
    step = np.median(np.linalg.norm(np.diff(y, axis=0), axis=1))
    assert np.linalg.norm(f[0] - y[99]) < 3 * step
    assert np.linalg.norm(f[-1] - y[140]) < 3 * step


def test_baselines_linear_and_global_cubic():
    y = polynomial(100, 1)
    seen = np.ones(100, dtype=bool)
    seen[30:50] = False
    assert np.abs(fill_linear(y, seen, 30, 50) - y[30:50]).max() < 1e-12
    y3 = polynomial(100, 3)
    assert np.abs(fill_cubic_global(y3, seen, 30, 50) - y3[30:50]).max() < 1e-9


class TestDistanceConstraint:
    """SPEC eq. 3: the three cases."""

    o = np.zeros((1, 3))
    r0, eps = 0.05, 0.003

    def radius(self, x):
        return float(np.linalg.norm(constrain_distance(x, self.o, self.r0, self.eps)))

    def test_too_far_is_pulled_to_r0_plus_eps(self):
        x = np.array([[0.06, 0.0, 0.0]])
        assert self.radius(x) == pytest.approx(self.r0 + self.eps, abs=1e-15)

    def test_too_close_is_pushed_to_r0_minus_eps(self):
        x = np.array([[0.0, 0.03, 0.0]])
        assert self.radius(x) == pytest.approx(self.r0 - self.eps, abs=1e-15)

    def test_within_the_band_is_unchanged(self):
        x = np.array([[0.0, 0.0, 0.051]])
        np.testing.assert_array_equal(constrain_distance(x, self.o, self.r0, self.eps), x)

    def test_direction_is_kept(self):
        x = np.array([[0.03, 0.04, 0.05]])
        new = constrain_distance(x, self.o, self.r0, self.eps)
        np.testing.assert_allclose(new / np.linalg.norm(new), x / np.linalg.norm(x))

    def test_nan_and_centre_pass_through(self):
        x = np.array([[np.nan, 0, 0], [0, 0, 0]])
        out = constrain_distance(x, np.zeros((2, 3)), self.r0, self.eps)
        assert np.isnan(out[0, 0]) and (out[1] == 0).all()

"""The gap solver's parts: the candidates' weights (minimum variance of their mean under
a shrunk covariance) and the motion's departure from an interpolation."""

from __future__ import annotations

import numpy as np

from mocaptk.markers import Markers
from mocaptk.rebuild.solver import (CUBIC_BEND_MAX, SHRINK, GapSolver, best_weights,
                                    shrunk_weights)


def test_two_candidates_match_the_closed_form():
    a, b, c = 4.0, 1.0, 1.5  # variances and covariance
    w, mse = shrunk_weights(np.array([[a, c], [c, b]]))
    cs = (1 - SHRINK) * c
    w1 = (b - cs) / (a + b - 2 * cs)
    assert np.allclose(w, [w1, 1 - w1])
    assert np.isclose(mse, w1 ** 2 * a + (1 - w1) ** 2 * b + 2 * w1 * (1 - w1) * cs)


def test_correlated_candidates_share_their_weight_and_the_mean_is_better():
    """Two candidates share an error component, a third is independent; all have the
    same variance. Inverse-variance weights (1/3 each) count the shared error twice."""
    rng = np.random.default_rng(1)

    def draw(k):
        z, n = rng.normal(size=(k, 1)), rng.normal(size=(k, 3))
        return np.hstack([np.sqrt(0.8) * z + np.sqrt(0.2) * n[:, :2], n[:, 2:]])

    w, _ = best_weights(draw(5000))
    # Halfway shrunk, the covariance 0.8 between the first two counts as 0.4: the third
    # weighs 1 / (1 + 2 / 1.4) = 0.41 (0.47 at the true covariance, 1/3 ignoring it).
    assert abs(w[2] - 0.41) < 0.03 and np.isclose(w.sum(), 1.0) and (w >= 0).all()
    fresh = draw(200_000)  # the mean's error: 0.48 against 0.51 for equal weights
    assert np.mean((fresh @ w) ** 2) < 0.96 * np.mean((fresh @ np.full(3, 1 / 3)) ** 2)


def test_a_worse_copy_of_a_candidate_gets_no_weight():
    rng = np.random.default_rng(2)
    e = rng.normal(size=(500, 1))
    errors = np.hstack([e, 3 * e + 0.01 * rng.normal(size=(500, 1)),
                        rng.normal(size=(500, 1))])
    w, _ = best_weights(errors)
    assert w[1] == 0.0 and np.isclose(w.sum(), 1.0) and w[0] > 0 and w[2] > 0


def test_an_exact_candidate_takes_all_the_weight():
    errors = np.array([[0.0, 1.0], [0.0, -2.0]])
    w, mse = best_weights(errors)
    assert np.array_equal(w, [1.0, 0.0]) and mse == 0.0


def test_departure_is_from_the_cubic_on_short_gaps_and_the_line_on_long_ones():
    """Markers moving along cubics of time: the cubic fitted beside a gap draws them, so
    a short gap's departure is zero; over a long one it is from the chord, computed here
    in closed form."""
    T, rng = 600, np.random.default_rng(3)
    t = np.arange(T, dtype=float)
    coef = rng.normal(size=(4, 3, 3)) * np.array([1, 1e-2, 1e-4, 1e-6])[:, None, None]
    pos = sum(coef[p][None] * t[:, None, None] ** p for p in range(4))  # (T, 3 markers, 3)
    solver = GapSolver(Markers(pos, ("A", "B", "C"), 100.0), None, wanted=(), degree=3,
                       extrapolate=False, max_gap=None, max_donor_gap=None, cv_windows=4)
    assert solver._bend([0, 1, 2], 200, 40) < 1e-9
    n, a = CUBIC_BEND_MAX + 20, 200
    x = pos[a - 1:a + n + 1]
    lam = np.linspace(0, 1, n + 2)[:, None, None]
    chord = np.sqrt(np.mean(np.sum((x - ((1 - lam) * x[0] + lam * x[-1])) ** 2, axis=-1)))
    assert chord > 1e-3 and np.isclose(solver._bend([0, 1, 2], a, n), chord)
    # where the cubic's samples are not all measured, the chord is used at any length
    seen = pos.copy()
    seen[a - 3, 1] = np.nan
    gappy = GapSolver(Markers(seen, ("A", "B", "C"), 100.0), None, wanted=(), degree=3,
                      extrapolate=False, max_gap=None, max_donor_gap=None, cv_windows=4)
    x = pos[a - 1:a + 41]
    lam = np.linspace(0, 1, 42)[:, None, None]
    chord = np.sqrt(np.mean(np.sum((x - ((1 - lam) * x[0] + lam * x[-1])) ** 2, axis=-1)))
    assert np.isclose(gappy._bend([0, 1, 2], a, 40), chord)

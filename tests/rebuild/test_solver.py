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
    # the weighted mean's error under the covariance itself, not the shrunk one
    assert np.isclose(mse, w1 ** 2 * a + (1 - w1) ** 2 * b + 2 * w1 * (1 - w1) * c)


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

    def solver(p):
        return GapSolver(Markers(p, ("A", "B", "C"), 100.0), None, wanted=(), degree=3,
                         extrapolate=False, max_gap=None, max_donor_gap=None, cv_windows=4)

    def chord(a, n):
        x = pos[a - 1:a + n + 1]
        lam = np.linspace(0, 1, n + 2)[:, None, None]
        return np.sqrt(np.mean(np.sum((x - ((1 - lam) * x[0] + lam * x[-1])) ** 2, axis=-1)))

    cols, full = [0, 1, 2], solver(pos)
    fits = full._cubic_contexts(cols, [200, 300], 40)
    assert fits is not None
    assert full._bend(cols, 200, 40, fits[0]) < 1e-9 < chord(200, 40)
    assert np.isclose(full._bend(cols, 200, 40), chord(200, 40))
    assert full._cubic_contexts(cols, [200], CUBIC_BEND_MAX) is None  # long: the chord
    # one of the cubic's samples missing beside one stretch: the chord for every stretch
    gappy = pos.copy()
    gappy[300 - 3, 1] = np.nan
    part = solver(gappy)
    assert part._cubic_contexts(cols, [200], 40) is not None
    assert part._cubic_contexts(cols, [300], 40) is None
    assert part._cubic_contexts(cols, [200, 300], 40) is None
    assert np.isclose(part._bend(cols, 300, 40, None), chord(300, 40))
    # and at a trial's end
    assert full._cubic_contexts(cols, [3], 40) is None


def test_tiny_and_disparate_errors_still_give_weights_summing_to_one():
    for cov in (np.diag([1e-300, 1.0]), np.array([[4e-14, 3.9e-14], [3.9e-14, 4e-14]]),
                np.diag([1e-12, 1e-6, 1.0])):
        w, mse = shrunk_weights(cov)
        assert np.isclose(w.sum(), 1.0) and (w >= 0).all() and np.isfinite(mse)
        assert np.argmax(w) == np.argmin(np.diag(cov))


def test_leave_one_out_error_is_the_geometric_mean_of_the_stretches():
    """A candidate and a copy of it with twice its errors: each fold's weights go to the
    first, so each stretch's error is the first's own, and the typical error their
    geometric mean, in closed form."""
    rng = np.random.default_rng(4)
    win = np.repeat(np.arange(4), 30)
    e = rng.normal(size=120) * np.repeat([0.5, 1.0, 2.0, 4.0], 30)
    errors = np.c_[e, 2 * e]
    each = [np.sqrt(3 * np.mean(e[win == j] ** 2)) for j in range(4)]
    assert np.isclose(GapSolver._loo(errors, win, np.arange(4)),
                      np.exp(np.mean(np.log(each))))

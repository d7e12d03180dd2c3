"""The compiled evaluation of a timed path against scipy's spline and the constant-
acceleration timing written out in numpy."""

from __future__ import annotations

import numpy as np
import toppra as ta

from mocaptk.timing.retime import _Timed


def test_timed_path_kernels_equal_scipy():
    rng = np.random.default_rng(4)
    s = np.linspace(0, 3, 40)
    q = np.cumsum(rng.normal(size=(40, 5)), axis=0) * 0.1
    path = ta.SplineInterpolator(s, q)
    grid = np.linspace(0, 3, 25)
    sd = rng.uniform(0.3, 1.5, grid.size)
    out = _Timed(path, grid, sd)
    t = np.sort(rng.uniform(-0.1, out.duration + 0.1, 500))
    # the timing by hand: constant path acceleration on each grid interval
    tc = np.clip(t, 0, out.duration)
    i = np.clip(np.searchsorted(out.t, tc, side="right") - 1, 0, grid.size - 2)
    tau = tc - out.t[i]
    acc = (sd[1:] ** 2 - sd[:-1] ** 2) / (2 * np.diff(grid))
    sdt = sd[i] + acc[i] * tau
    st = np.minimum(grid[i] + sd[i] * tau + 0.5 * acc[i] * tau ** 2, grid[-1])
    got_s, got_sd, got_a = out._state(t)
    np.testing.assert_allclose(got_s, st, atol=1e-12)
    np.testing.assert_allclose(got_sd, sdt, atol=1e-12)
    spl = path.cspl
    pos, vel, accel = out.evaluate(t)
    np.testing.assert_allclose(pos, spl(st), atol=1e-12)
    np.testing.assert_allclose(vel, spl(st, 1) * sdt[:, None], atol=1e-12)
    np.testing.assert_allclose(accel, spl(st, 1) * acc[i][:, None]
                               + spl(st, 2) * (sdt ** 2)[:, None], atol=1e-10)
    vl, al = np.full(4, 0.7), np.full(4, 2.0)
    rv, ra = out.ratios(t, vl, al)
    np.testing.assert_allclose(rv, np.abs(vel[:, :4]) / vl, rtol=1e-12)
    np.testing.assert_allclose(ra, np.abs(accel[:, :4]) / al, rtol=1e-10, atol=1e-12)


def test_hermite_peak_bounds_the_densely_sampled_cubic_and_touches_it():
    """The closed-form peak of the cubic Hermite's velocity against scipy's
    CubicHermiteSpline sampled 2,000 times an interval: never below the samples, and
    within what the sampling can miss."""
    from scipy.interpolate import CubicHermiteSpline

    from mocaptk.export.check import hermite_peak

    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.005, 0.02, 60))
    q = np.cumsum(rng.normal(0, 0.01, (60, 4)), axis=0)
    v = rng.normal(0, 1.0, (60, 4))
    per = hermite_peak(t, q, v, per_interval=True)
    spl = CubicHermiteSpline(t, q, v, axis=0)
    for i in range(len(t) - 1):
        td = np.linspace(t[i], t[i + 1], 2001)
        sampled = np.abs(spl(td, 1)).max(0)
        assert np.all(per[i] >= sampled - 1e-12)
        assert np.allclose(per[i], sampled, rtol=1e-5)
    vmax = np.array([1.0, 2.0, 0.5, 4.0])
    assert np.allclose(hermite_peak(t, q, v, scale=1 / vmax), per.max(0) / vmax, rtol=1e-15)

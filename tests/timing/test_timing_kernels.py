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

"""The timed path at many instants, compiled: :class:`.retime._Timed`'s evaluation and
the dense check of :mod:`.retime` without numpy's temporaries (it spent its time on
13,600 x 16 arrays, several times a solve).

The timing is toppra's (constant path acceleration between grid points: grid ``grid``,
instants ``tgrid``, path speed ``sd0`` at each interval's start, path acceleration
``acc``); the path is a cubic spline (breakpoints ``x``, coefficients ``c`` (4, m, D) as
scipy's ``PPoly`` holds them, extrapolated past its ends). At time t the joints are at
``q(s)``, move at ``q'(s) sd`` and accelerate at ``q'(s) a + q''(s) sd^2``.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _right(v, x):  # pragma: no cover - compiled
    """``searchsorted(v, x, side="right")``."""
    lo, hi = 0, v.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if v[mid] <= x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def _state(tgrid, grid, sd0, acc, t):  # pragma: no cover - compiled
    """(path coordinate s, path speed, path acceleration) at time ``t``."""
    t = min(max(t, 0.0), tgrid[-1])
    i = min(max(_right(tgrid, t) - 1, 0), acc.shape[0] - 1)
    tau = t - tgrid[i]
    a = acc[i]
    return min(grid[i] + sd0[i] * tau + 0.5 * a * tau * tau, grid[-1]), sd0[i] + a * tau, a


@njit(cache=True)
def states(tgrid, grid, sd0, acc, t):  # pragma: no cover - compiled
    """:func:`_state` at each of the instants ``t``: three (N,) arrays."""
    N = t.shape[0]
    s, sd, a = np.empty(N), np.empty(N), np.empty(N)
    for n in range(N):
        s[n], sd[n], a[n] = _state(tgrid, grid, sd0, acc, t[n])
    return s, sd, a


@njit(cache=True)
def _spline_at(x, s):  # pragma: no cover - compiled
    """(the spline's interval, the offset into it) at path coordinate ``s`` (extrapolated
    past the ends, as scipy's ``PPoly`` does)."""
    j = min(max(_right(x, s) - 1, 0), x.shape[0] - 2)
    return j, s - x[j]


@njit(cache=True)
def _derivatives(c, j, k, u):  # pragma: no cover - compiled
    """(q', q'') of coordinate ``k`` at offset ``u`` into interval ``j``."""
    c0, c1, c2 = c[0, j, k], c[1, j, k], c[2, j, k]
    return (3.0 * c0 * u + 2.0 * c1) * u + c2, 6.0 * c0 * u + 2.0 * c1


@njit(cache=True)
def evaluate(tgrid, grid, sd0, acc, x, c, t):  # pragma: no cover - compiled
    """(positions, velocities, accelerations), each (N, D), at the instants ``t``."""
    N, D = t.shape[0], c.shape[2]
    q, v, w = np.empty((N, D)), np.empty((N, D)), np.empty((N, D))
    for n in range(N):
        s, sd, a = _state(tgrid, grid, sd0, acc, t[n])
        j, u = _spline_at(x, s)
        for k in range(D):
            d1, d2 = _derivatives(c, j, k, u)
            q[n, k] = ((c[0, j, k] * u + c[1, j, k]) * u + c[2, j, k]) * u + c[3, j, k]
            v[n, k] = d1 * sd
            w[n, k] = d1 * a + d2 * (sd * sd)
    return q, v, w


@njit(cache=True)
def limit_ratios(tgrid, grid, sd0, acc, x, c, t, vl, al):  # pragma: no cover - compiled
    """(|velocity| / vl, |acceleration| / al), each (N, J), at the instants ``t``, of the
    first J = len(vl) path coordinates."""
    N, J = t.shape[0], vl.shape[0]
    over_v, over_a = np.empty((N, J)), np.empty((N, J))
    for n in range(N):
        s, sd, a = _state(tgrid, grid, sd0, acc, t[n])
        j, u = _spline_at(x, s)
        for k in range(J):
            d1, d2 = _derivatives(c, j, k, u)
            over_v[n, k] = abs(d1 * sd) / vl[k]
            over_a[n, k] = abs(d1 * a + d2 * (sd * sd)) / al[k]
    return over_v, over_a


@njit(cache=True, error_model="numpy")
def hermite_peaks(t, q, v, scale):  # pragma: no cover - compiled
    """The exact highest |velocity| times ``scale[j]``, (T - 1, J), of the cubic Hermite
    through positions ``q`` (T, J) and velocities ``v`` at times ``t`` on each interval:
    with ``h`` the interval and ``u`` in [0, 1], ``p'(u) h = A u^2 + B u + C``, whose
    extreme lies at an end or at the vertex ``u = -B / 2A``. A zero interval gives inf or
    NaN, as numpy would."""
    T, J = q.shape
    out = np.empty((max(T - 1, 0), J))
    for i in range(T - 1):
        h = t[i + 1] - t[i]
        for k in range(J):
            d0, d1, m = v[i, k] * h, v[i + 1, k] * h, q[i + 1, k] - q[i, k]
            A = 3.0 * (d0 + d1) - 6.0 * m
            B = 6.0 * m - 4.0 * d0 - 2.0 * d1
            peak = max(abs(d0), abs(A + B + d0))
            if A != 0.0:
                u = min(max(-B / (2.0 * A), 0.0), 1.0)
                peak = max(peak, abs((A * u + B) * u + d0))
            out[i, k] = peak / h * scale[k]
    return out

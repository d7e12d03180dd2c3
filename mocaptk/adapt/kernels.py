"""The adaptation's per-frame steps, compiled (numba), each written once: looped over a
recording off-line, called on one frame in real time.

* :func:`saturate_frame`: one frame bent smoothly into the range (:mod:`.saturate`);
* :func:`pollard_step`: one step of the Pollard filter's recursion (:mod:`.pollard`),
  and :func:`pollard_loop` its forward pass.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

VELOCITY, ACCELERATION, BRAKE = 0, 1, 2  # what pollard_step limits


@njit(cache=True)
def saturate_frame(q, top, bottom, k, out):  # pragma: no cover - compiled
    """``out`` = ``q`` (J,) with every joint past its knee (``top``, ``bottom``, width
    ``k``) bent onto its bound along a tanh; returns whether any was."""
    bent = False
    for j in range(q.shape[0]):
        x = q[j]
        if x > top[j]:
            out[j] = top[j] + k[j] * math.tanh((x - top[j]) / k[j])
            bent = True
        elif x < bottom[j]:
            out[j] = bottom[j] - k[j] * math.tanh((bottom[j] - x) / k[j])
            bent = True
        else:
            out[j] = x
    return bent


@njit(cache=True)
def saturate_rows(q, top, bottom, k):  # pragma: no cover - compiled
    """:func:`saturate_frame` of every row of ``q`` (T, J): (out (T, J), bent (T,))."""
    out = np.empty_like(q)
    bent = np.zeros(q.shape[0], dtype=np.bool_)
    for t in range(q.shape[0]):
        bent[t] = saturate_frame(q[t], top, bottom, k, out[t])
    return out, bent


@njit(cache=True)
def pollard_step(theta, vF, qi, prev, c1, c2, vmax, amax, qlo, qhi,
                 mode):  # pragma: no cover - compiled
    """One step of the recursion, in place: the filter's state (``theta``, ``vF``) moves
    on from the samples ``qi`` = theta_i and ``prev`` = theta_{i-1}; ``c1 = 2 sqrt(Ks)``,
    ``c2 = Ks``; ``vmax`` per frame and, ``mode`` ACCELERATION or BRAKE, ``amax`` per
    frame^2. With BRAKE the velocity towards each bound ``qlo``, ``qhi`` is held to what
    can still stop there at the acceleration limit (``v (v + a) / 2a <= distance``)."""
    for j in range(theta.shape[0]):
        acc = c1 * (qi[j] - prev[j] - vF[j]) + c2 * (qi[j] - theta[j])
        lo, hi = -vmax[j], vmax[j]
        if mode != VELOCITY:
            a = amax[j]
            acc = min(max(acc, -a), a)
            if mode == BRAKE:
                up = math.sqrt(max(qhi[j] - theta[j], 0.0) * (2.0 * a) + 0.25 * a * a) - 0.5 * a
                down = 0.5 * a - math.sqrt(max(theta[j] - qlo[j], 0.0) * (2.0 * a)
                                           + 0.25 * a * a)
                hi = min(hi, up)
                lo = max(lo, down)
        v = min(max(vF[j] + acc, lo), hi)
        vF[j] = v
        theta[j] += v


@njit(cache=True)
def pollard_loop(q, v0, c1, c2, vmax, amax, qlo, qhi, mode):  # pragma: no cover - compiled
    """The forward pass over the rows of ``q`` (T, K), from the first sample moving at
    ``v0`` per frame."""
    T = q.shape[0]
    out = np.empty_like(q)
    out[0] = q[0]
    theta = q[0].copy()
    vF = v0.copy()
    prev = q[0] - vF
    for i in range(T - 1):
        pollard_step(theta, vF, q[i], prev, c1, c2, vmax, amax, qlo, qhi, mode)
        out[i + 1] = theta
        prev = q[i]
    return out

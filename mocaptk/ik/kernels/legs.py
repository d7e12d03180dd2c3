"""NAO's leg angles from one frame of a skeleton (SPEC section 8), compiled.

In the torso frame, NAO's order HipRoll (x) -> HipPitch (y) -> KneePitch (y) ->
AnklePitch (y) -> AnkleRoll (x): the thigh ``Rx(roll) Ry(pitch) (0, 0, -1)`` gives hip
roll and pitch, the shank in the thigh's frame the knee, the foot (heel -> toe) in the
shank's frame the ankle pitch; ankle roll is minus the hip roll (the sole parallel to the
torso's transverse plane: one foot line cannot show the foot's roll).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .vec import in_axes, row, sub, unit


@njit(cache=True)
def _ry_t(a, v):  # Ry(a)^T v
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[2], v[1], s * v[0] + c * v[2])


@njit(cache=True)
def _rx_t(a, v):  # Rx(a)^T v
    c, s = math.cos(a), math.sin(a)
    return (v[0], c * v[1] + s * v[2], -s * v[1] + c * v[2])


@njit(cache=True)
def leg(x, y, z, hip, knee, ankle, heel, toe):
    """(HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll) of one frame, the torso
    frame's axes ``x``, ``y``, ``z`` and the points in lab axes."""
    t = unit(in_axes(x, y, z, sub(knee, hip)))
    s = unit(in_axes(x, y, z, sub(ankle, knee)))
    f = unit(in_axes(x, y, z, sub(toe, heel)))
    roll = math.atan2(t[1], -t[2])
    pitch = math.atan2(-t[0], math.hypot(t[1], t[2]))
    s1 = _ry_t(pitch, _rx_t(roll, s))
    knee_a = math.atan2(-s1[0], -s1[2])
    f1 = _ry_t(knee_a, _ry_t(pitch, _rx_t(roll, f)))
    return roll, pitch, knee_a, math.atan2(-f1[2], f1[0]), -roll


@njit(cache=True)
def legs_all(F, P):
    """:func:`leg` of every frame: ``F`` (T, 3, 3) torso frames (columns the axes),
    ``P`` (T, 5, 3) hip, knee, ankle, heel, toe: (T, 5)."""
    T = F.shape[0]
    out = np.empty((T, 5))
    for t in range(T):
        x = (F[t, 0, 0], F[t, 1, 0], F[t, 2, 0])
        y = (F[t, 0, 1], F[t, 1, 1], F[t, 2, 1])
        z = (F[t, 0, 2], F[t, 1, 2], F[t, 2, 2])
        p = P[t]
        out[t, 0], out[t, 1], out[t, 2], out[t, 3], out[t, 4] = leg(
            x, y, z, row(p, 0), row(p, 1), row(p, 2), row(p, 3), row(p, 4))
    return out

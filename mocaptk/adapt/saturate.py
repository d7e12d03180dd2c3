"""Smooth saturation into the robot's range: the nearest reachable angle, per joint, with
the corner of a clamp rounded off.

Inside ``[lo + knee, hi - knee]`` (``lo``, ``hi`` the guard's bounds) an angle is kept as
it is; past that it bends towards the bound along a tanh,

    y = (hi - knee) + knee tanh((x - (hi - knee)) / knee)       for x > hi - knee

(and the mirror image at ``lo``), which has the clamp's limit but no corner: the slope is
1 at the knee and falls smoothly to 0, with no jump in the second derivative either. A
hard clamp's corner is a kink in the path: a time-parameterisation must nearly stop the
robot there to turn it at finite acceleration. Unlike range scaling, every angle inside
the knees is the human's own.
"""

from __future__ import annotations

import math

import numpy as np

from ..trajectory import JointTrajectory
from .guard import MARGIN, guard_bounds

KNEE = math.radians(4.0)  # width of the rounded corner inside each end of the range


def saturate_array(q: np.ndarray, lo: np.ndarray, hi: np.ndarray, knee: float = KNEE
                   ) -> np.ndarray:
    """``q`` (..., J) bent smoothly into ``[lo, hi]`` (J,); the knee shrinks to a quarter
    of the range for narrow joints."""
    k = np.minimum(knee, 0.25 * (hi - lo))
    top, bottom = hi - k, lo + k
    out = np.array(q, dtype=float, copy=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        above, below = out > top, out < bottom
        kk = np.broadcast_to(k, out.shape)
        tt, bb = np.broadcast_to(top, out.shape), np.broadcast_to(bottom, out.shape)
        out[above] = tt[above] + kk[above] * np.tanh((out[above] - tt[above]) / kk[above])
        out[below] = bb[below] - kk[below] * np.tanh((bb[below] - out[below]) / kk[below])
    return out


class FrameSaturation:
    """:func:`saturate_array` one frame at a time (real time): the knees precomputed, and
    only the joints past one bent, in plain floats."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, knee: float = KNEE):
        k = np.minimum(knee, 0.25 * (hi - lo))
        self.top, self.bottom, self.k = hi - k, lo + k, k

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """``q`` (J,) bent into the range (a new array when any joint is past a knee)."""
        past = np.flatnonzero((q > self.top) | (q < self.bottom))
        if not past.size:
            return q
        out = q.copy()
        for j in past:
            x, k = float(q[j]), float(self.k[j])
            if x > self.top[j]:
                out[j] = self.top[j] + k * math.tanh((x - self.top[j]) / k)
            else:
                out[j] = self.bottom[j] - k * math.tanh((self.bottom[j] - x) / k)
        return out


def saturate(traj: JointTrajectory, limits, *, knee: float = KNEE,
             margin: float = MARGIN) -> JointTrajectory:
    """Every joint bent smoothly into the guard's bounds ``[lower + margin, upper -
    margin]`` (see the module). Flags ``saturated`` frames (some joint past a knee)."""
    traj.require_finite("saturation")
    lo, hi = guard_bounds(limits.select(traj.joint_names), margin)
    out = saturate_array(traj.positions, lo, hi, knee)
    k = np.minimum(knee, 0.25 * (hi - lo))
    bent = ((traj.positions > hi - k) | (traj.positions < lo + k)).any(1)
    flags = dict(traj.flags)
    flags["saturated"] = bent
    return traj.with_stage("saturate", {"knee_deg": math.degrees(knee),
                                         "margin_deg": math.degrees(margin),
                                         "saturated_frames": int(bent.sum())},
                      positions=out, flags=flags)

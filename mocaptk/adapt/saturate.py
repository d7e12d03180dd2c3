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
from .kernels import saturate_frame, saturate_rows

KNEE = math.radians(4.0)  # width of the rounded corner inside each end of the range


def knees(lo: np.ndarray, hi: np.ndarray, knee: float = KNEE) -> tuple:
    """(top, bottom, width) of each joint's knees inside ``[lo, hi]``: the knee shrinks
    to a quarter of the range for narrow joints."""
    k = np.minimum(knee, 0.25 * (np.asarray(hi, float) - np.asarray(lo, float)))
    return (np.ascontiguousarray(hi - k, dtype=np.float64),
            np.ascontiguousarray(lo + k, dtype=np.float64), np.ascontiguousarray(k))


def saturate_array(q: np.ndarray, lo: np.ndarray, hi: np.ndarray, knee: float = KNEE
                   ) -> np.ndarray:
    """``q`` (T, J) bent smoothly into ``[lo, hi]`` (J,) (:func:`.kernels.saturate_frame`
    on every frame)."""
    return saturate_rows(np.ascontiguousarray(q, dtype=np.float64), *knees(lo, hi, knee))[0]


class FrameSaturation:
    """:func:`saturate_array` one frame at a time (real time)."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, knee: float = KNEE):
        self.top, self.bottom, self.k = knees(lo, hi, knee)

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """``q`` (J,) bent into the range (a new array)."""
        out = np.empty(q.shape[0])
        saturate_frame(np.ascontiguousarray(q, dtype=np.float64), self.top, self.bottom,
                       self.k, out)
        return out


def saturate(traj: JointTrajectory, limits, *, knee: float = KNEE,
             margin: float = MARGIN) -> JointTrajectory:
    """Every joint bent smoothly into the guard's bounds ``[lower + margin, upper -
    margin]`` (see the module). Flags ``saturated`` frames (some joint past a knee)."""
    traj.require_finite("saturation")
    lo, hi = guard_bounds(limits.select(traj.joint_names), margin)
    out, bent = saturate_rows(np.ascontiguousarray(traj.positions, dtype=np.float64),
                              *knees(lo, hi, knee))
    flags = dict(traj.flags)
    flags["saturated"] = bent
    return traj.with_stage("saturate", {"knee_deg": math.degrees(knee),
                                         "margin_deg": math.degrees(margin),
                                         "saturated_frames": int(bent.sum())},
                      positions=out, flags=flags)

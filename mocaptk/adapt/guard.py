"""Position guard: the last clamp into the robot's range, with a small margin."""

from __future__ import annotations

import math

import numpy as np

from ..trajectory import JointTrajectory

MARGIN = math.radians(0.5)  # inside each end of the range


def guard_bounds(limits, margin: float = MARGIN) -> tuple[np.ndarray, np.ndarray]:
    """``(lower + margin, upper - margin)`` per joint of ``limits``; the margin shrinks to
    a quarter of the range for very narrow joints."""
    m = np.minimum(margin, 0.25 * (limits.upper - limits.lower))
    return limits.lower + m, limits.upper - m


def guard(traj: JointTrajectory, limits, *, margin: float = MARGIN) -> JointTrajectory:
    """Clamp every joint into ``[lower + margin, upper - margin]`` (the margin shrinks to
    a quarter of the range for very narrow joints). Flags ``clamped`` frames."""
    traj.require_finite("the position guard")
    lo, hi = guard_bounds(limits.select(traj.joint_names), margin)
    out = np.clip(traj.positions, lo, hi)
    clamped = (out != traj.positions).any(1)
    flags = dict(traj.flags)
    flags["clamped"] = clamped
    return traj.with_stage("guard", {"margin_deg": math.degrees(margin),
                                      "clamped_frames": int(clamped.sum())},
                      positions=out, flags=flags)

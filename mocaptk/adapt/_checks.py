"""Input checks shared by the adaptation stages."""

from __future__ import annotations

import numpy as np

from ..gaps import runs
from ..trajectory import JointTrajectory


def require_finite(traj: JointTrajectory, stage: str) -> None:
    """:meth:`JointTrajectory.require_finite` (kept for the public API)."""
    traj.require_finite(stage)


def split_finite(traj: JointTrajectory, *, min_frames: int = 2) -> list[JointTrajectory]:
    """The runs of frames where every joint angle is finite, as separate trajectories."""
    ok = np.isfinite(traj.positions).all(1)
    out = []
    for a, b in runs(ok):
        if b - a >= min_frames:
            out.append(traj.slice(slice(a, b)))
    return out

"""Input checks shared by the adaptation stages."""

from __future__ import annotations

import numpy as np

from ..errors import DataError
from ..trajectory import JointTrajectory


def require_finite(traj: JointTrajectory, stage: str) -> None:
    """Refuse a trajectory with NaN: name the first frame and joint, and say what to do."""
    bad = ~np.isfinite(traj.positions)
    if bad.any():
        t, j = np.argwhere(bad)[0]
        src = traj.source or "the trajectory"
        raise DataError(
            f"{src}: {stage} needs every joint angle, but {int(bad.any(1).sum())} frames "
            f"have none (first: frame {t}, t = {traj.time[t]:.3f} s, joint "
            f"{traj.joint_names[j]}); fill the marker gaps first (mocaptk clean, or "
            "max_gap=None), or cut the trajectory at the holes (split_finite)")


def split_finite(traj: JointTrajectory, *, min_frames: int = 2) -> list[JointTrajectory]:
    """The runs of frames where every joint angle is finite, as separate trajectories."""
    ok = np.isfinite(traj.positions).all(1)
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(np.int8), 0]))
    out = []
    for a, b in zip(edges[::2], edges[1::2]):
        if b - a >= min_frames:
            out.append(_slice(traj, slice(a, b)))
    return out


def _slice(traj: JointTrajectory, sl: slice) -> JointTrajectory:
    def cut(x):
        return None if x is None else x[sl]

    return traj.replace(positions=traj.positions[sl], time=traj.time[sl],
                        velocities=cut(traj.velocities), accelerations=cut(traj.accelerations),
                        source_time=cut(traj.source_time),
                        flags={k: v[sl] for k, v in traj.flags.items()})


def with_stage(traj: JointTrajectory, name: str, params: dict, **changes) -> JointTrajectory:
    """A copy with ``changes`` and the stage appended to the provenance."""
    prov = dict(traj.provenance)
    prov["stages"] = list(prov.get("stages", [])) + [{name: params}]
    return traj.replace(provenance=prov, **changes)


def rate_of(traj: JointTrajectory) -> float:
    """Sampling rate [Hz] of a uniformly sampled trajectory: the recording's own rate
    (``provenance["rate_hz"]``, as the real-time path takes it) where the median step
    agrees with it, else the median step's."""
    if traj.n_frames < 2:
        raise DataError("a trajectory of fewer than 2 frames has no rate")
    step = float(np.median(np.diff(traj.time)))
    nominal = traj.provenance.get("rate_hz")
    if nominal and abs(float(nominal) * step - 1.0) < 1e-9:
        return float(nominal)
    return 1.0 / step

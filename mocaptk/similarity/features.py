"""The features the similarity compares: the person's segment directions (the ones that
drive the robot, unit vectors in the robot's root axes: :func:`~mocaptk.pipeline.
pose_error.human_segments`) and the robot's joint angles, paired on the capture clock
(the robot's pose that plays each capture frame)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import DataError


class Paired(NamedTuple):
    """Human and robot poses of the same capture instants."""

    time: np.ndarray  # (T,) capture instants [s]
    human: np.ndarray  # (T, 3 x segments)
    robot: np.ndarray  # (T, joints) [rad]
    segments: tuple
    joints: tuple


def robot_on_capture_clock(traj, capture_time: np.ndarray):
    """(capture instants inside the played span, the trajectory's angles there (T, J)):
    through its ``source_time`` when it was re-timed, else on its own clock."""
    src = traj.source_time
    if src is not None and np.isfinite(src).sum() > 1:
        ok = np.isfinite(src)
        s, tau = src[ok], traj.time[ok]
    else:
        s = tau = traj.time
    keep = (capture_time >= s[0]) & (capture_time <= s[-1])
    t_out = np.interp(capture_time[keep], s, tau)
    q = np.stack([np.interp(t_out, traj.time, traj.positions[:, j])
                  for j in range(traj.n_joints)], axis=1)
    return capture_time[keep], q


def paired(markers, robot, traj, *, legs: bool | None = None, **arm_options) -> Paired:
    """The person of ``markers`` and the robot of ``traj`` at the same capture instants,
    frames where either is missing left out."""
    from ..pipeline.pose_error import human_segments

    if legs is None:
        legs = True
        if robot.kind == "nao-like":
            from ..ik.nao import has_legs

            legs = has_legs(traj)
    segs = human_segments(markers, robot, legs=legs, **arm_options)
    if not segs:
        raise DataError(f"robot {robot.name!r}: no human segments drive it, so there is "
                        "nothing to compare", path=markers.source or None)
    names = tuple(sorted(segs))
    time, q = robot_on_capture_clock(traj, markers.time)
    frame = np.clip(np.searchsorted(markers.time, time - 1e-9), 0, markers.n_frames - 1)
    H = np.hstack([segs[n][frame] for n in names])
    ok = np.isfinite(H).all(axis=1) & np.isfinite(q).all(axis=1)
    if ok.sum() < 2:
        raise DataError("fewer than two frames with both the person's segments and the "
                        "robot's angles", path=markers.source or None)
    return Paired(time[ok], H[ok], q[ok], names, tuple(traj.joint_names))

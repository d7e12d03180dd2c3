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


def driving_joints(robot, traj, legs: bool) -> list[int]:
    """Columns of ``traj`` that the person's segments drive: the joints ``retarget.toml``
    maps to the arms (and the legs, with ``legs``). The head, the hands, the wrist yaws
    and NAO's hip yaw-pitch have no human segment to compare with; a robot without such
    a map (a plain URDF) keeps every joint."""
    parts = ["arms"] + (["legs"] if legs else [])
    names = {j for part in parts for spec in robot.retarget.get(part, {}).values()
             for j in spec.get("joints", ())}
    cols = [k for k, n in enumerate(traj.joint_names) if n in names]
    return cols or list(range(traj.n_joints))


def paired(markers, robot, traj, *, legs: bool | None = None, **arm_options) -> Paired:
    """The person of ``markers`` and the robot of ``traj`` at the same capture instants:
    the segments that drive the robot and the joints they drive; frames where either is
    missing left out. ``arm_options``: ``shoulder_offset``, ``elbow_width`` as the IK
    used them, ``image_size``."""
    from ..pipeline.fidelity import played_at
    from ..pipeline.pose_error import follows_legs, human_segments

    if legs is None:
        legs = follows_legs(robot, traj)
    segs = human_segments(markers, robot, legs=legs, **arm_options)
    if not segs:
        raise DataError(f"robot {robot.name!r}: no human segments drive it, so there is "
                        "nothing to compare", path=markers.source or None)
    names = tuple(sorted(segs))
    legs = legs and any(n.endswith(("thigh", "shank")) for n in names)
    cols = driving_joints(robot, traj, legs)
    keep, q = played_at(markers.time, traj)
    q = q[:, cols]
    H = np.hstack([segs[n][keep] for n in names])
    ok = np.isfinite(H).all(axis=1) & np.isfinite(q).all(axis=1)
    if ok.sum() < 2:
        raise DataError("fewer than two frames with both the person's segments and the "
                        "robot's angles", path=markers.source or None)
    return Paired(markers.time[keep][ok], H[ok], q[ok], names,
                  tuple(traj.joint_names[k] for k in cols))

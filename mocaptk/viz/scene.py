"""One scene to compare the person and the robot: where the robot stands beside them.

The robot stands next to the person and follows them: at each instant turned to face the
way they face, its shoulders level with theirs and :data:`SIDE_STEP` shoulder widths to
their right, scaled so that its shoulders are as wide apart as theirs at their starting
pose (the median of the first half second, as the IK's template). Its facing comes from the same
human-to-robot axes the IK uses (``retarget.toml``'s ``[thorax]`` or ``[body]``), so a
pose that matches reads the same on both.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: How far to the person's right the robot stands, in the person's shoulder widths.
SIDE_STEP = 2.5
#: Labels of the left and right shoulders in the marker sets mocaptk knows.
SHOULDERS = (("LSHO", "RSHO"), ("left_shoulder", "right_shoulder"))
#: The markers-only view's camera stands this many times the half-diagonal of the
#: take's box back from its centre: the box within 25 degrees of its axis (the headless
#: viewer shows ktk_tennis_serve and cmu_135_02 whole at every frame tried).
FRAME_DISTANCE = 2.0


class Placement(NamedTuple):
    """The robot's root in the scene at instants ``time``:
    ``x_scene = scale * rotation[k] @ x_robot + translation[k]``; and a camera in front."""

    time: np.ndarray  # (n,) capture instants [s]
    rotation: np.ndarray  # (n, 3, 3)
    translation: np.ndarray  # (n, 3)
    scale: float
    eye: list
    target: list
    up: list


def placement(markers, robot, times) -> Placement | None:
    """Where to draw ``robot`` beside the person of ``markers`` at the capture instants
    ``times`` [s]: it follows them (their shoulders at each instant, linearly
    interpolated over missing frames), at the scale of their starting pose. None when the
    recording has no shoulders to stand beside (or the robot no arms to measure)."""
    from ..ik.frames import initial_pose
    from ..robot.arm_chain import axes_matrix, shoulder_centre

    if markers is None or markers.space not in ("lab", "world") or not len(times):
        return None
    pair = _shoulders(markers)
    arms = robot.retarget.get("arms", {})
    if pair is None or not all(side in arms for side in ("left", "right")):
        return None
    L, Rs = markers.marker(pair[0]), markers.marker(pair[1])
    try:
        width = float(np.linalg.norm(initial_pose(L, markers.rate)
                                     - initial_pose(Rs, markers.rate)))
    except Exception:  # noqa: BLE001 - no frame has them: no scene, not an error
        return None
    ok = np.isfinite(L).all(1) & np.isfinite(Rs).all(1)
    if width < 1e-6 or ok.sum() < 2:
        return None
    times = np.asarray(times, dtype=float)
    at = lambda x: np.stack([np.interp(times, markers.time[ok], x[ok, k])  # noqa: E731
                             for k in range(3)], axis=1)
    left_sh, right_sh = at(L), at(Rs)
    up = _up(markers)
    across = left_sh - right_sh
    left = across - (across @ up)[:, None] * up
    norm = np.linalg.norm(left, axis=1, keepdims=True)
    if not (norm > 1e-6).all():
        return None
    left /= norm
    forward = np.cross(left, up)
    ups = np.broadcast_to(up, left.shape)
    if "thorax" in robot.retarget:  # x left, y back, z up (the IK's thorax frame)
        human = np.stack([left, -forward, ups], axis=-1)
        M = axes_matrix(robot.retarget["thorax"].get("axes", {}), "[thorax] axes")
    else:  # x forward, y left, z up (the body frame of NAO and Pepper)
        human = np.stack([forward, left, ups], axis=-1)
        M = axes_matrix(robot.retarget.get("body", {}).get("axes", {"x": "+x", "y": "+y",
                                                                     "z": "+z"}),
                        "[body] axes")
    R = human @ M.T  # scene from robot: robot axes -> human axes -> scene
    sh = {side: shoulder_centre(robot, side) for side in ("left", "right")}
    robot_width = float(np.linalg.norm(sh["left"] - sh["right"]))
    if robot_width < 1e-6:
        return None
    scale = width / robot_width
    mid_h = 0.5 * (left_sh + right_sh)
    stand = mid_h - SIDE_STEP * width * left  # the robot's mid-shoulder in the scene
    t = stand - scale * R @ (0.5 * (sh["left"] + sh["right"]))
    # One camera for the whole take: in front of where both are on average, back far
    # enough for the two of them and some of the ground they cover.
    centre = 0.5 * (mid_h + stand).mean(axis=0) - 0.8 * width * up
    travel = float(np.ptp(np.vstack([mid_h, stand]), axis=0).max())
    span = (SIDE_STEP + 2.0) * width + 0.2 * travel
    ahead = forward.mean(axis=0)
    ahead = ahead / max(float(np.linalg.norm(ahead)), 1e-9)
    eye = centre + 1.1 * span * ahead + 0.25 * span * up
    return Placement(times, R, t, scale, eye.tolist(), centre.tolist(), up.tolist())


def framing(markers) -> tuple[list, list, list] | None:
    """A camera (eye, target, up) for the markers alone that sees the whole take: aimed
    at the centre of the box their positions fill over every frame (the 0.5th to 99.5th
    percentile on each axis, so that a stray sample does not push the person into a
    corner), :data:`FRAME_DISTANCE` half-diagonals back, in front of the person where
    their shoulders tell which way they face (else obliquely), a little above. None for
    image-space landmarks or when no marker is measured."""
    if markers is None or markers.space not in ("lab", "world"):
        return None
    pos = markers.positions.reshape(-1, 3)
    pos = pos[np.isfinite(pos).all(axis=1)]
    if not len(pos):
        return None
    lo, hi = np.percentile(pos, [0.5, 99.5], axis=0)
    centre, radius = 0.5 * (lo + hi), max(0.5 * float(np.linalg.norm(hi - lo)), 0.1)
    up = _up(markers)
    ahead = np.array([1.0, -1.0, 0.0]) if markers.space == "lab" else np.array([1.0, 0, -1])
    pair = _shoulders(markers)
    if pair is not None:
        across = markers.marker(pair[0]) - markers.marker(pair[1])
        across = across[np.isfinite(across).all(axis=1)]
        if len(across):
            facing = np.cross(np.mean(across, axis=0), up)
            if np.linalg.norm(facing) > 1e-6:
                ahead = facing
    ahead = ahead - (ahead @ up) * up
    ahead = ahead / np.linalg.norm(ahead)
    eye = centre + FRAME_DISTANCE * radius * (0.95 * ahead + 0.3 * up)
    return eye.tolist(), centre.tolist(), up.tolist()


def _up(markers) -> np.ndarray:
    """The vertical of ``markers``' space: z in a lab, -y in MediaPipe's world."""
    return np.array([0.0, 0.0, 1.0]) if markers.space == "lab" else np.array([0.0, -1.0, 0.0])


def _shoulders(markers) -> tuple[str, str] | None:
    """The labels of the left and right shoulders (:data:`SHOULDERS`), if present."""
    return next((p for p in SHOULDERS if all(s in markers.labels for s in p)), None)

"""Pepper's joint angles from pose landmarks or upper-body markers (SPEC section 7,
paper 000).

Input, any of:

* MediaPipe world landmarks (metres; x to the subject's left, y down, z away from the
  camera): used directly.
* MediaPipe image landmarks (pixels, or normalised with ``image_size``): depth from the
  initial-pose template (paper 000 III-B): each segment's length ``l`` is measured in the
  first frames (arms stretched sideways, torso straight, facing the camera); later
  ``dz = sqrt(l^2 - dx^2 - dy^2)``, 0 where the projection is longer than ``l``, the arm
  taken to be in front of the body (the sign is unobservable).
* Plug-in Gait upper-body markers (C3D): the same segments from LSHO, LELB and the wrist
  markers, the body frame from the thorax.

Body frame: y = unit(left shoulder - right shoulder), z = the torso (shoulder centre minus
hip centre, or the thorax z axis) made normal to y, x = y cross z (forward): Pepper's
torso axes.

Two methods:

* ``"model"`` (default): the exact inverse of Pepper's arm as its model defines it. The
  upper arm (shoulder -> elbow) fixes ShoulderPitch and ShoulderRoll, the forearm in that
  frame fixes ElbowYaw and ElbowRoll, each a Paden-Kahan subproblem 2 on the model's own
  axes (ElbowYaw's axis is tilted 9 degrees from the shoulder-elbow line in Pepper's
  model; the printed angles ignore that). Singular poses (arm along the shoulder-pitch
  axis, as in the initial pose; forearm within 20 degrees of the elbow-yaw axis) take the
  angle from the neighbouring frames and are flagged.
* ``"paper"``: paper 000 eq. 2-6 as SPEC states them: shoulder roll = angle(SE, SE without its
  lateral component), shoulder pitch the
  upper arm's angle below the horizontal, elbow roll = angle(SE, EW), and the three-valued
  elbow yaw (+-pi/2 or 0 from whether the wrist is clearly above, level with or below the
  elbow; 0 while the elbow is within 15 degrees of straight, where the yaw turns nothing).

Head yaw and pitch: from the nose relative to the ears (3D), or proportional to the
nose's displacement from the template relative to the shoulders (image, paper eq. 7-8).
Hip roll and pitch: the torso's lean relative to the template (3D), or arccos of the
waist-width and torso-height ratios (image, paper eq. 9-10; pitch forward only).
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError, MissingMarkersError, MocaptkError
from ..markers import Markers
from ..robot.arm_chain import arm4_geometry, body_axes
from ..trajectory import JointTrajectory
from .arm7 import SINGULAR_DEG
from .frames import WORLD_TO_BODY, body_frame, dot, initial_pose, thorax_frame, to_frame, unit
from .arm4 import solve_arm4
from .result import trajectory
from .segments import pick

METHODS = ("model", "paper")
YAW_LEVEL_DEG = 20.0     # paper method: wrist within +-20 deg of the elbow's level = level
STRAIGHT_DEG = 15.0      # paper method: an elbow bent less than this keeps a neutral yaw
HEAD_RADIUS = 0.26       # nose's distance from the neck axis, in shoulder widths (2D head)


def _landmarks(markers: Markers, names):
    column = {s.lower(): i for i, s in enumerate(markers.labels)}
    missing = [n for n in names if n not in column]
    if missing:
        raise MissingMarkersError(f"Pepper's angles need landmarks {', '.join(missing)}",
                        path=markers.source or None)
    return {n: markers.positions[:, column[n]] for n in names}


#: the MediaPipe landmarks Pepper's angles use
LANDMARKS = ("nose", "left_ear", "right_ear", "left_shoulder", "right_shoulder",
             "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip", "right_hip")


def _angle(a, b):
    return np.arccos(np.clip(dot(unit(a), unit(b)), -1.0, 1.0))


def _paper_arm(side: str, u, f):
    """Paper 000 eq. 2-6 and the three-valued elbow yaw (body-frame vectors)."""
    un = unit(u)
    roll = np.arcsin(np.clip(un[:, 1], -1, 1))          # angle(SE, SE_without_lateral)
    pitch = np.arcsin(np.clip(-un[:, 2], -1, 1))        # below the horizontal: positive
    elbow = _angle(u, f) * (-1.0 if side == "left" else 1.0)
    v = unit(f)[:, 2]
    s = np.sin(np.radians(YAW_LEVEL_DEG))
    above = np.where(v > s, 1.0, np.where(v < -s, -1.0, 0.0))
    # a straight elbow turns nothing: neutral (the paper's rule would pick +-pi/2 for a
    # straight arm pointing down, which the robot then has to unwind)
    above[np.abs(elbow) < np.radians(STRAIGHT_DEG)] = 0.0
    yaw = above * (np.pi / 2) * (-1.0 if side == "left" else 1.0)
    out = np.stack([pitch, roll, yaw, elbow], axis=1)
    out[~(np.isfinite(u).all(1) & np.isfinite(f).all(1))] = np.nan
    return out


def pepper_angles(markers: Markers, robot="pepper", *, method: str = "model",
                  image_size=None, singular_deg: float = SINGULAR_DEG,
                  causal: bool = False) -> JointTrajectory:
    """Pepper's arm, head and hip angles (radians, not clamped) from MediaPipe landmarks
    (world or image) or Plug-in Gait upper-body markers.

    Returns:
        Joints ``LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll`` and the right
        arm's, ``HeadYaw, HeadPitch, HipRoll, HipPitch``; flags ``singular`` and
        ``out_of_range``, and with ``method="model"`` ``out_of_reach`` (per arm too,
        ``left_out_of_reach``: the person's arm beyond Pepper's ranges, its angles the
        nearest pose inside them).
    """
    from ..robot import load_robot

    if method not in METHODS:
        raise MocaptkError(f"method must be one of {', '.join(METHODS)}, not {method!r}")
    rob = load_robot(robot) if isinstance(robot, str) else robot
    R_bt = body_axes(rob)
    seg, head, hip, space = _segments(markers, image_size)
    lim = rob.limits()
    names, cols, singular = [], [], np.zeros(markers.n_frames, dtype=bool)
    flags = {}
    for side in ("left", "right"):
        u, f = seg[side]
        if method == "model":
            joints, axes, p_u, p_f = arm4_geometry(rob, side)
            sel = lim.select(joints)
            q, sing, reach = solve_arm4(axes, p_u, p_f, sel.lower, sel.upper,
                                        unit(u) @ R_bt.T, unit(f) @ R_bt.T,
                                        singular_deg=singular_deg, causal=causal,
                                        rate=markers.rate)
            singular |= sing
            flags[f"{side}_out_of_reach"] = reach
        else:
            joints = tuple(rob.retarget["arms"][side]["joints"])
            q = _paper_arm(side, u, f)
        names += joints
        cols.append(q)
    names += list(rob.retarget["head"]["joints"]) + list(rob.retarget["hip"]["joints"])
    cols += [head, hip]
    q = np.concatenate(cols, axis=1)
    return trajectory(markers, rob, names, q, lim, singular=singular, flags=flags,
                      stage={"method": method, "input": space, "singular_deg": singular_deg,
                             "causal": causal})


def arm_segments(markers: Markers, *, image_size=None) -> dict:
    """side -> (upper arm, forearm) directions (T, 3) in the human body frame (x forward,
    y left, z up), as Pepper's angles see them."""
    return _segments(markers, image_size)[0]


def _arm_segments(body: dict, F: np.ndarray) -> dict:
    """side -> (upper arm, forearm), in the body frames ``F``."""
    seg = {}
    for side in ("left", "right"):
        s, e, w = (body[f"{side}_{n}"] for n in ("shoulder", "elbow", "wrist"))
        seg[side] = (to_frame(F, e - s), to_frame(F, w - e))
    return seg


def body_points(p: dict, space: str, image_size=None, source: str = "") -> dict:
    """Landmarks name -> (T, 3) in body axes, camera-fixed, from MediaPipe landmarks
    ``p`` in ``space``: ``"world"`` (metres) or ``"image"``/``"pixels"`` (the image
    plane; the depth still unknown, 0)."""
    plane_space(space)
    if space == "world":
        return {k: v @ WORLD_TO_BODY.T for k, v in p.items()}
    scale = np.array([1.0, 1.0, 0.0])
    if space == "image":
        if image_size is None:
            raise DataError("image landmarks are normalised by the image's width and "
                            "height; give image_size (--image-size W H) to make them pixels",
                            path=source or None)
        scale[:2] = image_size[:2]
    return {k: (v * scale) @ WORLD_TO_BODY.T for k, v in p.items()}


def plane_space(space: str) -> str:
    """``"world"`` or ``"image"`` (pixels or normalised): which measures apply. Raises
    for a space that is not MediaPipe landmarks."""
    if space not in ("world", "image", "pixels"):
        raise MocaptkError(f"Pepper's angles from landmarks need MediaPipe world or image "
                           f"landmarks, not space {space!r}")
    return "world" if space == "world" else "image"


#: the measures whose initial-pose values the angles are read against, per input space
TEMPLATE = {"world": ("elev", "roll", "pitch"),
            "image": ("d2_0", "d2_1", "d2_2", "d2_3", "width", "dy", "dz", "lw", "lt")}
_ARM = (("left", "shoulder", "elbow"), ("left", "elbow", "wrist"),
        ("right", "shoulder", "elbow"), ("right", "elbow", "wrist"))


def measures(body: dict, space: str) -> dict:
    """What each frame of landmarks (:func:`body_points`) gives before the initial pose
    is known: name -> (T,), the keys of :data:`TEMPLATE` among them.

    World landmarks: the arm segments in the body frame (``seg``), the head yaw, the
    nose's elevation and the trunk's roll and pitch. Image landmarks: the squared image
    lengths of the four arm segments (the depth comes from their initial lengths), and
    the head and trunk measures of paper 000 eq. 7-10."""
    ls, rs = body["left_shoulder"], body["right_shoulder"]
    sh_mid = 0.5 * (ls + rs)
    torso = sh_mid - 0.5 * (body["left_hip"] + body["right_hip"])
    if space == "world":
        F = body_frame(ls, rs, torso)
        n = to_frame(F, body["nose"] - 0.5 * (body["left_ear"] + body["right_ear"]))
        up = unit(torso)
        return {"seg": _arm_segments(body, F), "yaw": np.arctan2(n[:, 1], n[:, 0]),
                "elev": np.arctan2(n[:, 2], np.hypot(n[:, 0], n[:, 1])),
                "roll": np.arctan2(-up[:, 1], up[:, 2]),
                "pitch": np.arctan2(up[:, 0], up[:, 2])}
    out = {"body": body, "lean": torso[:, 1]}
    for k, (side, a, b) in enumerate(_ARM):
        d = body[f"{side}_{b}"] - body[f"{side}_{a}"]
        out[f"d2_{k}"] = dot(d, d)
    d = body["nose"] - sh_mid
    out.update(width=np.sqrt(dot(ls - rs, ls - rs)), dy=d[:, 1], dz=d[:, 2],
               lw=np.sqrt(dot(body["left_hip"] - body["right_hip"],
                              body["left_hip"] - body["right_hip"])),
               lt=np.sqrt(dot(torso, torso)))
    return out


def template_of(m: dict, space: str, rate: float) -> dict:
    """The initial-pose value of each of ``space``'s :data:`TEMPLATE` measures."""
    return {k: float(initial_pose(m[k][:, None], rate)[0]) for k in TEMPLATE[space]}


def parts(m: dict, template: dict, space: str) -> tuple[dict, np.ndarray, np.ndarray]:
    """(side -> (upper arm, forearm) in the body frame, head yaw and pitch (T, 2), hip
    roll and pitch (T, 2)) from the :func:`measures` and their initial-pose values."""
    t = template
    if space == "world":
        head = np.stack([m["yaw"], t["elev"] - m["elev"]], axis=1)
        hip = np.stack([m["roll"] - t["roll"], m["pitch"] - t["pitch"]], axis=1)
        return m["seg"], head, hip
    # depth from the template: each segment keeps its initial length, the arm in front
    # of the body (toward the camera: +x in body axes)
    body = dict(m["body"])
    for side in ("left", "right"):
        x = np.zeros_like(m["lean"])
        for k, (sd, _, b) in enumerate(_ARM):
            if sd == side:
                length = np.sqrt(t[f"d2_{k}"])
                x = x + np.sqrt(np.clip(length * length - m[f"d2_{k}"], 0.0, None))
                p = body[f"{side}_{b}"].copy()
                p[:, 0] = x
                body[f"{side}_{b}"] = p
    up = np.zeros_like(body["left_shoulder"])
    up[:, 2] = 1.0  # no depth for the torso: upright, hips lean only in the image
    F = body_frame(body["left_shoulder"], body["right_shoulder"], up)
    r = HEAD_RADIUS * t["width"]
    with np.errstate(invalid="ignore", divide="ignore"):
        head = np.stack([np.arcsin(np.clip((m["dy"] - t["dy"]) / r, -1, 1)),
                         -np.arcsin(np.clip((m["dz"] - t["dz"]) / r, -1, 1))], axis=1)
        # leaning to the subject's left is negative roll
        hip = np.stack([-np.sign(m["lean"]) * np.arccos(np.clip(m["lw"] / t["lw"], -1, 1)),
                        np.arccos(np.clip(m["lt"] / t["lt"], -1, 1))], axis=1)
    return _arm_segments(body, F), head, hip


def _segments(markers: Markers, image_size):
    """Body-frame upper-arm and forearm vectors per side, head (T, 2), hip (T, 2)."""
    if markers.space == "lab":
        return _segments_markers(markers)
    space = plane_space(markers.space)
    body = body_points(_landmarks(markers, LANDMARKS), markers.space, image_size,
                       markers.source)
    m = measures(body, space)
    return (*parts(m, template_of(m, space, markers.rate), space), space)


def _segments_markers(markers: Markers):
    """The same from Plug-in Gait upper-body markers (thorax frame as the body frame)."""
    mk = pick(markers, ("LSHO", "RSHO", "T10", "STRN", "LELB", "RELB", "LWRA", "LWRB",
                        "RWRA", "RWRB", "LFHD", "RFHD", "LBHD", "RBHD"))
    F0 = thorax_frame(mk["LSHO"], mk["RSHO"], mk["T10"], mk["STRN"])
    # thorax (left, back, up) -> body (forward, left, up)
    F = np.stack([-F0[..., 1], F0[..., 0], F0[..., 2]], axis=-1)
    seg = {}
    for s, side in (("L", "left"), ("R", "right")):
        w = 0.5 * (mk[s + "WRA"] + mk[s + "WRB"])
        seg[side] = (to_frame(F, mk[s + "ELB"] - mk[s + "SHO"]), to_frame(F, w - mk[s + "ELB"]))
    fwd = to_frame(F, 0.5 * (mk["LFHD"] + mk["RFHD"]) - 0.5 * (mk["LBHD"] + mk["RBHD"]))
    head = np.stack([np.arctan2(fwd[:, 1], fwd[:, 0]),
                     -np.arctan2(fwd[:, 2], np.hypot(fwd[:, 0], fwd[:, 1]))], axis=1)
    up = np.broadcast_to([0.0, 0.0, 1.0], (markers.n_frames, 3))
    tz = to_frame(F0, up)  # the lab's vertical in thorax axes: the trunk's lean
    hip = np.stack([np.arctan2(tz[:, 0], tz[:, 2]), np.arctan2(tz[:, 1], tz[:, 2])], axis=1)
    return seg, head, hip, "markers"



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

from ..errors import DataError, MocaptkError
from ..markers import Markers
from ..trajectory import JointTrajectory
from .arm7 import SINGULAR_DEG, _fill, _pick, axes_matrix
from .result import trajectory
from .segments import pick, thorax_frame, to_frame
from .subproblems import dot, norm, rotate, sub1, sub2, unit, wrap_near

METHODS = ("model", "paper")
TEMPLATE_SECONDS = 0.5   # the initial pose is measured over the first half second
YAW_LEVEL_DEG = 20.0     # paper method: wrist within +-20 deg of the elbow's level = level
STRAIGHT_DEG = 15.0      # paper method: an elbow bent less than this keeps a neutral yaw
HEAD_RADIUS = 0.26       # nose's distance from the neck axis, in shoulder widths (2D head)
# Elbow yaw comes from the neighbouring frames while the forearm lies within this angle of
# the elbow-yaw axis: there the yaw barely moves the hand and landmark noise swings it
# (Pepper's straight arm sits 9 degrees off that axis).
ELBOW_YAW_DEG = 20.0


def _landmarks(markers: Markers, names):
    column = {s.lower(): i for i, s in enumerate(markers.labels)}
    missing = [n for n in names if n not in column]
    if missing:
        src = markers.source or "the landmarks"
        raise DataError(f"{src}: Pepper's angles need landmarks {', '.join(missing)}")
    return {n: markers.positions[:, column[n]] for n in names}


def _template(x: np.ndarray, rate: float) -> np.ndarray:
    """Median over the first TEMPLATE_SECONDS of frames where ``x`` is finite."""
    n = max(1, round(TEMPLATE_SECONDS * rate))
    finite = np.isfinite(x).all(axis=tuple(range(1, x.ndim)))
    idx = np.flatnonzero(finite)[:n]
    if idx.size == 0:
        raise DataError("no frame with the initial pose: every landmark is missing at the "
                        "start")
    return np.median(x[idx], axis=0)


#: the MediaPipe landmarks Pepper's angles use
LANDMARKS = ("nose", "left_ear", "right_ear", "left_shoulder", "right_shoulder",
             "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip", "right_hip")


def body_axes(robot) -> np.ndarray:
    """The robot's body axes (``[body] axes`` of its retarget map) as a matrix: each human
    body axis in robot axes."""
    return axes_matrix(robot.retarget.get("body", {}).get("axes", {}),
                       f"robot {robot.name!r} retarget.toml [body] axes")


def _world_points(markers: Markers, image_size=None):
    """(points dict in world-landmark axes, space used) from MediaPipe landmarks."""
    if markers.space == "world":
        return _landmarks(markers, LANDMARKS), "world"
    if markers.space not in ("image", "pixels"):
        raise MocaptkError(f"Pepper's angles from landmarks need MediaPipe world or image "
                           f"landmarks, not space {markers.space!r}")
    p = _landmarks(markers, LANDMARKS)
    if markers.space == "image":
        if image_size is None:
            raise DataError(f"{(markers.source or 'the landmarks')}: image "
                            "landmarks are normalised by the image's width and height; "
                            "give image_size (--image-size W H) to make them pixels")
        scale = np.array([image_size[0], image_size[1], image_size[0]], dtype=float)
        p = {k: v * scale for k, v in p.items()}
    # depth from the template: arms in front of the body (toward the camera, -z)
    for side in ("left", "right"):
        sh, el, wr = p[f"{side}_shoulder"], p[f"{side}_elbow"], p[f"{side}_wrist"]
        out = [sh[..., :2]]
        z = np.zeros(sh.shape[0])
        zs = [z]
        for a, b in ((sh, el), (el, wr)):
            d2 = np.sum((b[:, :2] - a[:, :2]) ** 2, axis=1)
            length = np.sqrt(_template(d2[:, None], markers.rate)[0])
            z = z - np.sqrt(np.clip(length * length - d2, 0.0, None))
            zs.append(z)
            out.append(b[..., :2])
        for name, xy, zz in zip(("shoulder", "elbow", "wrist"), out, zs):
            p[f"{side}_{name}"] = np.concatenate([xy, zz[:, None]], axis=1)
    for k in ("nose", "left_ear", "right_ear", "left_hip", "right_hip"):
        p[k] = np.concatenate([p[k][:, :2], np.zeros((p[k].shape[0], 1))], axis=1)
    return p, "image"


# world-landmark axes -> body axes (x forward, y left, z up)
_WORLD_TO_BODY = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def body_frame(left_sh, right_sh, up):
    """Frames (T, 3, 3), columns x (forward), y (left), z (up), from the shoulders and an
    upward torso direction."""
    y = unit(left_sh - right_sh)
    z = unit(up - dot(up, y)[:, None] * y)
    return np.stack([np.cross(y, z), y, z], axis=-1)



def arm4_geometry(robot, side: str):
    """(joint names, zero-pose axes (4, 3), upper (3,), fore (3,)) of a Pepper/NAO arm:
    the upper arm along the elbow yaw axis, the forearm from the elbow yaw joint's origin
    to the wrist's (``[arms] upper`` / ``fore`` of the retarget map)."""
    import pinocchio as pin

    from ..robot.model import joint_axis

    spec = robot.retarget["arms"][side]
    m = robot.pin_model
    d = m.createData()
    pin.forwardKinematics(m, d, pin.neutral(m))

    def origin(j):
        return d.oMi[m.getJointId(j)].translation.copy()

    axes = [joint_axis(m, d, m.getJointId(j)) for j in spec["joints"]]
    # the upper arm is the humeral rotation's axis (the elbow yaw joint), pointing from
    # shoulder to elbow: the line between the two joints' origins is off it by the
    # link's own offset (NAO 8 deg, Pepper 5 deg), which a hanging arm would otherwise
    # have to make up with shoulder and elbow roll
    up = axes[2] * np.sign(float(axes[2] @ (origin(spec["upper"][1]) - origin(spec["upper"][0])))
                           or 1.0)
    fo = unit(origin(spec["fore"][1]) - origin(spec["fore"][0]))
    return tuple(spec["joints"]), np.array(axes), up, fo


def solve_arm4(axes, p_u, p_f, lo, hi, u, f, *, singular_deg=SINGULAR_DEG, causal=False,
               prev=None):
    """(q (T, 4), singular (T,)) of a pitch-roll-yaw-roll arm from body-frame unit
    directions of the upper arm ``u`` and forearm ``f``. ``causal``: undefined angles
    are held from the last good frame (``prev``: the frame before), not interpolated."""
    T = u.shape[0]
    mid = 0.5 * (lo + hi)
    s_thr = np.sin(np.radians(singular_deg))
    q = np.full((T, 4), np.nan)
    q1s, q2s, c1 = sub2(axes[0], axes[1], np.broadcast_to(p_u, (T, 3)), u)
    q[:, :2] = _pick(q1s, q2s, lo[:2], hi[:2], mid[:2])[0]
    sh_sing = c1 < s_thr
    if sh_sing.any():
        q[:, 0] = _fill(q[:, 0], sh_sing | ~np.isfinite(q[:, 0]), mid[0], causal=causal,
                        prev=None if prev is None else float(prev[0]))
        q2, _ = sub1(axes[1], np.broadcast_to(p_u, (T, 3)), rotate(axes[0], -q[:, 0], u))
        q[sh_sing, 1] = wrap_near(q2, mid[1])[sh_sing]
    fb = rotate(axes[1], -q[:, 1], rotate(axes[0], -q[:, 0], f))
    q3s, q4s, c3 = sub2(axes[2], axes[3], np.broadcast_to(p_f, (T, 3)), fb)
    q[:, 2:] = _pick(q3s, q4s, lo[2:], hi[2:], mid[2:])[0]
    el_sing = c3 < np.sin(np.radians(max(singular_deg, ELBOW_YAW_DEG)))
    if el_sing.any():
        q[:, 2] = _fill(q[:, 2], el_sing | ~np.isfinite(q[:, 2]), mid[2], causal=causal,
                        prev=None if prev is None else float(prev[2]))
        q4, _ = sub1(axes[3], np.broadcast_to(p_f, (T, 3)), rotate(axes[2], -q[:, 2], fb))
        q[el_sing, 3] = wrap_near(q4, mid[3])[el_sing]
    bad = ~(np.isfinite(u).all(1) & np.isfinite(f).all(1))
    q[bad] = np.nan
    return q, (sh_sing | el_sing) & ~bad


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
        ``out_of_range``.
    """
    from ..robot import load_robot

    if method not in METHODS:
        raise MocaptkError(f"method must be one of {', '.join(METHODS)}, not {method!r}")
    rob = load_robot(robot) if isinstance(robot, str) else robot
    R_bt = body_axes(rob)
    seg, head, hip, space = _segments(markers, image_size)
    lim = rob.limits()
    names, cols, singular = [], [], np.zeros(markers.n_frames, dtype=bool)
    for side in ("left", "right"):
        u, f = seg[side]
        if method == "model":
            joints, axes, p_u, p_f = arm4_geometry(rob, side)
            sel = lim.select(joints)
            q, sing = solve_arm4(axes, p_u, p_f, sel.lower, sel.upper, unit(u) @ R_bt.T,
                                 unit(f) @ R_bt.T, singular_deg=singular_deg, causal=causal)
            singular |= sing
        else:
            joints = tuple(rob.retarget["arms"][side]["joints"])
            q = _paper_arm(side, u, f)
        names += joints
        cols.append(q)
    names += list(rob.retarget["head"]["joints"]) + list(rob.retarget["hip"]["joints"])
    cols += [head, hip]
    q = np.concatenate(cols, axis=1)
    return trajectory(markers, rob, names, q, lim, singular=singular,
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


def world_parts(body: dict) -> dict:
    """From 3D landmarks in body axes (name -> (T, 3)): the arm segments in the body frame
    (``seg``), and the raw head yaw, nose elevation, trunk roll and pitch (T,) that the
    initial-pose template turns into HeadPitch, HipRoll and HipPitch."""
    torso = (0.5 * (body["left_shoulder"] + body["right_shoulder"])
             - 0.5 * (body["left_hip"] + body["right_hip"]))
    F = body_frame(body["left_shoulder"], body["right_shoulder"], torso)
    n = to_frame(F, body["nose"] - 0.5 * (body["left_ear"] + body["right_ear"]))
    up = torso / norm(torso)[:, None]
    return {"seg": _arm_segments(body, F), "yaw": np.arctan2(n[:, 1], n[:, 0]),
            "elev": np.arctan2(n[:, 2], np.hypot(n[:, 0], n[:, 1])),
            "roll": np.arctan2(-up[:, 1], up[:, 2]), "pitch": np.arctan2(up[:, 0], up[:, 2])}


def _segments(markers: Markers, image_size):
    """Body-frame upper-arm and forearm vectors per side, head (T, 2), hip (T, 2)."""
    if markers.space == "lab":
        return _segments_markers(markers)
    p, space = _world_points(markers, image_size)
    body = {k: v @ _WORLD_TO_BODY.T for k, v in p.items()}  # body axes, camera-fixed
    sh_mid = 0.5 * (body["left_shoulder"] + body["right_shoulder"])
    hip_mid = 0.5 * (body["left_hip"] + body["right_hip"])
    torso = sh_mid - hip_mid
    rate = markers.rate
    if space == "world":
        w = world_parts(body)
        seg = w["seg"]
        head = np.stack([w["yaw"], _template(w["elev"][:, None], rate)[0] - w["elev"]], axis=1)
        hip = np.stack([w["roll"] - _template(w["roll"][:, None], rate)[0],
                        w["pitch"] - _template(w["pitch"][:, None], rate)[0]], axis=1)
    else:  # no depth for the torso: upright, hips lean only in the image
        F = body_frame(body["left_shoulder"], body["right_shoulder"],
                       np.broadcast_to([0.0, 0.0, 1.0], torso.shape))
        seg = _arm_segments(body, F)
        width = norm(body["left_shoulder"] - body["right_shoulder"])
        r = HEAD_RADIUS * _template(width[:, None], rate)[0]
        d = body["nose"] - sh_mid
        dy = d[:, 1] - _template(d[:, 1:2], rate)[0]      # to the subject's left
        dz = d[:, 2] - _template(d[:, 2:3], rate)[0]      # up
        head = np.stack([np.arcsin(np.clip(dy / r, -1, 1)),
                         -np.arcsin(np.clip(dz / r, -1, 1))], axis=1)
        lw = norm(body["left_hip"] - body["right_hip"])
        lt = norm(torso)
        lean = torso[:, 1]  # leaning to the subject's left is negative roll
        roll = -np.sign(lean) * np.arccos(np.clip(lw / _template(lw[:, None], rate)[0], -1, 1))
        pitch = np.arccos(np.clip(lt / _template(lt[:, None], rate)[0], -1, 1))
        hip = np.stack([roll, pitch], axis=1)
    return seg, head, hip, space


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



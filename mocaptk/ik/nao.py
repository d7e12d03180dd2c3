"""NAO's whole-body joint angles from a 3D skeleton (SPEC section 8, paper 002).

The skeleton comes from MediaPipe world landmarks or from full-body Plug-in Gait (its
bone outputs give the joint centres: LFEP hip, LFEO knee, LTIO ankle). Angles between
direction vectors, 20 human DoF onto NAO's 24 body joints:

* torso frame: y = unit(left shoulder - right shoulder), z = shoulder centre minus hip
  centre made normal to y, x = y cross z (NAO's torso axes);
* arms: shoulder pitch and roll from the upper arm, elbow yaw and roll from the forearm,
  exactly inverting NAO's own arm (Paden-Kahan subproblems on the model's axes);
* head: yaw of the nose seen from the ears' midpoint, and pitch relative to the first
  half second (3D), or of the head markers' front-back line (Plug-in Gait);
* legs, in the torso frame, NAO's order HipRoll (x) -> HipPitch (y) -> KneePitch (y) ->
  AnklePitch (y) -> AnkleRoll (x): the thigh ``Rx(roll) Ry(pitch) (0, 0, -1)`` gives
  hip roll and pitch, the shank in the thigh's frame the knee, the foot (heel -> toe) in
  the shank's frame the ankle pitch; ankle roll keeps the sole parallel to the torso's
  transverse plane (minus the hip roll): one foot line cannot show the foot's roll;
* LHipYawPitch = RHipYawPitch = 0 (one motor for both), LWristYaw = RWristYaw = 0.

Support-leg detection and the balance projection of paper 002 act on these angles and
belong to the adaptation stage.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError, MissingMarkersError
from ..markers import Markers
from ..trajectory import JointTrajectory
from ..robot.arm_chain import arm4_geometry, body_axes
from .arm4 import solve_arm4
from .arm7 import SINGULAR_DEG
from .frames import WORLD_TO_BODY, body_frame, initial_pose, to_frame, unit
from .joint_centres import LegMeasures, leg_centres, leg_markers
from .kernels.legs import legs_all
from .result import trajectory

#: skeleton point -> the MediaPipe landmark it is
LANDMARKS = {"nose": "nose", "lear": "left_ear", "rear": "right_ear"}
for _s, _n in (("l", "left"), ("r", "right")):
    LANDMARKS.update({f"{_s}sho": f"{_n}_shoulder", f"{_s}elb": f"{_n}_elbow",
                      f"{_s}wri": f"{_n}_wrist", f"{_s}hip": f"{_n}_hip",
                      f"{_s}kne": f"{_n}_knee", f"{_s}ank": f"{_n}_ankle",
                      f"{_s}hee": f"{_n}_heel", f"{_s}toe": f"{_n}_foot_index"})


#: the full-body Plug-in Gait markers (and bone outputs) of the skeleton
PIG = ("LSHO", "RSHO", "LELB", "RELB", "LWRA", "LWRB", "RWRA", "RWRB", "LFHD", "RFHD",
       "LBHD", "RBHD", "LFEP", "RFEP", "LFEO", "RFEO", "LTIO", "RTIO", "LHEE", "RHEE",
       "LTOE", "RTOE")


#: the bone outputs that give the leg joint centres directly
BONES = ("LFEP", "RFEP", "LFEO", "RFEO", "LTIO", "RTIO")

#: upper body only (``legs=False``): arms and head, and Plug-in Gait's thorax markers
#: for the torso's vertical (no hips)
UPPER = ("LSHO", "RSHO", "LELB", "RELB", "LWRA", "LWRB", "RWRA", "RWRB", "LFHD", "RFHD",
         "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN")
UPPER_BODY_HINT = ("; or retarget the arms and head only with --upper-body ([ik] upper_body "
                   "= true: NAO's legs then hold their standing pose)")


def inputs(space: str, labels=None, *, legs: bool = True) -> tuple:
    """The landmarks (``"world"``) or markers (``"lab"``) the skeleton is built from.
    From markers: Plug-in Gait's bone outputs for the leg joint centres when ``labels``
    has them (or ``labels`` is None), else the raw leg markers of a full-body set
    (:mod:`.joint_centres`: Plug-in Gait or CMU/HDM05); without ``legs``, :data:`UPPER`."""
    if space == "world":
        return tuple(LANDMARKS.values())
    if space != "lab":
        raise DataError(f"NAO's angles need a 3D skeleton (MediaPipe world landmarks or "
                        f"Plug-in Gait markers), not 2D image landmarks (space {space!r}): "
                        "export MediaPipe's pose_world_landmarks, or retarget to Pepper, "
                        "whose angles can come from image landmarks")
    if not legs:
        missing = [n for n in UPPER if labels is not None
                   and n not in {s.upper() for s in labels}]
        if missing:
            raise MissingMarkersError(f"NAO's arms and head need {', '.join(missing)} "
                                      "(Plug-in Gait's upper body: the thorax markers give "
                                      "the torso's vertical)")
        return UPPER
    have = {s.upper() for s in labels} if labels is not None else None
    if have is None or all(b in have for b in BONES):
        return PIG
    upper = tuple(n for n in PIG if n not in BONES)
    missing = [n for n in upper if n not in have]
    try:
        _, legs_need = leg_markers(have)
    except DataError as exc:
        raise MissingMarkersError(
            f"NAO's angles need the whole body: {exc.message} (nor Plug-in Gait's outputs "
            f"{', '.join(BONES)})" + (f"; and the arms, head and feet need {', '.join(missing)}"
                                      if missing else "") + UPPER_BODY_HINT) from None
    if missing:
        raise MissingMarkersError(f"NAO's angles need {', '.join(missing)} for the arms, head "
                                  "and feet")
    return upper + tuple(legs_need)


def skeleton(raw: dict, space: str, measures: LegMeasures | None = None, *,
             legs: bool = True) -> dict:
    """Skeleton points (T, 3) in body-like axes (x forward, y left, z up) from the
    :func:`inputs` (name -> (T, 3)); the leg joint centres from the raw markers with
    ``measures`` (:class:`~.joint_centres.LegMeasures`) when there are no bone outputs.
    Without ``legs`` (markers): no hips or legs, and ``"up"``, the thorax's vertical."""
    if space == "world":
        return {k: raw[v] @ WORLD_TO_BODY.T for k, v in LANDMARKS.items()}
    pig = {k.upper(): v for k, v in raw.items()}
    if not legs:
        p = {"lear": 0.5 * (pig["LBHD"] + pig["LFHD"]),
             "rear": 0.5 * (pig["RBHD"] + pig["RFHD"]), "nose": 0.5 * (pig["LFHD"] + pig["RFHD"]),
             "up": 0.5 * (pig["C7"] + pig["CLAV"]) - 0.5 * (pig["T10"] + pig["STRN"])}
        for s in ("L", "R"):
            k = s.lower()
            p.update({k + "sho": pig[s + "SHO"], k + "elb": pig[s + "ELB"],
                      k + "wri": 0.5 * (pig[s + "WRA"] + pig[s + "WRB"])})
        return p
    if not all(b in pig for b in BONES):
        for side, (hip, knee, ankle) in leg_centres(pig, measures).items():
            pig[side + "FEP"], pig[side + "FEO"], pig[side + "TIO"] = hip, knee, ankle
    p = {"lear": 0.5 * (pig["LBHD"] + pig["LFHD"]), "rear": 0.5 * (pig["RBHD"] + pig["RFHD"]),
         "nose": 0.5 * (pig["LFHD"] + pig["RFHD"])}
    for s in ("L", "R"):
        k = s.lower()
        p.update({k + "sho": pig[s + "SHO"], k + "elb": pig[s + "ELB"],
                  k + "wri": 0.5 * (pig[s + "WRA"] + pig[s + "WRB"]), k + "hip": pig[s + "FEP"],
                  k + "kne": pig[s + "FEO"], k + "ank": pig[s + "TIO"], k + "hee": pig[s + "HEE"],
                  k + "toe": pig[s + "TOE"]})
    return p


def _skeleton(markers: Markers, legs: bool = True) -> tuple[dict, str]:
    """Skeleton points (T, 3) in body-like axes and the input."""
    src = markers.source or None
    try:
        names = inputs(markers.space, markers.labels, legs=legs)
    except DataError as exc:
        raise type(exc)(exc.message, path=src) from None
    column = {s.upper(): i for i, s in enumerate(markers.labels)}
    missing = [n for n in names if n.upper() not in column]
    if missing:
        raise MissingMarkersError(f"NAO's angles need {', '.join(missing)}", path=src)
    raw = {n: markers.positions[:, column[n.upper()]] for n in names}
    return (skeleton(raw, markers.space, LegMeasures.of(markers) if legs else None,
                     legs=legs), ("world" if markers.space == "world" else "markers"))


def leg_centres_source(markers: Markers, legs: bool = True) -> str:
    """Where the hip, knee and ankle centres come from, in words (for the provenance)."""
    if not legs:
        return "none: the legs hold their standing pose (upper body only)"
    if markers.space == "world":
        return "MediaPipe's hip, knee and ankle landmarks"
    have = {s.upper() for s in markers.labels}
    if all(b in have for b in BONES):
        return "Plug-in Gait's bone outputs (" + ", ".join(BONES) + ")"
    name, _ = leg_markers(have)
    m = LegMeasures.of(markers)
    return (f"{name} raw markers: hips by Harrington et al. 2007, knees and ankles by the "
            f"chord with knee widths {1e3 * m.knee_width[0]:g}/{1e3 * m.knee_width[1]:g} mm, "
            f"ankle widths {1e3 * m.ankle_width[0]:g}/{1e3 * m.ankle_width[1]:g} mm and a "
            f"{1e3 * m.marker_radius:g} mm marker radius ({m.source})")


def leg_angles(F: np.ndarray, p: dict, k: str) -> np.ndarray:
    """(HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll) (T, 5) of leg ``k``
    (``"l"``/``"r"``) in the torso frames ``F`` (:mod:`.kernels.legs`)."""
    P = np.stack([p[k + n] for n in ("hip", "kne", "ank", "hee", "toe")], axis=1)
    return legs_all(np.ascontiguousarray(F, dtype=np.float64),
                    np.ascontiguousarray(P, dtype=np.float64))


def head(F: np.ndarray, p: dict) -> tuple[np.ndarray, np.ndarray]:
    """(HeadYaw, the nose's elevation) (T,): HeadPitch is the elevation's initial-pose
    value (world landmarks; 0 from markers) minus it."""
    n = unit(to_frame(F, p["nose"] - 0.5 * (p["lear"] + p["rear"])))
    return np.arctan2(n[:, 1], n[:, 0]), np.arctan2(n[:, 2], np.hypot(n[:, 0], n[:, 1]))


def torso(p: dict) -> np.ndarray:
    """The torso frames (T, 3, 3) of skeleton points: NAO's torso axes (the vertical from
    the hips to the shoulders, or the thorax's ``"up"`` without legs)."""
    up = p["up"] if "up" in p else 0.5 * (p["lsho"] + p["rsho"] - p["lhip"] - p["rhip"])
    return body_frame(p["lsho"], p["rsho"], up)


def has_legs(traj: JointTrajectory) -> bool:
    """Whether a NAO trajectory's legs follow the person (not held: upper body only)."""
    for st in traj.provenance.get("stages", []):
        if "ik" in st and isinstance(st["ik"], dict) and "legs" in st["ik"]:
            return bool(st["ik"]["legs"])
    return True


def arm_segments(markers: Markers, legs: bool = True) -> dict:
    """side -> (upper arm, forearm) directions (T, 3) in the human torso frame (x forward,
    y left, z up), as NAO's angles see them."""
    p, _ = _skeleton(markers, legs)
    F = torso(p)
    return {side: (unit(to_frame(F, p[k + "elb"] - p[k + "sho"])),
                   unit(to_frame(F, p[k + "wri"] - p[k + "elb"])))
            for side, k in (("left", "l"), ("right", "r"))}


def leg_segments(markers: Markers) -> dict:
    """side -> (thigh, shank) directions (T, 3) in the human torso frame, as NAO's angles
    see them."""
    p, _ = _skeleton(markers)
    F = torso(p)
    return {side: (unit(to_frame(F, p[k + "kne"] - p[k + "hip"])),
                   unit(to_frame(F, p[k + "ank"] - p[k + "kne"])))
            for side, k in (("left", "l"), ("right", "r"))}


def nao_angles(markers: Markers, robot="nao", *, singular_deg: float = SINGULAR_DEG,
               causal: bool = False, legs: bool = True) -> JointTrajectory:
    """NAO's 24 body joint angles (radians, not clamped; hands left out). ``causal``: an
    arm angle undefined at a singular pose is held from the last frame (as in real time)
    instead of interpolated between its neighbours. Without ``legs`` (upper body only:
    a recording without leg markers), the legs hold their home (standing) pose.

    Returns:
        Joints in NAO's order (``HeadYaw`` ... ``RElbowRoll``, ``*HipYawPitch`` and
        ``*WristYaw`` at 0), flags ``singular``, ``out_of_range`` and ``out_of_reach``
        (per arm too, ``left_out_of_reach``: the person's arm beyond NAO's ranges, its
        angles the nearest pose inside them).
    """
    from ..robot import load_robot

    rob = load_robot(robot) if isinstance(robot, str) else robot
    R_bt = body_axes(rob)
    p, space = _skeleton(markers, legs)
    T = markers.n_frames
    F = torso(p)
    home = rob.retarget.get("home", {})
    lim = rob.limits()
    q = {}
    singular = np.zeros(T, dtype=bool)
    flags = {}
    for side, k in (("left", "l"), ("right", "r")):
        joints, axes, p_u, p_f = arm4_geometry(rob, side)
        sel = lim.select(joints)
        u = unit(to_frame(F, p[k + "elb"] - p[k + "sho"])) @ R_bt.T
        f = unit(to_frame(F, p[k + "wri"] - p[k + "elb"])) @ R_bt.T
        qa, sing, reach = solve_arm4(axes, p_u, p_f, sel.lower, sel.upper, u, f,
                                     singular_deg=singular_deg, causal=causal,
                                     rate=markers.rate)
        singular |= sing
        flags[f"{side}_out_of_reach"] = reach
        q.update(zip(joints, qa.T))
        leg_joints = rob.retarget["legs"][side]["joints"]
        if legs:
            q.update(zip(leg_joints, leg_angles(F, p, k).T))
        else:
            q.update({j: np.full(T, np.radians(home.get(j, 0.0))) for j in leg_joints})
    yaw, elev = head(F, p)
    base = initial_pose(elev[:, None], markers.rate)[0] if space == "world" else 0.0
    q["HeadYaw"], q["HeadPitch"] = yaw, base - elev
    for j in rob.retarget["zero"]["joints"]:
        q[j] = np.zeros(T)
    for j, src in rob.retarget.get("tied", {}).items():
        q[j] = q[src]
    names = [j for j in rob.joint_names if j in q]
    Q = np.stack([q[j] for j in names], axis=1)
    return trajectory(markers, rob, names, Q, lim, singular=singular, flags=flags,
                      stage={"method": "vector angles (paper 002)", "input": space,
                             "singular_deg": singular_deg, "causal": causal,
                             "leg_centres": leg_centres_source(markers, legs),
                             "legs": legs})

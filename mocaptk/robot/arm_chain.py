"""The zero-pose geometry of a robot's limbs that the analytic IK works on, read off its
model (Pinocchio) and its retarget map.

* :func:`arm_chain`: a 7-DoF arm (iCub, a URDF arm) as an :class:`ArmChain`: joint axes
  with every joint at zero, the link-fixed directions that carry the human's upper arm,
  forearm, wrist bar and hand, the limits, the thorax axes in root axes.
  :func:`pattern_problems` says why the analytic chain would not fit an arm.
* :func:`arm4_geometry`: a pitch-roll-yaw-roll arm (Pepper, NAO).
* :func:`leg_geometry`: NAO's hip roll, hip pitch and knee.
* :func:`body_axes`, :func:`axes_matrix`: a human frame's axes in robot axes.

The robot model, not the printed equations, gives every axis and sign. Upper arm: the
shoulder's third axis, pointing from shoulder to elbow; forearm: the forearm-rotation
axis, pointing from elbow to wrist; wrist bar: ``bar.sign`` times the first wrist axis;
hand: from the wrist centre to the hand frame named in ``retarget.toml``, or that frame's
own axis ``hand_axis`` (iCub: its x axis, along the fingers; the frame's origin sits 16 mm
off that line, 14 degrees seen from the wrist).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import MocaptkError


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@dataclass(frozen=True)
class ArmChain:
    """A 7-DoF arm's zero-pose geometry, root axes.

    Attributes:
        joints: 7 joint names, shoulder to wrist.
        axes: Shape (7, 3), unit joint axes with every joint at zero.
        upper, fore, bar, hand: Link-fixed unit directions at zero, shape (3,).
        lower, upper_limit: Position limits, [rad], shape (7,).
        thorax_to_root: 3x3, columns the thorax axes (left, back, up) in root axes.
        lengths: Upper-arm, forearm and hand lengths of the robot, [m].
    """

    joints: tuple[str, ...]
    axes: np.ndarray
    upper: np.ndarray
    fore: np.ndarray
    bar: np.ndarray
    hand: np.ndarray
    lower: np.ndarray
    upper_limit: np.ndarray
    thorax_to_root: np.ndarray
    lengths: tuple[float, float, float]


def _meet(points: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Least-squares point nearest to lines ``points + t dirs``."""
    A, b = np.zeros((3, 3)), np.zeros(3)
    for p, d in zip(points, dirs):
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    return np.linalg.lstsq(A, b, rcond=None)[0]


_AXIS = {"x": 0, "y": 1, "z": 2}


def signed_axis(text: str, where: str) -> np.ndarray:
    """The unit vector of ``"+x"``, ``"-y"``, ``"z"``, ..."""
    s = str(text).strip().lower()
    if len(s) not in (1, 2) or s[-1] not in _AXIS or (len(s) == 2 and s[0] not in "+-"):
        raise MocaptkError(f"{where}: must be one of +x, -x, +y, -y, +z, -z, not {text!r}")
    return np.eye(3)[_AXIS[s[-1]]] * (-1.0 if s[0] == "-" else 1.0)


def axes_matrix(spec: dict, where: str) -> np.ndarray:
    """Columns from ``{x = "-y", y = "+x", z = "+z"}``: each human axis in robot axes."""
    M = np.zeros((3, 3))
    for col, key in enumerate("xyz"):
        s = str(spec.get(key, "")).strip().lower()
        if len(s) not in (1, 2) or s[-1] not in _AXIS or (len(s) == 2 and s[0] not in "+-"):
            raise MocaptkError(f"{where}: {key} must be one of +x, -x, +y, -y, +z, -z")
        M[_AXIS[s[-1]], col] = -1.0 if s[0] == "-" else 1.0
    if abs(np.linalg.det(M) - 1.0) > 1e-9:
        raise MocaptkError(f"{where}: the axes {spec} do not form a right-handed frame")
    return M


def arm_chain(robot, side: str, *, limits=None) -> ArmChain:
    """The :class:`ArmChain` of ``robot``'s ``"left"`` or ``"right"`` arm (retarget.toml),
    with the position limits of ``limits`` (default: the robot's). The geometry is
    computed once per robot."""
    key = ("arm_chain", side)
    cache = getattr(robot, "cache", None)
    chain = cache.get(key) if cache is not None else None
    if chain is None:
        chain = _arm_chain(robot, side)
        if cache is not None:
            cache[key] = chain
    lim = limits if limits is not None else robot.limits(joints=chain.joints)
    if lim.joint_names != chain.joints:
        lim = lim.select(chain.joints)
    return dataclasses.replace(chain, lower=lim.lower.copy(), upper_limit=lim.upper.copy())


def shoulder_centre(robot, side: str) -> np.ndarray:
    """The ``side`` arm's shoulder centre at the neutral pose, root axes [m]: the point
    nearest the axes of its first two joints (``retarget.toml``'s ``[arms]``)."""
    import pinocchio as pin

    from .model import joint_axis

    joints = robot.retarget["arms"][side]["joints"][:2]
    m = robot.pin_model
    d = m.createData()
    pin.forwardKinematics(m, d, pin.neutral(m))
    ids = [m.getJointId(j) for j in joints]
    return _meet(np.array([d.oMi[i].translation for i in ids]),
                 np.array([joint_axis(m, d, i) for i in ids]))


def _arm_chain(robot, side: str) -> ArmChain:
    import pinocchio as pin

    from .model import joint_axis

    arms = robot.retarget.get("arms", {})
    if side not in arms:
        raise MocaptkError(f"robot {robot.name!r} has no {side} arm in its retarget map; "
                           f"arms: {', '.join(arms) or 'none'}")
    spec = arms[side]
    joints = tuple(spec["joints"])
    if len(joints) != 7:
        raise MocaptkError(f"robot {robot.name!r} {side} arm: the analytic solver needs 7 "
                           f"joints, the retarget map lists {len(joints)}")
    m = robot.pin_model
    d = m.createData()
    pin.framesForwardKinematics(m, d, pin.neutral(m))
    axes, origins = [], []
    for j in joints:
        jid = m.getJointId(j)
        if jid >= m.njoints:
            raise MocaptkError(f"robot {robot.name!r} has no joint {j!r}")
        axes.append(joint_axis(m, d, jid))
        origins.append(d.oMi[jid].translation.copy())
    axes, origins = np.array(axes), np.array(origins)
    S = _meet(origins[:3], axes[:3])
    W = _meet(origins[4:], axes[4:])
    # elbow: the point on the elbow axis nearest the upper-arm axis
    E = _meet(np.array([origins[3], S]), np.array([axes[3], axes[2]]))
    hand_frame = spec.get("hand")
    if not hand_frame or not m.existFrame(hand_frame):
        raise MocaptkError(f"robot {robot.name!r} {side} arm: hand frame {hand_frame!r} is "
                           "not in the model")
    H = d.oMf[m.getFrameId(hand_frame)].translation
    hand = _unit(H - W)
    if spec.get("hand_axis"):  # the hand frame's own long axis, not the line to its origin
        hand = d.oMf[m.getFrameId(hand_frame)].rotation @ signed_axis(
            spec["hand_axis"], f"robot {robot.name!r} {side} arm hand_axis")
    up = axes[2] * np.sign(float(axes[2] @ (E - S)) or 1.0)
    fo = axes[4] * np.sign(float(axes[4] @ (W - E)) or 1.0)
    bar_spec = spec.get("bar", {})
    bar = axes[joints.index(bar_spec.get("axis", joints[5]))] * float(bar_spec.get("sign", 1))
    lim = robot.limits(joints=joints)
    R_tr = axes_matrix(robot.retarget.get("thorax", {}).get("axes", {}),
                       f"robot {robot.name!r} retarget.toml [thorax] axes")
    return ArmChain(joints, axes, up, fo, bar, hand, lim.lower.copy(),
                    lim.upper.copy(), R_tr,
                    (float(np.linalg.norm(E - S)), float(np.linalg.norm(W - E)),
                     float(np.linalg.norm(H - W))))


PATTERN_MIN_DEG = 10.0  # smallest angle between the axes the analytic chain pairs up


def pattern_problems(chain: ArmChain) -> list[str]:
    """Why the analytic chain does not fit this arm (empty when it does): consecutive
    shoulder axes and the two wrist axes must not be parallel, the wrist bar must not lie
    along the forearm-rotation axis, nor the hand vector along the last wrist axis."""
    w = chain.axes
    pairs = [("shoulder axes 1 and 2", w[0], w[1]), ("shoulder axes 2 and 3", w[1], w[2]),
             ("wrist bar and forearm axis", chain.bar, w[4]),
             ("wrist axes 1 and 2", w[5], w[6]), ("hand vector and last wrist axis",
                                                  chain.hand, w[6])]
    out = []
    for what, a, b in pairs:
        angle = np.degrees(np.arccos(min(1.0, abs(float(a @ b)))))
        if angle < PATTERN_MIN_DEG:
            out.append(f"{what} are {angle:.1f} degrees apart")
    return out


def arm4_geometry(robot, side: str):
    """(joint names, zero-pose axes (4, 3), upper (3,), fore (3,)) of a Pepper/NAO arm:
    the upper arm along the elbow yaw axis, the forearm from the elbow yaw joint's origin
    to the wrist's (``[arms] upper`` / ``fore`` of the retarget map)."""
    import pinocchio as pin

    from .model import joint_axis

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
    fo = _unit(origin(spec["fore"][1]) - origin(spec["fore"][0]))
    return tuple(spec["joints"]), np.array(axes), up, fo


def body_axes(robot) -> np.ndarray:
    """The robot's body axes (``[body] axes`` of its retarget map) as a matrix: each human
    body axis in robot axes."""
    return axes_matrix(robot.retarget.get("body", {}).get("axes", {}),
                       f"robot {robot.name!r} retarget.toml [body] axes")


def leg_geometry(robot, side: str):
    """(joints HipRoll, HipPitch, KneePitch; their zero-pose axes (3, 3); thigh (3,) from
    the hip pitch joint to the knee; shank (3,) from the knee to the ankle), torso axes."""
    import pinocchio as pin

    from .model import joint_axis

    m = robot.pin_model
    d = m.createData()
    pin.forwardKinematics(m, d, pin.neutral(m))
    legs = robot.retarget["legs"][side]["joints"]
    hip_roll, hip_pitch, knee, ankle = legs[0], legs[1], legs[2], legs[3]

    def origin(j):
        return d.oMi[m.getJointId(j)].translation.copy()

    axes = np.array([joint_axis(m, d, m.getJointId(j)) for j in (hip_roll, hip_pitch, knee)])
    return ((hip_roll, hip_pitch, knee), axes, _unit(origin(knee) - origin(hip_pitch)),
            _unit(origin(ankle) - origin(knee)))

"""The robot in the viewer: a Pinocchio model as a tree of link frames under ``/robot``
(each joint entity holds its transform from the parent joint, a point and a segment to
each child; the viewer composes them into the forward kinematics), its poses sampled
from a trajectory, and a camera that frames it."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

ROBOT_RATE = 30.0  # [Hz] robot poses per second of capture (the viewer needs no more)
ROBOT_JOINT_COLOUR = (230, 230, 230)
ROBOT_LINK_COLOUR = (255, 160, 40)
LINK_RADIUS = 0.025  # a link's capsule radius, in the robot's size (its joints' extent)


class Link(NamedTuple):
    """One joint of a robot model as an entity of ``/robot``: its transform from the parent
    joint at the neutral pose, its motion axis and the origins of its children."""

    name: str
    path: str
    translation: np.ndarray  # (3,) parent-from-joint at the neutral pose
    quaternion: np.ndarray  # (4,) xyzw
    rotation: np.ndarray  # (3, 3) the same rotation as a matrix
    angular: np.ndarray  # (3,) rotation axis in the joint frame (revolute), else 0
    linear: np.ndarray  # (3,) sliding axis in the joint frame (prismatic), else 0
    children: list

    def at(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Translations (n, 3) and quaternions (n, 4) of the joint at angles ``q`` (n,):
        the neutral placement times the joint's motion (exp of its axis times ``q``)."""
        t = self.translation + (q[:, None] * self.linear) @ self.rotation.T
        half = 0.5 * q[:, None]
        motion = np.concatenate([np.sin(half) * self.angular, np.cos(half)], axis=1)
        return t, _quat_mul(self.quaternion, motion)


def robot_links(model) -> dict[str, Link]:
    """The joints of a Pinocchio model as ``/robot`` entities (by joint name). Joints of one
    degree of freedom (revolute, prismatic; unaligned axes included) move; any other joint
    keeps its neutral pose."""
    import pinocchio as pin

    d = model.createData()
    pin.forwardKinematics(model, d, pin.neutral(model))
    paths = {0: "/robot"}
    links = {}
    for i in range(1, model.njoints):
        name = model.names[i]
        paths[i] = f"{paths[int(model.parents[i])]}/{name}"
        M = d.liMi[i]
        S = np.array(d.joints[i].S).reshape(6, -1) if model.joints[i].nv == 1 else np.zeros((6, 1))
        children = [np.array(d.liMi[c].translation) for c in range(1, model.njoints)
                    if int(model.parents[c]) == i]
        links[name] = Link(name, paths[i], np.array(M.translation),
                           np.array(pin.Quaternion(M.rotation).coeffs()), np.array(M.rotation),
                           S[3:, 0], S[:3, 0], children)
    return links


def _neutral_joints(model) -> np.ndarray:
    """The positions (n, 3) of a model's joints at its neutral pose (Pinocchio FK)."""
    import pinocchio as pin

    d = model.createData()
    pin.forwardKinematics(model, d, pin.neutral(model))
    return np.array([M.translation for M in d.oMi.tolist()])


def eye(model) -> tuple[list, list]:
    """A camera in front of the robot (+x, REP 103) and a little above, framing its joints
    at the neutral pose."""
    pts = _neutral_joints(model)
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    reach = max(float(np.ptp(pts, axis=0).max()), 0.3)
    return (centre + reach * np.array([1.6, 0.9, 0.5])).tolist(), centre.tolist()


def size(model) -> float:
    """The robot's size [m]: the largest extent of its joints at the neutral pose."""
    return max(float(np.ptp(_neutral_joints(model), axis=0).max()), 0.1)


def _z_to(v: np.ndarray) -> list:
    """The xyzw quaternion of the shortest rotation taking +z onto the unit vector ``v``."""
    x, y, z = v
    if z < -1 + 1e-9:  # straight down: half a turn about x
        return [1.0, 0.0, 0.0, 0.0]
    q = np.array([-y, x, 0.0, 1.0 + z])  # (z cross v, 1 + z . v), normalised
    return (q / np.linalg.norm(q)).tolist()


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of xyzw quaternions (broadcast)."""
    ax, ay, az, aw = np.moveaxis(np.broadcast_to(a, np.broadcast_shapes(a.shape, b.shape)), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.broadcast_to(b, np.broadcast_shapes(a.shape, b.shape)), -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def poses(traj, links: dict):
    """The robot's poses to log from a joint trajectory, ROBOT_RATE a second of capture:
    (capture instants (n,), the robot's own clock at them or None, the driven joints
    [(column in traj, Link)], their angles (n, k)). A re-timed trajectory is sampled at
    capture instants through its ``source_time``; frames without angles are left out."""
    src = traj.source_time
    body = np.isfinite(src) if src is not None else np.ones(traj.n_frames, bool)
    if src is not None and body.sum() > 1:
        s_b, t_b = src[body], traj.time[body]
        capture = np.arange(s_b[0], s_b[-1], 1.0 / ROBOT_RATE)
        played = np.interp(capture, s_b, t_b)
    else:
        capture = np.arange(traj.time[0], traj.time[-1], 1.0 / ROBOT_RATE)
        played = None
    driven = [(j, links[n]) for j, n in enumerate(traj.joint_names) if n in links]
    when = played if played is not None else capture
    if len(when) == 0 or not driven:
        return capture[:0], None, driven, np.zeros((0, len(driven)))
    Q = np.stack([np.interp(when, traj.time, traj.positions[:, j]) for j, _ in driven], 1)
    pose = np.isfinite(Q).all(axis=1)  # frames without angles show no robot
    return capture[pose], None if played is None else played[pose], driven, Q[pose]


def link_styling(rr, links: dict, moving: set, size: float = 0.5, *, drive=(),
                 drive_colour=ROBOT_LINK_COLOUR) -> dict:
    """Static archetypes per link entity: a sphere at the joint, a solid capsule to each
    child (radius :data:`LINK_RADIUS` of the robot's ``size`` [m]; ``drive_colour`` for
    the joints in ``drive``, the ones the person's segments drive), and for a joint no
    trajectory drives, its neutral placement."""
    static = {}
    radius = LINK_RADIUS * size
    for link in links.values():
        static[link.path] = [rr.Points3D([[0.0, 0.0, 0.0]], labels=[link.name],
                                         radii=[1.3 * radius], colors=[ROBOT_JOINT_COLOUR],
                                         show_labels=False)]
        bones = [c for c in link.children if np.linalg.norm(c) > 1e-3]
        if bones:
            lengths = [float(np.linalg.norm(c)) for c in bones]
            static[link.path].append(rr.Capsules3D(
                lengths=lengths, radii=[radius] * len(bones),
                translations=[[0.0, 0.0, 0.0]] * len(bones),
                quaternions=[_z_to(c / n) for c, n in zip(bones, lengths)],
                colors=[drive_colour if link.name in drive else ROBOT_LINK_COLOUR],
                fill_mode=rr.components.FillMode.Solid))
        if link.name not in moving:  # held at the model's neutral pose
            static[link.path].append(rr.Transform3D(translation=link.translation,
                                                    quaternion=link.quaternion))
    return static

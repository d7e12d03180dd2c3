"""The arm as a Pinocchio model (paper 003; SPEC section 9): a spherical shoulder
(quaternion) at the origin and a revolute elbow.

The upper arm lies along its frame's x axis, the elbow is at ``(L1, 0, 0)`` and turns
about the upper arm's z axis; the forearm (with the hand) lies along its own x axis to
the wrist at ``(L2, 0, 0)``. Elbow angle 0 is a straight arm and positive is flexion,
range [0, pi]; any arm pose has such an angle, since the shoulder turns freely.

The world frame is the camera's (x right, y down, z forward); gravity points along
``gravity`` (default the image's downward axis, +y). The shoulder is taken as fixed in
it: its own acceleration (a person walking) is not modelled.

Configuration ``q = (qx, qy, qz, qw, elbow)`` (nq 5); velocity ``(wx, wy, wz, elbow')``
with the shoulder's angular velocity in the upper arm's frame (nv 4), and the shoulder's
torque in that frame too (:func:`shoulder_to_world` turns it into the world's).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from .body import ArmBody

G = 9.81  # [m/s^2]
NQ, NV = 5, 4


def arm_model(body: ArmBody, *, gravity=(0.0, 1.0, 0.0)):
    """(Pinocchio model, data) of ``body``; frames ``"elbow"`` and ``"wrist"``."""
    import pinocchio as pin

    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)) or np.linalg.norm(g) < 1e-9:
        raise ConfigError(f"gravity must be a nonzero direction X Y Z, not {gravity!r}")
    model = pin.Model()
    model.name = "arm"
    ua, fa = body.upper_arm, body.forearm
    shoulder = model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "shoulder")
    model.appendBodyToJoint(shoulder, pin.Inertia(ua.mass, np.array([ua.com * ua.length, 0, 0]),
                                                  ua.inertia()), pin.SE3.Identity())
    at_elbow = pin.SE3(np.eye(3), np.array([ua.length, 0.0, 0.0]))
    elbow = model.addJoint(shoulder, pin.JointModelRZ(), at_elbow, "elbow",
                           max_effort=np.array([1e3]), max_velocity=np.array([1e2]),
                           min_config=np.array([0.0]), max_config=np.array([math.pi]))
    model.appendBodyToJoint(elbow, pin.Inertia(fa.mass, np.array([fa.com * fa.length, 0, 0]),
                                               fa.inertia()), pin.SE3.Identity())
    model.addFrame(pin.Frame("elbow", elbow, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    model.addFrame(pin.Frame("wrist", elbow, 0, pin.SE3(np.eye(3), np.array([fa.length, 0, 0])),
                             pin.FrameType.OP_FRAME))
    model.gravity = pin.Motion(np.r_[G * g / np.linalg.norm(g), 0.0, 0.0, 0.0])
    return model, model.createData()


def static_torques(body: ArmBody) -> np.ndarray:
    """The holding torques [N m] (shoulder, elbow) of the straight arm held horizontal:
    the scales the inverse dynamics normalises its torques by. Shape (2,)."""
    ua, fa = body.upper_arm, body.forearm
    elbow = G * fa.mass * fa.com * fa.length
    shoulder = G * (ua.mass * ua.com * ua.length + fa.mass * (ua.length + fa.com * fa.length))
    return np.array([shoulder, elbow])


def shoulder_rotations(q: np.ndarray) -> np.ndarray:
    """The upper arm's orientation in the world, (T, 3, 3), from configurations (T, 5)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(q[:, :4]).as_matrix()


def shoulder_to_world(q: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Shoulder vectors ``x`` (T, 3) in the upper arm's frame (angular velocity, torque)
    expressed in the world's."""
    return np.einsum("tij,tj->ti", shoulder_rotations(q), x)


def positions(model, data, q: np.ndarray) -> np.ndarray:
    """Elbow and wrist positions relative to the shoulder, (T, 2, 3), of configurations
    (T, 5)."""
    import pinocchio as pin

    ie, iw = model.getFrameId("elbow"), model.getFrameId("wrist")
    out = np.empty((len(q), 2, 3))
    for t, qt in enumerate(q):
        pin.framesForwardKinematics(model, data, qt)
        out[t, 0], out[t, 1] = data.oMf[ie].translation, data.oMf[iw].translation
    return out

"""The legs' joint torques while the robot stands on its feet, by inverse dynamics, and
how hard they work to hold the exported poses up.

NAO's servos are weak for its weight (the knee pitch's effort holds its 5.3 kg only 58 mm
away from the knee). The balance keeps the centre of mass where the ankles and the knees
can hold it (:mod:`.com`), but not every joint: on cmu_135_02 the export asks the right
knee for 1.14 times its effort at capture time 9.3-9.9 s and the right hip pitch for 1.14
times at 12.5-12.6 s just to hold the pose still, and NAO falls there in MuJoCo. The
report says where (``balance.holding_torque``), so that a user knows which poses the
robot cannot hold.

Inverse dynamics with Pinocchio (RNEA) on the free-flying model, standing on its feet:
the root turned so that the supporting sole (the left one in double support) lies flat,
that sole still, which gives the root's velocity and acceleration from the joints'; the
root's own six rows of the torques are what the floor pushes with through the sole (or
both soles: the least wrench that does it), and that wrench's share of each joint is
taken off. What remains is each joint's torque; at rest (no velocity, no acceleration)
the part that holds the body up, which slowing down cannot lower.
"""

from __future__ import annotations

import numpy as np

from ..trajectory import JointTrajectory
from . import support as sp
from .com import SIDES, Body

EVERY_S = 0.02    # [s] of capture between the poses checked


def leg_joints(robot, body: Body, sides=SIDES) -> np.ndarray:
    """Indices, in :attr:`Body.names`, of the joints of the legs of ``sides`` (both)."""
    legs = {j for s in sides for j in robot.retarget["legs"][s]["joints"]}
    return np.array([i for i, n in enumerate(body.names) if n in legs], dtype=int)


def _standing(body: Body, q: np.ndarray, support: int) -> tuple[np.ndarray, list]:
    """(Pinocchio's configuration at joint angles ``q``, the root turned so that the
    standing sole (the left one in double support) lies flat, so that gravity is along
    its normal; the standing soles' Jacobians (6, nv) in their own frames), the
    kinematics and the Jacobians computed."""
    pin, m, d = body.pin, body.model, body.data
    cfg = body.configuration(q)
    feet = [body.soles["right" if support == sp.RIGHT else "left"]]
    if support == sp.BOTH:
        feet.append(body.soles["right"])
    pin.forwardKinematics(m, d, cfg)
    R = pin.updateFramePlacement(m, d, feet[0]).rotation
    cfg[3:7] = pin.Quaternion(R.T).coeffs()
    pin.computeJointJacobians(m, d, cfg)
    pin.updateFramePlacements(m, d)
    local = pin.ReferenceFrame.LOCAL
    return cfg, [pin.getFrameJacobian(m, d, f, local) for f in feet]


def _off_the_floor(body: Body, tau: np.ndarray, J: list) -> np.ndarray:
    """The joints' part (n,) of the generalised forces ``tau`` (nv,), the floor's wrench
    through the standing soles (Jacobians ``J``) taken off: the least wrench that takes
    the root's six rows."""
    Jall = np.vstack(J)
    f = np.linalg.lstsq(Jall[:, :6].T, tau[:6], rcond=None)[0]
    return tau[body.iv] - Jall[:, body.iv].T @ f


def holding_torques(body: Body, q: np.ndarray, support: int) -> np.ndarray:
    """The joints' torques (n,) [N m] that hold the body up at rest at joint angles ``q``
    (in :attr:`Body.names`' order) standing on ``support`` (BOTH, LEFT or RIGHT):
    Pinocchio's generalised gravity, the floor's wrench taken off."""
    cfg, J = _standing(body, q, support)
    return _off_the_floor(body, body.pin.computeGeneralizedGravity(body.model, body.data,
                                                                   cfg), J)


def torques(body: Body, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, support: int
            ) -> tuple[np.ndarray, np.ndarray]:
    """(the joints' torques (n,), the part of them that holds the body up at rest (n,))
    [N m] at joint angles ``q``, velocities ``qd`` and accelerations ``qdd`` (n,) in
    :attr:`Body.names`' order, standing on ``support`` (BOTH, LEFT or RIGHT): see the
    module's docstring."""
    pin, m, d = body.pin, body.model, body.data
    iv = body.iv
    cfg, J = _standing(body, q, support)
    hold = _off_the_floor(body, pin.computeGeneralizedGravity(m, d, cfg), J)
    Jb, Jj = J[0][:, :6], J[0][:, iv]
    v = np.zeros(m.nv)
    v[iv] = qd
    v[:6] = -np.linalg.solve(Jb, Jj @ qd)  # the standing sole does not move
    pin.forwardKinematics(m, d, cfg, v, np.zeros(m.nv))
    foot = body.soles["right" if support == sp.RIGHT else "left"]
    drift = pin.getFrameAcceleration(m, d, foot, pin.ReferenceFrame.LOCAL).vector
    a = np.zeros(m.nv)
    a[iv] = qdd
    a[:6] = -np.linalg.solve(Jb, Jj @ qdd + drift)
    return _off_the_floor(body, pin.rnea(m, d, cfg, v, a).copy(), J), hold


def holding(traj: JointTrajectory, robot, supports: np.ndarray, body: Body | None = None,
            *, every: float = EVERY_S) -> dict:
    """How hard the legs work to hold the exported poses up, at rest (the part of the
    torques slowing down cannot lower), every ``every`` seconds of capture: the share of
    those samples where a leg joint needs more than its effort, and the worst one
    (joint, torque over effort, capture time or None)."""
    body = body or Body(robot)
    legs = leg_joints(robot, body)
    effort = body.model.effortLimit[body.iv][legs]
    src = traj.source_time if traj.source_time is not None else traj.time
    ok = np.flatnonzero(np.isfinite(src))
    if not len(ok):
        return {"share_over_effort": 0.0, "worst_joint": None, "worst_ratio": 0.0,
                "worst_source_time_s": None}
    # one sample per ``every`` of capture (a slowed-down stretch plays the same poses)
    keep = ok[np.r_[True, np.diff(np.floor(src[ok] / every)) != 0]]
    angles = body.angles_of(traj)
    ratios = np.array([np.abs(holding_torques(body, angles[k], int(supports[k]))[legs])
                       / effort for k in keep])
    worst = np.unravel_index(np.argmax(ratios), ratios.shape)
    return {"share_over_effort": float(np.mean(ratios.max(axis=1) > 1.0)),
            "worst_joint": body.names[legs[worst[1]]], "worst_ratio": float(ratios[worst]),
            "worst_source_time_s": float(src[keep[worst[0]]])}

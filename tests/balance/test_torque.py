"""The legs' torques standing on one foot, against the statics of the body above the
ankle (Pinocchio's link masses and placements, summed here), and the report's check of
the poses the legs cannot hold."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mocaptk.balance import LEFT, RIGHT
from mocaptk.balance.com import Body
from mocaptk.balance.torque import torques
from mocaptk.robot import load_robot
from mocaptk.timing import home_pose

NAO = load_robot("nao")


def ankle_roll_statics(body: Body, angles: np.ndarray, side: str) -> float:
    """|The moment| [N m] of gravity on every link but the standing foot about that
    ankle's roll axis, the sole flat on the floor: what the ankle roll must hold."""
    m = body.model
    d = m.createData()
    pin.forwardKinematics(m, d, body.configuration(angles))
    pin.updateFramePlacements(m, d)
    sole = d.oMf[body.soles[side]]
    roll = m.getJointId(("L" if side == "left" else "R") + "AnkleRoll")
    down = -sole.rotation[:, 2] * 9.81  # gravity: along the sole's normal
    p, axis = d.oMi[roll].translation, d.oMi[roll].rotation[:, 0]
    moment = np.zeros(3)
    for i in range(1, m.njoints):
        if i == roll:  # the foot itself stands on the floor
            continue
        c = d.oMi[i].act(m.inertias[i].lever)
        moment += np.cross(c - p, m.inertias[i].mass * down)
    return abs(float(axis @ moment))


@pytest.mark.parametrize("side, support", [("left", LEFT), ("right", RIGHT)])
def test_standing_torques_match_the_statics_of_the_body_above_the_ankle(side, support):
    from mocaptk.balance.correct import body_angles

    body = Body(NAO)
    lim = NAO.limits()
    names = list(body.names)
    pose = body_angles(body, lim.joint_names, home_pose(NAO, lim, list(lim.joint_names)))
    zero = np.zeros(len(names))
    roll = names.index(("L" if side == "left" else "R") + "AnkleRoll")
    for lean in (0.0, 0.1, -0.15):  # the body leaning over the ankle, sideways
        q = pose.copy()
        q[roll] += lean
        tau, hold = torques(body, q, zero, zero, support)
        np.testing.assert_allclose(tau, hold)  # at rest: all of it holds the body up
        expected = ankle_roll_statics(body, q, side)
        assert abs(hold[roll]) == pytest.approx(expected, rel=1e-6, abs=1e-9)
    # leaning further asks more of the ankle
    assert expected > 0.3


def test_the_report_finds_the_poses_the_legs_cannot_hold():
    """NAO at home on both feet holds itself with a fraction of its efforts; on its left
    leg in a deep crouch (knee bent 120 deg, hip and ankle keeping the torso and the sole
    level), the left knee needs more than its effort."""
    from mocaptk.balance import BOTH
    from mocaptk.balance.correct import support_flags
    from mocaptk.balance.torque import holding
    from mocaptk.trajectory import JointTrajectory

    lim = NAO.limits()
    names = list(lim.joint_names)
    home = home_pose(NAO, lim, names)
    crouch = home.copy()
    for n, v in (("LHipPitch", -1.05), ("LKneePitch", 2.1), ("LAnklePitch", -1.05)):
        crouch[names.index(n)] = v
    for pose, support, over in ((home, BOTH, False), (crouch, LEFT, True)):
        n = 10
        traj = JointTrajectory(np.tile(pose, (n, 1)), names, np.arange(n) / 50.0,
                               flags=support_flags(np.full(n, support, dtype=np.int8)))
        traj = traj.replace(source_time=traj.time.copy())
        h = holding(traj, NAO, np.full(n, support, dtype=np.int8))
        assert (h["share_over_effort"] == 1.0) is over
        if over:
            assert h["worst_joint"] == "LKneePitch" and h["worst_ratio"] > 1.0
        else:
            assert h["worst_ratio"] < 0.5

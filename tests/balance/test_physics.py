"""The physics check (MuJoCo) on poses whose answer is known, and the ZMP of the
cart-table model against an independent computation."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mocaptk.balance import physics
from mocaptk.balance.com import Body
from mocaptk.balance.correct import correct_pose, setup
from mocaptk.balance.zmp import G, warp, zmp_margins
from mocaptk.robot import load_robot
from mocaptk.timing import home_pose
from mocaptk.trajectory import JointTrajectory

pytest.importorskip("mujoco")

NAO = load_robot("nao")
LIM = NAO.limits()
JOINTS = tuple(n for n in LIM.joint_names if n not in ("LHand", "RHand"))


def held(pose: np.ndarray, seconds: float = 2.0, rate: float = 50.0, support=None):
    """A trajectory that holds ``pose`` (J,), its support flags ``support`` (both)."""
    n = int(seconds * rate)
    flags = {}
    if support is not None:
        flags = {"support_left": np.full(n, support in ("left", "both")),
                 "support_right": np.full(n, support in ("right", "both"))}
    return JointTrajectory(np.tile(pose, (n, 1)), JOINTS, np.arange(n) / rate, robot="nao",
                           flags=flags)


def one_leg(balanced: bool) -> np.ndarray:
    """NAO on its left leg, the right thigh raised: as it is (the centre of mass stays
    between the feet, outside the left sole) or balanced over the left sole."""
    q = home_pose(NAO, LIM, JOINTS)
    col = {n: i for i, n in enumerate(JOINTS)}
    q[col["RHipPitch"]], q[col["RKneePitch"]], q[col["RAnklePitch"]] = -0.7, 1.2, -0.5
    if not balanced:
        return q
    body, w, free, lo, hi = setup(NAO, JOINTS, LIM, np.radians(0.5))
    a = np.array([q[col[n]] if n in col else 0.0 for n in body.names])
    a, m = correct_pose(body, a, "left", weights=w, free=free, lower=lo, upper=hi,
                        margin_m=0.025)
    assert m >= 0.025 - 1e-4
    return np.array([a[body.names.index(n)] for n in JOINTS])


def margin_left(pose) -> float:
    body = Body(NAO)
    body.update(np.array([pose[JOINTS.index(n)] if n in JOINTS else 0.0
                          for n in body.names]))
    return body.com_margin("left")


def test_the_home_pose_stands():
    res = physics.simulate(held(home_pose(NAO, LIM, JOINTS), 3.0), NAO)
    assert not res.fell and res.max_tilt_deg < 1.0


def test_a_servo_asked_too_fast_falls_behind_and_is_named():
    # the left shoulder pitch from 0 to 90 deg in 0.1 s (900 deg/s): its servo's torque
    # (1.33 N m) against the joint damping (1.084 N m s) caps it near 70 deg/s, so at the
    # end of the move it is more than 60 deg behind; holding home, no servo lags 1 deg
    home = home_pose(NAO, LIM, JOINTS)
    still = physics.simulate(held(home, 2.0), NAO)
    assert still.lag_deg < 1.0 and "furthest behind" not in still.summary()
    traj = held(home, 2.0)
    j = JOINTS.index("LShoulderPitch")
    q = traj.positions.copy()
    q[:, j] = np.interp(traj.time, [0.5, 0.6], [0.0, np.pi / 2])
    res = physics.simulate(traj.replace(positions=q), NAO)
    assert res.lag_joint == "LShoulderPitch" and res.lag_deg > 60.0
    assert 0.5 <= res.lag_time <= 0.8
    assert "LShoulderPitch" in res.summary()


def test_the_motor_line_damping_from_the_urdf():
    # damping = "motor": each joint's effort (the URDF's) over its no-load speed (the
    # manufacturer's, robots/nao/limits.toml), both read here directly; the shoulder
    # asked for 150 deg/s (over 0.6 s: its armature does not decide) then lags far less
    import tomllib
    import xml.etree.ElementTree as ET

    root = ET.parse(NAO.urdf).getroot()
    effort = {j.get("name"): float(j.find("limit").get("effort")) for j in root.iter("joint")
              if j.find("limit") is not None}
    no_load = tomllib.loads((NAO.urdf.parent / "limits.toml").read_text())["velocity"]["no_load"]
    p = physics.parameters(NAO) | {"damping": "motor"}
    model, names = physics.build_model(NAO, p)
    for n in ("RShoulderPitch", "LKneePitch", "RHipRoll"):
        want = effort[n] / no_load[n]
        assert model.dof_damping[model.joint(n).dofadr[0]] == pytest.approx(want, rel=1e-6)
    traj = held(home_pose(NAO, LIM, JOINTS), 2.0)
    q = traj.positions.copy()
    q[:, JOINTS.index("LShoulderPitch")] = np.interp(traj.time, [0.5, 1.1], [0.0, np.pi / 2])
    fast = traj.replace(positions=q)
    plain, motor = physics.simulate(fast, NAO), physics.simulate(fast, NAO,
                                                                 params={"damping": "motor"})
    assert plain.lag_deg > 30.0 and motor.lag_deg < 0.5 * plain.lag_deg
    from mocaptk.errors import ConfigError

    with pytest.raises(ConfigError, match="motor"):
        physics.build_model(NAO, p | {"damping": "motors"})


def test_the_check_fails_a_one_leg_stance_that_is_not_balanced():
    raw, bal = one_leg(False), one_leg(True)
    assert margin_left(raw) < -0.01 and margin_left(bal) > 0.02  # known answers, statically
    fell = physics.simulate(held(raw, support="left"), NAO)
    stood = physics.simulate(held(bal, support="left"), NAO)
    assert fell.fell and fell.cause == "tipped" and fell.fall_time < 1.0
    assert fell.lag_time <= fell.fall_time  # the servo that lagged: before it tipped
    assert not stood.fell and stood.max_tilt_deg < 3.0


def test_the_servo_models_and_their_parameters():
    stiff, soft = physics.parameters(NAO, "stiff"), physics.parameters(NAO, "compliant")
    assert stiff["kp"] == 2000.0 and soft["kp"] == 21.1  # robots/nao/retarget.toml
    model, names = physics.build_model(NAO, stiff)
    # the torque limits are the URDF's efforts
    knee = model.joint("LKneePitch").id
    assert model.jnt_actfrcrange[knee][1] == pytest.approx(3.023, abs=1e-6)
    assert set(JOINTS) <= set(names)
    with pytest.raises(Exception, match="stiff, compliant"):
        physics.parameters(NAO, "rubber")


def sway(seconds=4.0, rate=100.0, amp=0.3, hz=0.8):
    """NAO standing, both arms swinging forward and back together (a known motion)."""
    t = np.arange(int(seconds * rate)) / rate
    q = np.tile(home_pose(NAO, LIM, JOINTS), (len(t), 1))
    for n in ("LShoulderPitch", "RShoulderPitch"):
        q[:, JOINTS.index(n)] += amp * np.sin(2 * np.pi * hz * t)
    return JointTrajectory(q, JOINTS, t, robot="nao")


def independent_zmp(traj) -> np.ndarray:
    """The cart-table ZMP (T, 2) in the left sole's frame, by Pinocchio directly."""
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    sole = model.getFrameId("l_sole")
    com = []
    for row in traj.positions:
        q = pin.neutral(model)
        for j, name in enumerate(traj.joint_names):
            q[model.joints[model.getJointId(name)].idx_q] = row[j]
        c = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        com.append(data.oMf[sole].actInv(c))
    com = np.array(com)
    acc = np.gradient(np.gradient(com, traj.time, axis=0), traj.time, axis=0)
    return com[:, :2] - com[:, 2:3] * acc[:, :2] / (G + acc[:, 2:3])


def test_zmp_against_an_independent_cart_table_and_slowing_down():
    traj = sway()
    both = np.zeros(traj.n_frames, dtype=np.int8)  # BOTH
    m_com, m_zmp = zmp_margins(traj, NAO, both, momentum=False)
    zmp = independent_zmp(traj)
    body = Body(NAO)
    body.update(body.angles_of(traj)[0])
    poly = body.polygon("both", "left")
    from mocaptk.balance.com import margin
    expect = np.array([margin(poly, p) for p in zmp])
    assert np.abs(m_zmp - expect).max() < 1e-6   # same polygon (feet still): same margin
    # the arms' own turning moves the ZMP further (tests/balance/test_feet.py checks it)
    _, m_full = zmp_margins(traj, NAO, both)
    assert np.abs(m_full - m_zmp)[5:-5].max() > 1e-4
    offset = np.abs(m_com - m_zmp)[5:-5]
    assert offset.max() > 0.002                  # the arms' swing moves the ZMP
    slow = warp(traj, np.full(traj.n_frames, 2.0), rate=100.0)
    assert slow.time[-1] == pytest.approx(2 * traj.time[-1], rel=1e-9)
    c2, z2 = zmp_margins(slow, NAO, np.zeros(slow.n_frames, dtype=np.int8))
    ratio = np.abs(c2 - z2)[10:-10].max() / offset.max()
    assert ratio == pytest.approx(0.25, abs=0.03)  # twice as slow: a quarter of the offset

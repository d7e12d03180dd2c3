"""Robot models: mocaptk's iCub against iCub's own URDF, limits files, any-URDF robots."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from helpers.robots import erd, random_pair

from mocaptk.errors import MocaptkError
from mocaptk.resources import data_dir
from mocaptk.robot import builtin_robots, load_robot, write_urdf


def axis_of(model, data, jid):
    j = model.joints[jid].extract()
    ax = np.asarray(j.axis) if hasattr(j, "axis") else np.eye(3)["XYZ".index(
        model.joints[jid].shortname()[-1])]
    return data.oMi[jid].translation, data.oMi[jid].rotation @ ax


@pytest.mark.parametrize("name", ["icub", "pepper", "nao"])
def test_committed_urdf_is_what_the_description_gives(name):
    folder = data_dir("robots") / name
    assert (folder / f"{name}.urdf").read_text() == write_urdf(folder)


def test_icub_matches_example_robot_data():
    ours = load_robot("icub")
    m, d = ours.pin_model, ours.pin_model.createData()
    ref = pin.buildModelFromUrdf(str(erd("icub_description/robots/icub.urdf")))
    rd = ref.createData()
    rng = np.random.default_rng(0)
    worst_line, worst_dot, worst_frame, worst_rot = 0.0, 1.0, 0.0, 0.0
    for _ in range(30):
        q, qr = random_pair(ours, ref, rng)
        pin.framesForwardKinematics(m, d, q)
        pin.framesForwardKinematics(ref, rd, qr)
        root = rd.oMf[ref.getFrameId("root_link")].inverse()
        for n in ours.joint_names:  # same joint names, axes on the same lines, same signs
            pa, aa = axis_of(m, d, m.getJointId(n))
            pb, ab = axis_of(ref, rd, ref.getJointId(n))
            pb, ab = root.act(pb), root.rotation @ ab
            worst_line = max(worst_line, np.linalg.norm(np.cross(pa - pb, ab)))
            worst_dot = min(worst_dot, float(aa @ ab))
        for side in "lr":
            for frame in ("upper_arm_dh_frame", "forearm_dh_frame", "hand_dh_frame"):
                ref_f = f"{side}_{frame}"
                A, B = d.oMf[m.getFrameId(ref_f)], root * rd.oMf[ref.getFrameId(ref_f)]
                worst_frame = max(worst_frame, np.linalg.norm(A.translation - B.translation))
                worst_rot = max(worst_rot, np.abs(A.rotation - B.rotation).max())
    assert worst_line < 1e-3          # every joint axis within 1 mm of the reference's
    assert worst_dot > 1 - 1e-8       # and pointing the same way
    assert worst_frame < 1e-3 and worst_rot < 1e-4  # the reference rounds its rpy
    # the DH table and the reference differ by 0.16 mm (SPEC section 3): a real check
    assert worst_frame > 1e-5


def test_icub_limit_profiles():
    r = load_robot("icub")
    lim = r.limits()
    i = lim.index("l_shoulder_roll")
    assert lim.upper[i] == pytest.approx(math.radians(160.8))
    assert np.allclose(lim.velocity, math.radians(100))
    paper = r.limits(position="paper", velocity="paper")
    assert paper.upper[i] == pytest.approx(math.radians(160.5))
    assert paper.velocity[paper.index("l_shoulder_pitch")] == 0.35
    assert paper.velocity[paper.index("l_elbow")] == 0.53
    assert lim.sources["position"][0] == "model" and "URDF" in lim.sources["position"][1]
    # the URDF was written from the default profile: Pinocchio reads the same ranges
    m = r.pin_model
    for n in r.joint_names:
        jm = m.joints[m.getJointId(n)]
        k = lim.index(n)
        assert m.lowerPositionLimit[jm.idx_q] == pytest.approx(lim.lower[k], abs=1e-11)
        assert m.upperPositionLimit[jm.idx_q] == pytest.approx(lim.upper[k], abs=1e-11)
    # the reference model's ranges (software limits of iCub's own URDF)
    ref = pin.buildModelFromUrdf(str(erd("icub_description/robots/icub.urdf")))
    for n in r.joint_names:
        jm = ref.joints[ref.getJointId(n)]
        assert ref.upperPositionLimit[jm.idx_q] == pytest.approx(lim.upper[lim.index(n)],
                                                                 abs=1e-5)


def test_unknown_robot_and_profile_are_clear_errors():
    with pytest.raises(MocaptkError, match="built-in robots are .*icub"):
        load_robot("asimo")
    with pytest.raises(MocaptkError, match="profiles are: model, paper"):
        load_robot("icub").limits(position="fast")
    assert "icub" in builtin_robots()


def test_any_urdf_robot_takes_its_limits_from_the_urdf():
    path = erd("panda_description/urdf/panda.urdf")
    r = load_robot(str(path))
    assert r.joint_names[:7] == tuple(f"panda_joint{i}" for i in range(1, 8))
    lim = r.limits(joints=r.joint_names[:7])
    assert lim.upper[3] == pytest.approx(-0.0698)
    assert lim.velocity[0] == pytest.approx(2.175)
    assert "URDF" in lim.sources["acceleration"][1]


@pytest.mark.parametrize("name, ref", [("pepper", "pepper_reference.urdf"),
                                       ("nao", "nao_v5_reference.urdf")])
def test_pepper_and_nao_match_the_manufacturers_models(name, ref):
    from conftest import DATA

    ours = load_robot(name)
    m, d = ours.pin_model, ours.pin_model.createData()
    rm = pin.buildModelFromUrdf(str(DATA / "robots" / ref))  # no mimic: it fails there
    rd = rm.createData()
    assert set(ours.joint_names) <= {rm.names[i] for i in range(1, rm.njoints)}
    rng = np.random.default_rng(1)
    links = [f.name for f in m.frames if f.type == pin.FrameType.BODY]
    assert len(links) > 15
    worst, worst_axis = 0.0, 1.0
    for _ in range(30):
        q, qr = random_pair(ours, rm, rng)
        pin.framesForwardKinematics(m, d, q)
        pin.framesForwardKinematics(rm, rd, qr)
        for link in links:
            body = pin.FrameType.BODY
            a, b = d.oMf[m.getFrameId(link, body)], rd.oMf[rm.getFrameId(link, body)]
            worst = max(worst, np.linalg.norm(a.translation - b.translation))
            worst_axis = min(worst_axis, np.trace(a.rotation.T @ b.rotation) / 3)
    assert worst < 1e-3 and worst_axis > 1 - 1e-9
    # same ranges as the manufacturer's model (profile "model")
    lim = ours.limits(position="model")
    for n in ours.joint_names:
        jm = rm.joints[rm.getJointId(n)]
        assert lim.lower[lim.index(n)] == pytest.approx(rm.lowerPositionLimit[jm.idx_q], abs=1e-5)
        assert lim.upper[lim.index(n)] == pytest.approx(rm.upperPositionLimit[jm.idx_q], abs=1e-5)


def test_nao_masses_and_centre_of_mass_match_the_reference():
    from conftest import DATA

    ours = load_robot("nao")
    m = ours.pin_model
    rm = pin.buildModelFromUrdf(str(DATA / "robots" / "nao_v5_reference.urdf"))
    assert sum(i.mass for i in m.inertias) == pytest.approx(sum(i.mass for i in rm.inertias),
                                                           abs=1e-4)  # fingers: 2 mg each
    rng = np.random.default_rng(2)
    d, rd = m.createData(), rm.createData()
    for _ in range(10):
        q, qr = random_pair(ours, rm, rng)
        c = pin.centerOfMass(m, d, q)
        cr = pin.centerOfMass(rm, rd, qr)
        assert np.linalg.norm(c - cr) < 1e-4  # 0.1 mm


def test_pepper_limits_follow_table_one_with_the_right_arm_mirrored():
    # the default range is the model's (Table I's +-90 deg shoulder pitch leaves out a
    # hanging arm); Table I stays a profile
    assert load_robot("pepper").limits().sources["position"][0] == "model"
    lim = load_robot("pepper").limits(position="table1", velocity="table1")
    assert lim.sources["position"][0] == "table1"
    assert lim.upper[lim.index("LShoulderRoll")] == pytest.approx(1.5620)
    assert lim.lower[lim.index("RShoulderRoll")] == pytest.approx(-1.5620)
    assert lim.upper[lim.index("RElbowRoll")] == pytest.approx(1.5620)
    assert lim.velocity[lim.index("HipRoll")] == pytest.approx(2.270)
    assert lim.velocity[lim.index("RShoulderRoll")] == pytest.approx(9.228)


def test_nao_default_speeds_are_nominal_not_no_load():
    r = load_robot("nao")
    nominal, no_load = r.limits(), r.limits(velocity="no_load")
    ratio = nominal.velocity / no_load.velocity
    assert np.all((ratio > 0.73) & (ratio < 0.80))
    assert math.degrees(nominal.velocity[nominal.index("HeadYaw")]) == pytest.approx(351.77,
                                                                                   abs=0.01)


@pytest.mark.parametrize("name", ["icub", "pepper", "nao"])
def test_link_capsules_run_from_each_joint_to_the_next(name, tmp_path):
    """The generated visuals (for viewers): every capsule cylinder (material
    ``mocaptk_limb``) of a link starts at the link's origin and ends at one of its child
    joints, and the declared shapes (``mocaptk_body``: torso, head, feet) are there.
    Checked with yourdfpy. The visuals change nothing else: Pinocchio reads the same
    joints, placements and inertias from the URDF as from one written without them."""
    import tomllib

    import yourdfpy

    from mocaptk.robot.describe import urdf_text

    robot = load_robot(name)
    u = yourdfpy.URDF.load(str(robot.urdf), load_meshes=False, build_scene_graph=False)
    children = {}
    for j in u.robot.joints:
        children.setdefault(j.parent, []).append(np.asarray(j.origin)[:3, 3])
    limbs = body = 0
    for link in u.robot.links:
        for v in link.visuals:
            g = v.geometry
            if v.material.name == "mocaptk_body":
                body += 1
                continue
            assert v.material.name == "mocaptk_limb"
            limbs += 1
            if g.cylinder is not None:
                T = np.asarray(v.origin)
                start = T[:3, 3] - 0.5 * g.cylinder.length * T[:3, 2]
                end = T[:3, 3] + 0.5 * g.cylinder.length * T[:3, 2]
                assert np.linalg.norm(start) < 1e-9
                assert min(np.linalg.norm(end - c) for c in children[link.name]) < 1e-9
    declared = tomllib.loads((robot.urdf.parent / "model.toml").read_text())
    assert body == len(declared["visual"]["shapes"]) >= 3  # torso, head, and more
    assert limbs >= 3 * 8  # both arms at least: cylinders with a sphere at each end
    del declared["visual"]
    bare = tmp_path / "bare.urdf"
    bare.write_text(urdf_text(declared, robot.limits()))
    m0, m1 = pin.buildModelFromUrdf(str(bare)), robot.pin_model
    assert list(m0.names) == list(m1.names) and m0.nq == m1.nq
    for i in range(m0.njoints):
        assert m0.jointPlacements[i].isApprox(m1.jointPlacements[i], 1e-12)
        assert m0.inertias[i].isApprox(m1.inertias[i], 1e-12)

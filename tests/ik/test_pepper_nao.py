"""Pepper and NAO joint angles: round trips through the robots' own forward kinematics,
the MediaPipe sample's ground truth, and real recordings."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from conftest import C3D, MP, SAMPLES
from helpers.pepper_sample import sample_errors
from helpers.robots import frames_at

from mocaptk.errors import DataError
from mocaptk.ik.nao import nao_angles
from mocaptk.ik.pepper import pepper_angles
from mocaptk.io import read_markers
from mocaptk.io.mediapipe import landmark_labels
from mocaptk.markers import Markers
from mocaptk.robot import load_robot
from mocaptk.robot.model import joint_axis

# MediaPipe world axes (x subject's left, y down, z away from the camera) from body axes
BODY_TO_WORLD = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


def smooth_angles(robot, joints, n, seed, hold=20, scale=0.8):
    """Smooth motion within (a share of) each range; the first ``hold`` frames keep
    every angle at the value of frame 0 with head and hips at 0 (the template pose)."""
    lim = robot.limits(joints=joints)
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, n)[:, None]
    x = np.sin(2 * np.pi * (rng.uniform(0.3, 1.2, len(joints)) * t + rng.uniform(0, 1, len(joints))))
    mid, half = 0.5 * (lim.lower + lim.upper), 0.5 * (lim.upper - lim.lower)
    q = mid + scale * half * x
    q[:hold] = q[hold]
    return q


def world_landmarks(robot, q_by_joint, points):
    """MediaPipe world landmarks from FK: ``points`` maps a landmark to (link frame,
    offset in that frame)."""
    m, d = robot.pin_model, robot.pin_model.createData()
    T = len(next(iter(q_by_joint.values())))
    labels = landmark_labels()
    pos = np.full((T, len(labels), 3), np.nan)
    for t in range(T):
        frames_at(m, d, q_by_joint, t)
        body = {}
        for name, (frame, off) in points.items():
            M = d.oMf[m.getFrameId(frame, pin.FrameType.BODY)]
            body[name] = M.translation + M.rotation @ off
        for side, s in (("left", "L"), ("right", "R")):
            if f"{side}_elbow" not in body:
                continue
            # a person's elbow lies on the upper arm's long axis (the robot's humeral
            # rotation axis, its elbow yaw joint) through the shoulder; the forearm
            # keeps its direction from the elbow joint to the wrist
            S, E, W = (body[f"{side}_{k}"] for k in ("shoulder", "elbow", "wrist"))
            a = joint_axis(m, d, m.getJointId(s + "ElbowYaw"))
            a = a * np.sign(a @ (E - S))
            body[f"{side}_elbow"] = S + np.linalg.norm(E - S) * a
            body[f"{side}_wrist"] = body[f"{side}_elbow"] + (W - E)
        for name, x in body.items():
            pos[t, labels.index(name)] = BODY_TO_WORLD @ x
    return Markers(pos, labels, 30.0, space="world")


def joint_point(robot, joint):
    """(child link, zero offset): the origin of a joint is its child link's origin."""
    m = robot.pin_model
    return m.frames[m.getFrameId(joint, pin.FrameType.JOINT)].name, np.zeros(3)


def arm_points(robot, prefix):
    pts = {}
    for side, s in (("left", "L"), ("right", "R")):
        for lm, j in (("shoulder", "ShoulderPitch"), ("elbow", "ElbowYaw"),
                      ("wrist", "WristYaw")):
            pts[f"{side}_{lm}"] = (_child(robot, s + j), np.zeros(3))
    pts["nose"] = ("Head", np.array([0.08, 0.0, 0.05]))
    pts["left_ear"] = ("Head", np.array([0.0, 0.06, 0.06]))
    pts["right_ear"] = ("Head", np.array([0.0, -0.06, 0.06]))
    return pts


def _child(robot, joint):
    m = robot.pin_model
    jid = m.getJointId(joint)
    for f in m.frames:
        if f.type == pin.FrameType.BODY and f.parentJoint == jid and np.allclose(
                f.placement.translation, 0) and np.allclose(f.placement.rotation, np.eye(3)):
            return f.name
    raise KeyError(joint)


def err(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)


def test_pepper_model_method_inverts_peppers_arm_and_head():
    pepper = load_robot("pepper")
    arms = list(pepper.retarget["arms"]["left"]["joints"] + pepper.retarget["arms"]["right"]["joints"])
    head = ["HeadYaw", "HeadPitch"]
    q = smooth_angles(pepper, arms + head, 150, seed=1)
    q[:20, -2:] = 0.0
    pts = arm_points(pepper, "")
    pts["left_hip"] = ("torso", np.array([-0.057, 0.1, -0.5]))  # below the shoulders
    pts["right_hip"] = ("torso", np.array([-0.057, -0.1, -0.5]))
    mk = world_landmarks(pepper, dict(zip(arms + head, q.T)), pts)
    tr = pepper_angles(mk)
    ok = ~tr.flags["singular"]
    assert ok.mean() > 0.5
    got = np.stack([tr.joint(j) for j in arms + head], 1)
    assert err(got, q)[ok].max() < 1e-6
    # the torso did not lean: hips read zero
    assert np.abs(tr.joint("HipRoll")).max() < 1e-9 and np.abs(tr.joint("HipPitch")).max() < 1e-9


def test_pepper_hip_lean_from_world_landmarks():
    pepper = load_robot("pepper")
    n = 60
    q = {"HipRoll": np.r_[np.zeros(20), np.linspace(0, 0.4, 40)],
         "HipPitch": np.r_[np.zeros(20), np.linspace(0, -0.3, 40)]}
    pts = arm_points(pepper, "")
    # hips stay on the base, the shoulders lean with the torso
    pts["left_hip"] = ("Tibia", np.array([0.0, 0.1, 0.0]))
    pts["right_hip"] = ("Tibia", np.array([0.0, -0.1, 0.0]))
    mk = world_landmarks(pepper, q, pts)
    tr = pepper_angles(mk)
    # the shoulder-to-hip line leans with HipRoll and HipPitch (the hips sit below the
    # pitch joint, so the line's lean differs a little from the joint angle)
    assert np.sign(tr.joint("HipRoll")[-1]) == 1 and np.sign(tr.joint("HipPitch")[-1]) == -1
    assert np.abs(tr.joint("HipRoll")[:20]).max() < 1e-9
    assert tr.n_frames == n


@pytest.mark.parametrize("space", ["world", "image"])
def test_pepper_paper_method_on_the_mediapipe_sample(space):
    """The sample's forward model follows the paper's (idealised) Pepper: the paper's
    method recovers it within the landmark noise, better than paper 000's own Table II
    except where the paper's approximations bite."""
    mae = sample_errors(space, "paper")
    limit = 0.06 if space == "world" else 0.3
    assert np.median(list(mae.values())) < limit
    assert mae["HeadPitch"] < 0.06 and mae["RShoulderRoll"] < 0.15


def test_pepper_needs_image_size_for_normalised_landmarks():
    mk = read_markers(SAMPLES / "arm_head_exercise.mediapipe.json", space="image")
    with pytest.raises(DataError, match="image_size"):
        pepper_angles(mk)


def test_pepper_from_c3d_markers_has_all_joints():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mk = read_markers(C3D / "btk_shd01.c3d")
    tr = pepper_angles(mk)
    assert tr.joint_names[:4] == ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll")
    assert np.isfinite(tr.positions).all()
    # arms hang: shoulder pitch near +pi/2 (Pepper: positive pitch lowers the arm)
    # (+9 deg: Pepper's upper arm is 9 deg above the horizontal at zero)
    assert 0.8 < np.median(tr.joint("LShoulderPitch")) < 2.1


def test_nao_round_trip_through_naos_kinematics():
    nao = load_robot("nao")
    arms = list(nao.retarget["arms"]["left"]["joints"] + nao.retarget["arms"]["right"]["joints"])
    legs = ["LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "RHipRoll", "RHipPitch",
            "RKneePitch", "RAnklePitch"]
    head = ["HeadYaw", "HeadPitch"]
    names = arms + legs + head
    q = smooth_angles(nao, names, 120, seed=3, scale=0.6)
    q[:20, -2:] = 0.0
    qd = dict(zip(names, q.T))
    qd["LAnkleRoll"], qd["RAnkleRoll"] = -qd["LHipRoll"], -qd["RHipRoll"]
    pts = arm_points(nao, "")
    for side, s in (("left", "L"), ("right", "R")):
        pts[f"{side}_hip"] = (_child(nao, s + "HipPitch"), np.zeros(3))
        pts[f"{side}_knee"] = (_child(nao, s + "KneePitch"), np.zeros(3))
        pts[f"{side}_ankle"] = (_child(nao, s + "AnklePitch"), np.zeros(3))
        foot = _child(nao, s + "AnkleRoll")
        pts[f"{side}_heel"] = (foot, np.array([-0.05, 0.0, -0.046]))
        pts[f"{side}_foot_index"] = (foot, np.array([0.1, 0.0, -0.046]))
    mk = world_landmarks(nao, qd, pts)
    tr = nao_angles(mk)
    assert tr.n_joints == 24
    ok = ~tr.flags["singular"]
    assert ok.mean() > 0.7
    for j in names + ["LAnkleRoll", "RAnkleRoll"]:
        assert err(tr.joint(j), qd[j])[ok].max() < 1e-6, j
    assert np.array_equal(tr.joint("RHipYawPitch"), tr.joint("LHipYawPitch"))
    assert not tr.joint("LWristYaw").any()


def test_nao_from_real_recordings():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        walk = read_markers(C3D / "pycgm_Movement_trial.c3d")
        mp = read_markers(MP / "2dto3d_pose_world_data.json")
    for mk in (walk, mp):
        tr = nao_angles(mk)
        good = ~tr.flags["missing"]
        assert good.mean() > 0.9
        # standing or walking: arms hang (NAO's shoulder pitch +pi/2 is arm down), knees
        # bend forward
        assert 0.7 < np.median(tr.joint("LShoulderPitch")[good]) < 2.0
        assert np.median(tr.joint("LKneePitch")[good]) > 0.0



def _arm_segments(robot, q_by_joint, side):
    """The upper arm and forearm directions (T, 3) in the robot's torso frame that
    ``q_by_joint`` gives by the robot's kinematics (:func:`world_landmarks`)."""
    m = world_landmarks(robot, q_by_joint, arm_points(robot, ""))
    p = {k: m.positions[:, m.labels.index(f"{side}_{k}")] @ BODY_TO_WORLD
         for k in ("shoulder", "elbow", "wrist")}
    return [v / np.linalg.norm(v, axis=1, keepdims=True)
            for v in (p["elbow"] - p["shoulder"], p["wrist"] - p["elbow"])]


@pytest.mark.parametrize("causal", [False, True])
def test_nao_arm_out_of_reach_is_the_nearest_pose_inside_its_ranges(causal):
    # the left elbow yaw swept from 40 deg past its 119.5 deg limit to 183, held there
    # swinging +-4 deg, and back, the elbow bent 60 deg: the exact solution leaves the
    # range, and the branch inside or least outside flips at 181.5 deg (yaw - 180 with the
    # roll's sign turned is then less outside), where the exact solution clipped jumps
    # 239 deg in one frame, each time the swing crosses it
    from mocaptk.ik.arm4 import solve_arm4
    from mocaptk.ik.kernels.arm4 import REACH_PULL
    from mocaptk.robot.arm_chain import arm4_geometry

    nao = load_robot("nao")
    arm, axes, p_u, p_f = arm4_geometry(nao, "left")
    arm = list(arm)
    ramp = np.linspace(40.0, 183.0, 80)
    yaw = np.radians(np.r_[ramp, 183.0 + 4.0 * np.sin(np.arange(80) * 2 * np.pi / 20), ramp[::-1]])
    T = len(yaw)
    truth = {arm[0]: np.full(T, 0.3), arm[1]: np.full(T, 0.4), arm[2]: yaw,
             arm[3]: np.full(T, np.radians(-60.0))}
    u, f = _arm_segments(nao, truth, "left")
    lim = nao.limits().select(arm)
    got, _, reached = solve_arm4(axes, p_u, p_f, lim.lower, lim.upper, u, f, causal=causal)
    assert np.all(got >= lim.lower - 1e-12) and np.all(got <= lim.upper + 1e-12)
    q_truth = np.stack([truth[j] for j in arm], 1)
    inside = ((q_truth >= lim.lower) & (q_truth <= lim.upper)).all(1)
    assert 0.2 < inside.mean() < 0.8
    assert err(got, q_truth)[inside].max() < 1e-6  # inside the ranges: the exact solution
    np.testing.assert_array_equal(reached, ~inside)  # and flagged out of reach outside

    def misfit(q):  # the squared angles [rad^2] of both segments from the person's
        a, b = _arm_segments(nao, dict(zip(arm, q.T)), "left")
        return (np.arccos(np.clip((a * u).sum(1), -1, 1)) ** 2
                + np.arccos(np.clip((b * f).sum(1), -1, 1)) ** 2)

    # outside: never further from the person's arm than the exact solution clipped, but
    # for the pull to the frame before that makes a far branch wait (REACH_PULL), and
    # mostly nearer
    fit, clipped = misfit(got), misfit(np.clip(q_truth, lim.lower, lim.upper))
    wait = np.r_[0.0, REACH_PULL * ((np.clip(q_truth, lim.lower, lim.upper)[1:] - got[:-1]) ** 2
                                   ).sum(1)]
    assert np.all(fit <= clipped + wait + 1e-6)
    assert np.mean(fit > clipped + 1e-6) < 0.05
    assert np.mean(fit[~inside] < clipped[~inside] - 1e-4) > 0.5
    # and without flipping: at most one swing across the range each way, where choosing
    # the branch least outside and clipping it flipped at every crossing
    jumps = (np.degrees(np.abs(np.diff(got, axis=0))) > 90.0).any(1).sum()
    old = np.where(np.degrees(yaw) > 181.5, yaw - np.pi, yaw)
    old_jumps = (np.degrees(np.abs(np.diff(np.clip(old, lim.lower[2], lim.upper[2])))) > 90.0).sum()
    assert old_jumps >= 6
    assert jumps <= 2, jumps
    small = np.degrees(np.abs(np.diff(got, axis=0))).max(1)
    assert np.sort(small)[-3] < 5.0  # otherwise as smooth as the person's arm (1.8 deg a frame)


def test_a_moment_at_the_far_end_of_a_range_is_not_followed_there():
    # the left elbow yaw swept past its 119.5 deg limit to 230 and back, the elbow bent
    # 60 deg: the nearest pose inside the ranges flips to the range's other end and back
    # (239 deg a frame each way). Off-line, given the rate, a flip back within
    # FLICKER_S (0.5 s) is not followed: the arm keeps fitting from the near side. A
    # longer stay is the person's and is followed as before.
    from mocaptk.ik.arm4 import FLICKER_S, solve_arm4
    from mocaptk.robot.arm_chain import arm4_geometry

    nao = load_robot("nao")
    arm, axes, p_u, p_f = arm4_geometry(nao, "left")
    arm = list(arm)
    lim = nao.limits().select(arm)
    ramp = np.linspace(40.0, 230.0, 40)
    for hold in (20, 80):  # frames at 230 deg (120 Hz)
        yaw = np.radians(np.r_[ramp, np.full(hold, 230.0), ramp[::-1]])
        T = len(yaw)
        truth = {arm[0]: np.full(T, 0.3), arm[1]: np.full(T, 0.4), arm[2]: yaw,
                 arm[3]: np.full(T, np.radians(-60.0))}
        u, f = _arm_segments(nao, truth, "left")
        plain = solve_arm4(axes, p_u, p_f, lim.lower, lim.upper, u, f)[0]
        given = solve_arm4(axes, p_u, p_f, lim.lower, lim.upper, u, f, rate=120.0)[0]
        step = {k: np.degrees(np.abs(np.diff(q, axis=0))).max(1) for k, q in
                (("plain", plain), ("given", given))}
        jumps = np.flatnonzero(step["plain"] > 90.0)
        assert len(jumps) == 2
        if jumps[1] - jumps[0] <= FLICKER_S * 120.0:
            assert hold == 20
            assert step["given"].max() < 15.0
            assert np.all(given >= lim.lower - 1e-12) and np.all(given <= lim.upper + 1e-12)
            span = np.zeros(T, bool)
            span[jumps[0] + 1:jumps[1] + 1] = True
            np.testing.assert_array_equal(given[~span], plain[~span])
        else:
            assert hold == 80
            np.testing.assert_array_equal(given, plain)

"""Arm IK (iCub and any 7-joint arm): forward-kinematics round trips, real recordings."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pinocchio as pin
import pytest
from armsynth import robot_markers
from conftest import C3D
from helpers.robots import erd
from helpers.rotations import rotate, wrap_near

from mocaptk.errors import DataError, MocaptkError
from mocaptk.ik import arm_angles
from mocaptk.ik.arm7 import solve_arm
from mocaptk.ik.kernels.vec import sub2
from mocaptk.ik.numerical import ArmSolver
from mocaptk.ik.segments import arm_vectors
from mocaptk.io import read_markers
from mocaptk.markers import Markers
from mocaptk.robot import load_robot
from mocaptk.robot.arm_chain import ArmChain, arm_chain, pattern_problems

ICUB = load_robot("icub")
ARMS = ICUB.retarget["arms"]["left"]["joints"] + ICUB.retarget["arms"]["right"]["joints"]


def random_angles(n, seed):
    """Smooth random motion through the whole of each joint's range (the numerical solver
    follows the motion from frame to frame, as on a real recording)."""
    lim = ICUB.limits(joints=ARMS)
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n)[:, None]
    x = sum(np.sin(2 * np.pi * (rng.uniform(0.5, 3.0, len(ARMS)) * t + rng.uniform(0, 1, len(ARMS))))
            for _ in range(3)) / 3
    return lim.lower + (lim.upper - lim.lower) * (0.5 + 0.5 * x)


# Plug-in Gait subject measurements of the synthetic markers (armsynth's defaults)
PIG = {"shoulder_offset": 0.05, "elbow_width": 0.07}


def synth(q, **kw):
    pos, labels = robot_markers(ICUB, {j: q[:, i] for i, j in enumerate(ARMS)}, **kw)
    return Markers(pos, tuple(labels), 100.0)


def angle_error(a, b):
    return np.abs(wrap_near(a, b) - b)


def test_subproblem2_finds_both_solutions():
    rng = np.random.default_rng(1)
    w1, w2 = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    a1, a2 = rng.uniform(-3, 3, 100), rng.uniform(-3, 3, 100)
    p = np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])
    q = rotate(w1, a1, rotate(w2, a2, np.broadcast_to(p, (100, 3))))
    sols = [sub2(tuple(w1), tuple(w2), tuple(p), tuple(r)) for r in q]
    s1 = np.array([s[0] for s in sols])
    s2 = np.array([s[1] for s in sols])
    err = np.minimum(angle_error(s1[:, 0], a1) + angle_error(s2[:, 0], a2),
                     angle_error(s1[:, 1], a1) + angle_error(s2[:, 1], a2))
    assert err.max() < 1e-9
    for k in range(2):  # and each solution really maps p to q
        back = rotate(w1, s1[:, k], rotate(w2, s2[:, k], np.broadcast_to(p, (100, 3))))
        assert np.abs(back - q).max() < 1e-9


@pytest.mark.parametrize("solver", ["analytic", "numerical"])
def test_round_trip_without_noise(solver):
    q = random_angles(150, seed=2)
    tr = arm_angles(synth(q), ICUB, solver=solver, **PIG)
    assert tr.joint_names == tuple(ARMS)
    ok = ~tr.flags["singular"]
    # random poses, drawn anew every frame: most are regular (off-line, angles within
    # 12 deg of a singular pose fade into their neighbours' and count as singular)
    assert ok.mean() > 0.5
    assert angle_error(tr.positions, q)[ok].max() < 1e-6
    assert not tr.flags["out_of_range"][ok].any()  # the poses were drawn inside the ranges


def test_round_trip_with_2mm_noise():
    q = random_angles(300, seed=3)
    mk = synth(q, noise=0.002, seed=4)
    for solver in ("analytic", "numerical"):
        tr = arm_angles(mk, ICUB, solver=solver, **PIG)
        ok = ~tr.flags["singular"]
        med = np.degrees(np.median(angle_error(tr.positions, q)[ok]))
        assert 0.1 < med < 2.0, solver


def test_singular_frames_are_flagged_and_continuous():
    n = 200
    q = np.tile(random_angles(1, seed=5), (n, 1))
    el = ARMS.index("l_elbow")
    q[:, el] = np.radians(np.concatenate([np.linspace(40, 6, n // 2), np.linspace(6, 40, n // 2)]))
    q[:, ARMS.index("l_elbow") - 1] = np.radians(np.linspace(-20, 60, n))  # humeral rotation
    tr = arm_angles(synth(q, lab_motion=False), ICUB, arm="left", **PIG)
    straight = tr.flags["left_straight_arm"]
    assert straight.any() and not straight.all()
    assert np.array_equal(tr.flags["singular"], tr.flags["left_singular"])
    # the humeral rotation keeps moving smoothly through the singular frames
    yaw = tr.joint("l_shoulder_yaw")
    assert np.abs(np.diff(yaw)).max() < 0.05
    # every other frame is exact
    err = angle_error(tr.positions, q[:, :7])[~straight]
    assert err.max() < 1e-6


def test_zero_pose_is_the_human_reference_pose():
    """Arm hanging, elbow straight, palm to the thigh, thumb forward -> all zero."""
    mk = synth(np.zeros((3, len(ARMS))), lab_motion=False)
    v = arm_vectors(mk, "left", **PIG)
    assert v.upper[0] == pytest.approx([0, 0, -1], abs=1e-6)        # down the thorax
    assert v.bar[0] == pytest.approx([0, -1, 0], abs=1e-9)          # radial side forward
    tr = arm_angles(mk, ICUB, **PIG)
    # iCub's elbow does not straighten fully: the arm is out of reach, its nearest pose
    # has the elbow at its bound and the shoulder turned by no more than that
    lo = ICUB.limits().select(tr.joint_names).lower
    assert tr.flags["out_of_reach"].all()
    assert tr.positions[:, [3, 10]] == pytest.approx(lo[[3, 10]][None].repeat(3, 0), abs=1e-9)
    assert np.abs(tr.positions[:, [0, 1, 7, 8]]).max() < lo[3]
    # iCub's raised-forward arm: shoulder pitch negative, as iCub's own docs say
    q = np.zeros((3, len(ARMS)))
    q[:, 0] = np.radians(-90)
    up = arm_vectors(synth(q, lab_motion=False), "left", **PIG).upper[0]
    assert up[1] < -0.9  # forward is -y in the thorax frame (y points backward)


def test_elbow_and_forearm_rotation_against_the_sample_truth(make_samples):
    """The sample's own forward model (a human arm, not the robot): iCub's elbow is the
    elbow flexion, its forearm rotation the (negated) pronation."""
    _, a, labels, clean = make_samples.clean_mocap()
    tr = arm_angles(Markers(clean, tuple(labels), 100.0), ICUB, arm="left",
                    shoulder_offset=0.04, elbow_width=0.07)
    ok = ~tr.flags["singular"]
    el = np.degrees(np.abs(tr.joint("l_elbow") - a["L_el_flex"]))[ok]
    pro = np.degrees(np.abs(-tr.joint("l_wrist_prosup") - a["L_pronation"]))[ok]
    assert np.median(el) < 2.0 and np.median(pro) < 3.0


def fk_directions(robot, chain: ArmChain, q):
    """Upper-arm and forearm directions (root axes) from Pinocchio FK of the joint angles:
    shoulder-centre -> elbow and elbow -> wrist axis directions of the model."""
    m, d = robot.pin_model, robot.pin_model.createData()
    ids = [m.getJointId(j) for j in chain.joints]
    pin.forwardKinematics(m, d, pin.neutral(m))
    R0 = [d.oMi[i].rotation.copy() for i in ids]  # link rotations in the zero pose
    out = np.full((len(q), 2, 3), np.nan)
    for t, qt in enumerate(q):
        if not np.isfinite(qt).all():
            continue
        full = pin.neutral(m)
        for k, jid in enumerate(ids):
            full[m.joints[jid].idx_q] = qt[k]
        pin.forwardKinematics(m, d, full)
        for i, (k, v0) in enumerate(((2, chain.upper), (3, chain.fore))):
            # the link-fixed direction at zero, carried by the link's rotation
            out[t, i] = d.oMi[ids[k]].rotation @ (R0[k].T @ v0)
    return out


@pytest.mark.parametrize("name", ["btk_shd01", "pycgm_Movement_trial", "ktk_tennis_serve"])
def test_real_recordings_fk_reproduces_the_marker_segments(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mk = read_markers(C3D / f"{name}.c3d")
    tr = arm_angles(mk, ICUB, reach=False)  # the exact solution, in range or not
    for side in ("left", "right"):
        chain = arm_chain(ICUB, side)
        q = np.stack([tr.joint(j) for j in chain.joints], 1)
        fk = fk_directions(ICUB, chain, q)
        v = arm_vectors(mk, side)
        marker = np.stack([v.upper, v.fore], 1)  # thorax axes
        regular = ~tr.flags[f"{side}_singular"] & ~tr.flags["missing"]
        assert regular.mean() > 0.9
        # one constant rotation between robot root and thorax: fitted, not assumed
        A, B = fk[regular].reshape(-1, 3), marker[regular].reshape(-1, 3)
        U, _, Vt = np.linalg.svd(A.T @ B)
        Rc = U @ np.diag([1, 1, np.linalg.det(U @ Vt)]) @ Vt
        err = np.degrees(np.arccos(np.clip(np.einsum("tki,ij,tkj->tk", fk, Rc, marker),
                                           -1, 1)))
        assert np.median(err[regular]) < 5.0
        assert np.allclose(Rc, chain.thorax_to_root, atol=1e-6)  # the retarget map's one


@pytest.mark.parametrize("name", ["btk_shd01", "pycgm_Movement_trial"])
def test_analytic_and_numerical_agree_on_real_recordings(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mk = read_markers(C3D / f"{name}.c3d")
    a = arm_angles(mk, ICUB, reach=False)
    n = arm_angles(mk, ICUB, solver="numerical")
    err = angle_error(n.positions, a.positions).max(1)
    assert np.median(err) < 1e-9
    # the rest: near-singular frames, which the analytic solver fades into their
    # neighbours off-line, and frames far outside iCub's ranges where the two pick
    # different branches (over the whole recording vs. following the previous frame)
    assert (err < 1e-6)[~a.flags["singular"]].mean() > 0.98


def test_out_of_reach_the_arm_takes_the_nearest_pose_inside_the_ranges():
    """pycgm_Movement_trial's right arm is outside iCub's ranges in every frame (the
    upper arm turned past the shoulder's). Clipping each joint of the exact solution
    turned the forearm 18 deg away; the nearest pose inside the ranges points the
    forearm within a few degrees, by Pinocchio's forward kinematics against the markers.
    Frames with an exact solution inside the ranges keep it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mk = read_markers(C3D / "pycgm_Movement_trial.c3d")
    exact = arm_angles(mk, ICUB, reach=False)
    fitted = arm_angles(mk, ICUB)
    lim = ICUB.limits().select(fitted.joint_names)
    assert not lim.outside(fitted.positions).any()
    for side in ("left", "right"):
        chain = arm_chain(ICUB, side)
        cols = [fitted.joint_names.index(j) for j in chain.joints]
        v = arm_vectors(mk, side)
        marker = np.stack([v.upper, v.fore], 1) @ chain.thorax_to_root.T  # root axes

        def err(q):
            fk = fk_directions(ICUB, chain, q)
            return np.degrees(np.arccos(np.clip(np.einsum("tki,tki->tk", fk, marker), -1, 1)))

        out = fitted.flags[f"{side}_out_of_reach"]
        q_exact = exact.positions[:, cols]
        clipped = err(np.clip(q_exact, lim.lower[cols], lim.upper[cols]))
        near = err(fitted.positions[:, cols])
        if side == "right":
            assert out.all()
            assert np.median(clipped[:, 1]) > 15 and np.median(near[:, 1]) < 5
        # the sum over upper arm and forearm never worse than clipping (bar, hand aside)
        assert (near.sum(1) <= clipped.sum(1) + 2.0)[out].mean() > 0.95
        assert np.array_equal(fitted.positions[~out][:, cols], q_exact[~out])


def test_missing_markers_are_named():
    mk = synth(random_angles(5, seed=6))
    keep = [i for i, s in enumerate(mk.labels) if s != "LWRB"]
    bad = Markers(mk.positions[:, keep], tuple(mk.labels[i] for i in keep), 100.0,
                  provenance={"source": "trial.c3d"})
    with pytest.raises(DataError, match="trial.c3d: joint angles need markers LWRB"):
        arm_angles(bad, ICUB, arm="left")
    arm_angles(bad, ICUB, arm="right")  # the other arm does not need it
    with pytest.raises(MocaptkError, match="arm must be left, right or both"):
        arm_angles(mk, ICUB, arm="middle")


def test_gaps_give_nan_rows_not_guesses():
    q = random_angles(20, seed=7)
    mk = synth(q)
    pos = mk.positions.copy()
    pos[5:8, mk.labels.index("LELB")] = np.nan
    tr = arm_angles(mk.replace(positions=pos), ICUB)
    left = np.stack([tr.joint(j) for j in ARMS[:7]], 1)
    assert np.isnan(left[5:8]).all() and np.isfinite(left[:5]).all()
    assert tr.flags["missing"][5:8].all() and not tr.flags["out_of_range"][5:8].any()


def test_any_urdf_arm_numerical_round_trip():
    """Franka Panda from example-robot-data: a 7-joint arm given as a plain URDF."""
    panda = load_robot(str(erd("panda_description/urdf/panda.urdf")))
    joints = [f"panda_joint{i}" for i in range(1, 8)]
    rob = panda.__class__(panda.name, panda.urdf, panda.joint_names, {
        "thorax": {"axes": {"x": "+y", "y": "-x", "z": "+z"}},
        "arms": {"left": {"joints": joints, "hand": "panda_hand",
                          "bar": {"axis": "panda_joint6", "sign": 1}}}}, panda.limit_table)
    chain = arm_chain(rob, "left")
    T = 60
    t = np.linspace(0, 1, T)[:, None]
    mid, half = 0.5 * (chain.lower + chain.upper_limit), 0.35 * (chain.upper_limit - chain.lower)
    q = mid + half * np.sin(2 * np.pi * (0.7 * t + np.arange(7) / 7))

    def directions(q):
        dirs = []
        for v, n in ((chain.upper, 3), (chain.fore, 4), (chain.bar, 5), (chain.hand, 7)):
            out = np.broadcast_to(v, (T, 3))
            for k in reversed(range(n)):
                out = rotate(chain.axes[k], q[:, k], out)
            dirs.append(out @ chain.thorax_to_root)
        return np.stack(dirs, 1)

    dirs = directions(q)
    qn = ArmSolver(rob, chain).solve(*dirs.transpose(1, 0, 2))
    qa, flags = solve_arm(chain, *dirs.transpose(1, 0, 2))
    # the first five joints are fixed by the upper arm, forearm and bar
    assert angle_error(qn, q)[:, :5].max() < 1e-6
    assert angle_error(qa, q)[~flags["singular"], :5].max() < 1e-6
    # Panda's last two joints turn (almost) about the hand direction, so several wrist
    # poses give the same hand vector: both solvers must reproduce it, not the angles
    assert np.abs(directions(qn) - dirs).max() < 1e-6
    assert np.abs(directions(qa) - dirs)[~flags["singular"]].max() < 1e-6
    assert pattern_problems(chain) == []  # Panda's joint pattern fits the analytic chain
    # an arm whose wrist bar lies along the forearm axis does not
    bad = dataclasses.replace(chain, bar=chain.axes[4])
    assert "wrist bar and forearm axis" in pattern_problems(bad)[0]


def test_errors_about_a_file_carry_it_in_path(tmp_path):
    from mocaptk.robot import load_robot as load

    m = Markers(np.zeros((3, 1, 3)), ("LSHO",), 100.0,
                provenance={"source": str(tmp_path / "trial.c3d")})
    with pytest.raises(DataError) as err:
        arm_angles(m, ICUB)
    assert err.value.path == str(tmp_path / "trial.c3d")
    assert str(err.value).startswith(f"{tmp_path / 'trial.c3d'}: joint angles need markers")
    with pytest.raises(MocaptkError) as err:
        load(tmp_path / "nowhere.urdf")
    assert err.value.path == str(tmp_path / "nowhere.urdf")

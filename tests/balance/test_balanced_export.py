"""The exported trajectory of ``retarget --robot nao`` with balance, checked the way a
user would: its centre of mass and cart-table ZMP recomputed with Pinocchio from the
exported joint angles and support flags (not by mocaptk.balance), and NAO playing it in
MuJoCo. Without balance the same checks fail."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from conftest import C3D
from scipy.spatial import ConvexHull

from mocaptk.io import read_markers
from mocaptk.pipeline import retarget
from mocaptk.robot import load_robot

SOLE = {"left": ([-0.047, 0.110], [-0.038, 0.050]), "right": ([-0.047, 0.110], [-0.050, 0.038])}
NAO = load_robot("nao")


def holdable():
    """The soles cut to where the ankle's pitch and roll hold the body up with
    ``torque_share`` of their efforts (the URDF's numbers; NAO's ankles are straight
    above the soles' origins)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(NAO.urdf).getroot()
    weight = 9.81 * sum(float(i.find("mass").get("value")) for i in root.iter("inertial"))
    effort = {j.get("name"): float(j.find("limit").get("effort"))
              for j in root.iter("joint") if j.find("limit") is not None}
    share = NAO.retarget["balance"]["torque_share"]
    out = {}
    for side, s in (("left", "L"), ("right", "R")):
        rx, ry = (share * effort[s + a] / weight for a in ("AnklePitch", "AnkleRoll"))
        (x0, x1), (y0, y1) = SOLE[side]
        out[side] = ([max(x0, -rx), min(x1, rx)], [max(y0, -ry), min(y1, ry)])
    return out


def independent_margins(traj, soles=SOLE):
    """(the COM's, the ZMP's margin (T,)) [m] inside the support polygon the flags give
    (of ``soles``' rectangles): the anchor sole flat on the floor (its frame), the
    other's corners projected; the ZMP of the cart-table model from the COM's second
    differences over the exported time."""
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    left, right = traj.flags["support_left"], traj.flags["support_right"]
    frames = {s: model.getFrameId(s[0] + "_sole") for s in ("left", "right")}
    com = {s: [] for s in frames}
    polys = []
    for t in range(traj.n_frames):
        q = pin.neutral(model)
        for j, name in enumerate(traj.joint_names):
            q[model.joints[model.getJointId(name)].idx_q] = traj.positions[t, j]
        c = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        for s, f in frames.items():
            com[s].append(data.oMf[f].actInv(c))
        anchor = "left" if left[t] else "right"
        M = data.oMf[frames[anchor]]
        pts = []
        for side in (["left", "right"] if left[t] and right[t] else [anchor]):
            (x0, x1), (y0, y1) = soles[side]
            Ms = M.actInv(data.oMf[frames[side]])
            pts += [Ms.act(np.array([x, y, 0.0]))[:2]
                    for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]
        polys.append((anchor, ConvexHull(np.array(pts)).equations))
    out_c, out_z = [], []
    acc = {s: np.gradient(np.gradient(np.array(v), traj.time, axis=0), traj.time, axis=0)
           for s, v in com.items()}
    for t, (anchor, eq) in enumerate(polys):
        c, a = com[anchor][t], acc[anchor][t]
        z = c[:2] - c[2] * a[:2] / (9.81 + a[2])
        out_c.append(-np.max(eq[:, :2] @ c[:2] + eq[:, 2]))
        out_z.append(-np.max(eq[:, :2] @ z + eq[:, 2]))
    return np.array(out_c), np.array(out_z)


@pytest.fixture(scope="module")
def runs():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    on = retarget(m, NAO)  # balanced by default
    off = retarget(m, NAO, config={"balance": {"enabled": "off"}})
    return on, off


def test_the_balanced_export_keeps_com_and_zmp_inside(runs):
    on, _ = runs
    traj = on.final
    m_com, m_zmp = independent_margins(traj)
    assert np.mean(m_com >= 0.010 - 1e-6) == 1.0     # every exported sample, 10 mm inside
    assert np.mean(m_zmp >= 0.0) >= 0.99             # the moving robot's ZMP too
    rep = on.fidelity["balance"]["exported_margin_mm"]
    assert rep["min"] == pytest.approx(1e3 * m_com.min(), abs=0.05)
    assert rep["zmp_share_inside"] == pytest.approx(np.mean(m_zmp >= 0.0), abs=0.01)
    # starts and ends at home, at rest, both feet down
    assert traj.flags["approach"][0] and traj.flags["approach"][-1]
    assert traj.flags["support_left"][[0, -1]].all() and traj.flags["support_right"][[0, -1]].all()
    assert np.abs(traj.velocities[[0, -1]]).max() < 1e-6
    # balance costs the legs: the arms' and the head's pose error stay where they were
    for seg in ("left_upper_arm", "left_forearm", "right_upper_arm", "right_forearm"):
        a = on.fidelity["segments"][seg]["final"]["median_deg"]
        b = runs[1].fidelity["segments"][seg]["final"]["median_deg"]
        assert abs(a - b) < 5.0


def test_without_balance_the_checks_fail(runs):
    _, off = runs
    from mocaptk.balance import support_legs
    from mocaptk.balance.correct import support_flags

    # the unbalanced export, labelled with the capture's supports at the samples it plays
    traj = off.final
    src = np.nan_to_num(traj.source_time, nan=off.ik.time[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    s = support_legs(m)[np.clip(np.searchsorted(m.time, src - 1e-9), 0, m.n_frames - 1)]
    m_com, _ = independent_margins(traj.replace(flags=dict(traj.flags) | support_flags(s)))
    assert np.mean(m_com < 0.010) > 0.5              # NAO would fall over most of it


def test_nao_plays_the_balanced_export_without_falling_and_falls_without_it(runs):
    pytest.importorskip("mujoco")
    from mocaptk.balance.physics import simulate

    on, off = runs
    stood, fell = simulate(on.final, NAO), simulate(off.final, NAO)
    assert not stood.fell and stood.max_tilt_deg < 15.0
    assert fell.fell and fell.fall_time < off.final.time[-1]
    # not by a hair: a slipperier floor, softer servos and a finer step stand it too (with
    # the ZMP 5 mm inside, before hops got their time to cross, NAO fell at 7.0 s on
    # this floor and with two of these)
    for variant in ({"friction": 0.7}, {"kp": 1000.0}, {"timestep": 0.001}):
        res = simulate(on.final, NAO, params=variant)
        assert not res.fell, (variant, res.summary())


def test_rerun_shows_the_support_and_the_margins(runs, tmp_path):
    from rerun.chunk import RrdReader

    from mocaptk.viz import log_retarget

    on, _ = runs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    path = log_retarget(on, NAO, m, path=tmp_path / "nao.rrd")
    got = {}
    for ch in RrdReader(str(path)).stream():
        if ch.entity_path.startswith("/balance/") and not ch.is_static:
            b = ch.to_record_batch()
            got.setdefault(ch.entity_path, []).extend(
                v[0] for v in b.column(b.schema.names.index("Scalars:scalars")).to_pylist())
    traj = on.final
    assert len(got["/balance/support"]) == traj.n_frames
    left, right = traj.flags["support_left"], traj.flags["support_right"]
    expect = np.where(left & right, 0.0, np.where(left, 1.0, -1.0))
    # logged in two parts (the moves from home on the robot's clock, then the rest)
    assert sorted(got["/balance/support"]) == sorted(expect.tolist())
    m_com, _ = independent_margins(traj)
    assert min(got["/balance/margin/com"]) == pytest.approx(1e3 * m_com.min(), abs=0.05)


def _cut(m, start, stop):
    keep = (m.time >= start) & (m.time < stop)
    return m.replace(positions=m.positions[keep], time=m.time[keep] - m.time[keep][0],
                     residuals=None if m.residuals is None else m.residuals[keep])


def test_the_path_between_balanced_frames_is_balanced_too(monkeypatch):
    """cmu_135_02 from 23.5 to 25.5 s: the weight moves onto the right foot while the
    balanced hip roll changes 18 deg between two frames; the spline the timing plays
    between them took the centre of mass under the margin (7 mm inside the soles before
    they were cut to where the ankles hold the body; 10.0 mm in that cut). With the
    poses the path check
    inserts, every exported sample keeps 10 mm inside where the ankles can hold the body
    (recomputed here); without them it does not."""
    from mocaptk.balance import path

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = _cut(read_markers(C3D / "cmu_135_02.c3d"), 23.5, 25.5)
        # paper 002's support rule, the soles free to slide: where the dip was seen
        cfg = {"balance": {"foot_speed_mps": 0.0, "hold_feet": False}}
        on = retarget(m, NAO, config=cfg)
        densify = path.densify
        monkeypatch.setattr(path, "densify", lambda *a, **k: densify(*a, **k, rounds=0))
        unmended = retarget(m, NAO, config=cfg)
    assert on.fidelity["balance"]["path"]["poses_inserted"] > 0
    assert unmended.fidelity["balance"]["path"]["poses_inserted"] == 0
    m_on, _ = independent_margins(on.final, holdable())
    m_off, _ = independent_margins(unmended.final, holdable())
    assert m_on.min() >= 0.010 - 1e-6
    assert m_off.min() < 0.010 - 1e-6
    # the probes between the frames saw the dip the exported samples show
    probe = unmended.fidelity["balance"]["path"]["probe_margin_min_mm"]["before"]
    assert probe == pytest.approx(1e3 * m_off.min(), abs=0.5)


def test_the_path_check_probes_the_joints_clamped_as_the_timing_clamps_them():
    """Where the spline through the frames bulges past a joint's range, the timing clamps
    it (``mocaptk.timing.retime._sample``), and the robot plays the clamped pose: the path
    check must probe that one. Synthetic: NAO standing on both feet at home, its right hip
    roll swinging out and back over five frames, its range cut below the swing's peak.
    The probes' margins are those of the clamped spline's poses (recomputed here with
    Pinocchio), which differ from the unclamped spline's."""
    from scipy.interpolate import CubicSpline

    from mocaptk.balance import BOTH
    from mocaptk.balance.com import Body
    from mocaptk.balance.correct import support_flags
    from mocaptk.balance.path import PROBES, probe_margins
    from mocaptk.timing import home_pose
    from mocaptk.trajectory import JointTrajectory

    lim = NAO.limits()
    names = list(lim.joint_names)
    home = home_pose(NAO, lim, names)
    j = names.index("RHipRoll")
    swing = np.array([0.0, 0.08, 0.3, 0.08, 0.0])
    pos = np.tile(home, (len(swing), 1))
    pos[:, j] = home[j] + swing
    time = np.arange(len(swing)) / 120.0
    supports = np.full(len(swing), BOTH, dtype=np.int8)
    traj = JointTrajectory(pos, names, time, flags=support_flags(supports))
    lower, upper = lim.lower.copy(), lim.upper.copy()
    upper[j] = home[j] + 0.2  # below the swing's peak: the timing clamps the bulge
    body = Body(NAO)
    _, clamped = probe_margins(traj, NAO, supports, body, bounds=(lower, upper))
    _, free = probe_margins(traj, NAO, supports, body)
    u = (np.arange(PROBES) + 1.0) / (PROBES + 1.0)
    at = (time[:-1, None] + u * np.diff(time)[:, None]).ravel()
    q = np.clip(CubicSpline(time, pos, axis=0, bc_type="not-a-knot")(at), lower, upper)
    probes = JointTrajectory(q, names, at, flags=support_flags(np.full(len(at), BOTH)))
    expected, _ = independent_margins(probes, holdable())
    assert (q[:, j] == upper[j]).any()                      # the bulge was clamped
    np.testing.assert_allclose(clamped, expected, atol=1e-6)
    assert np.abs(free - expected).max() > 5e-4               # unclamped, it is not so


def test_poses_inserted_in_rounds_stay_apart_for_the_timing():
    """Each round of the path check inserts poses between the last round's, and the
    intervals shrink (0.1 us apart on cmu_135_02 from 37.0 to 39.5 s with a 0.75 torque
    share, where toppra found no timing): the rows after each frame are spread evenly
    over its interval. That window is retargeted, every exported sample 10 mm inside
    where the ankles can hold the body (recomputed here)."""
    from mocaptk.balance.path import _spread

    t = np.array([0.0, 0.5, 0.5 + 1e-7, 0.5 + 2e-7, 1.0, 1.5])
    origin = np.array([0, 1, 1, 1, 2, 3])
    np.testing.assert_allclose(_spread(t, origin, np.array([0.0, 0.5, 1.0, 1.5])),
                               [0.0, 0.5, 0.5 + 1 / 6, 0.5 + 2 / 6, 1.0, 1.5])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = retarget(_cut(read_markers(C3D / "cmu_135_02.c3d"), 37.0, 39.5), NAO)
    assert res.fidelity["balance"]["path"]["poses_inserted"] > 0
    m_com, _ = independent_margins(res.final, holdable())
    assert m_com.min() >= 0.010 - 1e-6


def test_the_lowest_corner_of_the_other_foot():
    """The other sole's lowest corner over the standing sole's floor, against Pinocchio's
    frame placements directly: both feet flat at home (0), the left foot lifted with the
    robot on its right leg (above), and pushed below the floor (under it)."""
    from mocaptk.balance import BOTH, RIGHT
    from mocaptk.balance.com import Body
    from mocaptk.balance.correct import body_angles
    from mocaptk.balance.path import lowest_corner
    from mocaptk.timing import home_pose

    body = Body(NAO)
    lim = NAO.limits()
    base = body_angles(body, lim.joint_names, home_pose(NAO, lim, list(lim.joint_names)))
    lifted, pushed = base.copy(), base.copy()
    # the left knee bent lifts the left foot; the standing right knee bent lowers the
    # body, and the straight left leg goes into the floor
    for pose, side in ((lifted, "L"), (pushed, "R")):
        for n, v in (("HipPitch", -0.2), ("KneePitch", 0.4), ("AnklePitch", -0.2)):
            pose[body.names.index(side + n)] += v
    angles = np.stack([base, lifted, pushed])
    got = lowest_corner(body, body.placements(angles), np.array([BOTH, RIGHT, RIGHT]))
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    want = []
    for q in angles:
        cfg = pin.neutral(model)
        for i, n in enumerate(body.names):
            cfg[model.joints[model.getJointId(n)].idx_q] = q[i]
        pin.framesForwardKinematics(model, data, cfg)
        stand = data.oMf[model.getFrameId("r_sole")]
        other = data.oMf[model.getFrameId("l_sole")]
        (x0, x1), (y0, y1) = SOLE["left"]
        want.append(min(stand.actInv(other.act(np.array([x, y, 0.0])))[2]
                        for x in (x0, x1) for y in (y0, y1)))
    # at home, on both feet, the left sole is the anchor and the right one the other
    np.testing.assert_allclose(got[1:], want[1:], atol=1e-9)
    assert abs(got[0]) < 1e-3 and got[1] > 0.002 and got[2] < -0.002


def test_nao_stands_through_the_martial_arts_recording():
    # cmu_135_02: 43 s of kicks, lunges and a hop from foot to foot. Before each frame of
    # a held double support carried the correction's shift of the weight along, NAO fell
    # at capture time 14.79 s in all these (the right hip's roll 22 deg behind)
    pytest.importorskip("mujoco")
    from mocaptk.balance.physics import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = retarget(read_markers(C3D / "cmu_135_02.c3d"), NAO)
    for variant in ({}, {"kp": 1000.0}, {"friction": 0.7}):
        r = simulate(res.final, NAO, params=variant)
        assert not r.fell, (variant, r.summary())

"""NAO's feet: a low step is a step (the support detector reads the feet's speeds too),
the weight gets time to cross from one leg to the other, the soles do not slide while
both are down (recomputed with Pinocchio from the exported angles, independently of
mocaptk.balance), the part of a sole the ankle and the knee can hold the body over (from
the URDF's numbers), and the limbs' angular momentum in the ZMP (against a sum over the links)."""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from conftest import C3D

from mocaptk.balance import BOTH, LEFT, RIGHT, SupportQueue, support_legs
from mocaptk.balance.com import Body
from mocaptk.balance.correct import HOLD_GIVE
from mocaptk.balance.support import CROSS_S, foot_speeds
from mocaptk.balance.zmp import _along_path, angular_momenta, warp, warp_grid, warped_times
from mocaptk.gaps import runs
from mocaptk.io import read_markers
from mocaptk.markers import Markers
from mocaptk.pipeline import retarget
from mocaptk.robot import load_robot

NAO = load_robot("nao")
RATE = 120.0
FOOT = {"HEE": (-0.05, 0.0), "TOE": (0.15, 0.0), "MT5": (0.10, -0.04)}


def feet(left_xz, right_xz) -> Markers:
    """Markers of two feet (heel, toe, fifth metatarsal) from each foot's (T, 2) forward
    position and height [m]; the left foot at y = +0.1, the right at -0.1, and two
    shoulders above (the lab's z is up)."""
    T = len(left_xz)
    labels, cols = [], []
    for side, xz, y0 in (("L", left_xz, 0.1), ("R", right_xz, -0.1)):
        for name, (dx, dy) in FOOT.items():
            labels.append(side + name)
            cols.append(np.column_stack([xz[:, 0] + dx, np.full(T, y0 + dy), xz[:, 1] + 0.02]))
    for name, y in (("LSHO", 0.2), ("RSHO", -0.2)):
        labels.append(name)
        cols.append(np.column_stack([np.zeros(T), np.full(T, y), np.full(T, 1.4)]))
    return Markers(np.stack(cols, axis=1), tuple(labels), RATE)


def test_a_low_step_stands_on_the_other_foot():
    # the right foot slides 0.4 m forward at 1 m/s, 10 mm up (inside lambda = 35 mm),
    # between two stands on both feet; the left foot never moves
    T = 240
    left = np.zeros((T, 2))
    right = np.zeros((T, 2))
    move = slice(60, 108)  # 0.4 s
    right[move, 0] = np.linspace(0.0, 0.4, 48)
    right[move, 1] = 0.010
    right[108:, 0] = 0.4
    m = feet(left, right)
    truth = np.full(T, BOTH, dtype=np.int8)
    truth[62:106] = LEFT  # the speed over 50 ms reads the first and last frames as still
    got = support_legs(m)
    assert np.mean(got == truth) >= 0.98
    assert (support_legs(m, max_speed=None) == BOTH).all()  # the heights alone: both
    v = foot_speeds(m)
    assert np.allclose(v[70:100, 1], 0.4 / 47 * RATE, rtol=1e-6) and np.allclose(v[:, 0], 0)
    # the real-time queue, fed the same speeds
    q = SupportQueue()
    causal = np.array([q.step(a, b, va, vb) for (a, b), (va, vb) in
                       zip(m.positions[:, [0, 3], 2], v)])
    assert np.mean(causal == truth) >= 0.95


def test_the_weight_gets_time_to_cross():
    # on the right foot, the left one lifted; it comes down and at once the right one
    # slides away low and fast, then lifts: by the speeds alone the weight would cross
    # from the right leg to the left in one frame
    T = 240
    left, right = np.zeros((T, 2)), np.zeros((T, 2))
    left[:60, 1] = 0.10
    right[60:90, 0] = np.linspace(0.0, 0.3, 30)
    right[60:90, 1] = 0.005
    right[90:, :] = (0.3, 0.10)
    m = feet(left, right)
    got = support_legs(m)
    plain = support_legs(m, max_speed=None)
    assert got[40] == RIGHT and got[150] == LEFT
    run = np.flatnonzero(got == BOTH)
    assert len(run) >= CROSS_S * RATE                 # double support long enough...
    assert np.array_equal(run, np.flatnonzero(plain == BOTH))  # ...the heights' own


def relative_sole_places(traj):
    """The right sole's (x, y, heading) on the left sole's floor at every sample, its
    height [m] over that floor and its tilt from it [deg] (T, 5), by Pinocchio directly
    from the exported joint angles."""
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    fl, fr = model.getFrameId("l_sole"), model.getFrameId("r_sole")
    idx = [model.joints[model.getJointId(n)].idx_q for n in traj.joint_names]
    out = np.empty((traj.n_frames, 5))
    for t in range(traj.n_frames):
        q = pin.neutral(model)
        q[idx] = traj.positions[t]
        pin.framesForwardKinematics(model, data, q)
        rel = data.oMf[fl].actInv(data.oMf[fr])
        out[t] = (rel.translation[0], rel.translation[1],
                  np.arctan2(rel.rotation[1, 0], rel.rotation[0, 0]), rel.translation[2],
                  np.degrees(np.arccos(min(1.0, rel.rotation[2, 2]))))
    return out


def slides(traj):
    """Per run of exported samples on both feet: how far [m] and how much [rad] the right
    sole moves on the left's floor from where it was at the run's start."""
    both = np.asarray(traj.flags["support_left"]) & np.asarray(traj.flags["support_right"])
    place = relative_sole_places(traj)
    edges = np.flatnonzero(np.diff(np.r_[0, both.astype(np.int8), 0]))
    out = []
    for a, b in zip(edges[::2], edges[1::2]):
        d = place[a:b] - place[a]
        out.append((np.hypot(d[:, 0], d[:, 1]).max(), np.abs(d[:, 2]).max()))
    return np.array(out)


@pytest.fixture(scope="module")
def pycgm_runs():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    return (retarget(m, NAO), retarget(m, NAO, config={"balance": {"hold_feet": False}}),
            retarget(m, NAO, config={"balance": {"land_ms": 0.0}}))


@pytest.fixture(scope="module")
def pycgm(pycgm_runs):
    return pycgm_runs[0].final, pycgm_runs[1].final


def touchdowns(traj):
    """The height [m] and tilt [deg] each sole comes down by in the frame it lands flat
    on the floor (level with the other within 0.5 mm and 0.5 deg), per landing."""
    h = relative_sole_places(traj)[:, 3:]
    flat = (np.abs(h[:, 0]) < 0.0005) & (h[:, 1] < 0.5)
    land = np.flatnonzero(flat[1:] & ~flat[:-1]) + 1
    return np.abs(h[land] - h[land - 1])


def test_a_landing_foot_is_led_down_to_the_floor(pycgm_runs):
    # the support detector counts a foot down within 35 mm of the other's height; put
    # flat from that frame, pycgm's soles came down 60-64 mm and 19-20 deg in one frame
    # (8 ms); led in over land_ms, at most half that (19 mm and 8 deg when measured),
    # and the balance is kept
    led, _, plain = (r.stages["balanced"] for r in pycgm_runs)
    a, b = touchdowns(led), touchdowns(plain)
    assert len(a) >= 3 and len(b) >= 3
    assert b[:, 0].max() > 0.05                        # without the lead: a drop
    assert a[:, 0].max() <= 0.5 * b[:, 0].max()
    assert a[:, 1].max() <= 0.5 * b[:, 1].max()
    m = pycgm_runs[0].fidelity["balance"]["exported_margin_mm"]
    assert m["min"] >= 10.0 and m["zmp_share_inside"] == 1.0
    from mocaptk.errors import ConfigError

    with pytest.raises(ConfigError, match="land_ms"):
        retarget(read_markers(C3D / "pycgm_Movement_trial.c3d"), NAO,
                 config={"balance": {"land_ms": -5.0}})


def test_a_hop_from_foot_to_foot_gets_time_to_cross():
    # the person hops from the right foot onto the left: the feet's heights differ by
    # less than 35 mm for two frames only (cmu_135_02 at 9.88 s); NAO must carry its
    # weight across on both feet for CROSS_S, half before the hop and half after
    T = 240
    left, right = np.zeros((T, 2)), np.zeros((T, 2))
    left[:119, 1] = 0.10
    right[121:, 1] = 0.10
    m = feet(left, right)
    plain = support_legs(m, max_speed=None)
    got = support_legs(m)
    assert (plain == BOTH).sum() <= 3                 # the heights: a frame or three
    run = np.flatnonzero(got == BOTH)
    assert len(run) == round(CROSS_S * RATE)          # widened to the time to cross...
    assert np.all(np.diff(run) == 1)
    assert abs(run.mean() - np.flatnonzero(plain == BOTH).mean()) <= 1.0  # ...about it
    assert got[60] == RIGHT and got[180] == LEFT
    # two hops close together: the stance between them keeps a frame
    from mocaptk.balance.support import widen_crossings

    x = np.array([RIGHT] * 5 + [BOTH] + [LEFT] * 2 + [BOTH] + [RIGHT] * 5, dtype=np.int8)
    w = widen_crossings(x, 6)
    assert (w == LEFT).sum() >= 1 and w[0] == RIGHT and w[-1] == RIGHT


def test_a_foot_that_only_taps_the_floor_is_not_put_down():
    # NAO stands on the right foot; the left comes down for 50 ms and lifts again
    # (cmu_135_02 at 12.43 s): not a step, the weight never leaves the right foot
    from mocaptk.balance.support import TAP_S, drop_taps

    T = 240
    left, right = np.zeros((T, 2)), np.zeros((T, 2))
    left[:, 1] = 0.10
    left[100:106, 1] = 0.0
    m = feet(left, right)
    plain = support_legs(m, max_speed=None)
    assert (plain[95:111] == BOTH).sum() >= 4          # the heights: a touch
    got = support_legs(m)
    assert np.all(got == RIGHT)
    # a longer touch is a stance on both feet; a run between different legs is kept
    x = np.array([RIGHT] * 5 + [BOTH] * 3 + [RIGHT] * 5, dtype=np.int8)
    assert np.array_equal(drop_taps(x, 3), x)
    assert np.all(drop_taps(x, 4) == RIGHT)
    y = np.array([RIGHT] * 5 + [BOTH] * 3 + [LEFT] * 5, dtype=np.int8)
    assert np.array_equal(drop_taps(y, round(TAP_S * RATE)), y)


def test_the_feet_do_not_slide_while_both_are_down(pycgm):
    held, free = (slides(t) for t in pycgm)
    assert len(held) >= 3
    # within the hold's own give (a frame that cannot keep its foot nearer lets it go)
    assert np.median(held[:, 0]) < 0.001
    assert held[:, 0].max() < HOLD_GIVE and np.degrees(held[:, 1].max()) < 0.5
    assert free[:, 0].max() > 0.03  # without the hold, one sole slides over the other


def test_where_the_ankle_can_hold_the_body():
    root = ET.parse(NAO.urdf).getroot()
    mass = sum(float(i.find("mass").get("value")) for i in root.iter("inertial"))
    effort = {j.get("name"): float(j.find("limit").get("effort"))
              for j in root.iter("joint") if j.find("limit") is not None}
    share = NAO.retarget["balance"]["torque_share"]
    body = Body(NAO)
    for side, s in (("left", "L"), ("right", "R")):
        reach_x = share * effort[s + "AnklePitch"] / (mass * 9.81)
        reach_y = share * effort[s + "AnkleRoll"] / (mass * 9.81)
        (x0, x1), (y0, y1) = (NAO.retarget["balance"][f"{side}_polygon"][k] for k in "xy")
        r = body.rects[side]
        # the ankle is straight above the sole's origin on NAO
        assert r[:, 0].min() == pytest.approx(max(x0, -reach_x), abs=1e-6)
        assert r[:, 0].max() == pytest.approx(min(x1, reach_x), abs=1e-6)
        assert r[:, 1].min() == pytest.approx(max(y0, -reach_y), abs=1e-6)
        assert r[:, 1].max() == pytest.approx(min(y1, reach_y), abs=1e-6)
        assert np.array_equal(body.soles_rects[side][:, 0], [x0, x1, x1, x0])
    assert body.rects["left"][:, 0].max() < 0.5 * 0.110  # the cut matters: under half the sole
    # and a bent knee holds the body only so far ahead of or behind it, along the sole
    for side, s in (("left", "L"), ("right", "R")):
        assert body.knee_reach[side] == pytest.approx(share * effort[s + "KneePitch"]
                                                      / (mass * 9.81), rel=1e-4)
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    q = pin.neutral(model)
    bend = {"LHipPitch": -0.6, "LKneePitch": 1.2, "LAnklePitch": -0.6}
    for name, v in bend.items():
        q[model.joints[model.getJointId(name)].idx_q] = v
    pin.framesForwardKinematics(model, data, q)
    knee = data.oMf[model.getFrameId("l_sole")].actInv(
        data.oMi[model.getJointId("LKneePitch")].translation)
    angles = np.zeros(len(body.names))
    for name, v in bend.items():
        angles[body.names.index(name)] = v
    body.update(angles)
    lo, hi = body.knee_band("left")
    assert knee[0] > 0.03  # the knee well ahead of the ankle
    assert (lo + hi) / 2 == pytest.approx(knee[0], abs=1e-9)
    assert hi - lo == pytest.approx(2 * body.knee_reach["left"])


def test_the_angular_momentum_rate_against_a_sum_over_the_links():
    # both legs still (the left sole and the torso fixed to each other), the arms
    # swinging: the rate of the angular momentum about the centre of mass in the left
    # sole's frame, from every link's mass, lever and inertia by finite differences
    body = Body(NAO)
    n = len(body.names)
    t = np.linspace(0.0, 1.0, 201)
    angles = np.zeros((len(t), n))
    for name, amp, ph in (("LShoulderPitch", 1.0, 0.0), ("RShoulderPitch", 0.8, 1.0),
                          ("LElbowRoll", -0.6, 0.5), ("HeadYaw", 0.5, 0.3)):
        angles[:, body.names.index(name)] = amp * np.sin(2 * np.pi * t + ph)
    got = np.gradient(angular_momenta(body, angles, t)["left"], t, axis=0)
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    sole = model.getFrameId("l_sole")
    L = np.empty((len(t), 3))
    P, R, C = [], [], []
    for k in range(len(t)):
        q = pin.neutral(model)
        q[body.iq] = angles[k]
        pin.framesForwardKinematics(model, data, q)
        S = data.oMf[sole]
        C.append(S.actInv(pin.centerOfMass(model, data, q)))
        P.append([S.actInv(data.oMi[i].act(model.inertias[i].lever))
                  for i in range(1, model.njoints)])
        R.append([S.rotation.T @ data.oMi[i].rotation for i in range(1, model.njoints)])
    P, R, C = np.array(P), np.array(R), np.array(C)
    dP = np.gradient(P, t, axis=0)
    dR = np.gradient(R, t, axis=0)
    for k in range(len(t)):
        total = np.zeros(3)
        for i in range(1, model.njoints):
            Y = model.inertias[i]
            W = dR[k, i - 1] @ R[k, i - 1].T
            w = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2
            Ri = R[k, i - 1]
            total += Y.mass * np.cross(P[k, i - 1] - C[k], dP[k, i - 1]) \
                + Ri @ Y.inertia @ Ri.T @ w
        L[k] = total
    want = np.gradient(L, t, axis=0)
    inner = slice(5, -5)
    scale = np.abs(want[inner]).max()
    assert scale > 0.01  # the arms' swing turns the body
    assert np.abs(got[inner] - want[inner]).max() < 0.03 * scale


def test_the_kinematics_carried_along_a_re_timed_path_match_its_own():
    # the arms and a leg swinging, the path then played up to 3x slower in its middle:
    # the centre of mass, the soles and the angular momentum slow_down carries along the
    # path (a spline through the first clock's samples) against Pinocchio's at the
    # re-timed samples themselves
    from mocaptk.trajectory import JointTrajectory

    body = Body(NAO)
    t = np.linspace(0.0, 2.0, 241)
    angles = np.zeros((len(t), len(body.names)))
    for name, amp, ph in (("LShoulderPitch", 1.0, 0.0), ("RElbowRoll", 0.6, 1.0),
                          ("LHipPitch", -0.4, 0.5), ("LKneePitch", 0.5, 0.5)):
        angles[:, body.names.index(name)] = amp * np.sin(2 * np.pi * t + ph)
    traj = JointTrajectory(angles, tuple(body.names), t, "nao")
    placed0 = body.placements(angles)
    along = _along_path(t, placed0, angular_momenta(body, angles, t))
    k = 1.0 + 2.0 * np.exp(-((t - 1.0) / 0.3) ** 2)
    slow = warp(traj, k, 120.0)
    tw = warped_times(t, k)
    orig = np.interp(warp_grid(tw, 120.0), tw, t)
    (com, pos, rot), ang = along(orig, slow.time)
    com_x, pos_x, rot_x = body.placements(body.angles_of(slow))
    ang_x = angular_momenta(body, body.angles_of(slow), slow.time)
    assert np.abs(com - com_x).max() < 2e-5
    for s in ("left", "right"):
        assert np.abs(pos[s] - pos_x[s]).max() < 2e-5
        assert np.abs(rot[s] - rot_x[s]).max() < 2e-4
        inner = slice(2, -2)  # (finite differences at the ends)
        scale = np.abs(ang_x[s]).max()
        assert scale > 1e-3
        assert np.abs(ang[s] - ang_x[s])[inner].max() < 0.01 * scale


def outside_sole(model, data, traj, t: int, side: str, margin: float = 0.010) -> float:
    """How far [m] NAO's centre of mass (Pinocchio, from the joint angles of frame ``t``)
    lies outside ``side``'s sole cut ``margin`` in, on that sole's floor."""
    q = pin.neutral(model)
    for j, name in enumerate(traj.joint_names):
        q[model.joints[model.getJointId(name)].idx_q] = traj.positions[t, j]
    c = pin.centerOfMass(model, data, q)
    pin.updateFramePlacements(model, data)
    x, y, _ = data.oMf[model.getFrameId(side[0] + "_sole")].actInv(c)
    (x0, x1), (y0, y1) = (-0.047, 0.110), ((-0.038, 0.050) if side == "left" else (-0.050, 0.038))
    return float(np.hypot(max(x0 + margin - x, 0.0, x - x1 + margin),
                          max(y0 + margin - y, 0.0, y - y1 + margin)))


def test_the_weight_moves_onto_the_next_leg_while_both_feet_are_down(pycgm_runs):
    # with both soles held where they came down, each frame of a double support was
    # started from the one before plus the person's motion only: the correction's shift
    # of the weight across the phase was lost, the centre of mass moved away from the leg
    # to stand on next in all five of pycgm's double supports (24-65 mm outside its sole
    # at the phase's last frame but one), and the frame that must have it over that leg
    # moved it across at once (a hip roll 18 deg in 8 ms)
    res = pycgm_runs[0]
    b = res.stages["balanced"]
    s = support_legs(res.rebuilt)[np.searchsorted(res.rebuilt.time, b.time - 1e-9)]
    model = pin.buildModelFromUrdf(str(NAO.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    start, end = [], []
    for a, e in runs(s == BOTH):
        # the run's last frame has the weight over the next leg already (held)
        if a == 0 or e == len(s) or e - a < 6:
            continue
        side = "left" if s[e] == LEFT else "right"
        start.append(outside_sole(model, data, b, a, side))
        end.append(outside_sole(model, data, b, e - 2, side))
        assert outside_sole(model, data, b, e - 1, side) < 1e-3
    assert len(end) >= 4
    assert max(end) < 0.020
    assert sum(end) < sum(start)

"""NAO's balance: the support detector on synthetic steps with known contacts, and the
correction's centre of mass recomputed with Pinocchio, independently of mocaptk.balance,
from the balanced joint angles of real recordings."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from conftest import C3D
from scipy.spatial import ConvexHull

from mocaptk.balance import BOTH, LEFT, RIGHT, SupportQueue, balance, support_legs
from mocaptk.balance.support import decide, held, majority, through_both
from mocaptk.ik import joint_angles
from mocaptk.io import read_markers
from mocaptk.markers import Markers
from mocaptk.robot import load_robot

SOLE = {"left": ([-0.047, 0.110], [-0.038, 0.050]), "right": ([-0.047, 0.110], [-0.050, 0.038])}


def steps(rng, n_steps=20, rate=120.0):
    """Feet heights of a person marching in place: 0.6 s on one leg (the other lifted
    8-15 cm within two frames), 0.25 s on both; 3 mm noise and a few one-frame spikes."""
    truth, h = [], []
    for k in range(n_steps):
        lift = rng.uniform(0.08, 0.15)
        swing = LEFT if k % 2 else RIGHT  # the foot that stays down supports
        n1, n2 = int(0.6 * rate), int(0.25 * rate)
        up = np.zeros((n1, 2))
        up[:, 1 if swing == LEFT else 0] = lift
        truth += [swing] * n1 + [BOTH] * n2
        h += [up, np.zeros((n2, 2))]
    truth = np.array(truth, dtype=np.int8)
    h = np.vstack(h) + rng.normal(0, 0.003, (len(truth), 2))
    both = np.flatnonzero(truth == BOTH)
    spikes = rng.choice(both[(both % 30) > 5], 12, replace=False)
    h[spikes, 0] += 0.06  # a heel marker jumping for one frame in double support
    return h, truth, spikes


def test_support_on_synthetic_steps():
    rng = np.random.default_rng(0)
    h, truth, spikes = steps(rng)
    raw = decide(h)
    got = majority(raw)
    assert (raw[spikes] != truth[spikes]).mean() > 0.5  # the spikes fool the rule...
    assert np.mean(got == truth) >= 0.98               # ...not the majority window
    q = SupportQueue()
    causal = np.array([q.step(a, b) for a, b in h])
    assert np.mean(causal == truth) >= 0.95            # the queue lags by about three frames


def test_never_straight_from_one_leg_to_the_other():
    x = np.array([LEFT, LEFT, RIGHT, RIGHT, BOTH, LEFT], dtype=np.int8)
    assert through_both(x).tolist() == [LEFT, LEFT, BOTH, RIGHT, BOTH, LEFT]
    # next to a change the weight stays on the single leg (a tie: the leg it was on)
    assert held(through_both(x)).tolist() == [LEFT, LEFT, LEFT, RIGHT, RIGHT, LEFT]


def com_margin(model, data, q, support):
    """The COM's margin [m] inside the support polygon, by Pinocchio directly: the
    anchor sole flat on the floor (its frame), the other sole's corners projected."""
    pin.framesForwardKinematics(model, data, q)
    com = pin.centerOfMass(model, data, q)
    anchor = "left" if support in (BOTH, LEFT) else "right"
    M = data.oMf[model.getFrameId(anchor[0] + "_sole")]
    c = M.actInv(com)[:2]
    pts = []
    for side in (["left", "right"] if support == BOTH else [anchor]):
        (x0, x1), (y0, y1) = SOLE[side]
        Ms = M.actInv(data.oMf[model.getFrameId(side[0] + "_sole")])
        for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
            pts.append(Ms.act(np.array([x, y, 0.0]))[:2])
    hull = ConvexHull(np.array(pts))
    eq = hull.equations  # a x + b y + c <= 0 inside, (a, b) unit
    return float(-np.max(eq[:, :2] @ c + eq[:, 2]))


@pytest.mark.parametrize("name, frames", [("pycgm_Movement_trial", slice(None)),
                                          ("cmu_135_02", slice(600, 1200))])
def test_balanced_poses_keep_the_com_over_the_support(name, frames):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / f"{name}.c3d")
    m = Markers(m.positions[frames], m.labels, m.rate, provenance=m.provenance)
    nao = load_robot("nao")
    lim = nao.limits()
    q = joint_angles(m, nao)
    sel = lim.select(q.joint_names)
    q = q.replace(positions=np.clip(np.nan_to_num(q.positions), sel.lower, sel.upper))
    s = support_legs(m)
    out, report = balance(q, nao, s, lim)
    model = pin.buildModelFromUrdf(str(nao.urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    held_s = held(s)

    def margins(traj):
        res = []
        for t in range(traj.n_frames):
            cfg = pin.neutral(model)
            for j, name_ in enumerate(traj.joint_names):
                cfg[model.joints[model.getJointId(name_)].idx_q] = traj.positions[t, j]
            res.append(com_margin(model, data, cfg, held_s[t]))
        return np.array(res)

    before, after = margins(q), margins(out)
    assert (before < 0.010).mean() > 0.2         # unbalanced, NAO would often fall
    assert after.min() >= 0.010 - 1e-4            # every frame 10 mm inside
    # the report's margin is in the part of the soles the ankles and knees hold the body
    # over: never more than in the soles
    assert report["margin_after_mm"]["min"] <= 1e3 * after.min() + 1e-6
    assert report["margin_after_mm"]["min"] >= 10.0 - 0.1
    upper = [j for j, n in enumerate(q.joint_names)
             if n.startswith(("L", "R", "Head")) and not any(k in n for k in
                                                              ("Hip", "Knee", "Ankle"))]
    change = np.degrees(np.abs(out.positions[:, upper] - q.positions[:, upper]))
    assert np.median(change) < 1.0               # the legs balance, not the arms


def test_balance_refuses_a_y_up_recording_and_a_timing_without_toppra():
    from mocaptk.errors import ConfigError, DataError
    from mocaptk.pipeline import retarget

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    y_up = Markers(m.positions[:, :, [0, 2, 1]] * np.array([1, 1, -1]), m.labels, m.rate)
    with pytest.raises(DataError, match="shoulders are not above the feet along z"):
        support_legs(y_up)
    with pytest.raises(ConfigError, match="needs \\[timing\\] method"):
        retarget(m, "nao", config={"balance": {"enabled": True},
                                   "timing": {"method": "none"}})


def test_the_support_hull_equals_qhull():
    from mocaptk.balance.com import hull, margin

    rng = np.random.default_rng(3)
    for _ in range(500):
        pts = rng.normal(size=(8, 2))
        got, ref = hull(pts), pts[ConvexHull(pts).vertices]
        assert len(got) == len(ref) and {tuple(p) for p in got} == {tuple(p) for p in ref}
        q = rng.normal(size=2)
        assert margin(got, q) == pytest.approx(margin(ref, q), abs=1e-12)  # both CCW


def test_margins_and_the_inside_point_against_qhull():
    """The compiled margin, its many-samples form and the point aimed at, against the
    hull's half-planes from Qhull."""
    from mocaptk.balance.com import hull, hull_margins, inside_point, margin

    rng = np.random.default_rng(5)
    pts = rng.normal(scale=0.05, size=(300, 8, 2))
    p = rng.normal(scale=0.05, size=(300, 2))
    ref = np.array([-np.max(ConvexHull(x).equations[:, :2] @ q + ConvexHull(x).equations[:, 2])
                    for x, q in zip(pts, p)])
    assert np.allclose(hull_margins(pts, p), ref, atol=1e-12)
    reached = 0
    for x, q, r in zip(pts, p, ref):
        poly = hull(x)
        assert margin(poly, q) == pytest.approx(r, abs=1e-12)
        target = inside_point(poly, q, 0.01)
        if r >= 0.01:
            assert np.array_equal(target, q)  # already inside: unchanged
            continue
        centre = poly.mean(axis=0)
        cross = (target - q)[0] * (centre - q)[1] - (target - q)[1] * (centre - q)[0]
        assert abs(cross) < 1e-12  # on the way to the centroid
        if margin(poly, centre) > 0.01:
            reached += 1
            assert margin(poly, target) == pytest.approx(0.01, abs=1e-9)
    assert reached > 50


def test_upper_body_without_toppra_is_left_unbalanced_with_a_warning():
    """The arms only, timed on the capture's clock: the balance says it cannot run (it
    needs toppra) instead of failing later for want of the support flags."""
    from conftest import SAMPLES

    from mocaptk.errors import MocaptkWarning
    from mocaptk.pipeline import retarget

    m = read_markers(SAMPLES / "wave_figure8.c3d")
    with pytest.warns(MocaptkWarning, match="needs \\[timing\\] method"):
        r = retarget(m, "nao", config={"ik": {"upper_body": True},
                                       "timing": {"method": "none"}})
    assert "balance" not in r.fidelity and np.isfinite(r.final.positions).all()

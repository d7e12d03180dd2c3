"""The fidelity report's figures against independent computations: the segment pose
errors against Pinocchio's forward kinematics of the joint centres (not mocaptk's product
of exponentials), on synthetic markers with a known answer and on a real recording; the
playback bound and the real-time share against hand-computed values."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from armsynth import arm_points, robot_markers
from conftest import C3D

from mocaptk.ik import joint_angles
from mocaptk.io import read_markers
from mocaptk.markers import Markers
from mocaptk.pipeline import retarget
from mocaptk.pipeline.fidelity import fidelity, on_capture_clock, velocity_bound
from mocaptk.pipeline.pose_error import segment_errors
from mocaptk.robot import load_robot
from mocaptk.trajectory import JointTrajectory

ICUB = load_robot("icub")
SIDES = ("left", "right")
ARMS = [j for s in SIDES for j in ICUB.retarget["arms"][s]["joints"]]


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def angle(a, b):
    return np.degrees(np.arccos(np.clip(np.sum(unit(a) * unit(b), -1), -1.0, 1.0)))


def fk_segments(q: np.ndarray) -> dict:
    """Per arm segment, its direction (T, 3) in iCub's root axes by Pinocchio's forward
    kinematics of the joint centres at ``q`` (T, 14) in ``ARMS`` order."""
    m = ICUB.pin_model
    d = m.createData()
    out = {f"{s}_{g}": [] for s in SIDES for g in ("upper_arm", "forearm", "hand")}
    for row in q:
        x = pin.neutral(m)
        for j, v in zip(ARMS, row):
            x[m.joints[m.getJointId(j)].idx_q] = v
        pin.framesForwardKinematics(m, d, x)
        for s in SIDES:
            p = arm_points(ICUB, m, d, s)
            out[f"{s}_upper_arm"].append(p["elbow"] - p["shoulder"])
            out[f"{s}_forearm"].append(p["wrist"] - p["elbow"])
            out[f"{s}_hand"].append(p["hand"] - p["wrist"])
    return {k: np.array(v) for k, v in out.items()}


def smooth_motion(n: int, seed: int, share: float = 0.8) -> np.ndarray:
    lim = ICUB.limits(joints=ARMS)
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n)[:, None]
    x = np.sin(2 * np.pi * (rng.uniform(0.5, 2.0, len(ARMS)) * t + rng.uniform(0, 1, len(ARMS))))
    mid, half = 0.5 * (lim.lower + lim.upper), 0.5 * (lim.upper - lim.lower)
    return mid + share * half * x


def test_segment_errors_equal_pinocchio_forward_kinematics_on_known_poses():
    """Markers from known angles (moving about the lab); the report's error of other
    angles must be the angle between the two poses' segments by Pinocchio's FK."""
    q_true = smooth_motion(60, seed=4)
    q_other = q_true + np.radians(25.0) * np.sin(np.linspace(0, 6, 60))[:, None] * \
        np.random.default_rng(5).uniform(-1, 1, len(ARMS))
    pos, labels = robot_markers(ICUB, dict(zip(ARMS, q_true.T)))
    markers = Markers(pos, tuple(labels), 100.0)
    ik = JointTrajectory(q_true, tuple(ARMS), markers.time, "icub")
    fn = segment_errors(markers, ICUB, ik, ICUB.limits(), shoulder_offset=0.05,
                        elbow_width=0.07)
    got = fn(np.ones(60, bool), q_true, q_other, tuple(ARMS))
    want_true, want_other = fk_segments(q_true), fk_segments(q_other)
    assert set(got) == set(want_true)
    for name in got:
        np.testing.assert_allclose(got[name]["ik"], 0.0, atol=1e-5)
        np.testing.assert_allclose(got[name]["final"],
                                   angle(want_other[name], want_true[name]), atol=1e-5)
        assert got[name]["final"].max() > 5.0  # the perturbation shows
        assert got[name]["reachable"].all()    # the known poses are inside the ranges


def test_the_report_on_a_real_recording_equals_pinocchio_against_the_markers():
    """btk_shd01 through the default pipeline: the report's final pose error per segment
    (median) against the markers' segments in the thorax frame (SPEC eq. 4-7, computed
    here) and Pinocchio's FK of the played angles at the same capture instants."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "btk_shd01.c3d")
    r = retarget(m, ICUB)
    ts, qf, keep = on_capture_clock(r.ik, r.final)
    q = qf[:, [r.final.joint_names.index(j) for j in ARMS]]
    robot = fk_segments(q)
    P = {lab.split(":")[-1]: m.positions[:, i] for i, lab in enumerate(m.labels)}
    frame = np.searchsorted(m.time, ts - 1e-9)
    x = unit(P["LSHO"] - P["RSHO"])
    z = unit(np.cross(x, P["T10"] - P["STRN"]))
    F = np.stack([x, np.cross(z, x), z], -1)[frame]   # thorax axes, lab (T, 3, 3)
    to_root = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # x=-y, y=+x
    for s, c in (("left", "L"), ("right", "R")):
        wjc = 0.5 * (P[c + "WRA"] + P[c + "WRB"])
        seg = {"upper_arm": P[c + "ELB"] - P[c + "SHO"], "forearm": wjc - P[c + "ELB"],
               "hand": P[c + "FIN"] - wjc}
        for g, v in seg.items():
            human = np.einsum("tji,tj->ti", F, v[frame]) @ to_root.T
            want = np.median(angle(robot[f"{s}_{g}"], human))
            got = r.fidelity["segments"][f"{s}_{g}"]["final"]["median_deg"]
            assert got == pytest.approx(want, abs=1e-3), (s, g)


def test_the_playback_bound_of_a_known_motion():
    """A joint at rest, then 2x its velocity limit for 1 s, then at rest: the limits
    allow it no faster than 1 s + 2 s + 1 s (the smoothing rounds the corners a little)."""
    lim = ICUB.limits(joints=["l_elbow"])
    rate = 200.0
    t = np.arange(int(4 * rate)) / rate
    v = 2.0 * lim.velocity[0]
    q = np.radians(20.0) + v * np.clip(t - 1.0, 0.0, 1.0)
    ik = JointTrajectory(q[:, None], ("l_elbow",), t, "icub")
    capture = t[-1] - t[0]
    assert velocity_bound(ik, lim) == pytest.approx(capture + 1.0, rel=0.02)


def test_real_time_share_and_playback_ratio():
    """A final trajectory that plays its first half at real time and its second at half
    speed: playback 1.5x, a real-time share of one half."""
    lim = ICUB.limits(joints=["l_elbow"])
    s = np.linspace(0.0, 2.0, 201)
    q = np.radians(30.0) + 0.01 * s
    ik = JointTrajectory(q[:, None], ("l_elbow",), s, "icub")
    tau = np.where(s <= 1.0, s, 1.0 + 2.0 * (s - 1.0))
    final = JointTrajectory(q[:, None], ("l_elbow",), tau, "icub",
                            velocities=np.zeros((201, 1)), source_time=s)
    tm = fidelity(ik, final, lim)["timing"]
    assert tm["playback_ratio"] == pytest.approx(1.5)
    assert tm["real_time_share"] == pytest.approx(0.5, abs=0.01)
    assert tm["bound_ratio"] == pytest.approx(1.0)


def test_no_joint_jumps_by_more_than_30_degrees_unless_flagged():
    """btk_shd01 (paper's IK continuity): on the raw markers every jump over 30 degrees
    between frames is flagged (the hand's markers glitch there); through the pipeline
    (markers low-passed before the IK) there is none at all."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "btk_shd01.c3d")
    ik = joint_angles(m, ICUB)
    jump = np.r_[False, (np.abs(np.diff(ik.positions, axis=0)) > np.radians(30)).any(1)]
    flagged = ik.flags["singular"] | ik.flags["branch"] | ik.flags["input_jump"]
    assert jump.any() and not (jump & ~flagged).any()
    r = retarget(m, ICUB)
    assert np.degrees(np.abs(np.diff(r.ik.positions, axis=0)).max()) < 30.0

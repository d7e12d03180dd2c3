"""The arm's segments and its Pinocchio model against independent computations:
Pinocchio's own inertia algebra for the forearm-with-hand, the textbook holding torque
for RNEA, forward kinematics for the IK, the projection for the camera fit."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from mocaptk.dynamics import ik
from mocaptk.dynamics.body import DE_LEVA, arm_body, read_body
from mocaptk.dynamics.camera import Camera, fit_shoulder
from mocaptk.dynamics.model import G, arm_model, positions, static_torques
from mocaptk.errors import ConfigError, DataError


def test_de_leva_masses_and_the_hand_on_the_forearm():
    b = arm_body(mass=80.0, sex="female", upper_arm=0.3, forearm=0.25)
    tab = DE_LEVA["female"]
    assert b.upper_arm.mass == pytest.approx(80.0 * tab["upper_arm"][0] / 100)
    assert b.forearm.mass == pytest.approx(80.0 * (tab["forearm"][0] + tab["hand"][0]) / 100)
    # Pinocchio's inertia algebra: the forearm and the hand placed on one axis, summed
    fa = arm_body(mass=80.0, sex="female", upper_arm=0.3, forearm=0.25).forearm
    L, Lh = 0.25, 0.25 * tab["hand"][3] / tab["forearm"][3]
    parts = []
    for name, length, start in (("forearm", L, 0.0), ("hand", Lh, L)):
        m, com, gyr, _ = tab[name]
        mass = 80.0 * m / 100
        sag, trans, lon = (mass * (g / 100 * length) ** 2 for g in gyr)
        parts.append(pin.Inertia(mass, np.array([start + com / 100 * length, 0, 0]),
                                 np.diag([lon, sag, trans])))
    total = parts[0] + parts[1]
    assert fa.mass == pytest.approx(total.mass)
    assert fa.com * L == pytest.approx(total.lever[0])
    assert np.allclose(fa.inertia(), total.inertia, rtol=1e-12)


def test_overrides_and_their_errors(tmp_path):
    b = arm_body(overrides={"forearm": {"mass": 2.0, "gyration": [0.3, 0.3, 0.1]}})
    assert b.forearm.mass == 2.0 and b.forearm.gyration == (0.3, 0.3, 0.1)
    with pytest.raises(ConfigError, match=r"unknown key forearm.weight.*length, mass"):
        arm_body(overrides={"forearm": {"weight": 2.0}})
    with pytest.raises(ConfigError, match=r"unknown table \[hand\]"):
        arm_body(overrides={"hand": {"mass": 0.4}})
    with pytest.raises(ConfigError, match="outside a human range"):
        arm_body(mass=154000.0)
    bad = tmp_path / "body.toml"
    bad.write_text("[upper_arm]\nmass = \n")
    with pytest.raises(ConfigError, match="not valid TOML") as e:
        read_body(bad)
    assert str(bad) in str(e.value)


def test_rnea_holds_the_level_arm_with_the_textbook_torque():
    b = arm_body(mass=65.0, upper_arm=0.29, forearm=0.26)
    model, data = arm_model(b)
    tau = pin.rnea(model, data, pin.neutral(model), np.zeros(4), np.zeros(4))
    ua, fa = b.upper_arm, b.forearm
    shoulder = G * (ua.mass * ua.com * ua.length + fa.mass * (ua.length + fa.com * fa.length))
    assert np.allclose(np.abs(tau[[2, 3]]), [shoulder, G * fa.mass * fa.com * fa.length])
    assert np.allclose(static_torques(b), np.abs(tau[[2, 3]]))
    assert model.lowerPositionLimit[4] == 0.0 and model.upperPositionLimit[4] == math.pi


def test_task_priority_ik_round_trips_forward_kinematics():
    model, data = arm_model(arm_body())
    t = np.linspace(0, 3, 91)
    q = np.array([np.r_[pin.Quaternion(pin.exp3(np.array([0.4 * np.sin(t_), 0.9 * np.sin(
        1.3 * t_), 0.6 * t_]))).coeffs(), 1.2 + 0.9 * np.sin(2 * t_)] for t_ in t])
    target = positions(model, data, q)
    out = ik.solve(model, data, target)
    assert np.abs(positions(model, data, out) - target).max() < 1e-8
    assert np.allclose(out[:, 4], q[:, 4], atol=1e-8)
    assert np.all((out[:, 4] >= 0) & (out[:, 4] <= math.pi))


def test_the_shoulder_track_from_exact_projections():
    cam = Camera.from_fov(60.0, 1280, 720)
    assert cam.fx == pytest.approx(640 / math.tan(math.radians(30)))
    rng = np.random.default_rng(0)
    T = 40
    track = np.array([0.2, -0.3, 2.5]) + np.cumsum(rng.normal(0, 0.002, (T, 3)), axis=0)
    rel = np.concatenate([np.zeros((T, 1, 3)), rng.normal(0, 0.2, (T, 2, 3))], axis=1)
    uv = cam.project(track[:, None] + rel)
    got = fit_shoulder(cam, rel, uv, smooth_m=1e3)
    assert np.abs(got - track).max() < 1e-6
    behind = track * np.array([1.0, 1.0, -1.0])  # the same pixels, seen from the back
    with pytest.raises(DataError, match="behind it"):
        fit_shoulder(cam, rel, cam.project(behind[:, None] + rel))


def test_ik_on_a_real_mediapipe_recording_is_exact_and_the_fit_follows_it():
    """2dto3d_pose_world_data.json (real Tasks-API world landmarks, 42.7 fps, limb
    lengths varying +-30 %): the IK meets every rescaled target (a warm start past pi
    used to be clamped into a folded arm), and the fit stays near the landmarks."""
    from conftest import MP

    from mocaptk.dynamics import arm_dynamics
    from mocaptk.dynamics.arm import arm_landmarks
    from mocaptk.io import read
    from mocaptk.markers import Markers

    m = read(MP / "2dto3d_pose_world_data.json", space="world")
    lm = arm_landmarks(m, "right")
    ok = np.isfinite(lm).all((1, 2))
    body = arm_body(upper_arm=0.226, forearm=0.197)
    model, data = arm_model(body)
    target = ik.rescaled(lm[ok, 0], lm[ok, 1], lm[ok, 2], (0.226, 0.197))
    q = ik.solve(model, data, target)
    assert np.abs(positions(model, data, q) - target).max() < 1e-6
    part = Markers(m.positions[100:300], m.labels, m.rate, space="world")
    fit = arm_dynamics(part, side="right")
    assert fit.report["converged"]
    assert fit.report["error_3d_m"]["median"] < 0.05

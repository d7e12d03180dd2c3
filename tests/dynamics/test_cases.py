"""Paper 003's checks, and one more, on simulated arms filmed by a known camera
(tests/helpers/arm_sim.py: Pinocchio's forward dynamics, MediaPipe-like noise: world
landmarks 1 cm with limb lengths varying +-5 %, image 2 px), recovered through a real
MediaPipe file."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import arm_sim as S

from mocaptk.dynamics.model import arm_model, positions, static_torques


@pytest.mark.parametrize("seed", [1, 2])
def test_free_fall_needs_no_torque(tmp_path, seed):
    mo = S.free_fall()
    assert 0.05 < mo.q[:, 4].min() and mo.q[:, 4].max() < np.pi - 0.05  # stays in range
    fit = S.recover(mo, tmp_path, seed=seed)
    assert fit.report["converged"]
    shoulder, elbow = S.rms_share(fit.torque, mo.tau, static_torques(fit.body))
    assert shoulder < 0.05 and elbow < 0.05


def test_static_arm_holds_with_the_holding_torque_and_is_where_it_is(tmp_path):
    mo = S.static_arm()
    truth = np.linalg.norm(mo.tau[0, :3])
    fit = S.recover(mo, tmp_path, seed=3, body=mo.body)  # lengths given (measured)
    held = np.linalg.norm(fit.torque[:, :3], axis=1).mean()
    assert abs(held - truth) < 0.03 * truth
    model, data = arm_model(fit.body)
    err = np.linalg.norm(positions(model, data, fit.q) - positions(mo.model, mo.data, mo.q),
                         axis=2)
    assert err.mean() < 0.005


def test_a_reach_driven_by_a_known_torque_is_recovered(tmp_path):
    mo = S.reaching()
    fit = S.recover(mo, tmp_path, seed=2)
    shoulder, elbow = S.rms_share(fit.torque, mo.tau, S.peaks(mo.tau))
    assert shoulder < 0.10 and elbow < 0.10


def test_the_fit_beats_differentiating_the_noise_free_frames(tmp_path):
    """Central differences of the exact 30 fps frames miss a falling arm's torque-free
    motion by several per cent of the static torque; the fit, which holds the dynamics on
    knots between the frames, by a fraction of that."""
    mo = S.free_fall()
    scale = static_torques(mo.body)
    diffs = S.rms_share(S.differentiated_torques(mo), mo.tau[1:-1], scale)
    fit = S.recover(mo, tmp_path, body=mo.body, world_noise=0.0, px_noise=0.0,
                    length_jitter=0.0)
    fitted = S.rms_share(fit.torque, mo.tau, scale)
    assert min(diffs) > 0.04
    assert max(fitted) < 0.02


def test_fits_are_deterministic(tmp_path):
    mo = S.free_fall(duration=0.5)
    a, b = S.recover(mo, tmp_path), S.recover(mo, tmp_path)
    assert np.array_equal(a.torque, b.torque) and np.array_equal(a.q, b.q)

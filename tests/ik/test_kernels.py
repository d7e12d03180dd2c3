"""The IK kernels called frame by frame (real time) against the same kernels looped
off-line, on random poses through every singular case and on a real recording; the
vector kernels against scipy's rotations."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import C3D
from helpers.rotations import chain_directions, rotate

from mocaptk.ik.arm import arm_angles
from mocaptk.ik.arm7 import solve_arm
from mocaptk.ik.kernels import vec
from mocaptk.io import read_markers
from mocaptk.realtime.angles import ArmAngles
from mocaptk.robot import load_robot
from mocaptk.robot.arm_chain import arm_chain


def _poses(chain, n, rng):
    """Random segment directions (thorax frame) with every singular case mixed in:
    straight arms, the upper arm along the first shoulder axis, the hand along the first
    wrist axis, a missing direction, a zero-length one."""
    v = [rng.normal(size=(n, 3)) for _ in range(4)]
    to_thorax = chain.thorax_to_root.T
    k = n // 6
    v[1][:k] = v[0][:k] + 1e-4 * rng.normal(size=(k, 3))  # straight arm
    v[0][k:2 * k] = chain.axes[0] @ to_thorax.T + 1e-4 * rng.normal(size=(k, 3))
    v[3][2 * k:3 * k] = chain.axes[5] @ to_thorax.T  # hand along w6
    v[2][3 * k:3 * k + 5] = np.nan  # a missing wrist bar
    v[3][3 * k + 5:3 * k + 10] = 0.0  # a zero-length hand vector
    return v


@pytest.mark.parametrize("side", ["left", "right"])
def test_causal_block_equals_frame_by_frame(side):
    """One call over the recording carries the last angles exactly as one call per frame
    with ``prev`` does (the real-time step), through every singular branch."""
    chain = arm_chain(load_robot("icub"), side)
    vecs = _poses(chain, 3000, np.random.default_rng(7))
    whole, flags = solve_arm(chain, *vecs, causal=True)
    for kind in ("straight_arm", "shoulder_singular", "wrist_singular"):
        assert flags[kind].sum() > 50, kind  # every singular branch is exercised
    assert np.isnan(whole).any(1).sum() == 10
    prev = None
    for t in range(3000):
        got, _ = solve_arm(chain, *(v[t:t + 1] for v in vecs), causal=True, prev=prev)
        np.testing.assert_array_equal(got[0], whole[t], err_msg=str(t))
        if np.isfinite(got[0]).all():
            prev = got[0]


@pytest.mark.parametrize("causal", [False, True])
def test_kernels_invert_forward_kinematics(causal):
    """Angles inside the ranges, away from singular poses, come back exactly from the
    directions scipy's rotations give them (both the off-line and the causal chain)."""
    chain = arm_chain(load_robot("icub"), "left")
    rng = np.random.default_rng(3)
    mid, half = 0.5 * (chain.lower + chain.upper_limit), 0.5 * (chain.upper_limit - chain.lower)
    q = mid + 0.8 * half * np.sin(np.linspace(0, 6, 400)[:, None] * rng.uniform(1, 3, 7)
                                  + rng.uniform(0, 6, 7))
    got, flags = solve_arm(chain, *chain_directions(chain, q), causal=causal)
    ok = ~flags["singular"]
    assert ok.mean() > 0.8
    np.testing.assert_allclose(got[ok], q[ok], rtol=0, atol=1e-8)


def test_real_time_arms_equal_the_causal_ik_on_a_recording():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    icub = load_robot("icub")
    want = arm_angles(m, icub, causal=True, shoulder_offset=0.04, elbow_width=0.07).positions
    rt = ArmAngles(icub, m.labels, icub.limits(), shoulder_offset=0.04, elbow_width=0.07)
    got = np.array([rt.push(x)[0] for x in m.positions])
    assert np.isfinite(want).all()
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_vector_kernels_against_scipy():
    rng = np.random.default_rng(5)
    for _ in range(200):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        a, v = rng.uniform(-4, 4), rng.normal(size=3)
        np.testing.assert_allclose(vec.rotate(tuple(w), a, tuple(v)), rotate(w, a, v)[0],
                                   atol=1e-12)
        q = rotate(w, a, v)[0]
        ang, cond = vec.sub1(tuple(w), tuple(v), tuple(q))
        assert abs(vec.wrap(ang, a) - a) < 1e-9
        assert cond == pytest.approx(np.linalg.norm(v - (v @ w) * w))
        # sub_angle: both angles give the target dot product
        p = rng.normal(size=3)
        target = float(p @ rotate(w, a, v)[0])
        for s in vec.sub_angle(tuple(w), tuple(p), tuple(v), target):
            assert float(p @ rotate(w, s, v)[0]) == pytest.approx(target, abs=1e-9)
    assert np.isnan(vec.unit((0.0, 0.0, 0.0))).all()
    assert np.isnan(vec.unit((np.nan, 0.0, 1.0))).all()

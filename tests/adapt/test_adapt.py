"""Adaptation stages: smoothing, cosine range scaling, the Pollard filter, the guard."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers.trajectories import limits, make
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from mocaptk.adapt import (
    MovingAverage,
    butterworth,
    cosine_map,
    cosine_scale,
    guard,
    moving_average,
    pollard,
    pollard_pass,
    split_finite,
)
from mocaptk.errors import DataError
from mocaptk.robot import load_robot

trajectories = st.builds(
    lambda seed, n, amp, freq: np.cumsum(
        np.random.default_rng(seed).normal(0, 1, (n, 3)), axis=0) * amp / np.sqrt(n)
    + np.sin(np.linspace(0, freq, n))[:, None],
    st.integers(0, 10_000), st.integers(20, 400), st.floats(0.01, 3.0), st.floats(0.1, 30.0))


@settings(max_examples=60, deadline=None)
@given(q=trajectories, vmax=st.floats(0.05, 20.0), rate=st.sampled_from([30.0, 100.0, 250.0]))
def test_pollard_never_exceeds_the_velocity_limit(q, vmax, rate):
    tr = make(q, rate)
    lim = limits(tr.joint_names, v=vmax)
    for direction in ("both", "forward", "backward"):
        out = pollard(tr, lim, direction=direction).positions
        speed = np.abs(np.diff(out, axis=0)) * rate
        assert speed.max() <= vmax * (1 + 1e-9)
        assert np.isfinite(out).all()


def test_pollard_average_has_no_lag_on_a_symmetric_bump_but_the_forward_pass_does():
    t = np.arange(401) / 100.0
    bump = np.exp(-((t - 2.0) / 0.15) ** 2)   # peak speed ~ 5.7 rad/s, limit 2 rad/s
    tr = make(bump)
    lim = limits(tr.joint_names, v=2.0)
    fwd = pollard(tr, lim, direction="forward").positions[:, 0]
    avg = pollard(tr, lim, direction="both").positions[:, 0]

    def centre(x):  # the bump's centre of mass, in seconds
        return float(np.sum(t * x) / np.sum(x))

    assert centre(fwd) - centre(bump) > 0.05          # the forward pass is late
    assert abs(centre(avg) - centre(bump)) < 1e-9     # the average is not
    np.testing.assert_allclose(avg, avg[::-1], atol=1e-12)  # it stays symmetric


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 1000), f=st.floats(0.1, 2.0))
def test_pollard_with_loose_limits_returns_the_input(seed, f):
    t = np.arange(500) / 100.0
    phase = np.random.default_rng(seed).uniform(0, 6, 3)
    q = np.sin(2 * np.pi * f * t[:, None] + phase)
    tr = make(q)
    out = pollard(tr, limits(tr.joint_names, v=1e3)).positions
    # a critically damped tracker trails by about acceleration / Ks (per frame): with
    # nothing clipped, that is all that separates it from the input
    accel = np.abs(np.diff(q, 2, axis=0)).max()
    assert np.abs(out - q).max() <= accel / 0.25 + 1e-12


@settings(max_examples=100, deadline=None)
@given(b0=st.floats(-3, 0), span=st.floats(0.01, 4), t0=st.floats(-3, 0), tspan=st.floats(0.01, 4))
def test_cosine_map_is_monotone_hits_both_ends_and_stays_inside(b0, span, t0, tspan):
    b1, t1 = b0 + span, t0 + tspan
    x = np.linspace(b0 - 1, b1 + 1, 2001)
    y = cosine_map(x, b0, b1, t0, t1)
    assert np.all(np.diff(y) >= -1e-12)
    assert cosine_map(b0, b0, b1, t0, t1) == pytest.approx(t0, abs=1e-12)
    assert cosine_map(b1, b0, b1, t0, t1) == pytest.approx(t1, abs=1e-12)
    assert y.min() >= t0 - 1e-12 and y.max() <= t1 + 1e-12


def test_cosine_scale_uses_the_human_table_and_the_recording():
    icub = load_robot("icub")
    names = ("l_shoulder_pitch", "l_wrist_pitch")
    q = np.stack([np.linspace(-math.pi, math.radians(60), 200),
                  np.linspace(-0.2, 0.3, 200)], 1)
    tr = make(q, names=names)
    out = cosine_scale(tr, icub, icub.limits())
    lim = icub.limits(joints=names)
    # shoulder pitch: the table's [-180, 60] deg onto iCub's [-95, 5] deg, ends included
    assert out.positions[0, 0] == pytest.approx(lim.lower[0])
    assert out.positions[-1, 0] == pytest.approx(lim.upper[0])
    stage = out.provenance["stages"][-1]["scale"]["human_range_deg"]
    assert stage["l_shoulder_pitch"][:2] == [-180.0, 60.0]
    assert stage["l_wrist_pitch"][:2] == [None, None]  # no human range: unscaled
    np.testing.assert_array_equal(out.positions[:, 1], tr.positions[:, 1])
    rec = cosine_scale(tr, icub, icub.limits(), human="recording")
    assert rec.positions[:, 1].min() >= lim.lower[1] and rec.positions[:, 1].max() <= lim.upper[1]


def test_moving_average_matches_paper_001_and_streams():
    x = np.random.default_rng(1).normal(size=(50, 2))
    tr = make(x)
    causal = moving_average(tr, zero_phase=False).positions
    zi = signal.lfilter_zi([0.25] * 4, [1.0])[:, None] * x[:1]
    ref, _ = signal.lfilter([0.25] * 4, [1.0], x, axis=0, zi=zi)
    np.testing.assert_allclose(causal, ref)
    f = MovingAverage(2)
    np.testing.assert_allclose(np.array([f.step(r) for r in x]), ref)
    # zero phase: a constant stays put, a ramp is not delayed
    ramp = make(np.linspace(0, 1, 100))
    zp = moving_average(ramp).positions[:, 0]
    assert np.abs(zp[20:80] - ramp.positions[20:80, 0]).max() < 1e-9


def test_butterworth_keeps_slow_motion_and_removes_noise():
    t = np.arange(1000) / 100.0
    slow = np.sin(2 * np.pi * 0.5 * t)
    noisy = slow + np.random.default_rng(2).normal(0, 0.05, t.size)
    out = butterworth(make(noisy)).positions[:, 0]
    assert np.sqrt(np.mean((out - slow)[50:-50] ** 2)) < 0.02  # noise was 0.05
    shifts = range(-5, 6)  # no lag: the output lines up best with the unshifted motion
    fit = [np.mean((out[50:-50] - np.roll(slow, k)[50:-50]) ** 2) for k in shifts]
    assert list(shifts)[int(np.argmin(fit))] == 0


def test_nan_is_refused_with_a_clear_error_or_split():
    q = np.ones((30, 2))
    q[10:12, 1] = np.nan
    tr = make(q)
    with pytest.raises(DataError, match="frame 10.*joint j1.*split_finite"):
        butterworth(tr)
    parts = split_finite(tr)
    assert [p.n_frames for p in parts] == [10, 18]


def test_guard_clamps_inside_the_margin():
    tr = make(np.array([-3.0, 0.0, 3.0]))
    out = guard(tr, limits(("j0",)), margin=0.01)
    np.testing.assert_allclose(out.positions[:, 0], [-1.99, 0.0, 1.99])
    assert out.flags["clamped"].tolist() == [True, False, True]


def test_pollard_pass_refuses_an_unstable_stiffness():
    with pytest.raises(Exception, match="stable"):
        pollard_pass(np.zeros((5, 1)), np.ones(1), ks=1.5)


def test_a_one_tap_moving_average_is_the_identity():
    tr = make(np.random.default_rng(3).normal(size=(30, 2)))
    for zero_phase in (True, False):
        np.testing.assert_array_equal(moving_average(tr, taps=1, zero_phase=zero_phase)
                                      .positions, tr.positions)
    f = MovingAverage(2, taps=1)
    np.testing.assert_array_equal(f.step(tr.positions[5]), tr.positions[5])

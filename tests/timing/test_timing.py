"""Timing (toppra, ruckig, decimation) and exports (CSV, Parquet, NAOqi JSON)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers.trajectories import limits, make
from hypothesis import given, settings
from hypothesis import strategies as st

from mocaptk.adapt import guard, pollard
from mocaptk.export import LimitsError, check_limits, export
from mocaptk.io import read
from mocaptk.robot import load_robot
from mocaptk.timing import Tracker, decimate, move, retime, with_home_moves


def smooth_motion(T=300, rate=100.0, amp=0.5, f=0.3):
    """Rest-to-rest motion (zero velocity at both ends)."""
    t = np.arange(T) / rate
    x = 0.5 * (1 - np.cos(2 * np.pi * t / t[-1]))
    return make(np.stack([amp * x, -0.5 * amp * x * np.cos(2 * np.pi * f * t)], 1), rate)


def dense_ok(traj, lim, factor=10):
    """Positions and velocities of the re-timed trajectory within the limits at ``factor``
    times its rate (cubic Hermite through the samples)."""
    check_limits(traj, lim, dense=factor)
    return True


def test_feasible_human_timing_is_kept():
    tr = smooth_motion()
    lim = limits(tr.joint_names, v=5.0, a=50.0)
    out = retime(tr, lim)
    human = tr.time[-1] - tr.time[0]
    assert out.time[-1] - out.time[0] == pytest.approx(human, rel=0.01)
    # each output instant plays the capture instant of the same time
    assert np.abs(out.source_time - out.time).max() < 0.025  # the start from rest: 2 frames
    np.testing.assert_allclose(out.positions, np.stack([np.interp(out.source_time, tr.time,
                               tr.positions[:, j]) for j in range(2)], 1), atol=2e-3)
    assert dense_ok(out, lim)


@settings(max_examples=15, deadline=None)
@given(v=st.floats(0.05, 1.0), a=st.floats(0.2, 5.0), amp=st.floats(0.3, 1.5))
def test_infeasible_timing_respects_limits_and_is_never_faster(v, a, amp):
    tr = smooth_motion(amp=amp)
    lim = limits(tr.joint_names, v=v, a=a)
    out = retime(tr, lim)
    assert dense_ok(out, lim)
    acc = np.abs(out.accelerations) / lim.acceleration
    assert acc.max() <= 1.0 + 1e-6
    speed = np.diff(out.source_time) / np.diff(out.time)
    assert speed.max() <= 1.0 + 1e-6          # never faster than the human
    assert out.time[-1] > tr.time[-1]         # slower overall


def test_optimal_timing_can_be_faster_than_the_human():
    tr = smooth_motion(amp=0.05)
    lim = limits(tr.joint_names, v=5.0, a=50.0)
    fast = retime(tr, lim, timing="optimal")
    assert fast.time[-1] < 0.5 * tr.time[-1]
    assert dense_ok(fast, lim)


def test_home_moves_start_and_end_at_home_at_rest():
    icub = load_robot("icub")
    names = icub.retarget["arms"]["left"]["joints"]
    lim = icub.limits(joints=names)
    q = np.tile(0.5 * (lim.lower + lim.upper), (200, 1))
    q += 0.2 * np.sin(np.linspace(0, 2 * np.pi, 200))[:, None]
    tr = guard(make(q, names=tuple(names)), lim)
    out = with_home_moves(retime(tr, lim), icub, lim)
    home = out.positions[0]
    np.testing.assert_allclose(out.positions[-1], home, atol=1e-9)
    assert np.abs(out.velocities[[0, -1]]).max() < 1e-9
    approach = out.flags["approach"]
    assert approach[0] and approach[-1] and not approach.all()
    assert np.isnan(out.source_time[approach]).all()
    assert np.isfinite(out.source_time[~approach]).all()
    assert np.all(np.diff(out.time) > 0)
    assert dense_ok(out, lim)


def test_ruckig_move_and_tracker_stay_inside():
    lim = limits(("a", "b"), lo=-1.0, hi=1.0, v=1.0, a=4.0, j=40.0)
    _, p, v, a = move(np.array([-0.9, 0.0]), np.array([0.9, 0.5]), lim, rate=100.0)
    assert np.all(np.diff(p[:, 0]) >= -1e-12)          # rest to rest: monotone
    assert np.abs(v).max() <= 1.0 + 1e-9 and np.abs(a).max() <= 4.0 + 1e-9
    tracker = Tracker(np.zeros(2), lim, dt=0.01)
    for _ in range(300):
        out = tracker.step(np.array([2.0, -2.0]))      # target outside the range
    np.testing.assert_allclose(out, [1.0, -1.0], atol=1e-6)


def test_a_move_that_starts_under_way_toward_a_bound_stays_inside():
    # joint a leaves 0.01 rad above its lower bound at 0.8 rad/s toward it; b is under way
    # away from its bounds. Planned by ruckig alone, a brakes 0.06 rad past the bound
    # (ruckig ignores position limits); the move eases a's start velocity, not b's.
    from ruckig import InputParameter, Ruckig, Trajectory

    lim = limits(("a", "b"), lo=-1.0, hi=1.0, v=1.0, a=4.0, j=40.0)
    start, goal, v0 = np.array([-0.99, 0.0]), np.array([0.5, 0.5]), np.array([-0.8, 0.3])
    raw = InputParameter(2)
    raw.current_position, raw.current_velocity = start.tolist(), v0.tolist()
    raw.current_acceleration = [0.0, 0.0]
    raw.target_position, raw.target_velocity = goal.tolist(), [0.0, 0.0]
    raw.target_acceleration = [0.0, 0.0]
    raw.max_velocity, raw.max_acceleration, raw.max_jerk = [1.0] * 2, [4.0] * 2, [40.0] * 2
    plan = Trajectory(2)
    Ruckig(2).calculate(raw, plan)
    assert plan.position_extrema[0].min < -1.05            # the unchecked plan leaves
    t, p, v, _ = move(start, goal, lim, rate=1000.0, start_state=(v0, np.zeros(2)))
    assert p[:, 0].min() >= -1.0 - 1e-9 and p[:, 1].max() <= 1.0
    assert v[0, 1] == pytest.approx(0.3)                    # b starts as it was going
    assert -0.8 < v[0, 0] <= 0.0                            # a eased
    np.testing.assert_allclose(p[-1], goal)


def test_decimation_keeps_every_nth_frame():
    tr = smooth_motion(T=101)
    d = decimate(tr, 10)
    np.testing.assert_array_equal(d.time, tr.time[::10])
    np.testing.assert_array_equal(d.source_time, d.time)


def test_export_refuses_a_trajectory_outside_the_limits(tmp_path):
    tr = make(np.linspace(0, 3.0, 50))
    lim = limits(tr.joint_names)
    out = tmp_path / "x.csv"
    with pytest.raises(LimitsError, match="leaves its range"):
        export(tr, out, lim)
    assert not out.exists() and not list(tmp_path.iterdir())
    fast = make(np.linspace(0, 1.5, 10))  # 16 rad/s against 1 rad/s
    with pytest.raises(LimitsError, match="over its limit"):
        export(fast, out, lim)
    nan = make(np.r_[0.0, np.nan, 0.0])
    with pytest.raises(LimitsError, match="NaN"):
        export(nan, out, lim)


def test_exports_csv_parquet_and_naoqi(tmp_path):
    pepper = load_robot("pepper")
    names = ("HeadYaw", "HeadPitch")
    lim = pepper.limits(joints=names)
    tr = smooth_motion()
    tr = tr.replace(joint_names=names)
    final = with_home_moves(retime(pollard(tr, lim), lim), pepper, lim)
    for name in ("t.csv", "t.parquet"):
        path = export(final, tmp_path / name, lim)
        back = read(path)
        np.testing.assert_allclose(back.positions, final.positions)
        np.testing.assert_allclose(back.velocities, final.velocities)
        assert np.isnan(back.source_time).sum() == np.isnan(final.source_time).sum()
        assert back.provenance["limits"]["velocity"]["profile"] == "table1"
        assert "limits_check" in back.provenance
    path = export(final, tmp_path / "t.naoqi.json", lim)
    data = json.loads(path.read_text())
    assert data["names"] == list(names) and data["isAbsolute"] is True
    for angles, times in zip(data["angleLists"], data["timeLists"]):
        assert len(angles) == len(times) and times[0] > 0
        assert np.all(np.diff(times) > 0)
    for j, angles in enumerate(data["angleLists"]):
        assert lim.lower[j] <= min(angles) and max(angles) <= lim.upper[j]
    # no velocity columns when not asked
    path = export(final, tmp_path / "norates.csv", lim, rates=False)
    assert read(path).velocities is None

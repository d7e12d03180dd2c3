"""``retarget``: a recording in, a trajectory the robot can execute out.

read -> rebuild -> IK -> smoothing (marker noise) -> [cosine range scaling] -> smooth
saturation into the range -> [Pollard] -> position guard -> timing (toppra, the capture's
clock, or decimation) -> home moves (ruckig) -> limits check -> export.

Two modes (``[retarget] preserve``, see :mod:`~mocaptk.pipeline.config`): ``"pose"`` keeps
the human's pose and lets toppra slow down only where the limits require it; ``"timing"``
keeps the capture's clock and lets the Pollard filter give up amplitude where the human
is faster than the robot. Each stage is one of mocaptk's pure functions; this module
only composes them, times them and reports.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, DataError, MissingMarkersError, MocaptkError, MocaptkWarning
from ..markers import Markers
from ..trajectory import JointTrajectory
from .fidelity import fidelity
from .pose_error import segment_errors
from .settings import settings


@dataclass
class RetargetResult:
    """What the pipeline produced.

    Attributes:
        final: The trajectory to send to the robot.
        ik: The IK angles (capture clock), before any adaptation.
        fidelity: The fidelity report (see :func:`~mocaptk.pipeline.fidelity.fidelity`).
        seconds: Wall-clock time of each stage.
        stages: The trajectory after each stage: ``ik``, ``smoothed``, ``scaled``,
            ``filtered``, ``retimed`` (those that ran).
        rebuilt: The markers after the gap rebuild (the input when nothing was missing).
        limits: The robot's limits the run used (the profiles the configuration chose).
        rebuild_report: The gap rebuild's :class:`~mocaptk.rebuild.RebuildReport`, or
            None when nothing was rebuilt.
        pose_errors: Per arm segment, the pose error per capture frame behind the
            fidelity report: ``{segment: {"time", "ik", "final"}}`` ([s], [deg]).
    """

    final: JointTrajectory
    ik: JointTrajectory
    fidelity: dict
    seconds: dict = field(default_factory=dict)
    stages: dict = field(default_factory=dict)
    rebuilt: Markers | None = None
    limits: object = None
    rebuild_report: object = None
    pose_errors: dict = field(default_factory=dict)


def _holes(traj: JointTrajectory) -> JointTrajectory:
    """Trim frames without angles at both ends; interpolate the joints across inner holes
    (with a warning saying how many frames)."""
    ok = np.isfinite(traj.positions).all(1)
    if not ok.any():
        raise MocaptkError("no frame has every marker the IK needs",
                           path=traj.source or None)
    a, b = np.flatnonzero(ok)[[0, -1]]
    traj = traj.slice(slice(a, b + 1))
    ok = ok[a:b + 1]
    if not ok.all():
        q = traj.positions.copy()
        for j in range(q.shape[1]):
            q[~ok, j] = np.interp(traj.time[~ok], traj.time[ok], q[ok, j])
        warnings.warn(f"{int((~ok).sum())} frames without joint angles inside the recording "
                      "were interpolated in joint space", MocaptkWarning, stacklevel=3)
        traj = traj.replace(positions=q)
    return traj


CLOCK_TRIES = 4  # Pollard runs, each with the velocity limits lowered by what the last
                 # one's interpolation overshot
CLOCK_SLACK = 1.02  # ... and this much more: lowered by the overshoot alone, the runs
                    # stalled 0.5-0.8 % over (the filter's steps move to where the limit
                    # binds next: paper 001's chain on hdm05 for Pepper, ktk_tennis_serve
                    # for iCub)


def _ik_columns(markers: Markers, robot):
    """The columns a 7-DoF arm's IK reads (the thorax and arm markers), or None (all)."""
    if robot.kind != "arm7" or not robot.retarget.get("arms"):
        return None
    from ..ik.segments import arm_marker_names, marker_columns

    cols, _ = marker_columns(markers.labels, arm_marker_names("LR"))
    return sorted(cols.values()) or None


#: Frames the IK is first run on, before the gap rebuild, to name missing markers at once.
PREFLIGHT_FRAMES = 20


def _ik_args(c) -> dict:
    return dict(arm=c.ik.arm, solver=c.ik.solver, method=c.ik.method,
                base=c.ik.base or None, tip=c.ik.tip or None,
                shoulder_offset=c.ik.shoulder_offset, elbow_width=c.ik.elbow_width,
                position_limits=c.limits.position or None, upper_body=c.ik.upper_body)


def _check_markers(markers: Markers, rob, c) -> None:
    """Raise the IK's :class:`MissingMarkersError` before the rebuild and the denoising
    spend seconds on a recording it cannot use: the IK run on the first frames. Any
    other problem of those frames is left to the full run to report."""
    from ..ik import joint_angles

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            joint_angles(markers.first(PREFLIGHT_FRAMES), rob, **_ik_args(c))
        except MissingMarkersError:
            raise
        except Exception:  # noqa: BLE001 (not this check's to report)
            pass


def retarget(markers: Markers, robot, *, config: dict | None = None,
             progress=None) -> RetargetResult:
    """Run the whole pipeline on ``markers`` for ``robot`` (a name, a path or a Robot).

    Args:
        config: A configuration (``load_config()``); missing entries take the defaults.
        progress: Called as ``progress(stage_name)`` before each stage.
    """
    from ..adapt import butterworth, cosine_scale, guard, moving_average, pollard, saturate
    from ..adapt.guard import guard_bounds
    from ..ik import joint_angles
    from ..rebuild import rebuild
    from ..robot import load_robot
    from ..timing import decimate, retime, with_home_moves
    from ..timing.retime import HERMITE_MAX, capture_clock, hermite_ratio

    c = settings(config or {})
    rob = load_robot(robot) if isinstance(robot, str) else robot
    limits = rob.limits(position=c.limits.position or None,
                        velocity=c.limits.velocity or None)
    seconds = {}

    def stage(name, fn, *args, **kw):
        if progress:
            progress(name)
        t0 = time.perf_counter()
        out = fn(*args, **kw)
        seconds[name] = seconds.get(name, 0.0) + time.perf_counter() - t0
        return out

    if markers.n_frames < 2:
        raise DataError(f"retarget needs a motion, at least 2 frames; this recording has "
                        f"{markers.n_frames}", path=markers.source or None)
    m, gaps = markers, None
    if (c.rebuild.enabled and m.has_gaps) or c.denoise.cutoff_hz:
        _check_markers(m, rob, c)
    if c.rebuild.enabled and m.has_gaps:
        m, gaps = stage("rebuild", rebuild, m, method=c.rebuild.method,
                        max_gap=c.rebuild.gap_limit)
    rebuilt = m
    if c.denoise.cutoff_hz:
        from ..denoise import lowpass

        m = stage("denoise", lowpass, m, cutoff=c.denoise.cutoff_hz,
                  columns=_ik_columns(m, rob))
    ik = stage("ik", joint_angles, m, rob, **_ik_args(c))
    traj = _holes(ik)
    ik = traj
    kept = {"ik": ik}
    s = c.smooth
    if s.filter == "butterworth":
        traj = kept["smoothed"] = stage("smooth", butterworth, traj, cutoff=s.cutoff_hz,
                                        order=s.order)
    elif s.filter == "moving_average":
        traj = kept["smoothed"] = stage("smooth", moving_average, traj, taps=s.taps,
                                        zero_phase=s.zero_phase)
    if c.scale.method == "cosine":
        traj = kept["scaled"] = stage("scale", cosine_scale, traj, rob, limits,
                                      human=c.scale.human)
    margin = c.guard.margin
    if c.saturate.enabled:
        traj = kept["saturated"] = stage("saturate", saturate, traj, limits,
                                         knee=c.saturate.knee, margin=margin)
    p, tm = c.pollard, c.timing
    on_clock = tm.method not in ("toppra", "decimate")
    adapted, filter_limits = traj, limits
    for _ in range(CLOCK_TRIES):
        traj = adapted
        if p.enabled:
            traj = stage("pollard", pollard, traj, filter_limits, direction=p.direction,
                         ks=p.ks, acceleration=p.acceleration,
                         bounds=guard_bounds(limits.select(traj.joint_names), margin))
            kept["filtered"] = traj
        traj = stage("guard", guard, traj, limits, margin=margin)
        if not (on_clock and p.enabled):
            break
        # played on the capture's clock, the samples are what the robot gets: the cubic a
        # controller draws through them must stay inside the velocity limits too, which
        # a filter that only bounds the steps between samples does not ensure
        traj = capture_clock(traj)
        over = hermite_ratio(traj, limits) / HERMITE_MAX
        if over <= 1.0:
            break
        filter_limits = filter_limits._replace(
            velocity=filter_limits.velocity / (over * CLOCK_SLACK))
    balanced, supports = None, None
    if c.balance.enabled != "off" and "balance" in rob.retarget:
        supports = _supports(rebuilt, m, rob, c, tm)
    if supports is not None:
        from ..balance import BOTH, balance

        supports = supports[np.searchsorted(rebuilt.time, traj.time - 1e-9)]  # _holes
        from ..timing import home_pose

        home = home_pose(rob, limits, traj.joint_names) if c.moves.home else None
        traj, balanced = stage("balance", balance, traj, rob, supports, limits,
                               margin_m=c.balance.margin_mm / 1000.0, guard_margin=margin,
                               hold_feet=c.balance.hold_feet, home=home,
                               land_s=c.balance.land_ms / 1000.0)
        kept["balanced"] = traj
        if c.moves.home:  # from home and back, balanced too, timed with the rest
            from ..balance.correct import approach
            from ..timing import home_pose

            home = home_pose(rob, limits, traj.joint_names)
            into, s_in, out_of, s_out = stage(
                "balance", approach, traj, rob, supports, limits, home,
                margin_m=c.balance.margin_mm / 1000.0, guard_margin=margin)
            traj = _with_approach(traj, home, into, out_of)
            both = np.array([BOTH], dtype=np.int8)
            supports = np.r_[both, s_in, supports, s_out, both]
        captured_rate = traj.rate
        if tm.method == "toppra":  # it plays the spline through these poses: balanced
            from ..balance.path import densify  # between them too

            traj, supports, balanced["path"] = stage(
                "balance", densify, traj, rob, supports, limits,
                margin_m=c.balance.margin_mm / 1000.0, guard_margin=margin)
        played = traj  # the poses the timing plays
    rate = tm.rate_hz or (captured_rate if balanced is not None else None)
    if tm.method == "toppra":
        # balanced poses are kept sample by sample (a spline through fewer knots would
        # cut the corners where the weight moves from foot to foot)
        knots = {"knot_rate": np.inf} if balanced is not None else {}
        traj = stage("timing", retime, traj, limits, timing=tm.timing, rate=rate, **knots)
        if balanced is not None:
            traj = _with_support(traj, played.time, supports)
    elif tm.method == "decimate":
        traj = stage("timing", decimate, traj, tm.decimate)
    else:
        traj = capture_clock(traj)
    if c.moves.home and tm.method != "decimate" and balanced is None:
        traj = stage("home moves", with_home_moves, traj, rob, limits, rate=rate)
    if traj.velocities is None:
        traj = traj.replace(velocities=np.gradient(traj.positions, traj.time, axis=0))
    kept["retimed"] = traj
    segs = segment_errors(rebuilt, rob, ik, limits, shoulder_offset=c.ik.shoulder_offset,
                          elbow_width=c.ik.elbow_width)
    if balanced is not None:
        from ..balance.correct import exported_margins, support_of
        from ..balance.zmp import slow_down

        # where the moving robot's ZMP leaves the soles, slower
        traj, balanced["zmp_timing"], margins = stage(
            "balance", slow_down, traj, rob, support_of,
            rate=rate or 1.0 / float(np.median(np.diff(traj.time))),
            target=c.balance.zmp_margin_mm / 1000.0)
        if c.moves.home:  # shifts the clock and marks the moves: the margins stay
            traj = _approach_flags(traj, kept["balanced"])
        balanced["exported_margin_mm"] = exported_margins(traj, rob, margins)
        from ..balance.torque import holding

        # what the legs must give to hold the poses still: where it is more than their
        # torque limits, no timing helps
        balanced["holding_torque"] = stage("balance", holding, traj, rob, support_of(traj))
    series: dict = {}
    report = stage("fidelity", fidelity, ik, traj, limits, segments=segs, series=series)
    if balanced is not None:
        report["balance"] = balanced
    return RetargetResult(traj, ik, report, seconds, kept, rebuilt, limits, gaps, series)


def _supports(rebuilt, m, robot, c, tm):
    """The support legs per frame of the recording, for the balance; None where it
    cannot run (with ``[balance] enabled = "auto"``: a warning says why; ``"on"``: an
    error)."""
    from ..balance import BOTH, support_legs

    try:
        if tm.method != "toppra":
            raise ConfigError("[balance] needs [timing] method = \"toppra\": the balanced "
                              "legs move faster than the capture's clock allows")
        if c.ik.upper_body:  # the legs hold their standing pose: both feet down
            return np.full(rebuilt.n_frames, BOTH, dtype=np.int8)
        if m.space not in ("lab", "world"):
            raise ConfigError(f"balance needs 3D positions, not {m.space} coordinates")
        return support_legs(rebuilt, threshold=c.balance.threshold_mm / 1000.0,
                            max_speed=c.balance.foot_speed_mps or None)
    except MocaptkError as exc:
        if c.balance.enabled == "on":
            raise
        import warnings

        warnings.warn(f"{robot.name} is not balanced ([balance] enabled = \"auto\"): "
                      f"{exc}", MocaptkWarning, stacklevel=3)
        return None


def _with_approach(traj, home, into, out_of):
    """``traj`` (at the capture's rate) from ``home`` through the poses ``into`` to its
    first frame, and from its last through ``out_of`` back to ``home``: the added poses
    one capture step apart, before and after the capture's clock, for the timing to pace
    (it starts and ends at rest)."""
    dt = 1.0 / traj.rate
    before, after = np.vstack([home, into]), np.vstack([out_of, home])
    t = np.r_[traj.time[0] - dt * np.arange(len(before), 0, -1), traj.time,
              traj.time[-1] + dt * np.arange(1, len(after) + 1)]
    return traj.replace(positions=np.vstack([before, traj.positions, after]), time=t,
                        velocities=None, accelerations=None, source_time=None, flags={})


def _approach_flags(traj, frames):
    """The re-timed ``traj`` on a clock from 0, as with the home moves, with NaN
    ``source_time`` and the ``approach`` flag where it plays the moves from and to home,
    not the capture ``frames``."""
    src = traj.source_time
    out = (src < frames.time[0] - 1e-9) | (src > frames.time[-1] + 1e-9)
    return traj.replace(time=traj.time - traj.time[0], source_time=np.where(out, np.nan, src),
                        flags=dict(traj.flags) | {"approach": out})


def _with_support(traj, frame_time, supports):
    """``traj`` with flags ``support_left`` and ``support_right`` per sample: the support
    the two frames (at ``frame_time``, labelled ``supports``) around the instant it plays
    share (a single leg next to a change)."""
    from ..balance.correct import support_flags
    from ..balance.support import shared

    after = np.clip(np.searchsorted(frame_time, traj.source_time - 1e-9), 0, len(supports) - 1)
    before = np.clip(after - 1, 0, len(supports) - 1)
    at = shared(supports[after], supports[before])
    return traj.replace(flags=dict(traj.flags) | support_flags(at))

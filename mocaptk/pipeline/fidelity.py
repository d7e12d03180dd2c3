"""Fidelity report: how close the robot's final motion stays to the human's, in pose and
in time.

Everything is read at the capture instants: the final trajectory is read back through
its ``source_time`` (home moves left out).

* **Pose**, per segment (upper arm, forearm, hand of each arm; :mod:`.pose_error`): the
  angle between the robot's segment by forward kinematics and the human's segment from
  the markers, for the IK angles, for the IK clamped into the range (the best any
  per-joint limit handling can do) and for the final trajectory; medians and 95th
  percentiles over all frames and over the *reachable* frames (the IK inside the range).
* **Joints**: RMSE and correlation between the IK and the final angles, the lag the
  filters introduce (the shift, within +-0.5 s, that best aligns the two), the peak
  velocity as a share of the limit, and the share of output samples *at a limit*
  (within ``AT_LIMIT_DEG`` of an end of the range) beside the share of IK frames outside.
* **Timing**: the playback ratio (played duration over captured, home moves left out);
  the bound the velocity limits set on this path, the integral over the capture of
  ``max(1, max_j |qdot_j| / v_j)`` with ``qdot`` the IK's speed low-passed at
  ``BOUND_CUTOFF_HZ`` and each sample counting at most ``BOUND_CAP`` (an IK spike does
  not inflate it); and the share of the capture played at ``REAL_TIME`` or faster.

The headline names the worst segment and the playback ratio.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

from ..butter import lowpass_sos
from ..trajectory import JointTrajectory

MAX_LAG_S = 0.5
AT_LIMIT_DEG = 1.0      # an output sample this close to an end of the range is at a limit
REAL_TIME = 0.95        # playback at this share of real time or faster counts as real time
BOUND_CUTOFF_HZ = 6.0
BOUND_CAP = 4.0


def played_at(capture_time: np.ndarray, final: JointTrajectory) -> tuple:
    """(mask of the capture instants inside the played span, the trajectory's angles at
    them (T, J)): through its ``source_time`` when it was re-timed, else on its own
    clock."""
    src = final.source_time
    if src is not None and np.isfinite(src).sum() > 1:
        ok = np.isfinite(src)
        s, tau = src[ok], final.time[ok]
    else:
        s = tau = final.time
    keep = (capture_time >= s[0]) & (capture_time <= s[-1])
    t_out = np.interp(capture_time[keep], s, tau)  # s is nondecreasing: invert it
    q = np.stack([np.interp(t_out, final.time, final.positions[:, j])
                  for j in range(final.n_joints)], axis=1)
    return keep, q


def on_capture_clock(ik: JointTrajectory, final: JointTrajectory) -> tuple:
    """(capture times inside the played span, final angles there (T, J), mask over the
    IK's frames)."""
    keep, q = played_at(ik.time, final)
    return ik.time[keep], q, keep


def velocity_bound(ik: JointTrajectory, limits) -> float:
    """The shortest duration [s] the velocity limits allow for the IK's path, never faster
    than the human (see the module)."""
    lim = limits.select(ik.joint_names)
    t = ik.time
    if len(t) < 2:
        return 0.0
    rate = 1.0 / float(np.median(np.diff(t)))
    q = ik.positions
    if BOUND_CUTOFF_HZ < rate / 2 and len(t) > 27:
        q = signal.sosfiltfilt(lowpass_sos(4, BOUND_CUTOFF_HZ, rate), q,
                               axis=0)
    need = np.max(np.abs(np.gradient(q, t, axis=0)) / lim.velocity, axis=1)
    need = np.clip(need, 1.0, BOUND_CAP)
    return float(np.sum(0.5 * (need[1:] + need[:-1]) * np.diff(t)))


def _stats(x: np.ndarray) -> dict:
    x = x[np.isfinite(x)]
    if not x.size:
        return {"median_deg": float("nan"), "p95_deg": float("nan")}
    med, p95 = np.percentile(x, [50, 95])  # one partial sort for both
    return {"median_deg": float(med), "p95_deg": float(p95)}


def segment_report(errors: dict, reachable: np.ndarray) -> dict:
    """``errors``: ``{"ik", "clamped_ik", "final"}`` -> per-frame angles [deg] (T,) of one
    segment; ``reachable`` (T,) the frames whose IK is inside the range."""
    out = {k: _stats(v) for k, v in errors.items()}
    out["reachable_share"] = float(np.mean(reachable)) if reachable.size else float("nan")
    out["reachable_final"] = _stats(errors["final"][reachable])
    return out


def fidelity(ik: JointTrajectory, final: JointTrajectory, limits, *, segments=None,
             series: dict | None = None) -> dict:
    """The report as a JSON-ready dict (angles in degrees).

    Args:
        segments: Optional callable ``segments(keep, q_ik, q_final, final_names)`` ->
            ``{segment: {"ik", "clamped_ik", "final"} -> (T,) deg, "reachable" -> (T,)}``
            for the kept IK frames (the robot's and the input's own forward kinematics;
            see :func:`~mocaptk.pipeline.pose_error.segment_errors`).
        series: Optional dict filled with the per-frame pose errors behind the report:
            ``{segment: {"time": capture instants [s], "ik": deg, "final": deg}}``.
    """
    idx = [ik.joint_names.index(n) for n in final.joint_names]
    _, qf, keep = on_capture_clock(ik, final)
    qi = ik.positions[keep][:, idx]
    lim = limits.select(final.joint_names)
    outside = ((qi < lim.lower) | (qi > lim.upper)).mean(0)
    rate = 1.0 / float(np.median(np.diff(ik.time)))
    lags = _lags(qi, qf, int(MAX_LAG_S * rate)) / rate
    peak = (np.max(np.abs(final.velocities), axis=0) / lim.velocity
            if final.velocities is not None else np.full(final.n_joints, np.nan))
    body = np.isfinite(final.source_time)
    qb = final.positions[body]
    tol = math.radians(AT_LIMIT_DEG)
    at_limit = ((qb <= lim.lower + tol) | (qb >= lim.upper - tol)).mean(0)
    joints = {}
    for j, name in enumerate(final.joint_names):
        a, b = qi[:, j], qf[:, j]
        corr = float(np.corrcoef(a, b)[0, 1]) if a.std() > 1e-12 and b.std() > 1e-12 else \
            float("nan")
        joints[name] = {"rmse_deg": math.degrees(float(np.sqrt(np.mean((a - b) ** 2)))),
                        # a joint that does not move has no lag (nor a correlation)
                        "correlation": corr,
                        "lag_s": float(lags[j]) if np.isfinite(corr) else float("nan"),
                        "peak_velocity_share": float(peak[j]),
                        "at_limit_share": float(at_limit[j]),
                        "ik_outside_range_share": float(outside[j])}
    seg = {}
    if segments is not None:
        for name, e in segments(keep, ik.positions[keep], qf, final.joint_names).items():
            seg[name] = segment_report({k: e[k] for k in ("ik", "clamped_ik", "final")},
                                       e["reachable"])
            if series is not None:
                series[name] = {"time": ik.time[keep], "ik": e["ik"], "final": e["final"]}
    st, tt = final.source_time[body], final.time[body]
    span, capture = float(tt[-1] - tt[0]), float(st[-1] - st[0])
    ds, dt = np.diff(st), np.diff(tt)
    with np.errstate(invalid="ignore", divide="ignore"):
        fast = ds / dt >= REAL_TIME
    bound = velocity_bound(ik.replace(positions=ik.positions[keep], time=ik.time[keep],
                                      flags={}), limits)
    timing = {"duration_s": span, "capture_duration_s": capture,
              "playback_ratio": span / capture if capture > 0 else float("nan"),
              "bound_s": bound,
              "bound_ratio": bound / capture if capture > 0 else float("nan"),
              "real_time_share": float(ds[fast].sum() / ds.sum()) if ds.sum() > 0 else 1.0,
              "approach_s": float(tt[0] - final.time[0]),
              "return_s": float(final.time[-1] - tt[-1])}
    report = {"segments": seg, "joints": joints, "timing": timing}
    report["headline"] = headline(report)
    return report


def worst_segment(report: dict):
    """(name, its final figures) of the segment with the largest final median error, or
    (None, None) when the report has no segments."""
    seg = {k: v for k, v in report["segments"].items()
           if np.isfinite(v["final"]["median_deg"])}
    if not seg:
        return None, None
    name = max(seg, key=lambda k: seg[k]["final"]["median_deg"])
    return name, seg[name]


def headline(report: dict) -> str:
    """One line: the worst segment's pose error and the playback ratio."""
    tm = report["timing"]
    play = (f"playback {tm['playback_ratio']:.2f}x the capture's duration (the velocity "
            f"limits allow {tm['bound_ratio']:.2f}x), {100 * tm['real_time_share']:.0f} % "
            "of it at real time")
    name, s = worst_segment(report)
    if name is None:
        return play
    return (f"worst segment {name}: {s['final']['median_deg']:.1f} deg median pose error "
            f"({s['final']['p95_deg']:.1f} at p95; the IK clamped into the range: "
            f"{s['clamped_ik']['median_deg']:.1f}); {play}")


def _lags(a: np.ndarray, b: np.ndarray, max_shift: int) -> np.ndarray:
    """Frames (J,) by which each column of ``b`` (T, J) trails ``a``'s (positive: late):
    the shift within +-``max_shift`` of the largest mean product of the overlapping
    centred samples (one FFT correlation for all joints)."""
    n = len(a)
    a0, b0 = a - a.mean(0), b - b.mean(0)
    size = 1 << int(np.ceil(np.log2(max(2 * n, 2))))
    corr = np.fft.irfft(np.fft.rfft(b0, size, axis=0) * np.conj(np.fft.rfft(a0, size, axis=0)),
                        size, axis=0)
    shifts = np.arange(-min(max_shift, n - 3), min(max_shift, n - 3) + 1)
    c = corr[shifts % size] / (n - np.abs(shifts))[:, None]
    return shifts[np.argmax(c, axis=0)].astype(float)


def fidelity_table(report: dict) -> str:
    """The report as text: segments, joints, timing, and the headline last."""
    lines = []
    if report["segments"]:
        lines.append(f"{'segment':16s} {'pose error, deg: IK':>19s} {'IK clamped':>11s} "
                     f"{'final':>6s} {'p95':>6s}   {'reachable':>9s} {'final':>6s} {'p95':>6s}")
        for name, s in report["segments"].items():
            lines.append(f"{name:16s} {s['ik']['median_deg']:19.1f} "
                         f"{s['clamped_ik']['median_deg']:11.1f} "
                         f"{s['final']['median_deg']:6.1f} {s['final']['p95_deg']:6.1f}   "
                         f"{100 * s['reachable_share']:8.0f}% "
                         f"{s['reachable_final']['median_deg']:6.1f} "
                         f"{s['reachable_final']['p95_deg']:6.1f}")
    lines.append(f"{'joint':18s} {'RMSE':>7s} {'corr':>6s} {'lag':>7s} {'peak v':>7s} "
                 f"{'at limit':>9s} {'IK out':>7s}")
    lines.append(f"{'':18s} {'deg':>7s} {'':>6s} {'s':>7s} {'/limit':>7s} {'':>9s} {'':>7s}")
    for name, j in report["joints"].items():
        lines.append(f"{name:18s} {j['rmse_deg']:7.2f} {j['correlation']:6.3f} "
                     f"{j['lag_s']:7.3f} {j['peak_velocity_share']:7.2f} "
                     f"{100 * j['at_limit_share']:8.0f}% "
                     f"{100 * j['ik_outside_range_share']:6.0f}%")
    tm = report["timing"]
    lines.append(f"played in {tm['duration_s']:.2f} s for {tm['capture_duration_s']:.2f} s "
                 f"captured; home moves {tm['approach_s']:.2f} s + {tm['return_s']:.2f} s")
    lines.append(report["headline"])
    return "\n".join(lines)

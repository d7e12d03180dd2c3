"""Fidelity report: how close the robot's final trajectory stays to the IK angles.

Per joint, at the same capture instants (the final trajectory is read back through its
``source_time``): RMSE and correlation between the IK angles and the final ones, the lag
the filters introduce (the shift, within +-0.5 s, that best aligns the two), and the peak
velocity as a share of the limit. Overall: how much of the time was slowed down and by
how much, and the joints the robot's range clamps.
"""

from __future__ import annotations

import math

import numpy as np

from ..trajectory import JointTrajectory

MAX_LAG_S = 0.5
SLOWED = 0.99       # playback faster than this share of real time counts as real time
CLAMPED_SHARE = 0.05  # a joint is "clamped" when this share of its IK frames is outside


def _on_capture_clock(ik: JointTrajectory, final: JointTrajectory) -> tuple:
    """(capture times inside the played span, final angles there (T, J), mask)."""
    src = final.source_time
    ok = np.isfinite(src)
    s, tau = src[ok], final.time[ok]
    keep = (ik.time >= s[0]) & (ik.time <= s[-1])
    t_out = np.interp(ik.time[keep], s, tau)  # s is nondecreasing: invert by interpolation
    q = np.stack([np.interp(t_out, final.time, final.positions[:, j])
                  for j in range(final.n_joints)], axis=1)
    return ik.time[keep], q, keep


def fidelity(ik: JointTrajectory, final: JointTrajectory, limits) -> dict:
    """The report as a JSON-ready dict (angles in degrees)."""
    idx = [ik.joint_names.index(n) for n in final.joint_names]
    _, qf, keep = _on_capture_clock(ik, final)
    qi = ik.positions[keep][:, idx]
    lim = limits.select(final.joint_names)
    outside = ((qi < lim.lower) | (qi > lim.upper)).mean(0)
    rate = 1.0 / float(np.median(np.diff(ik.time)))
    shifts = np.arange(-int(MAX_LAG_S * rate), int(MAX_LAG_S * rate) + 1)
    peak = (np.max(np.abs(final.velocities), axis=0) / lim.velocity
            if final.velocities is not None else np.full(final.n_joints, np.nan))
    joints = {}
    for j, name in enumerate(final.joint_names):
        a, b = qi[:, j], qf[:, j]
        corr = float(np.corrcoef(a, b)[0, 1]) if a.std() > 1e-12 and b.std() > 1e-12 else \
            float("nan")
        joints[name] = {"rmse_deg": math.degrees(float(np.sqrt(np.mean((a - b) ** 2)))),
                        "correlation": corr, "lag_s": _lag(a, b, shifts) / rate,
                        "peak_velocity_share": float(peak[j]),
                        "ik_outside_range_share": float(outside[j]),
                        "clamped": bool(outside[j] > CLAMPED_SHARE)}
    body = np.isfinite(final.source_time)
    speed = np.gradient(final.source_time[body], final.time[body])
    span = final.time[body][-1] - final.time[body][0]
    capture = final.source_time[body][-1] - final.source_time[body][0]
    free = [v["correlation"] for v in joints.values() if not v["clamped"]
            and np.isfinite(v["correlation"])]
    return {"joints": joints,
            "median_correlation_unclamped": float(np.median(free)) if free else float("nan"),
            "slowed_share": float(np.mean(speed < SLOWED)),
            "duration_s": float(span), "capture_duration_s": float(capture),
            "slowest_playback": float(np.min(speed)) if speed.size else float("nan"),
            "approach_s": float(final.time[body][0] - final.time[0]),
            "return_s": float(final.time[-1] - final.time[body][-1])}


def _lag(a: np.ndarray, b: np.ndarray, shifts: np.ndarray) -> float:
    """Frames by which ``b`` trails ``a`` (positive: b is late)."""
    a0, b0 = a - a.mean(), b - b.mean()
    best, arg = -np.inf, 0
    n = len(a)
    for s in shifts:
        if abs(s) >= n - 2:
            continue
        x, y = (a0[: n - s], b0[s:]) if s >= 0 else (a0[-s:], b0[: n + s])
        c = float(x @ y) / max(len(x), 1)
        if c > best:
            best, arg = c, s
    return float(arg)


def fidelity_table(report: dict) -> str:
    """The report as a text table."""
    lines = [f"{'joint':18s} {'RMSE':>7s} {'corr':>6s} {'lag':>7s} {'peak v':>7s} {'clamped':>8s}",
             f"{'':18s} {'deg':>7s} {'':>6s} {'s':>7s} {'/limit':>7s} {'':>8s}"]
    for name, j in report["joints"].items():
        lines.append(f"{name:18s} {j['rmse_deg']:7.2f} {j['correlation']:6.3f} "
                     f"{j['lag_s']:7.3f} {j['peak_velocity_share']:7.2f} "
                     f"{'yes' if j['clamped'] else '':>8s}")
    lines.append(f"median correlation (joints not clamped): "
                 f"{report['median_correlation_unclamped']:.3f}")
    lines.append(f"played in {report['duration_s']:.2f} s for {report['capture_duration_s']:.2f} s "
                 f"captured; slowed {100 * report['slowed_share']:.0f} % of the time (slowest "
                 f"{report['slowest_playback']:.2f}x real time); home moves "
                 f"{report['approach_s']:.2f} s + {report['return_s']:.2f} s")
    return "\n".join(lines)

"""The arm's inverse dynamics in Rerun: the arm in the camera frame with its torques as
arrows, the image with the landmarks and the model's reprojection, and the torques and
errors over time. All in columns (``send_columns``), styling once as static.

Entity tree:

=========================  ==============================================================
``/arm/model``             the model's shoulder-elbow-wrist, camera frame [m]
``/arm/landmarks``         the world landmarks placed at the fitted shoulder
``/arm/torque/shoulder``   the shoulder's torque as an arrow at the shoulder
``/arm/torque/elbow``      the elbow's, along its flexion axis, at the elbow
``/image/landmarks``       the image landmarks [px]
``/image/model``           the model reprojected [px]
``/torque/<joint>``        torques [N m] (shoulder x, y, z in the camera frame; elbow)
``/error/3d_mm``, ``/error/reprojection_px``
=========================  ==============================================================
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .rerun_log import viewer_executable

ARROW_M_PER_NM = 0.02   # an arrow 2 cm long per N m
MODEL_COLOUR, LANDMARK_COLOUR = (80, 200, 255), (255, 190, 60)
TORQUE_COLOURS = {"shoulder": (240, 80, 80), "elbow": (120, 230, 120)}


def log_dynamics(fit, markers, *, camera=None, path=None, spawn=False) -> Path | None:
    """Log ``fit`` (:class:`~mocaptk.dynamics.arm.ArmDynamics`) of ``markers`` to an .rrd
    at ``path`` (written to a temporary name, renamed when complete) and/or a viewer.
    Only styling is static (static data would hide the frames' own)."""
    import rerun as rr
    import rerun.blueprint as rrb

    from ..dynamics.arm import arm_landmarks
    from ..dynamics.model import arm_model, positions, shoulder_rotations

    path = Path(path) if path else None
    tmp = path.with_name(path.name + ".part") if path else None
    rec = rr.RecordingStream("mocaptk", recording_id="mocaptk-dynamics")
    rec.set_log_time_enabled(False)
    if tmp:
        rec.save(str(tmp))
    elif spawn:
        rr.spawn(recording=rec, executable_path=viewer_executable())
    try:
        T = len(fit.time)
        frames = np.arange(T)
        idx = [rr.TimeColumn("frame", sequence=frames), rr.TimeColumn("time", duration=fit.time)]
        model, data = arm_model(fit.body)
        rel = positions(model, data, fit.q)
        origin = fit.shoulder if fit.shoulder is not None else np.zeros((T, 3))
        pts = np.concatenate([origin[:, None], origin[:, None] + rel], axis=1)  # (T, 3, 3)
        rec.log("/arm", rr.ViewCoordinates.RDF, static=True)  # the camera's axes
        rec.log("/arm/model", rr.LineStrips3D.from_fields(colors=[MODEL_COLOUR],
                                                          radii=[0.01]), static=True)
        rec.send_columns("/arm/model", indexes=idx,
                         columns=rr.LineStrips3D.columns(strips=pts).partition(np.ones(T, int)))
        first = int(np.argmin(np.abs(markers.time - fit.time[0])))
        lm = arm_landmarks(markers, fit.side)[first:first + T]
        placed = origin[:, None] + (lm - lm[:, :1])
        seen = np.isfinite(placed).all((1, 2))
        rec.log("/arm/landmarks", rr.Points3D.from_fields(colors=[LANDMARK_COLOUR],
                                                          radii=[0.012]), static=True)
        rec.send_columns("/arm/landmarks", indexes=_rows(rr, fit.time, seen),
                         columns=rr.Points3D.columns(positions=placed[seen].reshape(-1, 3))
                         .partition(np.full(int(seen.sum()), 3)))
        R = shoulder_rotations(fit.q)
        arrows = {"shoulder": (pts[:, 0], fit.torque[:, :3]),
                  "elbow": (pts[:, 1], R[:, :, 2] * fit.torque[:, 3:4])}
        for name, (at, vec) in arrows.items():
            rec.log(f"/arm/torque/{name}", rr.Arrows3D.from_fields(
                colors=[TORQUE_COLOURS[name]]),
                    static=True)
            rec.send_columns(f"/arm/torque/{name}", indexes=idx, columns=rr.Arrows3D.columns(
                origins=at, vectors=vec * ARROW_M_PER_NM).partition(np.ones(T, int)))
        has_image = camera is not None and fit.error_px is not None
        if has_image:
            from ..dynamics.arm import image_landmarks

            uv = image_landmarks(markers, fit.side, camera)[first:first + T]
            ok = np.isfinite(uv).all((1, 2))
            rec.log("/image/landmarks", rr.Points2D.from_fields(colors=[LANDMARK_COLOUR],
                                                                radii=[4.0]), static=True)
            rec.send_columns("/image/landmarks", indexes=_rows(rr, fit.time, ok),
                             columns=rr.Points2D.columns(positions=uv[ok].reshape(-1, 2))
                             .partition(np.full(int(ok.sum()), 3)))
            proj = camera.project(pts)
            rec.log("/image/model", rr.LineStrips2D.from_fields(colors=[MODEL_COLOUR],
                                                                radii=[2.0]), static=True)
            rec.send_columns("/image/model", indexes=idx, columns=rr.LineStrips2D.columns(
                strips=proj).partition(np.ones(T, int)))
        series = {"shoulder_x": fit.torque[:, 0], "shoulder_y": fit.torque[:, 1],
                  "shoulder_z": fit.torque[:, 2], "elbow": fit.torque[:, 3]}
        for name, values in series.items():
            rec.log(f"/torque/{name}", rr.SeriesLines(names=[name]), static=True)
            rec.send_columns(f"/torque/{name}", indexes=idx,
                             columns=rr.Scalars.columns(scalars=values))
        errors = {"3d_mm": 1e3 * fit.error_3d}
        if fit.error_px is not None:
            errors["reprojection_px"] = fit.error_px
        for name, values in errors.items():
            ok = np.isfinite(values)
            rec.log(f"/error/{name}", rr.SeriesLines(names=[name]), static=True)
            rec.send_columns(f"/error/{name}", indexes=_rows(rr, fit.time, ok),
                             columns=rr.Scalars.columns(scalars=values[ok]))
        views = [rrb.Spatial3DView(origin="/arm", name="arm (camera frame)")]
        if has_image:
            views.append(rrb.Spatial2DView(origin="/image", name="image", visual_bounds=
                                           rrb.VisualBounds2D(x_range=[0, camera.width],
                                                              y_range=[0, camera.height])))
        plots = [rrb.TimeSeriesView(origin="/torque", name="torques [N m]"),
                 rrb.TimeSeriesView(origin="/error", name="errors")]
        rec.send_blueprint(rrb.Blueprint(rrb.Vertical(rrb.Horizontal(*views),
                                                      rrb.Horizontal(*plots)),
                                         rrb.TimePanel(timeline="frame",
                                                       fps=float(1.0 / np.median(
                                                           np.diff(fit.time))))),
                           make_active=True, make_default=True)
        rec.flush()
        rec.disconnect()
    except BaseException:
        rec.disconnect()
        if tmp and tmp.exists():
            tmp.unlink()
        raise
    if tmp:
        os.replace(tmp, path)
        if spawn:
            import subprocess
            import sys

            subprocess.Popen([sys.executable, "-m", "rerun", str(path)])
    return path


def _rows(rr, time: np.ndarray, keep: np.ndarray) -> list:
    """``frame`` and ``time`` columns of the frames ``keep``."""
    frames = np.flatnonzero(keep)
    return [rr.TimeColumn("frame", sequence=frames), rr.TimeColumn("time", duration=time[frames])]

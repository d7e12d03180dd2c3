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

from pathlib import Path

import numpy as np

from .rerun_log import Recording

ARROW_M_PER_NM = 0.02   # an arrow 2 cm long per N m
MODEL_COLOUR, LANDMARK_COLOUR = (80, 200, 255), (255, 190, 60)
TORQUE_COLOURS = {"shoulder": (240, 80, 80), "elbow": (120, 230, 120)}


def log_dynamics(fit, markers, *, camera=None, path=None, spawn=False) -> Path | None:
    """Log ``fit`` (:class:`~mocaptk.dynamics.arm.ArmDynamics`) of ``markers`` to an .rrd
    at ``path`` (written to a temporary name, renamed when complete) and/or a viewer.
    Only styling is static (static data would hide the frames' own)."""
    import rerun as rr
    import rerun.blueprint as rrb

    from ..dynamics.arm import arm_landmarks, image_landmarks
    from ..dynamics.model import arm_model, positions, shoulder_rotations

    with Recording(path, spawn=spawn, recording_id="mocaptk-dynamics") as recording:
        rec = recording.rec
        T = len(fit.time)
        every = np.ones(T, bool)
        idx = _rows(rr, fit.time, every)
        model, data = arm_model(fit.body)
        rel = positions(model, data, fit.q)
        origin = fit.shoulder if fit.shoulder is not None else np.zeros((T, 3))
        pts = np.concatenate([origin[:, None], origin[:, None] + rel], axis=1)  # (T, 3, 3)
        rec.log("/arm", rr.ViewCoordinates.RDF, static=True)  # the camera's axes
        first = int(np.argmin(np.abs(markers.time - fit.time[0])))
        lm = arm_landmarks(markers, fit.side)[first:first + T]
        _frames(rec, rr, "/arm/model", rr.LineStrips3D, "strips", pts, every, fit.time,
                colors=[MODEL_COLOUR], radii=[0.01])
        _frames(rec, rr, "/arm/landmarks", rr.Points3D, "positions",
                origin[:, None] + (lm - lm[:, :1]), None, fit.time,
                colors=[LANDMARK_COLOUR], radii=[0.012])
        R = shoulder_rotations(fit.q)
        arrows = {"shoulder": (pts[:, 0], fit.torque[:, :3]),
                  "elbow": (pts[:, 1], R[:, :, 2] * fit.torque[:, 3:4])}
        for name, (at, vec) in arrows.items():
            rec.log(f"/arm/torque/{name}", rr.Arrows3D.from_fields(
                colors=[TORQUE_COLOURS[name]]), static=True)
            rec.send_columns(f"/arm/torque/{name}", indexes=idx, columns=rr.Arrows3D.columns(
                origins=at, vectors=vec * ARROW_M_PER_NM).partition(np.ones(T, int)))
        has_image = camera is not None and fit.error_px is not None
        if has_image:
            uv = image_landmarks(markers, fit.side, camera)[first:first + T]
            _frames(rec, rr, "/image/landmarks", rr.Points2D, "positions", uv, None,
                    fit.time, colors=[LANDMARK_COLOUR], radii=[4.0])
            _frames(rec, rr, "/image/model", rr.LineStrips2D, "strips", camera.project(pts),
                    every, fit.time, colors=[MODEL_COLOUR], radii=[2.0])
        series = {"/torque/shoulder_x": fit.torque[:, 0], "/torque/shoulder_y": fit.torque[:, 1],
                  "/torque/shoulder_z": fit.torque[:, 2], "/torque/elbow": fit.torque[:, 3],
                  "/error/3d_mm": 1e3 * fit.error_3d}
        if fit.error_px is not None:
            series["/error/reprojection_px"] = fit.error_px
        for entity, values in series.items():
            ok = np.isfinite(values)
            rec.log(entity, rr.SeriesLines(names=[entity.rsplit("/", 1)[1]]), static=True)
            rec.send_columns(entity, indexes=_rows(rr, fit.time, ok),
                             columns=rr.Scalars.columns(scalars=values[ok]))
        views = [rrb.Spatial3DView(origin="/arm", name="arm (camera frame)")]
        if has_image:
            views.append(rrb.Spatial2DView(origin="/image", name="image", visual_bounds=
                                           rrb.VisualBounds2D(x_range=[0, camera.width],
                                                              y_range=[0, camera.height])))
        plots = [rrb.TimeSeriesView(origin="/torque", name="torques [N m]"),
                 rrb.TimeSeriesView(origin="/error", name="errors")]
        recording.layout = rrb.Blueprint(
            rrb.Vertical(rrb.Horizontal(*views), rrb.Horizontal(*plots)),
            rrb.TimePanel(timeline="frame", fps=float(1.0 / np.median(np.diff(fit.time)))))
    return recording.path


def _frames(rec, rr, entity, archetype, field, points, keep, time, **style):
    """``points`` (T, K, d) as one ``archetype`` row a frame: K points, or one strip of K
    (``field`` ``"strips"``), for the frames ``keep`` (None: those whose points are all
    finite); the ``style`` logged once as static."""
    if keep is None:
        keep = np.isfinite(points).all(axis=(1, 2))
    rec.log(entity, archetype.from_fields(**style), static=True)
    n = int(keep.sum())
    if field == "strips":
        columns = archetype.columns(strips=points[keep]).partition(np.ones(n, int))
    else:
        flat = points[keep].reshape(-1, points.shape[2])
        columns = archetype.columns(**{field: flat}).partition(np.full(n, points.shape[1]))
    rec.send_columns(entity, indexes=_rows(rr, time, keep), columns=columns)


def _rows(rr, time: np.ndarray, keep: np.ndarray) -> list:
    """``frame`` and ``time`` columns of the frames ``keep``."""
    frames = np.flatnonzero(keep)
    return [rr.TimeColumn("frame", sequence=frames), rr.TimeColumn("time", duration=time[frames])]

"""Every Rerun call of mocaptk lives here; the rest of the library knows nothing of Rerun.

Entity tree (stable; tests and the default blueprint rely on it):

=============================  ==============================================================
``/markers/raw``               measured samples only (missing ones left out frame by frame)
``/markers/rebuilt``           filled samples only, coloured by the method that filled them
``/skeleton``                  every marker of the cleaned set, with the marker set's edges
``/joints/<stage>/<joint>``    joint angles [rad] of a stage: ``ik``, ``smoothed``,
                               ``scaled``, ``filtered``, ``retimed``
``/joints/limits/<joint>``     the joint's lower and upper limit (two series)
``/robot``                     the robot's link origins from forward kinematics (Pinocchio),
                               drawn with its parent-child links as a skeleton
``/report``                    the fidelity and gap reports (text)
=============================  ==============================================================

Timelines: ``frame`` (capture frame index) and ``time`` (capture seconds) for everything
on the capture clock; the retimed trajectory and the robot carry ``robot_time`` (the
robot's own clock) and, where they play a capture instant, ``time`` too. Bulk data goes
in with ``send_columns``; styling is logged once as static; log time is disabled, so two
runs on the same input give the same recording.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..markers import Markers
from ..trajectory import JointTrajectory

STAGES = ("ik", "smoothed", "scaled", "filtered", "retimed")
STAGE_COLOURS = {"ik": (150, 150, 150), "smoothed": (90, 160, 230), "scaled": (80, 200, 120),
                 "filtered": (240, 160, 40), "retimed": (220, 60, 60),
                 "streamed": (255, 255, 255)}
METHOD_COLOURS = {1: (255, 210, 0), 2: (0, 200, 255), 3: (255, 90, 200), 4: (160, 110, 255),
                  5: (120, 255, 120), 6: (255, 130, 40), 7: (255, 255, 255)}
RAW_COLOUR = (200, 200, 200)
ROBOT_RATE = 30.0  # [Hz] robot poses per second of capture (the viewer needs no more)


class Recording:
    """A Rerun recording of one mocaptk run, saved to ``path`` (an .rrd) and/or shown in
    a spawned viewer. Use as a context manager; the file is written to a temporary name
    and renamed on a clean exit."""

    def __init__(self, path: str | Path | None = None, *, spawn: bool = False,
                 recording_id: str = "mocaptk"):
        import rerun as rr

        self.rr = rr
        self.path = Path(path) if path else None
        self.tmp = self.path.with_name(self.path.name + ".part") if self.path else None
        self.rec = rr.RecordingStream("mocaptk", recording_id=recording_id)
        self.rec.set_log_time_enabled(False)
        if self.tmp:
            self.rec.save(str(self.tmp))
        elif spawn:
            self.rec.spawn()
        self.spawn = spawn
        self.rate = None
        self.t0 = None  # capture time of frame 0
        self.joints: list[str] = []
        self.stages: list[str] = []
        self.has_robot = False
        self.rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)

    # ------------------------------------------------------------ markers
    def _capture_index(self, time: np.ndarray, rate: float | None = None, *, extra=()):
        """``frame`` and ``time`` columns for capture instants (plus ``extra`` columns)."""
        rr = self.rr
        rate = rate or self.rate or 1.0 / float(np.median(np.diff(time)))
        t0 = self.t0 if self.t0 is not None else time[0]
        frames = np.rint((time - t0) * rate).astype(np.int64)
        return [rr.TimeColumn("frame", sequence=frames), rr.TimeColumn("time", duration=time),
                *extra]

    def markers(self, raw: Markers, rebuilt: Markers | None = None, markerset=None) -> None:
        """Raw (measured only), rebuilt (filled only, by method) and the skeleton."""
        rr = self.rr
        self.rate, self.t0 = raw.rate, float(raw.time[0])
        idx = self._capture_index(raw.time, raw.rate)
        names = list(raw.labels)
        edges = _edges(markerset, names)
        ctx = rr.AnnotationContext([rr.ClassDescription(
            info=rr.AnnotationInfo(id=0, label="marker"),
            keypoint_annotations=[rr.AnnotationInfo(id=i, label=s) for i, s in enumerate(names)],
            keypoint_connections=edges)])
        self.rec.log("/skeleton", ctx, static=True)
        self.rec.log("/markers", ctx, static=True)
        self._points("/markers/raw", raw.positions, ~raw.missing, idx)
        self.rec.log("/markers/raw", rr.Points3D.from_fields(colors=[RAW_COLOUR], radii=[0.008],
                                                             show_labels=False), static=True)
        self.rec.log("/skeleton", rr.Points3D.from_fields(show_labels=False), static=True)
        full = rebuilt if rebuilt is not None else raw
        if rebuilt is not None and rebuilt.filled_by is not None:
            code = rebuilt.filled_by
            filled = code > 0
            colours = np.zeros(code.shape + (3,), dtype=np.uint8)
            for k, c in METHOD_COLOURS.items():
                colours[code == k] = c
            self._points("/markers/rebuilt", rebuilt.positions, filled, idx, colours=colours,
                         radii=0.012)
        self._points("/skeleton", full.positions, ~full.missing, idx, class_ids=True)

    def _points(self, entity, pos, keep, idx, *, colours=None, radii=None, class_ids=False):
        rr = self.rr
        lengths = keep.sum(axis=1)
        flat = pos[keep]
        kwargs = {"positions": flat.astype(np.float32)}
        ids = np.nonzero(keep)[1]
        kwargs["keypoint_ids"] = ids.astype(np.uint16)
        if class_ids:
            kwargs["class_ids"] = np.zeros(len(ids), dtype=np.uint16)
        if colours is not None:
            kwargs["colors"] = colours[keep]
        if radii is not None:
            kwargs["radii"] = np.full(len(ids), radii, dtype=np.float32)
        cols = rr.Points3D.columns(**kwargs).partition(lengths)
        self.rec.send_columns(entity, indexes=idx, columns=cols)

    # ------------------------------------------------------------ joints
    def joints_stage(self, traj: JointTrajectory, stage: str) -> None:
        """One stage's joint angles on the capture clock (``retimed``: on the robot's)."""
        rr = self.rr
        if stage not in self.stages:
            self.stages.append(stage)
        for j in traj.joint_names:
            if j not in self.joints:
                self.joints.append(j)
        if stage == "retimed":
            self._retimed(traj)
            return
        if self.rate is None:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(traj.time))), float(traj.time[0])
        idx = self._capture_index(traj.time)
        for j, name in enumerate(traj.joint_names):
            ent = f"/joints/{stage}/{name}"
            self.rec.log(ent, rr.SeriesLines(colors=[STAGE_COLOURS.get(stage, (255, 255, 255))],
                                             names=[stage], widths=[1.5]), static=True)
            self.rec.send_columns(ent, indexes=idx,
                                  columns=rr.Scalars.columns(scalars=traj.positions[:, j]))

    def _retimed(self, traj: JointTrajectory) -> None:
        rr = self.rr
        src = traj.source_time if traj.source_time is not None else traj.time
        body = np.isfinite(src)
        t = traj.time
        if self.rate is None and body.sum() > 1:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(src[body]))), float(src[body][0])
        for j, name in enumerate(traj.joint_names):
            ent = f"/joints/retimed/{name}"
            self.rec.log(ent, rr.SeriesLines(colors=[STAGE_COLOURS["retimed"]], names=["retimed"],
                                             widths=[1.5]), static=True)
            q = traj.positions[:, j]
            self.rec.send_columns(ent, indexes=[rr.TimeColumn("robot_time", duration=t[~body])],
                                  columns=rr.Scalars.columns(scalars=q[~body]))
            if body.any():
                idx = self._capture_index(src[body], extra=[
                    rr.TimeColumn("robot_time", duration=t[body])])
                self.rec.send_columns(ent, indexes=idx,
                                      columns=rr.Scalars.columns(scalars=q[body]))

    def limits(self, limits, names, time: np.ndarray) -> None:
        """Lower and upper limit lines of each joint over the capture span."""
        rr = self.rr
        lim = limits.select(names)
        span = np.array([time[0], time[-1]])
        for j, name in enumerate(names):
            ent = f"/joints/limits/{name}"
            self.rec.log(ent, rr.SeriesLines(colors=[(255, 60, 60), (255, 60, 60)],
                                             names=["lower", "upper"], widths=[1.0, 1.0]),
                         static=True)
            vals = np.array([[lim.lower[j], lim.upper[j]]] * 2)
            self.rec.send_columns(ent, indexes=self._capture_index(span),
                                  columns=rr.Scalars.columns(scalars=vals.ravel()).partition(
                                      [2, 2]))

    # ------------------------------------------------------------ robot
    def robot(self, robot, traj: JointTrajectory) -> None:
        """The robot animated: link origins by Pinocchio FK, ROBOT_RATE poses per second of
        capture. A re-timed trajectory is sampled at capture instants (through its
        ``source_time``) and logged on both ``time`` and ``robot_time``."""
        import pinocchio as pin

        rr = self.rr
        m = robot.pin_model
        d = m.createData()
        src = traj.source_time
        body = np.isfinite(src) if src is not None else np.ones(traj.n_frames, bool)
        if src is not None and body.sum() > 1:
            s_b, t_b = src[body], traj.time[body]
            capture = np.arange(s_b[0], s_b[-1], 1.0 / ROBOT_RATE)
            played = np.interp(capture, s_b, t_b)
        else:
            capture = np.arange(traj.time[0], traj.time[-1], 1.0 / ROBOT_RATE)
            played = None
        joints = [(j, m.joints[m.getJointId(n)].idx_q) for j, n in enumerate(traj.joint_names)
                  if m.existJointName(n)]
        when = played if played is not None else capture
        Q = np.stack([np.interp(when, traj.time, traj.positions[:, j]) for j, _ in joints], 1)
        pose = np.isfinite(Q).all(axis=1)  # frames without angles show no robot
        Q, when, capture = Q[pose], when[pose], capture[pose]
        if played is not None:
            played = played[pose]
        q = np.tile(pin.neutral(m), (len(when), 1))
        q[:, [i for _, i in joints]] = Q
        n = m.njoints
        pts = np.empty((len(when), n, 3))
        for k in range(len(when)):  # Pinocchio's FK is per configuration
            pin.forwardKinematics(m, d, q[k])
            pts[k] = [M.translation for M in d.oMi]
        names = [m.names[i] for i in range(n)]
        edges = [(int(m.parents[i]), i) for i in range(1, n)]
        self.rec.log("/robot", rr.AnnotationContext([rr.ClassDescription(
            info=rr.AnnotationInfo(id=0, label=robot.name),
            keypoint_annotations=[rr.AnnotationInfo(id=i, label=s) for i, s in enumerate(names)],
            keypoint_connections=edges)]), static=True)
        if self.rate is None:
            self.rate, self.t0 = ROBOT_RATE, float(capture[0])
        idx = self._capture_index(capture, extra=[rr.TimeColumn("robot_time", duration=played)]
                                  if played is not None else ())
        cols = rr.Points3D.columns(positions=pts.reshape(-1, 3).astype(np.float32),
                                   keypoint_ids=np.tile(np.arange(n, dtype=np.uint16), len(when)),
                                   class_ids=np.zeros(len(when) * n, dtype=np.uint16)
                                   ).partition(np.full(len(when), n))
        self.rec.send_columns("/robot", indexes=idx, columns=cols)
        self.rec.log("/robot", rr.Points3D.from_fields(radii=[0.01], show_labels=False),
                     static=True)
        self.has_robot = True

    # ------------------------------------------------------------ reports, layout
    def report(self, title: str, text: str) -> None:
        """A text report under ``/report/<title>``."""
        self.rec.log(f"/report/{title}", self.rr.TextDocument(text), static=True)

    def blueprint(self):
        """Markers, skeleton and robot side by side; per-joint time series of every
        stage with the limits; the time panel on ``frame`` at the capture rate."""
        import rerun.blueprint as rrb

        spatial = [rrb.Spatial3DView(origin="/", contents=["/markers/**", "/skeleton/**"],
                                     name="markers")]
        if self.has_robot:
            spatial.append(rrb.Spatial3DView(origin="/robot", name="robot"))
        series = [rrb.TimeSeriesView(origin="/joints", name=j,
                                     contents=[f"/joints/{s}/{j}" for s in self.stages]
                                     + [f"/joints/limits/{j}"],
                                     plot_legend=rrb.PlotLegend(visible=False))
                  for j in self.joints]
        top = rrb.Horizontal(*spatial) if len(spatial) > 1 else spatial[0]
        body = rrb.Vertical(top, rrb.Grid(*series)) if series else top
        return rrb.Blueprint(body, rrb.TimePanel(timeline="frame", fps=self.rate or 30.0),
                             collapse_panels=False)

    def close(self) -> Path | None:
        """Send the blueprint, write the footer and move the file into place."""
        self.rec.send_blueprint(self.blueprint(), make_active=True, make_default=True)
        self.rec.flush()
        self.rec.disconnect()
        if self.tmp:
            os.replace(self.tmp, self.path)
            if self.spawn:
                import subprocess
                import sys

                subprocess.Popen([sys.executable, "-m", "rerun", str(self.path)])
        return self.path

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            self.close()
        else:
            self.rec.disconnect()
            if self.tmp and self.tmp.exists():
                self.tmp.unlink()
        return False


def _edges(markerset, names) -> list[tuple[int, int]]:
    """Skeleton edges of a marker set as index pairs into ``names``."""
    if markerset is None:
        return []
    column = {s.upper(): i for i, s in enumerate(names)}
    out = []
    for a, b in getattr(markerset, "edges", ()):
        if a.upper() in column and b.upper() in column:
            out.append((column[a.upper()], column[b.upper()]))
    return out

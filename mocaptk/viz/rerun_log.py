"""Every Rerun call of mocaptk lives here; the rest of the library knows nothing of Rerun.

Entity tree (stable; tests and the default blueprint rely on it):

=============================  ==============================================================
``/markers/raw``               measured samples only (missing ones left out frame by frame)
``/markers/rebuilt``           filled samples only, coloured by the method that filled them
``/skeleton``                  every marker of the cleaned set, with the marker set's edges
``/joints/<stage>/<joint>``    joint angles [rad] of a stage: ``ik``, ``smoothed``,
                               ``scaled``, ``saturated``, ``filtered``, ``retimed``
                               (those that ran)
``/joints/limits/<joint>``     the joint's lower and upper limit (two series)
``/robot/<joint>/<child>/...`` the robot as a tree of link frames: each joint entity holds
                               its transform from the parent joint (model placement times
                               the joint's motion), a point, and a segment to each child;
                               the viewer composes them into the forward kinematics
``/report``                    the fidelity and gap reports (text)
=============================  ==============================================================

Timelines: ``frame`` (capture frame index) and ``time`` (capture seconds) for everything
on the capture clock; the retimed trajectory and the robot carry ``robot_time`` (the
robot's own clock) and, where they play a capture instant, ``time`` too. Bulk data goes
in as Arrow record batches (``send_record_batch``: one batch holds every entity of a stage,
one chunk per entity, the same chunks ``send_columns`` makes at a fraction of its
per-call cost); styling is logged once as static; log time is disabled, so two runs on
the same input give the same recording.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..markers import Markers
from ..trajectory import JointTrajectory

STAGES = ("ik", "smoothed", "scaled", "saturated", "filtered", "retimed")
STAGE_COLOURS = {"ik": (150, 150, 150), "smoothed": (90, 160, 230), "scaled": (80, 200, 120),
                 "saturated": (170, 110, 230), "filtered": (240, 160, 40),
                 "retimed": (220, 60, 60),
                 "streamed": (255, 255, 255)}
METHOD_COLOURS = {1: (255, 210, 0), 2: (0, 200, 255), 3: (255, 90, 200), 4: (160, 110, 255),
                  5: (120, 255, 120), 6: (255, 130, 40), 7: (255, 255, 255)}
RAW_COLOUR = (200, 200, 200)
ROBOT_JOINT_COLOUR = (230, 230, 230)
ROBOT_LINK_COLOUR = (255, 160, 40)
ROBOT_RATE = 30.0  # [Hz] robot poses per second of capture (the viewer needs no more)


def viewer_executable() -> str:
    """The Rerun viewer: on PATH, or beside this Python (a venv not activated)."""
    import shutil
    import sys

    from ..errors import MocaptkError

    found = shutil.which("rerun") or shutil.which("rerun", path=str(Path(sys.executable).parent))
    if not found:
        raise MocaptkError("the Rerun viewer ('rerun', from the rerun-sdk package) is not on "
                           "PATH nor beside this Python; install rerun-sdk, or save the "
                           "recording with --rrd FILE and open it with 'rerun FILE'")
    return found


def _vectors(v: np.ndarray):
    """(n, k) floats as Rerun's Arrow layout of k-vectors (fixed-size lists of float32)."""
    import pyarrow as pa

    return pa.FixedSizeListArray.from_arrays(
        pa.array(np.ascontiguousarray(v, dtype=np.float32).ravel()),
        type=pa.list_(pa.field("item", pa.float32(), nullable=False), v.shape[1]))


class ClosesOnExit:
    """A context manager that calls ``close()`` on a clean exit and ``abort()`` on an
    error (nothing half-written is kept)."""

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            self.close()
        else:
            self.abort()
        return False


class Recording(ClosesOnExit):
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
            rr.spawn(recording=self.rec, executable_path=viewer_executable())
        self.spawn = spawn
        self.rate = None
        self.t0 = None  # capture time of frame 0
        self.joints: list[str] = []
        self.stages: list[str] = []
        self.has_robot = False
        self.has_markers = False
        # the time panel's timeline and rate (a trajectory alone plays on the robot's)
        self.panel: tuple[str, float | None] = ("frame", None)
        self._links = None  # the robot's link tree, once logged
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
        self.has_markers = True
        idx = self._capture_index(raw.time, raw.rate)
        names = list(raw.labels)
        edges = _edges(markerset, names)
        ctx = rr.AnnotationContext([rr.ClassDescription(
            info=rr.AnnotationInfo(id=0, label="marker"),
            keypoint_annotations=[rr.AnnotationInfo(id=i, label=s) for i, s in enumerate(names)],
            keypoint_connections=edges)])
        self.rec.log("/skeleton", ctx, static=True)
        self.rec.log("/markers", ctx, static=True)
        raw_keep = ~raw.missing
        self.rec.log("/markers/raw", rr.Points3D.from_fields(colors=[RAW_COLOUR], radii=[0.008],
                                                             show_labels=False), static=True)
        self.rec.log("/skeleton", rr.Points3D.from_fields(show_labels=False), static=True)
        points = {"/markers/raw": {"pos": raw.positions, "keep": raw_keep}}
        full, full_keep = raw, raw_keep
        code = rebuilt.filled_by if rebuilt is not None else None
        changed = rebuilt is not None and rebuilt is not raw and (
            (code is not None and bool((code > 0).any()))
            or not np.array_equal(rebuilt.positions, raw.positions, equal_nan=True))
        if changed:  # else the skeleton shares the raw columns
            full, full_keep = rebuilt, ~rebuilt.missing
            if code is not None and (code > 0).any():
                colours = np.zeros(code.shape, dtype=np.uint32)
                for k, (r, g, b) in METHOD_COLOURS.items():
                    colours[code == k] = (r << 24) | (g << 16) | (b << 8) | 0xFF
                points["/markers/rebuilt"] = {"pos": rebuilt.positions, "keep": code > 0,
                                                  "colors": colours, "radii": 0.012}
        points["/skeleton"] = {"pos": full.positions, "keep": full_keep, "class_ids": True}
        self._points(idx, points)

    def _points(self, idx, points: dict) -> None:
        """Points3D rows, one per frame, of several entities in one Arrow batch. Per
        entity: ``pos`` (T, M, 3), ``keep`` (T, M) the samples to show (their marker index
        is the keypoint id), optional ``colors`` (T, M) packed RGBA, ``radii``, ``class_ids``."""
        import pyarrow as pa

        rr = self.rr
        descr = {b.component_descriptor().component.split(":")[1]: b.component_descriptor()
                 for b in rr.Points3D(np.zeros((1, 3)), colors=[0], radii=[0], class_ids=[0],
                                      keypoint_ids=[0]).as_component_batches()}
        fields, arrays = _index_columns(idx)
        done = {}  # identical positions and masks are sent once, shared between entities
        for ent, p in points.items():
            pos, keep = p["pos"], p["keep"]
            key = (id(pos), id(keep))
            if key not in done:
                if keep.all():
                    flat = pos.reshape(-1, 3)
                    ids = np.tile(np.arange(pos.shape[1], dtype=np.uint16), pos.shape[0])
                else:
                    flat, ids = pos[keep], np.nonzero(keep)[1].astype(np.uint16)
                offsets = np.zeros(len(keep) + 1, dtype=np.int32)
                np.cumsum(keep.sum(axis=1), out=offsets[1:])
                offsets = pa.array(offsets)
                done[key] = offsets, {"positions": _vectors(flat), "keypoint_ids": pa.array(ids)}
            offsets, cols = done[key]
            cols = dict(cols)
            n = len(cols["keypoint_ids"])
            if "colors" in p:
                cols["colors"] = pa.array(p["colors"][keep])
            if "radii" in p:
                cols["radii"] = pa.array(np.full(n, p["radii"], dtype=np.float32))
            if p.get("class_ids"):
                cols["class_ids"] = pa.array(np.zeros(n, dtype=np.uint16))
            for name, values in cols.items():
                column = pa.ListArray.from_arrays(offsets, values)
                fields.append(_data_field(ent, descr[name], column.type))
                arrays.append(column)
        self._send(fields, arrays)

    # ------------------------------------------------------------ joints
    def joints_stage(self, traj: JointTrajectory, stage: str) -> None:
        """One stage's joint angles on the capture clock (``retimed``: on the robot's).
        Every joint of the stage goes in one Arrow batch (one entity per joint). Calling it
        again with later samples of the same stage appends them (a stream)."""
        ents = [f"/joints/{stage}/{name}" for name in traj.joint_names]
        if stage not in self.stages:
            self.stages.append(stage)
            colour = STAGE_COLOURS.get(stage, (255, 255, 255))
            self._static(ents, self.rr.SeriesLines(colors=[colour], names=[stage],
                                                   widths=[1.5]))
        for j in traj.joint_names:
            if j not in self.joints:
                self.joints.append(j)
        if stage == "retimed":
            self._retimed(traj, ents)
            return
        if self.rate is None:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(traj.time))), float(traj.time[0])
        self._scalars(self._capture_index(traj.time), ents, traj.positions)

    def _retimed(self, traj: JointTrajectory, ents: list[str]) -> None:
        rr = self.rr
        src = traj.source_time if traj.source_time is not None else traj.time
        body = np.isfinite(src)
        t = traj.time
        if self.rate is None and body.sum() > 1:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(src[body]))), float(src[body][0])
        if (~body).any():  # home moves: on the robot's clock only
            self._scalars([rr.TimeColumn("robot_time", duration=t[~body])], ents,
                          traj.positions[~body])
        if body.any():
            idx = self._capture_index(src[body], extra=[
                rr.TimeColumn("robot_time", duration=t[body])])
            self._scalars(idx, ents, traj.positions[body])

    def limits(self, limits, names, time: np.ndarray) -> None:
        """Lower and upper limit lines of each joint over the capture span."""
        rr = self.rr
        lim = limits.select(names)
        ents = [f"/joints/limits/{name}" for name in names]
        self._static(ents, rr.SeriesLines(colors=[(255, 60, 60), (255, 60, 60)],
                                          names=["lower", "upper"], widths=[1.0, 1.0]))
        pairs = np.stack([lim.lower, lim.upper], axis=-1)  # (J, 2), the same at both ends
        values = np.stack([pairs, pairs])  # (2 rows, J, 2)
        self._scalars(self._capture_index(np.array([time[0], time[-1]])), ents, values)

    # ------------------------------------------------------------ Arrow batches
    def _scalars(self, idx, ents: list[str], values: np.ndarray) -> None:
        """``values[:, j]`` (one scalar per row, or a row of several series) as the
        ``Scalars`` of ``ents[j]``: one Arrow batch for all the entities."""
        import pyarrow as pa

        descr = self.rr.Scalars(np.zeros(1)).as_component_batches()[0].component_descriptor()
        fields, arrays = _index_columns(idx)
        n = values.shape[0]
        for j, ent in enumerate(ents):
            v = np.ascontiguousarray(values[:, j], dtype=np.float64)
            if v.ndim == 2:  # several series per row
                v = pa.ListArray.from_arrays(np.arange(0, v.size + 1, v.shape[1], dtype=np.int32),
                                             v.ravel())
            else:
                v = pa.array(v)
            fields.append(_data_field(ent, descr, v.type))
            arrays.append(v)
        if n:
            self._send(fields, arrays)

    def _send(self, fields: list, arrays: list, *, static: bool = False) -> None:
        """One Arrow batch of columns (``fields``, ``arrays``): Rerun makes a chunk per
        entity; ``static`` for a batch without index columns."""
        import pyarrow as pa

        batch = pa.RecordBatch.from_arrays(arrays, schema=pa.schema(fields))
        if static:
            self.rec.send_record_batch(batch, index=None)
        else:
            self.rec.send_record_batch(batch)

    def _static(self, ents: list[str], archetype) -> None:
        """The same static ``archetype`` (styling) on every entity of ``ents``, in one batch."""
        self._static_each({ent: [archetype] for ent in ents})

    def _static_each(self, items: dict) -> None:
        """Static archetypes, ``{entity: [archetype, ...]}``, in one batch."""
        import pyarrow as pa

        fields, arrays = [], []
        for ent, archetypes in items.items():
            for archetype in archetypes:
                for batch in archetype.as_component_batches():
                    values = batch.as_arrow_array()
                    one_row = pa.ListArray.from_arrays(pa.array([0, len(values)], pa.int32()),
                                                       values)
                    fields.append(_data_field(ent, batch.component_descriptor(), one_row.type))
                    arrays.append(one_row)
        if arrays:
            self._send(fields, arrays, static=True)


    # ------------------------------------------------------------ robot
    def robot(self, robot, traj: JointTrajectory) -> None:
        """The robot animated as a tree of link frames, ``/robot/<joint>/<child joint>/...``:
        each joint entity carries its transform from the parent (the model's placement times
        the joint's motion at the commanded angle), so the viewer composes the forward
        kinematics; a point at each joint and a segment to each child draw the links.
        ROBOT_RATE poses per second of capture. A re-timed trajectory is sampled at capture
        instants (through its ``source_time``) and logged on both ``time`` and
        ``robot_time``. Calling it again with a later part of a trajectory appends its
        poses (a stream); the links are drawn once."""
        rr = self.rr
        src = traj.source_time
        body = np.isfinite(src) if src is not None else np.ones(traj.n_frames, bool)
        if src is not None and body.sum() > 1:
            s_b, t_b = src[body], traj.time[body]
            capture = np.arange(s_b[0], s_b[-1], 1.0 / ROBOT_RATE)
            played = np.interp(capture, s_b, t_b)
        else:
            capture = np.arange(traj.time[0], traj.time[-1], 1.0 / ROBOT_RATE)
            played = None
        first = self._links is None  # the links are drawn with the first poses
        links = robot_links(robot.pin_model) if first else self._links
        driven = [(j, links[n]) for j, n in enumerate(traj.joint_names) if n in links]
        when = played if played is not None else capture
        if len(when) == 0 or not driven:
            return
        Q = np.stack([np.interp(when, traj.time, traj.positions[:, j]) for j, _ in driven], 1)
        pose = np.isfinite(Q).all(axis=1)  # frames without angles show no robot
        Q, capture = Q[pose], capture[pose]
        if played is not None:
            played = played[pose]
        moving = {link.name for _, link in driven}
        static = {}
        for link in links.values() if first else ():
            static[link.path] = [rr.Points3D([[0.0, 0.0, 0.0]], labels=[link.name], radii=[0.012],
                                             colors=[ROBOT_JOINT_COLOUR], show_labels=False)]
            if link.children:
                static[link.path].append(rr.LineStrips3D(
                    [[[0.0, 0.0, 0.0], c] for c in link.children], radii=[0.006],
                    colors=[ROBOT_LINK_COLOUR]))
            if link.name not in moving:  # held at the model's neutral pose
                static[link.path].append(rr.Transform3D(translation=link.translation,
                                                        quaternion=link.quaternion))
        self._static_each(static)
        if first:
            self._links = links
            self.robot_eye = _eye(robot.pin_model)
        if self.rate is None:
            self.rate, self.t0 = ROBOT_RATE, float(capture[0])
        idx = self._capture_index(capture, extra=[rr.TimeColumn("robot_time", duration=played)]
                                  if played is not None else ())
        self._transforms(idx, {link.path: link.at(Q[:, k]) for k, (_, link) in enumerate(driven)})
        self.has_robot = True

    def _transforms(self, idx, poses: dict) -> None:
        """Per entity, rows of (translation (n, 3), quaternion xyzw (n, 4)): one batch."""

        rr = self.rr
        descr = {b.component_descriptor().component: b.component_descriptor()
                 for b in rr.Transform3D(translation=[0, 0, 0], quaternion=rr.Quaternion(
                     xyzw=[0, 0, 0, 1])).as_component_batches()}
        fields, arrays = _index_columns(idx)
        for ent, (t, quat) in poses.items():
            for name, v in (("Transform3D:translation", t), ("Transform3D:quaternion", quat)):
                values = _vectors(v)
                fields.append(_data_field(ent, descr[name], values.type))
                arrays.append(values)
        if poses and len(arrays[0]):
            self._send(fields, arrays)

    # ------------------------------------------------------------ reports, layout
    def report(self, title: str, text: str) -> None:
        """A text report under ``/report/<title>``."""
        self.rec.log(f"/report/{title}", self.rr.TextDocument(text), static=True)

    def blueprint(self):
        """Markers, skeleton and robot side by side; per-joint time series of every
        stage with the limits; the time panel on ``frame`` at the capture rate."""
        import rerun.blueprint as rrb

        spatial = [rrb.Spatial3DView(origin="/", contents=["/markers/**", "/skeleton/**"],
                                     name="markers")] if self.has_markers else []
        if self.has_robot:
            eye, target = self.robot_eye
            spatial.append(rrb.Spatial3DView(origin="/robot", name="robot",
                                             eye_controls=rrb.EyeControls3D(
                                                 position=eye, look_target=target,
                                                 eye_up=[0.0, 0.0, 1.0])))
        series = [rrb.TimeSeriesView(origin="/joints", name=j,
                                     contents=[f"/joints/{s}/{j}" for s in self.stages]
                                     + [f"/joints/limits/{j}"],
                                     plot_legend=rrb.PlotLegend(visible=False))
                  for j in self.joints]
        top = (rrb.Horizontal(*spatial) if len(spatial) > 1 else spatial[0]) if spatial \
            else None
        parts = [x for x in (top, rrb.Grid(*series) if series else None) if x is not None]
        body = rrb.Vertical(*parts) if len(parts) > 1 else parts[0]
        timeline, fps = self.panel
        return rrb.Blueprint(body, rrb.TimePanel(timeline=timeline,
                                                 fps=fps or self.rate or 30.0),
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

    def abort(self) -> None:
        """Drop the recording: nothing half-written is left."""
        self.rec.disconnect()
        if self.tmp and self.tmp.exists():
            self.tmp.unlink()


def _index_columns(idx) -> tuple[list, list]:
    """Arrow fields and arrays of Rerun time columns, marked as indexes."""
    import pyarrow as pa

    fields, arrays = [], []
    for col in idx:
        arr = col.as_arrow_array()
        name = col.timeline_name()
        fields.append(pa.field(name, arr.type, nullable=False,
                               metadata={"rerun:kind": "index", "rerun:index_name": name}))
        arrays.append(arr)
    return fields, arrays


def _data_field(entity: str, descr, arrow_type):
    """An Arrow field holding component ``descr`` of ``entity``."""
    import pyarrow as pa

    return pa.field(f"{entity}:{descr.component}", arrow_type, metadata={
        "rerun:kind": "data", "rerun:entity_path": entity, "rerun:archetype": descr.archetype,
        "rerun:component": descr.component, "rerun:component_type": descr.component_type})


class Link(NamedTuple):
    """One joint of a robot model as an entity of ``/robot``: its transform from the parent
    joint at the neutral pose, its motion axis and the origins of its children."""

    name: str
    path: str
    translation: np.ndarray  # (3,) parent-from-joint at the neutral pose
    quaternion: np.ndarray  # (4,) xyzw
    rotation: np.ndarray  # (3, 3) the same rotation as a matrix
    angular: np.ndarray  # (3,) rotation axis in the joint frame (revolute), else 0
    linear: np.ndarray  # (3,) sliding axis in the joint frame (prismatic), else 0
    children: list

    def at(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Translations (n, 3) and quaternions (n, 4) of the joint at angles ``q`` (n,):
        the neutral placement times the joint's motion (exp of its axis times ``q``)."""
        t = self.translation + (q[:, None] * self.linear) @ self.rotation.T
        half = 0.5 * q[:, None]
        motion = np.concatenate([np.sin(half) * self.angular, np.cos(half)], axis=1)
        return t, _quat_mul(self.quaternion, motion)


def robot_links(model) -> dict[str, Link]:
    """The joints of a Pinocchio model as ``/robot`` entities (by joint name). Joints of one
    degree of freedom (revolute, prismatic; unaligned axes included) move; any other joint
    keeps its neutral pose."""
    import pinocchio as pin

    d = model.createData()
    pin.forwardKinematics(model, d, pin.neutral(model))
    paths = {0: "/robot"}
    links = {}
    for i in range(1, model.njoints):
        name = model.names[i]
        paths[i] = f"{paths[int(model.parents[i])]}/{name}"
        M = d.liMi[i]
        S = np.array(d.joints[i].S).reshape(6, -1) if model.joints[i].nv == 1 else np.zeros((6, 1))
        children = [np.array(d.liMi[c].translation) for c in range(1, model.njoints)
                    if int(model.parents[c]) == i]
        links[name] = Link(name, paths[i], np.array(M.translation),
                           np.array(pin.Quaternion(M.rotation).coeffs()), np.array(M.rotation),
                           S[3:, 0], S[:3, 0], children)
    return links


def _eye(model) -> tuple[list, list]:
    """A camera in front of the robot (+x, REP 103) and a little above, framing its joints
    at the neutral pose (Pinocchio FK)."""
    import pinocchio as pin

    d = model.createData()
    pin.forwardKinematics(model, d, pin.neutral(model))
    pts = np.array([M.translation for M in d.oMi.tolist()])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    size = max(float(np.ptp(pts, axis=0).max()), 0.3)
    return (centre + size * np.array([1.6, 0.9, 0.5])).tolist(), centre.tolist()


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of xyzw quaternions (broadcast)."""
    ax, ay, az, aw = np.moveaxis(np.broadcast_to(a, np.broadcast_shapes(a.shape, b.shape)), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.broadcast_to(b, np.broadcast_shapes(a.shape, b.shape)), -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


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

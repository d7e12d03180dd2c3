"""What mocaptk logs to Rerun, and how it is laid out. With :mod:`.arrow` (the column
encoding) and :mod:`.robot_view` (the robot), the only modules that know Rerun.

Entity tree (stable; tests and the default blueprint rely on it):

=============================  ==============================================================
``/markers/raw``               measured samples only (missing ones left out frame by frame)
``/markers/rebuilt``           filled samples only, coloured by the method that filled them
``/skeleton``                  every marker of the cleaned set, with the marker set's edges
``/drive``                     the markers and edges of the segments that drive the robot
``/joints/<stage>/<joint>``    joint angles [rad] of a stage: ``ik``, ``smoothed``,
                               ``scaled``, ``saturated``, ``filtered``, ``retimed``
                               (those that ran)
``/joints/limits/<joint>``     the joint's lower and upper limit (two series)
``/pose_error/<segment>/...``  per arm segment, the angle [deg] between robot (FK) and
                               person: ``ik`` and ``final`` (the exported angles)
``/robot``                     where the robot stands beside the person (:mod:`.scene`), per
                               pose: rotation, translation and scale
``/robot/<name>/...``          the robot's URDF through Rerun's URDF support: each
                               link's visual geometry, in its link's named frame (static)
``/robot/tf_static``           every joint's transform at zero, between named frames
``/robot/root``                the URDF's root link hung from ``/robot``
``/robot/joints/<joint>``      a driven joint's transform per pose, parent link to child
                               link; the viewer composes them into the forward kinematics
``/report``                    the fidelity and gap reports (text)
=============================  ==============================================================

Timelines: ``frame`` (capture frame index) and ``time`` (capture seconds) for everything
on the capture clock; the retimed trajectory and the robot carry ``robot_time`` (the
robot's own clock) and, where they play a capture instant, ``time`` too. Bulk data goes
in as Arrow record batches (:mod:`.arrow`); styling is logged once as static; log time
is disabled, so two runs on the same input give the same recording.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..markers import Markers
from ..trajectory import JointTrajectory
from .arrow import (frame_transform_columns, point_columns, scalar_columns, send, static_columns,
                    transform_columns)
from .meshes import robot_meshes
from .robot_view import (JOINTS, ROBOT_RATE, eye, joint_transforms, log_model, moving_joints,
                         poses, urdf_tree)
from .scene import framing

STAGES = ("ik", "smoothed", "scaled", "saturated", "filtered", "retimed")
LIMIT_COLOUR, LIMIT_DOTS = (120, 120, 120), 120  # the limits: grey dots along the span
GRID_COLUMNS = 4  # joint plots a row: room for the full joint names
STAGE_COLOURS = {"ik": (235, 235, 235), "smoothed": (90, 160, 230), "scaled": (80, 200, 120),
                 "saturated": (170, 110, 230), "filtered": (240, 160, 40),
                 "retimed": (220, 60, 60),
                 "streamed": (255, 255, 255)}
METHOD_COLOURS = {1: (255, 210, 0), 2: (0, 200, 255), 3: (255, 90, 200), 4: (160, 110, 255),
                  5: (120, 255, 120), 6: (255, 130, 40), 7: (255, 255, 255),
                  8: (0, 255, 190), 9: (255, 70, 70)}
RAW_COLOUR = (200, 200, 200)
DRIVE_COLOUR = (60, 200, 255)  # the segments that drive the robot, on both
#: Marker labels (parts, case-insensitive) of the segments that drive a robot's arms and
#: legs: Plug-in Gait, CMU/HDM05 and MediaPipe names.
DRIVING = {"arms": ("SHO", "ELB", "WRA", "WRB", "FIN", "UPA", "FRM", "shoulder", "elbow",
                    "wrist", "index", "pinky", "thumb"),
           "legs": ("ASI", "FWT", "THI", "KNE", "TIB", "SHN", "ANK", "HEE", "TOE", "MT5",
                    "hip", "knee", "ankle", "heel", "foot_index")}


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
        self.has_balance = False
        self.segments: list[str] = []
        self.scene = None
        self.shown = None  # the markers the skeleton shows (the view's camera frames them)
        self._robot_capture = None
        # the time panel's timeline and rate (a trajectory alone plays on the robot's)
        self.panel: tuple[str, float | None] = ("frame", None)
        self._urdf = None  # the robot's URDF tree, once logged
        self.layout = None  # a blueprint that replaces :meth:`blueprint` (other views)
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

    def markers(self, raw: Markers, rebuilt: Markers | None = None, markerset=None,
                robot=None) -> None:
        """Raw (measured only), rebuilt (filled only, by method) and the skeleton; with
        ``robot``, the segments that drive it under ``/drive`` (:meth:`drivers`), whose
        edges the skeleton then leaves to it."""
        rr = self.rr
        self.rate, self.t0 = raw.rate, float(raw.time[0])
        self.has_markers = True
        idx = self._capture_index(raw.time, raw.rate)
        names = list(raw.labels)
        edges = _edges(markerset, names)
        cols = _driving(names, robot) if robot is not None else []
        drive = set(cols)
        # The skeleton (and the markers, whose keypoints draw it too) keep the other
        # edges: the driving ones are drawn once, in their own colour.
        ctx = rr.AnnotationContext([rr.ClassDescription(
            info=rr.AnnotationInfo(id=0, label="marker"),
            keypoint_annotations=[rr.AnnotationInfo(id=i, label=s) for i, s in enumerate(names)],
            keypoint_connections=[(a, b) for a, b in edges
                                  if not (a in drive and b in drive)])])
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
        self.shown = full
        self._points(idx, points)
        if cols:
            self.drivers(idx, names, edges, cols, full.positions, full_keep)

    def drivers(self, idx, names, edges, cols, pos, keep) -> None:
        """The person's segments that drive the robot (markers ``cols`` and the
        ``edges`` between them), drawn in :data:`DRIVE_COLOUR` under ``/drive``; the
        robot's driven links get the same colour (:meth:`robot`)."""
        rr = self.rr
        sub = {c: k for k, c in enumerate(cols)}
        links = [(sub[a], sub[b]) for a, b in edges if a in sub and b in sub]
        self.rec.log("/drive", rr.AnnotationContext([rr.ClassDescription(
            info=rr.AnnotationInfo(id=0, label="drives the robot", color=DRIVE_COLOUR),
            keypoint_annotations=[rr.AnnotationInfo(id=k, label=names[c])
                                  for k, c in enumerate(cols)],
            keypoint_connections=links)]), static=True)
        self.rec.log("/drive", rr.Points3D.from_fields(colors=[DRIVE_COLOUR], radii=[0.011],
                                                       show_labels=False), static=True)
        self._points(idx, {"/drive": {"pos": pos[:, cols], "keep": keep[:, cols],
                                      "class_ids": True}})

    def _points(self, idx, points: dict) -> None:
        """Points3D rows of several entities in one Arrow batch (:func:`.arrow.point_columns`)."""
        send(self.rec, *point_columns(self.rr, idx, points))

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
        src = traj.source_time if traj.source_time is not None else traj.time
        body = np.isfinite(src)
        if self.rate is None and body.sum() > 1:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(src[body]))), float(src[body][0])
        self._played(traj, ents, traj.positions)

    def _played(self, traj: JointTrajectory, ents: list[str], values: np.ndarray) -> None:
        """``values`` (T, len(ents)) of a played trajectory's samples as ``Scalars``: on
        the robot's clock, and on the capture's where a sample plays a capture frame (the
        home moves on the robot's only)."""
        rr = self.rr
        src = traj.source_time if traj.source_time is not None else traj.time
        body = np.isfinite(src)
        t = traj.time
        if (~body).any():
            self._scalars([rr.TimeColumn("robot_time", duration=t[~body])], ents,
                          values[~body])
        if body.any():
            idx = self._capture_index(src[body], extra=[
                rr.TimeColumn("robot_time", duration=t[body])])
            self._scalars(idx, ents, values[body])

    def limits(self, limits, names, time: np.ndarray) -> None:
        """Lower and upper limit lines of each joint over the capture span."""
        rr = self.rr
        lim = limits.select(names)
        ents = [f"/joints/limits/{name}" for name in names]
        # grey dots, not a line: no stage's colour or style
        self._static(ents, rr.SeriesPoints(colors=[LIMIT_COLOUR, LIMIT_COLOUR],
                                           names=["lower limit", "upper limit"],
                                           markers=["circle", "circle"],
                                           marker_sizes=[1.0, 1.0]))
        pairs = np.stack([lim.lower, lim.upper], axis=-1)  # (J, 2), the same all along
        when = np.linspace(time[0], time[-1], LIMIT_DOTS)
        self._scalars(self._capture_index(when), ents,
                      np.broadcast_to(pairs, (LIMIT_DOTS,) + pairs.shape))

    # ------------------------------------------------------------ Arrow batches
    def _scalars(self, idx, ents: list[str], values: np.ndarray) -> None:
        """``values[:, j]`` as the ``Scalars`` of ``ents[j]``: one Arrow batch."""
        if values.shape[0]:
            send(self.rec, *scalar_columns(self.rr, idx, ents, values))

    def _static(self, ents: list[str], archetype) -> None:
        """The same static ``archetype`` (styling) on every entity of ``ents``, in one batch."""
        self._static_each({ent: [archetype] for ent in ents})

    def _static_each(self, items: dict) -> None:
        """Static archetypes, ``{entity: [archetype, ...]}``, in one batch."""
        fields, arrays = static_columns(items)
        if arrays:
            send(self.rec, fields, arrays, static=True)

    # ------------------------------------------------------------ robot
    def robot(self, robot, traj: JointTrajectory) -> None:
        """The robot from its URDF through Rerun's own URDF support (:mod:`.robot_view`),
        ROBOT_RATE poses per second of capture. A re-timed trajectory is logged on both
        ``time`` and ``robot_time``. Calling it again with a later part of a trajectory
        appends its poses (a stream); the model is logged once."""
        rr = self.rr
        first = self._urdf is None  # the model is logged with the first poses
        meshes, replace_all = robot_meshes(robot) if first else ((), False)
        tree = urdf_tree(robot, meshes, replace_all=replace_all) if first else self._urdf
        moving = moving_joints(tree)
        capture, played, driven, Q = poses(traj, moving)
        if len(capture) == 0:
            return
        self._robot_capture = capture if self._robot_capture is None else np.r_[
            self._robot_capture, capture]
        if first:
            drive = {j for part in _driven_parts(robot)
                     for spec in robot.retarget[part].values() for j in spec.get("joints", ())}
            log_model(rr, self.rec, tree, drive & moving, DRIVE_COLOUR, meshes)
            self._urdf = tree
            self.robot_eye = eye(robot.pin_model)
        if self.rate is None:
            self.rate, self.t0 = ROBOT_RATE, float(capture[0])
        idx = self._capture_index(capture, extra=[rr.TimeColumn("robot_time", duration=played)]
                                  if played is not None else ())
        moves = joint_transforms(tree, [name for _, name in driven], Q)
        fields, arrays = frame_transform_columns(
            rr, idx, {f"{JOINTS}/{name}": m for name, m in moves.items()})
        if len(arrays[0]):
            send(self.rec, fields, arrays)
        self.has_robot = True

    def place(self, markers, robot) -> None:
        """Stand the robot beside the person (:func:`.scene.placement`): the transform of
        ``/robot`` at each of the robot's poses, so that one 3D view shows both at a
        comparable size, facing the same way. Nothing when the recording has no
        shoulders to place it by (or no robot was logged)."""
        from scipy.spatial.transform import Rotation

        from .scene import placement

        where = placement(markers, robot, self._robot_capture)
        if where is None:
            return
        q = Rotation.from_matrix(where.rotation).as_quat()  # xyzw
        scale = np.full((len(where.time), 3), where.scale)
        fields, arrays = transform_columns(
            self.rr, self._capture_index(where.time), {"/robot": (where.translation, q,
                                                                  scale)})
        send(self.rec, fields, arrays)
        self.scene = where

    # ------------------------------------------------------------ balance
    def balance(self, traj: JointTrajectory, robot) -> None:
        """A balanced trajectory's support (+1 left, 0 both feet, -1 right) and the
        margins [mm] of its centre of mass and ZMP inside the soles' support polygon, per
        sample, on the robot's clock (and the capture's, where it plays a frame)."""
        from ..balance import LEFT, RIGHT
        from ..balance.correct import support_of
        from ..balance.zmp import zmp_margins

        rr = self.rr
        s = support_of(traj)
        m_com, m_zmp = zmp_margins(traj, robot, s, soles=True)
        support = np.select([s == LEFT, s == RIGHT], [1.0, -1.0], 0.0)
        ents = ["/balance/support", "/balance/margin/com", "/balance/margin/zmp",
                "/balance/margin/required"]
        styles = [("support: +1 left, 0 both, -1 right", (200, 200, 200)),
                  ("centre of mass margin, mm", (80, 160, 255)),
                  ("ZMP margin, mm", (255, 150, 60)), ("10 mm", LIMIT_COLOUR)]
        self._static_each({e: [rr.SeriesLines(colors=[c], names=[n], widths=[1.5])]
                           for e, (n, c) in zip(ents, styles)})
        values = np.stack([support, 1e3 * m_com, 1e3 * m_zmp, np.full(len(s), 10.0)], 1)
        self._played(traj, ents, values)
        self.has_balance = True

    # ------------------------------------------------------------ pose error
    def pose_errors(self, series: dict) -> None:
        """Per arm segment, the angle [deg] between the robot's segment (forward
        kinematics) and the person's, per capture frame: of the IK and of the exported
        angles (``RetargetResult.pose_errors``), under ``/pose_error/<segment>``. The
        segments share the capture instants: one Arrow batch for all."""
        rr = self.rr
        series = {k: e for k, e in series.items() if len(e["time"])}
        if not series:
            return
        time = np.asarray(next(iter(series.values()))["time"])
        ents, cols, styles = [], [], {}
        for name, e in series.items():
            if len(e["time"]) != len(time):
                continue
            ik, final = f"/pose_error/{name}/ik", f"/pose_error/{name}/final"
            styles[ik] = [rr.SeriesLines(colors=[STAGE_COLOURS["ik"]], names=["ik"],
                                         widths=[1.0])]
            styles[final] = [rr.SeriesLines(colors=[STAGE_COLOURS["retimed"]],
                                            names=["exported"], widths=[1.5])]
            ents += [ik, final]
            cols += [e["ik"], e["final"]]
            if name not in self.segments:
                self.segments.append(name)
        self._static_each(styles)
        if self.rate is None:
            self.rate, self.t0 = 1.0 / float(np.median(np.diff(time))), float(time[0])
        self._scalars(self._capture_index(time), ents, np.stack(cols, axis=1))

    # ------------------------------------------------------------ reports, layout
    def report(self, title: str, text: str) -> None:
        """A text report under ``/report/<title>``."""
        self.rec.log(f"/report/{title}", self.rr.TextDocument(text), static=True)

    def blueprint(self):
        """Markers, skeleton and robot side by side; per-joint time series of every
        stage with the limits; the time panel on ``frame`` at the capture rate."""
        import rerun.blueprint as rrb

        spatial = []
        together = self.has_markers and self.has_robot and self.scene is not None
        if together:
            spatial = [rrb.Spatial3DView(
                origin="/", contents=["/markers/**", "/skeleton/**", "/drive/**",
                                      "/robot/**"],
                name="person and robot", eye_controls=rrb.EyeControls3D(
                    position=self.scene.eye, look_target=self.scene.target,
                    eye_up=self.scene.up))]
        elif self.has_markers:  # the markers alone: a camera that frames the whole take
            camera = framing(self.shown)
            spatial = [rrb.Spatial3DView(
                origin="/", contents=["/markers/**", "/skeleton/**"], name="markers",
                eye_controls=None if camera is None else rrb.EyeControls3D(
                    position=camera[0], look_target=camera[1], eye_up=camera[2]))]
        if self.has_robot and not together:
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
        balance = rrb.Horizontal(
            rrb.TimeSeriesView(origin="/balance/support", name="support: +1 left, 0 both "
                               "feet, -1 right"),
            rrb.TimeSeriesView(origin="/balance/margin", name="centre of mass and ZMP, mm "
                               "inside the support"), column_shares=[1.0, 2.0]) \
            if self.has_balance else None
        pose = rrb.Grid(*[rrb.TimeSeriesView(
            origin=f"/pose_error/{seg}", name=pose_panel(seg),
            plot_legend=rrb.PlotLegend(visible=False))
            for seg in self.segments], grid_columns=4, name="pose error per arm segment, "
            "deg: white the IK, red the exported angles") if self.segments else None
        parts = [x for x in (top, balance, pose, rrb.Grid(*series, grid_columns=GRID_COLUMNS)
                                   if series else None) if x is not None]
        shares = {id(top): 6.0 if self.scene is not None else 3.0, id(balance): 1.5,
                  id(pose): 1.5}
        body = rrb.Vertical(*parts, row_shares=[shares.get(id(x), 4.0) for x in parts]) \
            if len(parts) > 1 else parts[0]
        timeline, fps = self.panel
        return rrb.Blueprint(body, rrb.TimePanel(timeline=timeline,
                                                 fps=fps or self.rate or 30.0),
                             collapse_panels=False)

    def close(self) -> Path | None:
        """Send the blueprint, write the footer and move the file into place."""
        if self.stages:
            self.report("colours", "joint panels, one colour per stage:\n" + "\n".join(
                f"  {stage:10s} rgb{STAGE_COLOURS.get(stage, (255, 255, 255))}"
                for stage in self.stages) + f"\n  {'limits':10s} rgb{LIMIT_COLOUR}, dots"
                + ("\npose error panels (robot segment against the person's, deg): the IK "
                   f"rgb{STAGE_COLOURS['ik']}, the exported angles "
                   f"rgb{STAGE_COLOURS['retimed']}" if self.segments else ""))
        self.rec.send_blueprint(self.layout or self.blueprint(), make_active=True,
                                make_default=True)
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


def _driven_parts(robot) -> tuple[str, ...]:
    """The limbs ``robot``'s ``retarget.toml`` maps: ``arms``, and ``legs`` when it has
    any."""
    return tuple(part for part in ("arms", "legs") if robot.retarget.get(part))


def _driving(names, robot) -> list[int]:
    """Columns of the markers on the segments that drive ``robot``: its arms, and its
    legs when ``retarget.toml`` maps any (:data:`DRIVING`)."""
    keys = [k.upper() for part in _driven_parts(robot) for k in DRIVING[part]]
    return [i for i, s in enumerate(names) if any(k in s.upper() for k in keys)]


def pose_panel(segment: str) -> str:
    """A pose-error panel's title, short enough for a quarter of the view:
    ``left_upper_arm`` -> ``L upper arm, deg``."""
    side, _, rest = segment.partition("_")
    side = {"left": "L", "right": "R"}.get(side, side)
    return f"{side} {rest.replace('_', ' ')}, deg"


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

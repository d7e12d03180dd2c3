"""Rerun recordings: read back with rerun.chunk.RrdReader, verified with `rerun rrd`."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from conftest import SAMPLES

from mocaptk.cli import main
from mocaptk.io import read, read_markers
from mocaptk.pipeline import retarget
from mocaptk.robot import load_robot
from mocaptk.viz import log_retarget

RERUN = str(Path(sys.executable).with_name("rerun"))


def chunks(path):
    """entity -> list of (record batch) of its non-static chunks; statics separately."""
    from rerun.chunk import RrdReader

    rows, static = {}, {}
    for ch in RrdReader(str(path)).stream():
        target = static if ch.is_static else rows
        target.setdefault(ch.entity_path, []).append(ch.to_record_batch())
    return rows, static


def column(batches, name):
    out = []
    for b in batches:
        if name in b.schema.names:
            out += b.column(b.schema.names.index(name)).to_pylist()
    return out


@pytest.fixture(scope="module")
def wave_run(tmp_path_factory):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = read_markers(SAMPLES / "wave_figure8.c3d")
        icub = load_robot("icub")
        result = retarget(raw, icub)
    path = tmp_path_factory.mktemp("rrd") / "wave.rrd"
    log_retarget(result, icub, raw, path=path)
    return raw, result, path


def test_every_stage_is_logged_with_its_rows(wave_run):
    raw, result, path = wave_run
    rows, static = chunks(path)
    for ent in ("/markers/raw", "/markers/rebuilt", "/skeleton"):
        assert ent in rows, ent
    icub = load_robot("icub").pin_model
    # every link of the model has its named frame, and every driven joint its rows
    frames = {c[0] for c in column(static["/robot/tf_static"], "Transform3D:child_frame")}
    links = {f.name for f in icub.frames if f.type == pin.FrameType.BODY}
    assert links - frames == {"root_link"}
    for j in result.final.joint_names:
        assert f"/robot/joints/{j}" in rows, j
    assert "/report/fidelity" in static
    gaps = column(static["/report/gaps"], "TextDocument:text")[0][0]
    n_gaps = len(result.rebuild_report.fills)
    assert n_gaps > 0 and f"gaps: {n_gaps} in" in gaps  # the rebuild's own figures
    assert list(result.stages) == ["ik", "smoothed", "saturated", "retimed"]  # the default
    for stage in result.stages:
        for j in result.ik.joint_names:
            assert f"/joints/{stage}/{j}" in rows, (stage, j)
    assert not any(e.startswith("/joints/scaled/") for e in rows)
    for j in result.ik.joint_names:
        assert f"/joints/limits/{j}" in rows
    count = {e: sum(b.num_rows for b in bs) for e, bs in rows.items()}
    assert count["/markers/raw"] == raw.n_frames == count["/skeleton"]
    assert count["/joints/ik/l_elbow"] == result.ik.n_frames
    assert count["/joints/retimed/l_elbow"] == result.final.n_frames


def test_values_round_trip(wave_run):
    raw, result, path = wave_run
    rows, _ = chunks(path)
    frames = column(rows["/markers/raw"], "frame")
    pos = column(rows["/markers/raw"], "Points3D:positions")
    ids = column(rows["/markers/raw"], "Points3D:keypoint_ids")
    k = frames.index(100)
    j = raw.labels.index("LFIN")
    got = np.array(pos[k][ids[k].index(j)])
    np.testing.assert_allclose(got, raw.positions[100, j], atol=1e-6)  # float32
    angles = [v[0] for v in column(rows["/joints/ik/l_elbow"], "Scalars:scalars")]
    np.testing.assert_allclose(angles, result.ik.joint("l_elbow"))


def test_missing_markers_are_absent_from_raw_exactly_where_missing(wave_run):
    raw, _, path = wave_run
    rows, _ = chunks(path)
    frames = column(rows["/markers/raw"], "frame")
    ids = column(rows["/markers/raw"], "Points3D:keypoint_ids")
    seen = np.zeros(raw.missing.shape, dtype=bool)
    for f, present in zip(frames, ids):
        seen[f, present] = True
    np.testing.assert_array_equal(seen, ~raw.missing)
    assert raw.missing.any()
    # the rebuilt entity holds the filled samples only
    rframes = column(rows["/markers/rebuilt"], "frame")
    rids = column(rows["/markers/rebuilt"], "Points3D:keypoint_ids")
    filled = np.zeros(raw.missing.shape, dtype=bool)
    for f, present in zip(rframes, rids):
        filled[f, present] = True
    np.testing.assert_array_equal(filled, raw.missing & ~result_missing(wave_run))


def named_frames(rows, static, when):
    """Every named frame's pose (R, p) in ``/robot``'s frame at the robot instant
    ``when``, composed from the logged transforms as the viewer does: the static ones
    (``/robot/tf_static``, ``/robot/root``), each overridden at ``when`` by a driven
    joint's row (``/robot/joints/<joint>``)."""
    edges = {}  # child frame -> (parent frame, R, p)

    def add(batches, at):
        child = column(batches, "Transform3D:child_frame")
        parent = column(batches, "Transform3D:parent_frame")
        tr = column(batches, "Transform3D:translation")
        quat = column(batches, "Transform3D:quaternion")
        for k in at if at is not None else range(len(child)):
            x, y, z, w = quat[k][0] if quat else (0.0, 0.0, 0.0, 1.0)  # none: identity
            edges[child[k][0]] = (parent[k][0], pin.Quaternion(w, x, y, z).toRotationMatrix(),
                                  np.array(tr[k][0]) if tr else np.zeros(3))

    add(static["/robot/tf_static"], None)
    add(static["/robot/root"], None)
    for ent, batches in rows.items():
        if ent.startswith("/robot/joints/"):
            add(batches, [column(batches, "robot_time").index(when)])
    out = {"tf#/robot": (np.eye(3), np.zeros(3))}

    def pose(frame):
        if frame not in out:
            parent, R, p = edges[frame]
            Rp, pp = pose(parent)
            out[frame] = (Rp @ R, pp + Rp @ p)
        return out[frame]

    for frame in edges:
        pose(frame)
    return out


def test_robot_frames_compose_to_pinocchio_forward_kinematics(wave_run):
    """Rerun's URDF support logs the model's static transforms between named link frames
    and mocaptk each driven joint's transform per pose: composed as the viewer does, at
    any logged instant they must put every link where Pinocchio's FK of the commanded
    angles does."""
    _, result, path = wave_run
    rows, static = chunks(path)
    m = load_robot("icub").pin_model
    d = m.createData()
    final = result.final
    when = column(rows["/robot/joints/l_elbow"], "robot_time")
    for k in (0, len(when) // 3, len(when) - 1):
        t = when[k].total_seconds() if hasattr(when[k], "total_seconds") else when[k] / 1e9
        q = pin.neutral(m)
        for name in final.joint_names:
            q[m.joints[m.getJointId(name)].idx_q] = np.interp(t, final.time, final.joint(name))
        pin.framesForwardKinematics(m, d, q)
        poses = named_frames(rows, static, when[k])
        checked = 0
        for i, f in enumerate(m.frames):
            if f.type == pin.FrameType.BODY:
                R, p = poses[f.name]
                np.testing.assert_allclose(p, d.oMf[i].translation, atol=1e-5)  # float32
                np.testing.assert_allclose(R, d.oMf[i].rotation, atol=1e-5)
                checked += 1
        assert checked == 24  # root, torso, both arms with their DH frames


def result_missing(run):
    return run[1].rebuilt.missing


def test_rrd_verifies_and_two_runs_match(wave_run, tmp_path):
    raw, result, path = wave_run
    env = dict(os.environ, RERUN_ANALYTICS="0")
    r = subprocess.run([RERUN, "rrd", "verify", str(path)], capture_output=True, text=True,
                       env=env)
    assert r.returncode == 0, r.stderr
    again = tmp_path / "again.rrd"
    log_retarget(result, load_robot("icub"), raw, path=again)
    r = subprocess.run([RERUN, "rrd", "compare", "--unordered", str(path), str(again)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr


def test_cli_rrd_options_and_view(tmp_path):
    src = SAMPLES / "arm_head_exercise.mediapipe.json"
    out, rrd = tmp_path / "p.csv", tmp_path / "p.rrd"
    assert main(["retarget", str(src), "--robot", "pepper", "-o", str(out), "--rrd",
                 str(rrd)]) == 0
    rows, static = chunks(rrd)
    assert any(e.startswith("/robot/") for e in rows) and "/joints/retimed/HeadYaw" in rows
    # Pepper is drawn with its URDF's own generated geometry, solid, the arms highlighted
    from mocaptk.viz.rerun_log import DRIVE_COLOUR

    rgba = (DRIVE_COLOUR[0] << 24) | (DRIVE_COLOUR[1] << 16) | (DRIVE_COLOUR[2] << 8) | 0xFF
    geometry = {e: b for e, b in static.items() if "/visual_geometries/" in e}
    link = {e: e.split("/visual_geometries/")[1].split("/")[0] for e in geometry}

    def colour(e):
        found = [c for a in ("Boxes3D", "Cylinders3D", "Ellipsoids3D")
                 for c in column(geometry[e], f"{a}:colors")]
        return found[-1][0]

    def solid(e):
        return any(column(geometry[e], f"{a}:fill_mode")
                   for a in ("Boxes3D", "Cylinders3D", "Ellipsoids3D"))

    assert {"torso", "Head", "LBicep", "LForeArm", "RBicep", "Tibia"} <= set(link.values())
    assert all(solid(e) for e in geometry)
    assert all(colour(e) == rgba for e in geometry if link[e] in ("LBicep", "LForeArm"))
    assert all(colour(e) != rgba for e in geometry if link[e] in ("torso", "Head", "Tibia"))
    view = tmp_path / "v.rrd"
    assert main(["view", str(out), "--rrd", str(view)]) == 0
    rows, _ = chunks(view)
    assert "/joints/retimed/LShoulderPitch" in rows
    assert any(e.endswith("/LShoulderPitch") and e.startswith("/robot/") for e in rows)
    assert sum(b.num_rows for b in rows["/joints/retimed/LShoulderPitch"]) == read(out).n_frames
    # an existing recording is not overwritten without --force, and nothing half-written
    assert main(["view", str(out), "--rrd", str(view)]) == 2
    assert not list(tmp_path.glob("*.part"))


from mocaptk.viz.headless import screenshot, unavailable  # noqa: E402


@pytest.mark.skipif(unavailable() is not None, reason=str(unavailable()))
def test_headless_viewer_renders_the_blueprint(wave_run, tmp_path):
    from mocaptk.viz.rerun_log import pose_panel

    _, result, path = wave_run
    shot = tmp_path / "shot.png"
    state = screenshot(path, shot, size=(1280, 720), at=500, settle=5.0)["state"]
    assert shot.exists() and shot.stat().st_size > 50_000
    kinds = {(v.view_class, v.name) for v in state.views}
    assert ("3D", "person and robot") in kinds  # one scene: the robot beside the person
    pose = {pose_panel(seg) for seg in result.pose_errors}
    assert "L upper arm, deg" in pose
    assert {n for c, n in kinds if c == "TimeSeries"} == set(result.ik.joint_names) | pose
    problems = [r for v in state.views for r in v.reports]
    assert problems == [], problems  # no visualiser errors or warnings in any view


@pytest.mark.skipif(unavailable() is not None, reason=str(unavailable()))
@pytest.mark.parametrize("source, robot_name, frame", [
    ("c3d/pycgm_Movement_trial.c3d", "icub", 150),
    ("c3d/cmu_135_02.c3d", "nao", 400),
    ("mediapipe:arm_head_exercise.mediapipe.json", "pepper", 150)])
def test_the_readme_recordings_render_without_viewer_errors(source, robot_name, frame,
                                                            tmp_path):
    """The README's three pictures: each recording, with its robot's URDF geometry (and
    iCub's meshes), renders in the headless viewer with no report in any view."""
    from conftest import DATA

    path = SAMPLES / source.split(":")[1] if source.startswith("mediapipe:") else DATA / source
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = read_markers(path)
        robot = load_robot(robot_name)
        result = retarget(raw, robot)
    rrd = log_retarget(result, robot, raw, path=tmp_path / "run.rrd")
    state = screenshot(rrd, tmp_path / "shot.png", size=(1280, 720), at=frame,
                       settle=20.0)["state"]
    assert ("3D", "person and robot") in {(v.view_class, v.name) for v in state.views}
    problems = [r for v in state.views for r in v.reports]
    assert problems == [], problems


def test_stream_log_writes_as_the_stream_runs(tmp_path):
    from rerun.chunk import RrdReader

    from mocaptk.viz import StreamLog

    icub = load_robot("icub")
    names = list(icub.limits().joint_names[:4])
    path = tmp_path / "live.rrd"

    def rows(p):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a file still being written has no footer
            return sum(c.to_record_batch().num_rows for c in RrdReader(str(p)).stream()
                       if c.entity_path == f"/joints/streamed/{names[0]}" and not c.is_static)

    log = StreamLog(icub, names, path=path, every=0.5)
    for k in range(120):
        log.add({"t": 0.01 * k, "q": np.full(4, 0.01 * k)})
    log.rec.rec.flush()
    part = path.with_name(path.name + ".part")
    assert rows(part) == 102  # two batches of 0.5 s are on disk before the end
    log.close()
    assert not part.exists() and rows(path) == 120
    # a stream that fails leaves nothing behind
    with pytest.raises(RuntimeError), StreamLog(icub, names, path=tmp_path / "x.rrd") as log:
        log.add({"t": 0.0, "q": np.zeros(4)})
        raise RuntimeError("input died")
    assert not list(tmp_path.glob("x.rrd*"))


def test_a_missing_viewer_is_one_clear_error(monkeypatch):
    import shutil

    import pytest

    from mocaptk.errors import MocaptkError
    from mocaptk.viz.rerun_log import viewer_executable

    assert viewer_executable().endswith("rerun")  # beside this Python, PATH or not
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    with pytest.raises(MocaptkError, match="--rrd FILE"):
        viewer_executable()


def test_an_exported_trajectory_alone_plays_on_its_clock_without_a_markers_panel(
        tmp_path, monkeypatch):
    from mocaptk.cli import main as cli_main
    from mocaptk.viz.rerun_log import Recording

    seen = {}
    original = Recording.blueprint

    def spy(self):
        seen.update(markers=self.has_markers, panel=self.panel)
        return original(self)

    monkeypatch.setattr(Recording, "blueprint", spy)
    out = tmp_path / "t.parquet"
    assert cli_main(["retarget", str(SAMPLES / "arm_head_exercise.mediapipe.json"), "--robot",
                     "pepper", "-o", str(out)]) == 0
    assert cli_main(["view", str(out), "--rrd", str(tmp_path / "t.rrd")]) == 0
    assert seen["markers"] is False
    timeline, fps = seen["panel"]
    assert timeline == "robot_time" and abs(fps - 30.0) < 0.5  # the output's own rate


def test_every_fill_method_has_a_colour():
    """A filled sample of any method is drawn: no code maps to the transparent default."""
    from mocaptk.rebuild import FILL_CODES
    from mocaptk.viz.rerun_log import METHOD_COLOURS

    assert {c for c in FILL_CODES.values() if c} <= set(METHOD_COLOURS)
    assert len(set(METHOD_COLOURS.values())) == len(METHOD_COLOURS)


def test_pose_error_per_segment_is_logged_as_the_report_measured_it(wave_run):
    """The per-frame pose error behind the fidelity report is in the recording, on the
    capture clock, and its median is the report's."""
    _, result, path = wave_run
    rows, static = chunks(path)
    segs = result.fidelity["segments"]
    assert set(result.pose_errors) == set(segs) and len(segs) == 6  # 3 per arm
    for name, e in result.pose_errors.items():
        for kind, key in (("ik", "ik"), ("final", "final")):
            ent = f"/pose_error/{name}/{kind}"
            logged = np.array([v[0] for v in column(rows[ent], "Scalars:scalars")])
            np.testing.assert_allclose(logged, e[key])
            assert np.median(logged) == pytest.approx(segs[name][key]["median_deg"])
            assert ent in static  # its line style
        t = column(rows[f"/pose_error/{name}/final"], "time")
        assert len(t) == len(e["time"])


def test_the_robot_stands_beside_the_person_facing_the_same_way(wave_run):
    """The logged /robot transform, composed with the model's shoulder centres, puts the
    robot's shoulders level with the person's, as wide apart as theirs at the start, to
    their right, its left shoulder on their left, at every logged instant."""
    from scipy.spatial.transform import Rotation

    from mocaptk.robot.arm_chain import shoulder_centre
    from mocaptk.viz.scene import SIDE_STEP

    raw, _, path = wave_run
    rows, _ = chunks(path)
    icub = load_robot("icub")
    when = column(rows["/robot"], "time")
    when = np.array([w.total_seconds() if hasattr(w, "total_seconds") else w / 1e9
                     for w in when])
    tr = np.array(column(rows["/robot"], "Transform3D:translation"))[:, 0]
    q = np.array(column(rows["/robot"], "Transform3D:quaternion"))[:, 0]
    sc = np.array(column(rows["/robot"], "Transform3D:scale"))[:, 0, 0]
    assert len(when) > 100 and np.ptp(sc) == 0
    sh = {s: shoulder_centre(icub, s) for s in ("left", "right")}
    L, R = raw.marker("LSHO"), raw.marker("RSHO")
    ok = np.isfinite(L).all(1) & np.isfinite(R).all(1)
    width0 = np.linalg.norm(np.median(L[ok][:50], 0) - np.median(R[ok][:50], 0))
    for k in (0, len(when) // 2, len(when) - 1):
        rot = Rotation.from_quat(q[k]).as_matrix()
        placed = {s: sc[k] * rot @ sh[s] + tr[k] for s in sh}
        person = {s: np.array([np.interp(when[k], raw.time[ok], X[ok, i]) for i in range(3)])
                  for s, X in (("left", L), ("right", R))}
        across = person["left"] - person["right"]
        left = across - across[2] * np.array([0, 0, 1.0])
        left /= np.linalg.norm(left)
        robot_across = placed["left"] - placed["right"]
        assert np.linalg.norm(robot_across) == pytest.approx(width0, rel=1e-3)
        assert robot_across @ left > 0.99 * np.linalg.norm(robot_across)  # same facing
        mid_p = 0.5 * (person["left"] + person["right"])
        mid_r = 0.5 * (placed["left"] + placed["right"])
        np.testing.assert_allclose(mid_r, mid_p - SIDE_STEP * width0 * left, atol=2e-3)


def test_the_segments_that_drive_the_robot_are_highlighted_on_both(wave_run):
    """/drive holds exactly the arm markers of the Plug-in Gait set, with the skeleton's
    edges between them; the robot's arm links share its colour, the others do not."""
    from mocaptk.viz.rerun_log import DRIVE_COLOUR

    raw, _, path = wave_run
    rows, static = chunks(path)
    ids = column(rows["/drive"], "Points3D:keypoint_ids")
    names = column(static["/drive"], "AnnotationContext:context")[0][0][0]["class_description"]
    labels = [k["label"] for k in names["keypoint_annotations"]]
    arm = {"LSHO", "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN",
           "RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB", "RFIN"}
    assert set(labels) == arm
    assert max(max(f) for f in ids if f) < len(labels)
    links = {tuple(sorted((labels[c["keypoint0"]], labels[c["keypoint1"]])))
             for c in names["keypoint_connections"]}
    assert ("LELB", "LWRA") in links or ("LELB", "LWRB") in links or ("LELB", "LFRM") in links
    assert all(a in arm and b in arm for a, b in links)
    rgba = (DRIVE_COLOUR[0] << 24) | (DRIVE_COLOUR[1] << 16) | (DRIVE_COLOUR[2] << 8) | 0xFF
    # iCub is drawn with example-robot-data's meshes (a test dependency), each in the
    # frame of one of mocaptk's links: the arms' in the drive colour, the body's not
    frame = {e: column(b, "CoordinateFrame:frame")[-1][0] for e, b in static.items()
             if e.startswith("/robot/meshes/")}
    colour = {e: column(static[e], "Mesh3D:albedo_factor")[-1][0] for e in frame}
    arm = {e for e, f in frame.items() if f.split("_")[0] in "lr" and f[2:] in (
        "shoulder_1", "shoulder_2", "upper_arm", "forearm", "hand")}
    body = {e for e, f in frame.items() if f in ("chest", "root_link", "torso_1")}
    assert len(arm) >= 8 and len(body) >= 10  # arms; torso, head, legs
    assert all(colour[e] == rgba for e in arm)
    assert all(colour[e] != rgba for e in body)
    assert not any("/visual_geometries/" in e for e in static)  # meshes replace them

@pytest.mark.parametrize("name", ["ktk_tennis_serve", "cmu_135_02"])
def test_the_markers_view_sees_the_whole_take_from_the_front(name):
    """The markers-only view's camera: nearly every sample of the take (all but the
    0.5 % beyond the box on each side) within 25 degrees of where it looks, well inside
    the view, from in front of the person (their shoulders' facing)."""
    from conftest import DATA

    from mocaptk.viz.scene import framing

    m = read_markers(DATA / "c3d" / f"{name}.c3d")
    eye, target, up = (np.array(v) for v in framing(m))
    pos = m.positions.reshape(-1, 3)
    pos = pos[np.isfinite(pos).all(axis=1)]
    look = (target - eye) / np.linalg.norm(target - eye)
    ray = (pos - eye) / np.linalg.norm(pos - eye, axis=1, keepdims=True)
    angle = np.degrees(np.arccos(np.clip(ray @ look, -1, 1)))
    assert np.percentile(angle, 99) < 25.0
    across = m.marker("LSHO") - m.marker("RSHO")
    facing = np.cross(np.nanmean(across, axis=0), up)  # left x up: forward

    def level(v):
        return v - (v @ up) * up

    back = level(eye - target)
    assert back @ level(facing) > 0.9 * np.linalg.norm(back) * np.linalg.norm(level(facing))

"""`mocaptk dynamics` end to end on simulated and sample MediaPipe files: the table,
its metadata, the Rerun recording, and the errors a user can meet."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from conftest import SAMPLES
from helpers import arm_sim as S

from mocaptk.cli import main

CAM = ["--camera", "900", "900", "640", "360", "--image-size", "1280", "720"]


@pytest.fixture(scope="module")
def reach_file(tmp_path_factory):
    mo = S.reaching(duration=1.0)
    world, img = S.landmarks(mo, rng=np.random.default_rng(5))
    folder = tmp_path_factory.mktemp("dyn")
    return mo, S.write_mediapipe(folder / "reach.json", mo.time, world, img), folder


def test_table_report_and_recording(reach_file, capsys):
    mo, src, folder = reach_file
    out, rep, rrd = folder / "t.parquet", folder / "r.json", folder / "d.rrd"
    assert main(["dynamics", str(src), "--arm", "left", "-o", str(out), *CAM,
                 "--report", str(rep), "--rrd", str(rrd)]) == 0
    df = pd.read_parquet(out)
    assert list(df.columns[:6]) == ["time", "shoulder_qx", "shoulder_qy", "shoulder_qz",
                                    "shoulder_qw", "elbow_q"]
    for c in ("shoulder_tau_x", "shoulder_tau_y", "shoulder_tau_z", "elbow_tau",
              "elbow_velocity", "shoulder_acceleration_x", "reprojection_px", "error_3d_m",
              "elbow_axis_seen"):
        assert c in df.columns, c
    assert len(df) == len(mo.time) and np.allclose(df.time, mo.time, atol=1e-3)
    assert df.elbow_q.between(0, np.pi).all()
    q = df[["shoulder_qx", "shoulder_qy", "shoulder_qz", "shoulder_qw"]].to_numpy()
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)
    # the torques are the motion's (the fit's accuracy itself: test_cases.py)
    tau = df[["shoulder_tau_x", "shoulder_tau_y", "shoulder_tau_z", "elbow_tau"]].to_numpy()
    assert S.rms_share(tau, mo.tau, S.peaks(mo.tau))[0] < 0.15
    meta = json.loads(rep.read_text())
    assert meta["camera"]["fx"] == 900.0 and meta["side"] == "left"
    assert meta["report"]["converged"]
    err = capsys.readouterr().err
    assert "torque: shoulder RMS" in err and "wrote" in err
    from rerun.chunk import RrdReader

    ents = {ch.entity_path for ch in RrdReader(str(rrd)).stream() if not ch.is_static}
    for e in ("/arm/model", "/arm/landmarks", "/arm/torque/shoulder", "/arm/torque/elbow",
              "/image/landmarks", "/image/model", "/torque/elbow", "/error/reprojection_px"):
        assert e in ents, e


def test_csv_without_a_camera(reach_file):
    _, src, folder = reach_file
    out = folder / "t.csv"
    assert main(["dynamics", str(src), "--arm", "left", "-o", str(out)]) == 0
    first = out.read_text().splitlines()[0]
    assert first.startswith("# mocaptk: ") and '"camera"' not in first
    df = pd.read_csv(out, comment="#")
    assert "reprojection_px" not in df.columns and len(df) > 20


def test_errors_name_the_problem(reach_file, tmp_path, capsys):
    mo, src, _ = reach_file
    base = ["dynamics", str(src), "--arm", "left"]

    def fails(args, text):
        assert main(args) == 2
        assert text in capsys.readouterr().err

    fails(base + ["-o", str(tmp_path / "a.csv"), "--mass", "700"], "outside a human range")
    fails(base + ["-o", str(tmp_path / "a.csv"), "--fov", "60"], "--fov needs --image-size")
    fails(base + ["-o", str(tmp_path / "a.txt")], ".csv or .parquet")
    assert not list(tmp_path.iterdir())  # nothing half-written
    frames = json.loads(src.read_text())
    one = tmp_path / "one.json"  # landmarks on one frame only
    for f in frames[1:]:
        f["pose_landmarks"], f["pose_world_landmarks"] = [], []
    one.write_text(json.dumps(frames))
    fails(["dynamics", str(one), "--arm", "left", "-o", str(tmp_path / "b.csv")],
          "seen in 1 frames")
    flipped = json.loads(src.read_text())  # the image upside down: a camera behind
    for f in flipped:
        for p in f["pose_landmarks"][0]:
            p["x"], p["y"] = 1.0 - p["x"], 1.0 - p["y"]
    bad = tmp_path / "flipped.json"
    bad.write_text(json.dumps(flipped))
    fails(["dynamics", str(bad), "--arm", "left", "-o", str(tmp_path / "c.csv"), *CAM],
          "behind it")
    assert not (tmp_path / "c.csv").exists()


def test_the_sample_with_its_documented_camera(tmp_path):
    """sample_data/README.md: 1280x720, f = 900 px, the hips 2.6 m in front of the
    camera, the shoulders 0.5 m above them and 0.19 m to each side."""
    from mocaptk.dynamics import Camera, arm_dynamics
    from mocaptk.io import read

    m = read(SAMPLES / "arm_head_exercise.mediapipe.json", space="world")
    fit = arm_dynamics(m, side="left", camera=Camera(900, 900, 640, 360, 1280, 720))
    assert fit.report["reprojection_px"]["median"] < 3.0  # the sample's noise: 1.5 px
    assert fit.report["error_3d_m"]["median"] < 0.01
    assert np.abs(np.median(fit.shoulder, axis=0) - [0.19, -0.4, 2.6]).max() < 0.05
    assert fit.report["frames_without_detection"] == 8


def test_options_and_timestamps_are_checked(reach_file, tmp_path, capsys):
    _, src, _ = reach_file
    assert main(["dynamics", str(src), "--arm", "left", "-o", str(tmp_path / "a.csv"),
                 "--substeps", "0"]) == 2
    assert "substeps must be a whole number of at least 1" in capsys.readouterr().err
    frames = json.loads(src.read_text())
    for f in frames[10:]:  # a dropped webcam frame: the timestamps jump by one frame
        f["timestamp_ms"] += 1000.0 / 30.0
    uneven = tmp_path / "uneven.json"
    uneven.write_text(json.dumps(frames))
    assert main(["dynamics", str(uneven), "--arm", "left", "-o", str(tmp_path / "b.csv")]) == 2
    err = capsys.readouterr().err
    assert "not evenly spaced (the step after frame 9" in err and "uneven.json" in err

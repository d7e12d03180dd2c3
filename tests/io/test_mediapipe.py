"""MediaPipe layouts: the real samples, and one file per layout of MEDIAPIPE.md."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import MP

from mocaptk.errors import FormatError
from mocaptk.io import detect, read_markers
from mocaptk.io.mediapipe import landmark_labels

REAL = {  # file: (layout, frames, frames with no detection, space)
    "dance_pose_data.json": ("A1", 701, 0, "image"),
    "2dto3d_pose_world_data.json": ("B1", 725, 25, "world"),
    "mediapipe_testdata_pose_landmarks.pbtxt": ("P1", 1, 0, "image"),
    "bodylang_poses_long.csv": ("C2", 130, 0, "image"),
}


@pytest.mark.parametrize("name", sorted(REAL))
def test_real_files(name):
    layout, frames, lost, space = REAL[name]
    assert detect(MP / name) == "mediapipe"
    m = read_markers(MP / name, fps=30)
    assert m.provenance["layout"] == layout
    assert (m.n_frames, m.n_markers) == (frames, 33)
    assert m.space == space
    assert int(m.missing.all(axis=1).sum()) == lost
    assert not m.missing[~m.missing.all(axis=1)].any()  # detected frames are complete
    assert m.labels == landmark_labels() and m.labels[11] == "left_shoulder"


def test_null_frames_stay_in_place():
    raw = json.loads((MP / "2dto3d_pose_world_data.json").read_text())
    m = read_markers(MP / "2dto3d_pose_world_data.json")
    nulls = [i for i, f in enumerate(raw["frames"]) if f is None]
    assert np.flatnonzero(m.missing.all(axis=1)).tolist() == nulls
    i = next(i for i in range(len(raw["frames"])) if raw["frames"][i] is not None and i > nulls[0])
    np.testing.assert_array_equal(m.positions[i, 15], raw["frames"][i][15][:3])
    assert m.rate == pytest.approx(raw["fps"]) and m.time[i] == pytest.approx(i / raw["fps"])


def test_pbtxt_values_and_fps_assumed():
    m = read_markers(MP / "mediapipe_testdata_pose_landmarks.pbtxt")
    np.testing.assert_allclose(m.positions[0, 0], [0.46507242, 0.41610304, -0.14999297])
    np.testing.assert_allclose(m.visibility[0, 0], 0.99998844)
    assert any("assumed 30 fps" in n for n in m.provenance["notes"])


def lm(i, k=0.0):
    return {"x": 0.3 + 0.01 * i + k, "y": 0.4 + 0.005 * i, "z": -0.1, "visibility": 0.9}


def frame(k=0.0):
    return [lm(i, k) for i in range(33)]


def world(k=0.0):
    return [{"x": 0.01 * (i - 16) + k, "y": -0.02 * i, "z": 0.0, "visibility": 0.9}
            for i in range(33)]


def write(tmp_path, name, obj):
    p = tmp_path / name
    p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return p


@pytest.mark.parametrize("layout,obj,frames,lost", [
    ("A0", frame(), 1, []),
    ("A1", [frame(), frame(0.01)], 2, []),
    ("A2", [{"frame": 10, "landmarks": frame()}, {"frame": 13, "landmarks": frame(0.03)}],
     4, [1, 2]),
    ("B1", {"fps": 25, "frames": [[[0.1 * i, 0.2, 0.3, 1] for i in range(33)], None]}, 2, [1]),
    ("T1", [{"pose_landmarks": [frame()], "pose_world_landmarks": [world()]},
            {"pose_landmarks": [], "pose_world_landmarks": []}], 2, [1]),
    ("T1", {"0": {"pose_landmarks": [frame()], "pose_world_landmarks": [world()]},
            "40": {"pose_landmarks": [frame(0.01)], "pose_world_landmarks": [world(0.01)]}},
     2, []),
    ("J1", [{"landmarks": [frame()], "worldLandmarks": [world()], "timestamp": 0},
            {"landmarks": [frame()], "worldLandmarks": [world()], "timestamp": 33}], 2, []),
    ("J1", {"poseLandmarks": frame(), "poseWorldLandmarks": world()}, 1, []),
    ("P0", {"landmark": frame()}, 1, []),
    ("P0", [{"landmark": frame()}, {}], 2, [1]),
])
def test_every_json_layout(tmp_path, layout, obj, frames, lost):
    m = read_markers(write(tmp_path, "x.json", obj), fps=30)
    assert m.provenance["layout"] == layout
    assert m.n_frames == frames and m.n_markers == 33
    assert np.flatnonzero(m.missing.all(axis=1)).tolist() == lost


def test_a2_gap_is_not_shifted(tmp_path):
    p = write(tmp_path, "a2.json", [{"frame": 0, "landmarks": frame()},
                                    {"frame": 3, "landmarks": frame(0.05)}])
    m = read_markers(p, fps=10)
    assert m.positions[3, 0, 0] == pytest.approx(0.35) and m.time[3] == pytest.approx(0.3)


def test_tasks_spaces_and_timestamps(tmp_path):
    obj = {"0": {"pose_landmarks": [frame()], "pose_world_landmarks": [world()]},
           "40": {"pose_landmarks": [frame(0.01)], "pose_world_landmarks": [world(0.01)]}}
    p = write(tmp_path, "t1.json", obj)
    w = read_markers(p)
    assert w.space == "world" and w.rate == pytest.approx(25.0)
    assert "image" in w.other_spaces
    i = read_markers(p, space="image", image_size=(640, 480))
    assert i.space == "pixels" and i.positions[0, 0, 0] == pytest.approx(0.3 * 640)
    mir = read_markers(p, space="image", mirror=True)
    # left shoulder of the mirrored frame is the right shoulder of the original, x flipped
    assert mir.positions[0, 11, 0] == pytest.approx(1 - i.positions[0, 12, 0] / 640)


def test_protobuf_text_p0(tmp_path):
    text = "\n".join(f"landmark {{ x: {0.1 + i / 100} y: 0.5 z: -0.2 visibility: 0.9 }}"
                     for i in range(33))
    m = read_markers(write(tmp_path, "p0.pbtxt", text))
    assert m.provenance["layout"] == "P0" and m.positions[0, 32, 0] == pytest.approx(0.42)


def test_openpose_folder_with_nan_tokens(tmp_path):
    d = tmp_path / "op"
    d.mkdir()
    for k in (0, 1, 3):
        kp = []
        for i in range(33):
            kp += [100.0 + i + k, 200.0 + i, 0.9]
        (d / f"video_{k:012d}_keypoints.json").write_text(
            json.dumps({"people": [{"pose_keypoints_2d": kp}]}))
    (d / "video_000000000002_keypoints.json").write_text(
        '{"people": [{"pose_keypoints_2d": [' + ", ".join(["NaN"] * 99) + "]}]}")
    m = read_markers(d, fps=30)
    assert m.provenance["layout"] == "O1" and m.n_frames == 4 and m.space == "pixels"
    assert m.missing[2].all() and not m.missing[3].any()
    assert m.positions[3, 0, 0] == pytest.approx(103.0)


def test_wide_csv_c1_with_lying_header(tmp_path):
    head = "class," + ",".join(f"x{i},y{i},z{i},v{i}" for i in range(1, 25))
    rows = ["wave," + ",".join(f"{0.1 + j / 100},0.5,-0.1,0.9" for j in range(33))
            for _ in range(3)]
    m = read_markers(write(tmp_path, "c1.csv", "\n".join([head, *rows])), fps=30)
    assert m.provenance["layout"] == "C1" and m.n_frames == 3 and m.n_markers == 33


@pytest.mark.parametrize("obj", [{"hello": 1}, [1, 2, 3], {"frames": [[1, 2]]}])
def test_unknown_json_refused_with_expectation(tmp_path, obj):
    with pytest.raises(FormatError, match="expected") as exc:
        read_markers(write(tmp_path, "u.json", obj))
    assert "u.json" in str(exc.value)


def test_wrong_space_names_the_available(tmp_path):
    p = write(tmp_path, "a1.json", [frame()])
    with pytest.raises(FormatError, match="no world landmarks.*image"):
        read_markers(p, space="world")


def test_sample_matches_its_forward_model(make_samples):
    m = read_markers(make_samples.HERE / "arm_head_exercise.mediapipe.json")
    assert m.provenance["layout"] == "T1" and m.rate == pytest.approx(30.0, abs=1e-3)
    t = np.arange(300) / 30.0
    truth = make_samples.pepper_landmarks(t, make_samples.pepper_angles(t))
    seen = ~m.missing
    err = np.linalg.norm(m.positions - truth, axis=2)[seen]
    assert np.median(err) < 0.01 and err.max() < 0.03  # 4 mm noise per axis
    assert int(m.missing.all(axis=1).sum()) == 8

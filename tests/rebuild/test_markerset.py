"""Marker sets: the shipped TOML files, matching real labels, user files."""

from __future__ import annotations

import pytest
from conftest import C3D, MP, SAMPLES

from mocaptk import MocaptkError
from mocaptk.io import read_markers
from mocaptk.io.mediapipe import landmark_labels
from mocaptk.rebuild import builtin_markersets, choose_markerset, load_markerset


def test_builtin_sets_load_and_are_consistent():
    assert set(builtin_markersets()) >= {"plugin_gait_upper", "plugin_gait_full",
                                         "mediapipe_pose33"}
    upper, full = load_markerset("plugin_gait_upper"), load_markerset("plugin_gait_full")
    assert set(upper.markers) < set(full.markers)
    assert {c.name for c in full.clusters} >= {"head", "thorax", "pelvis"}
    head = next(c for c in upper.clusters if c.name == "head")
    assert head.rigid and head.parallelogram == (("RBHD", "LFHD"), ("RFHD", "LBHD"))
    assert {d.marker for d in upper.distances} == {"LFIN", "RFIN"}
    assert all(d.eps == 0.003 for d in upper.distances)
    mp = load_markerset("mediapipe_pose33")
    assert mp.markers == tuple(landmark_labels())


@pytest.mark.parametrize("path, expected", [
    (SAMPLES / "wave_figure8.c3d", "plugin_gait_upper"),
    (C3D / "btk_shd01.c3d", "plugin_gait_full"),  # upper body plus the pelvis markers
    (C3D / "ktk_tennis_serve.c3d", "plugin_gait_full"),  # prefix "Derrick:" removed
    (C3D / "pycgm_Movement_trial.c3d", "plugin_gait_full"),
    (C3D / "cmu_135_02.c3d", "cmu_41"),  # all 41 labels
    (C3D / "hdm05_HDM_bd_05-01_01_120.c3d", "cmu_41"),
    (C3D / "ezc3d_Qualisys.c3d", None),  # ISB labels: donors from the data
    (MP / "2dto3d_pose_world_data.json", "mediapipe_pose33"),
])
def test_automatic_choice_from_real_labels(path, expected):
    m = read_markers(path, fps=30.0) if path.suffix == ".json" else read_markers(path)
    ms = choose_markerset(m.labels)
    assert (ms.name if ms else None) == expected


def test_aliases_and_case_are_matched():
    full = load_markerset("plugin_gait_full")
    cols = full.match(["lfra", "RBAC", "LFHD", "SACRUM"])
    assert cols == {"LFRM": 0, "RBAK": 1, "LFHD": 2, "SACR": 3}


def test_user_file_extends_a_builtin(tmp_path):
    p = tmp_path / "lab.toml"
    p.write_text('name = "lab"\nextends = "plugin_gait_upper"\nmarkers = ["LHAND"]\n'
                 '[[clusters]]\nname = "left_hand2"\nmarkers = ["LWRA", "LWRB", "LHAND"]\n'
                 'rigid = false\n')
    ms = load_markerset(p)
    assert ms.name == "lab" and "LHAND" in ms.markers
    assert any(c.name == "left_hand2" for c in ms.clusters)
    assert any(c.name == "head" for c in ms.clusters)


@pytest.mark.parametrize("text, words", [
    ('markers = ["A", "B", "C"]\n[[clusters]]\nname = "x"\nmarkers = ["A", "B", "Z"]\n',
     "not in the set: Z"),
    ('markers = ["A", "B"]\n[[clusters]]\nname = "x"\nmarkers = ["A", "B"]\n',
     "at least three"),
    ('markrs = ["A"]\n', "unknown keys"),
    ('markers = ["A", "B"\n', "not valid TOML"),
])
def test_bad_user_files_name_the_file_and_field(tmp_path, text, words):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(MocaptkError) as err:
        load_markerset(p)
    assert words in str(err.value) and str(p) in str(err.value)


def test_unknown_name_lists_the_builtins():
    with pytest.raises(MocaptkError, match="plugin_gait_upper"):
        load_markerset("plug_in_gait")

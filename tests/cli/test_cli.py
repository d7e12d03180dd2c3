"""The CLI end to end: info, convert, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import C3D, MP, ROOT

from mocaptk.cli import main
from mocaptk.io import read_markers


def run(*args, cwd=None):
    return subprocess.run([sys.executable, str(ROOT / "cli.py"), *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def test_info_json_fields(capsys):
    assert main(["info", str(C3D / "pycgm_Movement_trial.c3d"), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    for key in ("format", "layout", "rate_hz", "n_frames", "n_markers", "labels",
                "missing_fraction", "markers", "events"):
        assert key in s
    assert (s["format"], s["rate_hz"], s["n_frames"], s["n_markers"]) == ("c3d", 120, 323, 157)
    assert max(d["longest_gap_frames"] for d in s["markers"].values()) == 176
    m = read_markers(C3D / "pycgm_Movement_trial.c3d")
    assert s["missing_fraction"] == pytest.approx(m.missing.mean())
    assert s["analog"]["channels"] == 69


def test_info_mediapipe_says_fps_assumed(capsys):
    assert main(["info", str(MP / "dance_pose_data.json"), "--json"]) == 0
    out = capsys.readouterr()
    s = json.loads(out.out)
    assert s["layout"] == "A1" and s["n_markers"] == 33 and s["n_frames"] == 701
    assert "assumed 30 fps" in out.err


def test_info_text_runs_as_python_m(tmp_path):
    r = subprocess.run([sys.executable, "-m", "mocaptk", "info", str(C3D / "ezc3d_Qualisys.c3d")],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0 and "200 Hz" in r.stdout and "LHS" in r.stdout


def test_convert_and_force(tmp_path):
    out = tmp_path / "o.parquet"
    assert main(["convert", str(C3D / "btk_shd01.c3d"), str(out)]) == 0
    assert read_markers(out).n_frames == 237
    assert main(["convert", str(C3D / "btk_shd01.c3d"), str(out)]) == 2  # exists
    assert main(["convert", str(C3D / "btk_shd01.c3d"), str(out), "--force"]) == 0


def test_convert_mediapipe_image_space_csv(tmp_path):
    out = tmp_path / "img.csv"
    assert main(["convert", str(MP / "dance_pose_data.json"), str(out), "--fps", "30",
                 "--image-size", "720", "1280"]) == 0
    m = read_markers(out)
    assert m.space == "pixels" and m.rate == 30 and 100 < np.nanmax(m.positions[..., 1]) < 1280


def _bad_inputs(tmp):
    (tmp / "empty.c3d").write_bytes(b"")
    (tmp / "csv.c3d").write_text("frame,time,A_x,A_y,A_z\n1,0,1,2,3\n")
    (tmp / "trunc.c3d").write_bytes((C3D / "btk_shd01.c3d").read_bytes()[:700])
    data = bytearray((C3D / "btk_shd01.c3d").read_bytes())
    data[512 + 3] = 42  # processor type byte
    (tmp / "corrupt.c3d").write_bytes(bytes(data))
    (tmp / "unknown.json").write_text('{"hello": "world"}')
    (tmp / "garbage.bin").write_bytes(bytes(range(256)) * 4)
    return ["missing.c3d", "empty.c3d", "csv.c3d", "trunc.c3d", "corrupt.c3d", "unknown.json",
            "garbage.bin"]


@pytest.mark.parametrize("index", range(7))
def test_bad_input_one_line_exit_2_nothing_left(tmp_path, index):
    name = _bad_inputs(tmp_path)[index]
    out = tmp_path / "out" / "x.parquet"
    out.parent.mkdir()
    r = run("convert", tmp_path / name, out)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mocaptk: error: {tmp_path / name}: ")
    assert "Traceback" not in r.stderr
    assert list(out.parent.iterdir()) == []
    r = run("info", tmp_path / name)
    assert r.returncode == 2 and r.stderr.count("\n") == 1


def test_failed_write_leaves_nothing(tmp_path, monkeypatch):
    """A writer that dies half way leaves neither the output nor its temporary file."""
    import mocaptk.io.table as table

    def boom(m, path):
        open(path, "w").write("half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(table, "write_markers_csv", boom)
    with pytest.raises(RuntimeError):
        main(["convert", str(C3D / "btk_shd01.c3d"), str(tmp_path / "o.csv")])
    assert list(tmp_path.iterdir()) == []


def test_never_overwrites_input(tmp_path):
    src = tmp_path / "in.c3d"
    src.write_bytes((C3D / "btk_shd01.c3d").read_bytes())
    before = src.read_bytes()
    r = run("convert", src, src, "--force")
    assert r.returncode == 2 and "is the input" in r.stderr
    assert src.read_bytes() == before


def test_unknown_output_extension(tmp_path):
    r = run("convert", C3D / "btk_shd01.c3d", tmp_path / "o.xlsx")
    assert r.returncode == 2 and ".c3d" in r.stderr and not (tmp_path / "o.xlsx").exists()


def test_clean_writes_file_report_and_summary(tmp_path, capsys):
    out, rep = tmp_path / "clean.parquet", tmp_path / "report.json"
    assert main(["clean", str(ROOT / "sample_data" / "wave_figure8.c3d"), str(out),
                 "--report", str(rep)]) == 0
    err = capsys.readouterr().err
    assert "marker set: plugin_gait_upper" in err and "filled by" in err
    assert "rebuilding" not in err  # the progress bar only on a terminal
    m = read_markers(out)
    assert not m.missing.any() and (m.filled_by > 0).sum() == 970
    report = json.loads(rep.read_text())
    assert sum(report["filled_samples"].values()) == 970
    assert report["params"]["max_gap"] == "0.5s"
    # the same again needs --force, and nothing is changed meanwhile
    before = out.read_bytes()
    assert main(["clean", str(ROOT / "sample_data" / "wave_figure8.c3d"), str(out)]) == 2
    assert out.read_bytes() == before


def test_the_readme_clean_example_prints_what_clean_prints(tmp_path, capsys, monkeypatch):
    """The README's worked example of ``mocaptk clean``, run: the same lines."""
    text = (ROOT / "README.md").read_text()
    command = "$ mocaptk clean sample_data/wave_figure8.c3d wave_clean.parquet --report report.json\n"
    shown = text[text.index(command) + len(command):].split("```")[0].strip().splitlines()
    monkeypatch.chdir(tmp_path)
    assert main(["clean", str(ROOT / "sample_data" / "wave_figure8.c3d"), "wave_clean.parquet",
                 "--report", "report.json"]) == 0
    assert capsys.readouterr().err.strip().splitlines() == shown


def test_clean_bad_options_are_one_line_errors(tmp_path, capsys):
    src = str(ROOT / "sample_data" / "wave_figure8.c3d")
    assert main(["clean", src, str(tmp_path / "a.csv"), "--markerset", "nope"]) == 2
    assert "built-in sets are" in capsys.readouterr().err
    assert main(["clean", src, str(tmp_path / "a.csv"), "--max-gap", "soon"]) == 2
    assert "cannot read the duration" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_ik_writes_a_trajectory_that_matches_the_library(tmp_path, capsys):
    from mocaptk.ik import arm_angles
    from mocaptk.io import read

    out = tmp_path / "shd.parquet"
    assert main(["ik", str(C3D / "btk_shd01.c3d"), "--robot", "icub", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "singular:" in err and "out of range:" in err and "14 joints of icub" in err
    traj = read(out)
    expect = arm_angles(read_markers(C3D / "btk_shd01.c3d"), "icub")
    assert traj.joint_names == expect.joint_names and traj.robot == "icub"
    np.testing.assert_array_equal(traj.positions, expect.positions)
    np.testing.assert_array_equal(traj.flags["singular"], expect.flags["singular"])
    assert traj.provenance["stages"][-1]["ik"]["solver"] == "auto"
    # an existing output is kept unless --force
    assert main(["ik", str(C3D / "btk_shd01.c3d"), "-o", str(out)]) == 2


def test_ik_pepper_csv_and_nao(tmp_path):
    import pandas as pd

    out = tmp_path / "pepper.csv"
    assert main(["ik", str(ROOT / "sample_data" / "arm_head_exercise.mediapipe.json"),
                 "--robot", "pepper", "--method", "paper", "-o", str(out)]) == 0
    df = pd.read_csv(out, comment="#")
    assert list(df.columns[:3]) == ["time", "LShoulderPitch", "LShoulderRoll"]
    assert "flag.out_of_range" in df.columns
    out2 = tmp_path / "nao.parquet"
    assert main(["ik", str(MP / "2dto3d_pose_world_data.json"), "--robot", "nao",
                 "-o", str(out2)]) == 0


def test_ik_errors_are_one_line(tmp_path):
    r = run("ik", C3D / "btk_shd01.c3d", "--robot", "asimo", "-o", tmp_path / "x.csv")
    assert r.returncode == 2 and "unknown robot 'asimo'" in r.stderr
    assert "Traceback" not in r.stderr
    r = run("ik", MP / "dance_pose_data.json", "--robot", "icub", "-o", tmp_path / "x.csv")
    assert r.returncode == 2 and "need markers" in r.stderr
    assert not (tmp_path / "x.csv").exists()


def test_robots_lists_and_shows_limits(capsys):
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    assert "icub" in out and "pepper" in out and "nao" in out
    assert main(["robots", "nao", "--velocity", "no_load"]) == 0
    out = capsys.readouterr().out
    assert "LKneePitch" in out and "no-load" in out


def test_help_and_info_do_not_load_the_rebuilder():
    """``mocaptk --help`` and ``mocaptk info`` stay light: the rebuilder's scipy and numba
    are imported by the commands that rebuild (they took 0.8 s of every call)."""
    code = ("import sys; from mocaptk.cli import main; "
            f"main(['info', {str(C3D / 'cmu_135_02.c3d')!r}]); "
            "print(sorted(m for m in ('numba', 'scipy.interpolate', 'mocaptk.rebuild.solver') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "5202 frames" in out
    assert out.strip().splitlines()[-1] == "[]"

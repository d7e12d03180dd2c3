"""``retarget`` end to end: real recordings to iCub and Pepper, limits never left, the
fidelity report, the configuration and the CLI."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from conftest import C3D, MP, SAMPLES
from helpers.trajectories import limits, make
from hypothesis import given, settings
from hypothesis import strategies as st

from mocaptk.adapt import butterworth, cosine_scale, guard, pollard
from mocaptk.cli import main
from mocaptk.errors import MissingMarkersError, MocaptkError
from mocaptk.export import check_limits
from mocaptk.io import read, read_markers
from mocaptk.pipeline import load_config, retarget
from mocaptk.robot import load_robot
from mocaptk.timing import retime, with_home_moves


def read_quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(path)


def within_limits_densely(traj, lim, factor=10):
    """No NaN; positions and velocities inside the limits at ``factor`` x the rate."""
    assert np.isfinite(traj.positions).all()
    check_limits(traj, lim, dense=factor)  # raises when anything is outside


@pytest.mark.parametrize("path, robot", [
    (C3D / "btk_shd01.c3d", "icub"),
    (SAMPLES / "arm_head_exercise.mediapipe.json", "pepper"),
    (MP / "2dto3d_pose_world_data.json", "pepper"),
])
def test_real_recordings_end_to_end(path, robot):
    rob = load_robot(robot)
    result = retarget(read_quiet(path), rob)
    final, lim = result.final, rob.limits()
    within_limits_densely(final, lim)
    # the final pose is as close to the human's as the IK clamped into the range (out of
    # reach, the nearest pose inside it), to 2.5 deg: the low-pass after the IK turns a
    # hand held at iCub's narrow wrist ranges by up to that
    segs = result.fidelity["segments"]
    assert segs and all(s["final"]["median_deg"] <= s["clamped_ik"]["median_deg"] + 2.5
                        for s in segs.values()), segs
    assert result.fidelity["headline"].startswith("worst segment")
    # the approach and return moves carry no capture time; the rest plays it forward
    src = final.source_time[np.isfinite(final.source_time)]
    assert np.all(np.diff(src) >= -1e-9)
    assert src[0] == pytest.approx(result.ik.time[0], abs=1e-6)
    assert src[-1] == pytest.approx(result.ik.time[-1], abs=1e-6)
    stages = [next(iter(s)) for s in final.provenance["stages"]]
    assert stages[-7:] == ["denoise", "ik", "smooth", "saturate", "guard", "timing",
                           "home_moves"]
    assert set(result.seconds) >= {"denoise", "ik", "smooth", "saturate", "timing"}


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 10_000), v=st.floats(0.2, 3.0), a=st.floats(1.0, 20.0),
       noise=st.floats(0.0, 0.05))
def test_adapted_and_timed_trajectories_never_leave_the_limits(seed, v, a, noise):
    """Random joint motions (wider than the range, with noise) through every stage after
    the IK: no NaN, no position or velocity outside the limits at 10x the output rate."""
    rng = np.random.default_rng(seed)
    T = 200
    t = np.arange(T) / 50.0
    q = np.stack([1.5 * np.sin(2 * np.pi * rng.uniform(0.2, 2) * t + rng.uniform(0, 6))
                  + rng.normal(0, noise, T) for _ in range(3)], 1)
    tr = make(q, rate=50.0)
    lim = limits(tr.joint_names, lo=-1.0, hi=1.2, v=v, a=a, j=10 * a)

    class Stub:  # a robot with no human-range table: ranges from the recording
        name, retarget = "stub", {}

    out = guard(pollard(cosine_scale(butterworth(tr), Stub, lim, human="recording"), lim),
                lim)
    final = with_home_moves(retime(out, lim), Stub, lim)
    within_limits_densely(final, lim)


def test_naoqi_output_is_consistent(tmp_path):
    out = tmp_path / "pepper.naoqi.json"
    assert main(["retarget", str(SAMPLES / "arm_head_exercise.mediapipe.json"), "--robot",
                 "pepper", "-o", str(out), "--report", str(tmp_path / "r.json")]) == 0
    data = json.loads(out.read_text())
    lim = load_robot("pepper").limits()
    assert len(data["names"]) == len(data["angleLists"]) == len(data["timeLists"])
    for name, angles, times in zip(data["names"], data["angleLists"], data["timeLists"]):
        assert np.all(np.diff(times) > 0) and times[0] > 0
        i = lim.index(name)
        assert lim.lower[i] <= min(angles) and max(angles) <= lim.upper[i]
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["preserve"] == "pose" and report["timing"]["playback_ratio"] >= 1.0
    assert set(report["joints"]) == set(data["names"])
    assert set(report["segments"]) == {f"{s}_{g}" for s in ("left", "right")
                                       for g in ("upper_arm", "forearm")}


def test_config_init_and_override(tmp_path, capsys):
    path = tmp_path / "session.toml"
    assert main(["config", "init", str(path)]) == 0
    text = path.read_text()
    assert "[pollard]" in text and "cutoff_hz = 6.0" in text and "#" in text
    assert load_config([path]) == load_config()
    trial = tmp_path / "trial.toml"
    trial.write_text("[timing]\ntiming = \"optimal\"\n[smooth]\nfilter = \"none\"\n")
    cfg = load_config([path, trial])
    assert cfg["timing"]["timing"] == "optimal" and cfg["smooth"]["filter"] == "none"
    assert cfg["pollard"]["ks"] == 0.25
    bad = tmp_path / "bad.toml"
    bad.write_text("[pollard]\nstiffness = 3\n")
    with pytest.raises(MocaptkError, match="has no parameter 'stiffness'"):
        load_config([bad])
    out = tmp_path / "icub.csv"
    assert main(["retarget", str(C3D / "btk_shd01.c3d"), "--config", str(path), "--config",
                 str(trial), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "worst segment" in err and "time per stage" in err
    traj = read(out)
    timing = next(s for s in traj.provenance["stages"] if "timing" in s)["timing"]
    assert timing["timing"] == "optimal" and "source_sha256" in traj.provenance
    assert main(["config", "init", str(path)]) == 2  # exists: not overwritten


def test_decimation_baseline_runs():
    cfg = load_config()
    cfg["timing"]["method"] = "decimate"
    cfg["timing"]["decimate"] = 3
    result = retarget(read_quiet(SAMPLES / "arm_head_exercise.mediapipe.json"), "pepper",
                      config=cfg)
    assert result.final.n_frames < result.ik.n_frames
    assert np.isfinite(result.final.positions).all()


# ------------------------------------------------------------ fidelity of the two modes
FIDELITY_FILES = {"btk_shd01": C3D / "btk_shd01.c3d",
                  "pycgm_Movement_trial": C3D / "pycgm_Movement_trial.c3d",
                  "wave_figure8": SAMPLES / "wave_figure8.c3d"}
_RUNS: dict = {}


def run_mode(name, preserve):
    if (name, preserve) not in _RUNS:
        _RUNS[name, preserve] = retarget(read_quiet(FIDELITY_FILES[name]), "icub",
                                         config=load_config(preserve=preserve))
    return _RUNS[name, preserve]


@pytest.mark.parametrize("name", list(FIDELITY_FILES))
def test_preserve_pose_keeps_the_human_pose_and_plays_near_the_velocity_bound(name):
    r = run_mode(name, "pose")
    rep = r.fidelity
    within_limits_densely(r.final, r.limits)
    for seg, s in rep["segments"].items():
        # where the robot can reach the pose, it takes it
        if s["reachable_share"] > 0:
            assert s["reachable_final"]["median_deg"] < 3.0, seg
            assert s["reachable_final"]["p95_deg"] < 10.0, seg
        # elsewhere it comes as close as the IK clamped into its range (see above)
        assert s["final"]["median_deg"] <= s["clamped_ik"]["median_deg"] + 2.5, seg
    tm = rep["timing"]
    assert tm["playback_ratio"] <= 1.3 * tm["bound_ratio"]
    assert tm["playback_ratio"] >= 1.0 - 1e-6  # never faster than the human


def test_the_samples_still_phases_play_at_real_time():
    """wave_figure8's person stands still for 0-2 s, about 9.2-9.8 s and after 19.2 s
    (sample_data/make_samples.py): noise must not slow those down."""
    f = run_mode("wave_figure8", "pose").final
    body = np.isfinite(f.source_time)
    st, tt = f.source_time[body], f.time[body]
    for a, b in ((0.2, 1.8), (9.2, 9.8), (19.2, 19.8)):
        i, j = np.searchsorted(st, [a, b])
        assert (st[j] - st[i]) / (tt[j] - tt[i]) >= 0.95, (a, b)


@pytest.mark.parametrize("name", list(FIDELITY_FILES))
def test_preserve_timing_plays_on_the_capture_clock_within_the_limits(name):
    r = run_mode(name, "timing")
    f, lim = r.final, r.limits
    within_limits_densely(f, lim)
    body = np.isfinite(f.source_time)
    played = f.time[body][-1] - f.time[body][0]
    assert played == pytest.approx(r.ik.time[-1] - r.ik.time[0], abs=1e-9)
    np.testing.assert_allclose(np.diff(f.source_time[body]), np.diff(f.time[body]))
    # the body is velocity- and acceleration-limited (the Pollard filter, both passes)
    sel = lim.select(f.joint_names)
    qb, tb = f.positions[body], f.time[body]
    v = np.diff(qb, axis=0) / np.diff(tb)[:, None]
    assert np.all(np.abs(v) <= sel.velocity * (1 + 1e-9))
    a = np.diff(v, axis=0) / np.diff(tb)[1:, None]
    assert np.all(np.abs(a) <= sel.acceleration * (1 + 1e-6))
    for seg, s in r.fidelity["segments"].items():
        if s["reachable_share"] > 0:
            assert s["reachable_final"]["median_deg"] < 8.0, seg


def test_the_paper001_preset_keeps_the_seeds_chain():
    r = retarget(read_quiet(C3D / "btk_shd01.c3d"), "icub",
                 config=load_config(preset="paper001"))
    stages = [next(iter(s)) for s in r.final.provenance["stages"]]
    assert stages[-5:] == ["ik", "smooth", "scale", "pollard", "guard"] or \
        stages[-6:-1] == ["ik", "smooth", "scale", "pollard", "guard"]
    assert "denoise" not in stages and "saturate" not in stages
    smooth = next(s for s in r.final.provenance["stages"] if "smooth" in s)["smooth"]
    assert smooth == {"filter": "moving_average", "taps": 4, "zero_phase": False}
    body = np.isfinite(r.final.source_time)
    assert r.final.time[body][-1] - r.final.time[body][0] == pytest.approx(
        r.ik.time[-1] - r.ik.time[0])
    within_limits_densely(r.final, r.limits)


@pytest.mark.parametrize("name, robot", [("btk_shd01", "pepper"),
                                         ("ktk_tennis_serve", "icub")])
def test_the_paper001_preset_exports_inside_the_limits(name, robot):
    # the export check refused these: btk_shd01's return home swung Pepper's right elbow
    # roll 0.06 deg past its range (ruckig braking from the last frame's velocity), and
    # the Pollard runs on the capture's clock stalled 0.5-0.8 % over iCub's wrist speed
    r = retarget(read_quiet(C3D / f"{name}.c3d"), robot, config=load_config(preset="paper001"))
    within_limits_densely(r.final, r.limits)


def test_a_template_written_by_config_init_does_not_pin_the_mode(tmp_path):
    """`mocaptk config init` writes the mode-dependent lines commented (#~), so a session
    file made from it still follows --preserve and --preset."""
    path = tmp_path / "session.toml"
    assert main(["config", "init", str(path)]) == 0
    timing = load_config([path], preserve="timing")
    assert timing["pollard"]["enabled"] is True and timing["timing"]["method"] == "none"
    paper = load_config([path], preset="paper001")
    assert paper["scale"]["method"] == "cosine" and paper["denoise"]["cutoff_hz"] == 0.0
    pinned = tmp_path / "pinned.toml"
    pinned.write_text(path.read_text().replace('#~ method = "toppra"', 'method = "toppra"'))
    assert load_config([pinned], preserve="timing")["timing"]["method"] == "toppra"


def test_typed_settings_have_the_template_keys_and_check_values():
    import dataclasses

    from mocaptk.errors import ConfigError
    from mocaptk.pipeline.config import defaults
    from mocaptk.pipeline.settings import Settings, settings

    d = defaults()
    sections = {f.name: f.type for f in dataclasses.fields(Settings)}
    assert set(sections) == set(d)
    c = settings()
    for name in d:
        assert {f.name for f in dataclasses.fields(getattr(c, name))} == set(d[name]), name
        for key, value in d[name].items():
            assert getattr(getattr(c, name), key) == value, (name, key)
    assert settings({"saturate": {"knee_deg": 3}}).saturate.knee_deg == 3.0  # int for float
    assert settings({"retarget": {"preserve": "timing"}}).pollard.enabled is True
    with pytest.raises(ConfigError, match=r"\[saturate\] knee_deg must be a number"):
        settings({"saturate": {"knee_deg": "wide"}})
    with pytest.raises(ConfigError, match=r"\[ik\] arm must be one of left, right, both"):
        settings({"ik": {"arm": "third"}})
    with pytest.raises(ConfigError, match=r"\[smooth\] taps must be a whole number"):
        settings({"smooth": {"taps": True}})


@pytest.mark.parametrize("robot", ["icub", "pepper", "nao"])
def test_missing_markers_are_named_before_the_rebuild_starts(robot):
    """btk_Gait_MotionAnalysis has gaps, and one wrist marker per arm (RWRI) where the
    IK needs Plug-in Gait's two: the error names them before any stage has run."""
    m = read_quiet(C3D / "btk_Gait_MotionAnalysis.c3d")  # (its duplicate labels)
    assert m.has_gaps
    stages = []
    with pytest.raises(MissingMarkersError, match="WRA") as exc:
        retarget(m, robot, progress=stages.append)
    assert stages == []
    assert exc.value.path.endswith("btk_Gait_MotionAnalysis.c3d")


def test_inputs_retarget_cannot_use_are_named_with_the_file():
    """MediaPipe's own one-frame golden output is a pose, not a motion; image landmarks
    have no depth for NAO's legs. Each error names the file and what would do."""
    one = read_quiet(MP / "mediapipe_testdata_pose_landmarks.pbtxt")
    assert one.n_frames == 1
    with pytest.raises(MocaptkError, match="at least 2 frames") as exc:
        retarget(one, "pepper")
    assert exc.value.path.endswith("mediapipe_testdata_pose_landmarks.pbtxt")
    flat = read_quiet(MP / "bodylang_poses_long.csv")
    with pytest.raises(MocaptkError, match="pose_world_landmarks") as exc:
        retarget(flat, "nao")
    assert exc.value.path.endswith("bodylang_poses_long.csv")

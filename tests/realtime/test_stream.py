"""Real-time mode: the streaming retargeter against the off-line pipeline's causal
settings, robustness to bad input, and `mocaptk stream`."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest
from conftest import C3D, ROOT
from hypothesis import given, settings
from hypothesis import strategies as st

from mocaptk.adapt import cosine_scale, guard, moving_average, pollard, saturate
from mocaptk.adapt.guard import guard_bounds
from mocaptk.ik import arm_angles
from mocaptk.io import read_markers
from mocaptk.realtime import RealtimeRetargeter
from mocaptk.rebuild import fill_causal
from mocaptk.robot import load_robot

ICUB = load_robot("icub")


def quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(path)


def offline_causal(ik, robot):
    """The off-line pipeline with the real-time settings (``--preserve timing``, causal):
    causal moving average, smooth saturation, forward Pollard filter (velocity and
    acceleration), guard."""
    lim = robot.limits()
    assert np.isfinite(ik.positions).all()
    bounds = guard_bounds(lim.select(ik.joint_names))
    return guard(pollard(saturate(moving_average(ik, zero_phase=False), lim), lim,
                         direction="forward", acceleration=True, bounds=bounds),
                 lim).positions


def stream_all(rt, m):
    """Every command of ``rt`` fed ``m`` frame by frame."""
    commands = []
    for i in range(m.n_frames):
        commands += rt.step(float(m.time[i]), m.positions[i])
    return commands


def test_streaming_equals_the_offline_pipeline_with_causal_settings():
    m = quiet(C3D / "pycgm_Movement_trial.c3d")
    rt = RealtimeRetargeter(ICUB, m.labels, m.rate)
    targets = []
    for i in range(m.n_frames):
        rt.step(float(m.time[i]), m.positions[i])
        targets.append(rt.target.copy())
    ik = arm_angles(fill_causal(m), ICUB, causal=True)
    np.testing.assert_allclose(np.array(targets), offline_causal(ik, ICUB), rtol=0, atol=1e-12)


def within_limits(commands, lim, dt):
    q = np.array([c["q"] for c in commands])
    qd = np.array([c["qd"] for c in commands])
    assert np.isfinite(q).all() and np.isfinite(qd).all()
    assert np.all(q >= lim.lower - 1e-9) and np.all(q <= lim.upper + 1e-9)
    assert np.all(np.abs(qd) <= lim.velocity * (1 + 1e-6))
    acc = np.diff(qd, axis=0) / dt
    assert np.all(np.abs(acc) <= lim.acceleration * (1 + 1e-3) + 1e-6)
    jerk = np.diff(acc, axis=0) / dt
    assert np.all(np.abs(jerk) <= lim.jerk * (1 + 1e-3) + 1e-3)


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), drop=st.floats(0.0, 0.4), dup=st.floats(0.0, 0.2),
       swap=st.floats(0.0, 0.2), jump=st.floats(0.0, 0.05))
def test_every_command_stays_inside_the_limits_whatever_comes_in(seed, drop, dup, swap, jump):
    m = quiet(C3D / "btk_shd01.c3d")
    rng = np.random.default_rng(seed)
    frames = [(float(t), p.copy()) for t, p in zip(m.time, m.positions)]
    out = []
    for t, p in frames:
        p[rng.random(len(p)) < drop] = np.nan            # markers drop out
        if rng.random() < 0.05:
            p[:] = np.nan                                 # every marker missing
        if rng.random() < jump:
            p += rng.normal(0, 0.3, p.shape)              # an outlier jump
        out.append((t, p))
        if rng.random() < dup:
            out.append((t, p))                            # twice
    for i in range(len(out) - 1):                         # out of order
        if rng.random() < swap:
            out[i], out[i + 1] = out[i + 1], out[i]
    rt = RealtimeRetargeter(ICUB, m.labels, m.rate)
    commands = [c for t, p in out for c in rt.step(t, p)]
    assert len(commands) > 0.5 * m.n_frames
    within_limits(commands, rt.limits, rt.dt_out)
    times = [c["t"] for c in commands]
    assert np.all(np.diff(times) > 0)


def test_when_input_stops_the_robot_eases_to_a_stop():
    m = quiet(C3D / "btk_shd01.c3d")
    rt = RealtimeRetargeter(ICUB, m.labels, m.rate)
    for i in range(100):
        rt.step(float(m.time[i]), m.positions[i])
    t = float(m.time[99])
    empty = np.full_like(m.positions[0], np.nan)
    last = []
    for k in range(1, 600):  # nothing measured any more: the target is held
        last += rt.step(t + k / m.rate, empty)
    assert np.abs(last[-1]["qd"]).max() < 1e-6
    np.testing.assert_allclose(last[-1]["q"], rt.target, atol=1e-6)
    assert rt.step(t, m.positions[0]) == []  # a late frame changes nothing


def run_cli(*args, stdin=None):
    return subprocess.run([sys.executable, str(ROOT / "cli.py"), "stream", *map(str, args)],
                          input=stdin, capture_output=True, text=True)


def test_stream_cli_reads_json_lines_and_skips_bad_ones():
    m = quiet(C3D / "btk_shd01.c3d")
    lines = []
    for i in range(20):
        lines.append(json.dumps({"t": float(m.time[i]), "markers": {
            s: None if not np.isfinite(m.positions[i, j]).all() else
            [float(x) * 1000 for x in m.positions[i, j]] for j, s in enumerate(m.labels)}}))
    lines.insert(5, "not json")
    lines.insert(9, json.dumps({"t": 1.0, "markers": {"LSHO": [1, 2]}}))
    r = run_cli("--units", "mm", "--rate", m.rate, stdin="\n".join(lines) + "\n")
    assert r.returncode == 0, r.stderr
    assert "line 6" in r.stderr and "line 10" in r.stderr
    out = [json.loads(x) for x in r.stdout.splitlines()]
    assert len(out) == 20
    assert set(out[0]["q"]) == set(ICUB.retarget["arms"]["left"]["joints"]
                                   + ICUB.retarget["arms"]["right"]["joints"])


def test_stream_replay_fast():
    r = run_cli("--replay", C3D / "btk_shd01.c3d", "--fast")
    assert r.returncode == 0, r.stderr
    assert len(r.stdout.splitlines()) == 237
    assert "frames/s" in r.stderr


@pytest.mark.parametrize("space, size", [("world", None), ("image", (1280, 720))])
def test_pepper_streaming_from_landmarks_equals_the_offline_causal_pipeline(space, size):
    from conftest import SAMPLES

    from mocaptk.ik.pepper import pepper_angles

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(SAMPLES / "arm_head_exercise.mediapipe.json", space=space)
    m = m.replace(rate=1.0 / float(np.median(np.diff(m.time))))  # one clock for both
    pepper = load_robot("pepper")
    rt = RealtimeRetargeter(pepper, m.labels, m.rate, record=True, space=space,
                            image_size=size)
    commands = stream_all(rt, m)
    ik = pepper_angles(fill_causal(m), pepper, causal=True, image_size=size)
    np.testing.assert_allclose(np.array(rt.targets), offline_causal(ik, pepper), rtol=0,
                               atol=1e-12)
    within_limits(commands, rt.limits, rt.dt_out)
    # the first half second calibrates the initial pose: the robot holds its home
    assert len(commands) == m.n_frames


@pytest.mark.parametrize("space", ["world", "image"])
def test_stream_cli_landmarks_for_pepper(space):
    from conftest import SAMPLES

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(SAMPLES / "arm_head_exercise.mediapipe.json", space=space)
    lines = [json.dumps({"t": float(m.time[i]), "landmarks": [] if np.isnan(p).all() else
                         [[float(a) for a in r] + [1.0] for r in p]})
             for i, p in enumerate(m.positions[:40])]
    extra = ("--space", "image", "--image-size", 1280, 720) if space == "image" else ()
    r = run_cli("--robot", "pepper", "--source", "landmarks", "--rate", 30, *extra,
                stdin="\n".join(lines) + "\n")
    assert r.returncode == 0, r.stderr
    out = [json.loads(x) for x in r.stdout.splitlines()]
    assert len(out) == 40 and "HeadYaw" in out[-1]["q"]
    # past the half-second calibration the robot leaves its home pose
    assert out[-1]["q"] != out[0]["q"]


def test_stream_logs_to_rerun(tmp_path):
    from rerun.chunk import RrdReader

    rrd = tmp_path / "s.rrd"
    r = run_cli("--replay", C3D / "btk_shd01.c3d", "--fast", "--rrd", rrd)
    assert r.returncode == 0, r.stderr
    rows = {}
    for ch in RrdReader(str(rrd)).stream():
        if not ch.is_static:
            rows[ch.entity_path] = rows.get(ch.entity_path, 0) + ch.to_record_batch().num_rows
    assert rows["/joints/streamed/l_elbow"] == 237
    assert any(e.startswith("/robot/") and e.endswith("/l_elbow") for e in rows)


@pytest.mark.parametrize("source", ["landmarks", "markers"])
def test_nao_streaming_equals_the_offline_causal_pipeline(source):
    from conftest import SAMPLES

    from mocaptk.ik.nao import nao_angles

    m = quiet(SAMPLES / "arm_head_exercise.mediapipe.json" if source == "landmarks"
              else C3D / "pycgm_Movement_trial.c3d")  # full-body Plug-in Gait
    m = m.replace(rate=1.0 / float(np.median(np.diff(m.time))))
    nao = load_robot("nao")
    rt = RealtimeRetargeter(nao, m.labels, m.rate, record=True, space=m.space)
    commands = stream_all(rt, m)
    ik = nao_angles(fill_causal(m), nao, causal=True)
    assert rt.names == ik.joint_names
    np.testing.assert_allclose(np.array(rt.targets), offline_causal(ik, nao), rtol=0,
                               atol=1e-12)
    within_limits(commands, rt.limits, rt.dt_out)
    assert len(commands) == m.n_frames


def test_ctrl_c_ends_a_live_stream_and_completes_its_recording(tmp_path):
    import signal
    import time

    from rerun.chunk import RrdReader

    m = quiet(C3D / "btk_shd01.c3d")
    rrd = tmp_path / "live.rrd"
    # a shell's background job inherits SIGINT ignored, and Python then keeps ignoring
    # it: the stream gets the default disposition, as a terminal's foreground job has
    proc = subprocess.Popen([sys.executable, str(ROOT / "cli.py"), "stream", "--rate", "250",
                             "--rrd", str(rrd)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for i in range(100):
        frame = {s: (None if np.isnan(p).any() else [float(a) for a in p])
                 for s, p in zip(m.labels, m.positions[i])}
        proc.stdin.write(json.dumps({"t": float(m.time[i]), "markers": frame}) + "\n")
    proc.stdin.flush()
    got = [proc.stdout.readline() for _ in range(100)]  # every frame answered ...
    assert all(g.startswith("{") for g in got)
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)  # ... and the input still open: the user stops it
    try:  # not communicate(): it closes the input, and an end of input also ends a stream
        proc.wait(timeout=60)
    finally:
        proc.stdin.close()
    err = proc.stderr.read()
    assert proc.returncode == 0, err
    assert "interrupted" in err and rrd.exists()
    rows = sum(c.to_record_batch().num_rows for c in RrdReader(str(rrd)).stream()
               if c.entity_path == "/joints/streamed/l_elbow" and not c.is_static)
    assert rows == 100


def test_a_retarget_configuration_streams_in_its_causal_form():
    from mocaptk import MocaptkError, MocaptkWarning

    cfg = {"smooth": {"filter": "moving_average", "taps": 3},
           "limits": {"position": "paper", "velocity": "paper"}, "scale": {"method": "cosine"},
           "saturate": {"enabled": False},
           "pollard": {"ks": 0.2, "acceleration": True}, "guard": {"margin_deg": 2.0}}
    m = quiet(C3D / "pycgm_Movement_trial.c3d")
    rt = RealtimeRetargeter.from_config(ICUB, m.labels, m.rate, cfg, record=True)
    commands = stream_all(rt, m)
    lim = ICUB.limits(position="paper", velocity="paper")
    ik = arm_angles(fill_causal(m), ICUB, causal=True, position_limits="paper")
    smoothed = moving_average(ik, taps=3, zero_phase=False)
    bounds = guard_bounds(lim.select(ik.joint_names), np.radians(2.0))
    want = guard(pollard(cosine_scale(smoothed, ICUB, lim), lim, direction="forward", ks=0.2,
                         acceleration=True, bounds=bounds), lim,
                 margin=np.radians(2.0)).positions
    np.testing.assert_allclose(np.array(rt.targets), want, rtol=0, atol=1e-12)
    within_limits(commands, rt.limits, rt.dt_out)
    assert np.allclose(rt.limits.upper, lim.select(rt.names).upper)
    with pytest.warns(MocaptkWarning, match="Butterworth"):
        RealtimeRetargeter.from_config(ICUB, m.labels, m.rate, {})
    with pytest.raises(MocaptkError, match="human"):
        RealtimeRetargeter.from_config(ICUB, m.labels, m.rate,
                                       {"scale": {"method": "cosine", "human": "recording"}})


def test_stream_cli_takes_a_retarget_configuration(tmp_path):
    cfg = tmp_path / "rt.toml"
    cfg.write_text('[smooth]\nfilter = "moving_average"\ntaps = 2\n'
                   '[limits]\nposition = "paper"\n')
    r = run_cli("--replay", C3D / "btk_shd01.c3d", "--fast", "--config", cfg)
    assert r.returncode == 0, r.stderr
    got = [json.loads(x) for x in r.stdout.splitlines()]
    m = quiet(C3D / "btk_shd01.c3d")
    rt = RealtimeRetargeter.from_config(ICUB, m.labels, m.rate, {
        "smooth": {"filter": "moving_average", "taps": 2}, "limits": {"position": "paper"}})
    want = stream_all(rt, m)
    assert len(got) == len(want)
    np.testing.assert_allclose([list(got[-1]["q"].values())], [want[-1]["q"]], atol=1e-6)
    assert main_error("--replay", C3D / "btk_shd01.c3d", "--config", tmp_path / "none.toml")


def main_error(*args):
    """The CLI refuses with one line naming the problem (exit status 2)."""
    r = run_cli(*args)
    last = r.stderr.strip().splitlines()[-1]  # after any reader warnings
    return r.returncode == 2 and last.startswith("mocaptk: error:")


def test_a_plain_urdf_arm_streams_and_equals_the_offline_causal_pipeline():
    """Franka Panda (example-robot-data) from the left arm's Plug-in Gait markers."""
    from helpers.robots import erd

    from mocaptk import MocaptkError
    from mocaptk.robot.chain import urdf_arm

    panda = load_robot(str(erd("panda_description/urdf/panda.urdf")))
    m = quiet(C3D / "pycgm_Movement_trial.c3d")
    rt = RealtimeRetargeter(panda, m.labels, m.rate, base="panda_link0", tip="panda_hand",
                            record=True)
    commands = stream_all(rt, m)
    arm = urdf_arm(panda, base="panda_link0", tip="panda_hand", side="left")
    ik = arm_angles(fill_causal(m), arm, arm="left", causal=True)
    np.testing.assert_allclose(np.array(rt.targets), offline_causal(ik, arm), rtol=0,
                               atol=1e-12)
    within_limits(commands, rt.limits, rt.dt_out)
    with pytest.raises(MocaptkError, match="base and tip"):
        RealtimeRetargeter(panda, m.labels, m.rate)


def test_inputs_a_robot_cannot_stream_from_are_refused_with_the_reason():
    from mocaptk import DataError

    c3d = quiet(C3D / "pycgm_Movement_trial.c3d")
    with pytest.raises(DataError, match="Pepper from MediaPipe landmarks"):
        RealtimeRetargeter("pepper", c3d.labels, c3d.rate, space="lab")
    with pytest.raises(DataError, match="3D skeleton"):
        RealtimeRetargeter("nao", c3d.labels, c3d.rate, space="image")
    # through the CLI: one line naming the problem
    r = run_cli("--robot", "pepper", "--replay", C3D / "pycgm_Movement_trial.c3d", "--fast")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1].startswith(
        f"mocaptk: error: {C3D / 'pycgm_Movement_trial.c3d'}: real time drives Pepper")

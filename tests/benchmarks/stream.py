#!/usr/bin/env python3
"""`make bench`: real-time step time (in-process, p50 / p99 / max over a whole recording,
streamed PASSES times) beside the input's real-time budget, and `mocaptk stream --replay --fast` throughput
through the pipes."""

from __future__ import annotations

import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.realtime import RealtimeRetargeter  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"


PASSES = 5  # each recording is streamed this many times (a fresh retargeter each time)


def _steps(robot, m, name) -> None:
    us = []
    for _ in range(PASSES):
        rt = RealtimeRetargeter(robot, m.labels, m.rate, space=m.space)
        ts = []
        for i in range(m.n_frames):
            t0 = time.perf_counter()
            rt.step(float(m.time[i]), m.positions[i])
            ts.append(time.perf_counter() - t0)
        us += ts[1:]  # the first frame primes the filters
    us = np.array(us) * 1e6
    gaps = np.isnan(m.positions[:, rt.keep]).any(axis=(1, 2)).mean()
    print(f"  {name:34s} {m.n_markers:3d} points ({100 * gaps:2.0f} % of frames with a "
          f"used one missing): p50 {np.percentile(us, 50):5.0f} us, p99 "
          f"{np.percentile(us, 99):5.0f} us, max {us.max():6.0f} us; budget "
          f"{1e6 / m.rate:6.0f} us at {m.rate:.0f} Hz")


def main() -> None:
    print("Real-time step (iCub from C3D markers, in-process; goals: full frames p50 60 us "
          "and p99 150 us, with gaps p99 250 us)")
    for path in (DATA / "pycgm_Movement_trial.c3d", ROOT / "sample_data" / "wave_figure8.c3d"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m = read_markers(path)
        _steps("icub", m, path.name)
    print("Real-time step (Pepper from MediaPipe world landmarks, in-process)")
    for path in (ROOT / "sample_data" / "arm_head_exercise.mediapipe.json",
                 ROOT.parent / "shared" / "data" / "mediapipe" / "2dto3d_pose_world_data.json"):
        m = read_markers(path)
        _steps("pepper", m, path.name)
    print("Real-time step (NAO from MediaPipe world landmarks, in-process)")
    m = read_markers(ROOT / "sample_data" / "arm_head_exercise.mediapipe.json")
    _steps("nao", m, "arm_head_exercise.mediapipe.json")
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, str(ROOT / "cli.py"), "stream", "--replay",
                        str(DATA / "pycgm_Movement_trial.c3d"), "--fast"],
                       capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    n = len(r.stdout.splitlines())
    summary = next(x for x in r.stderr.splitlines() if "frames/s" in x)
    print(f"  stream --replay --fast through the pipe: {summary}; "
          f"{n / wall:.0f} commands/s including start-up ({wall:.2f} s)")


if __name__ == "__main__":
    main()

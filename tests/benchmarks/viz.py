#!/usr/bin/env python3
"""`make bench`: what Rerun logging adds to a 4,000-frame retarget run (time and .rrd
size against the raw float32 payload of everything logged), and its ratio to Rerun's own
floor for the same arrays (:func:`floor`). Medians of REPEAT runs."""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "sample_data"))
sys.path.insert(0, str(Path(__file__).parent))

from pipeline import recording  # noqa: E402

from mocaptk.pipeline import retarget  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402
from mocaptk.viz import log_retarget  # noqa: E402
from mocaptk.viz.robot_view import ROBOT_RATE  # noqa: E402


def payload(raw, result, robot) -> int:
    """Bytes of the logged values as float32: marker positions (raw + skeleton), joint
    angles of every stage and the robot's link transforms."""
    n = 2 * int((~raw.missing).sum()) * 3
    n += sum(t.positions.size for t in result.stages.values())
    f = result.final
    src = f.source_time[np.isfinite(f.source_time)]
    frames = int(np.ceil((src[-1] - src[0]) * ROBOT_RATE))
    n += frames * len(f.joint_names) * 7  # translation + quaternion per driven joint
    return 4 * n


def floor(raw, result, robot, path) -> float:
    """Rerun's own floor for the same data [s]: one ``send_columns`` per entity of the
    same arrays (markers raw and skeleton, every stage's joints, the driven joints'
    transforms, the pose errors) into a recording file, with no mocaptk code between."""
    import rerun as rr

    t0 = time.perf_counter()
    rec = rr.RecordingStream("floor")
    rec.save(str(path))
    keep = ~raw.missing
    idx = [rr.TimeColumn("frame", sequence=np.arange(raw.n_frames)),
           rr.TimeColumn("time", duration=raw.time)]
    for ent, mask in (("/markers/raw", keep), ("/skeleton", keep)):
        pts = raw.positions[mask]
        rec.send_columns(ent, indexes=idx, columns=rr.Points3D.columns(
            positions=pts).partition(mask.sum(axis=1)))
    for stage, traj in result.stages.items():
        t = [rr.TimeColumn("time", duration=traj.time)]
        for j, name in enumerate(traj.joint_names):
            rec.send_columns(f"/joints/{stage}/{name}", indexes=t,
                             columns=rr.Scalars.columns(scalars=traj.positions[:, j]))
    f = result.final
    src = f.source_time[np.isfinite(f.source_time)]
    n = int(np.ceil((src[-1] - src[0]) * ROBOT_RATE))
    t = [rr.TimeColumn("time", duration=np.arange(n) / ROBOT_RATE)]
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    for name in f.joint_names:  # the driven joints, between named frames
        rec.send_columns(f"/robot/joints/{name}", indexes=t,
                         columns=rr.Transform3D.columns(
                             translation=np.zeros((n, 3)), quaternion=quat,
                             parent_frame=["parent"] * n, child_frame=["child"] * n))
    for seg, e in result.pose_errors.items():
        t = [rr.TimeColumn("time", duration=e["time"])]
        for kind in ("ik", "final"):
            rec.send_columns(f"/pose_error/{seg}/{kind}", indexes=t,
                             columns=rr.Scalars.columns(scalars=e[kind]))
    rec.flush()
    rec.disconnect()
    return time.perf_counter() - t0


REPEAT = 7


def main() -> None:
    icub = load_robot("icub")
    print(f"Rerun logging of a retarget run (4,000 frames x 44 markers, iCub), "
          f"medians of {REPEAT} runs")
    for gaps in (False, True):
        m = recording(gaps)
        result = retarget(m, icub)
        pipe, log, low = [], [], []
        with tempfile.TemporaryDirectory() as d:
            log_retarget(result, icub, m, path=Path(d) / "warm.rrd")  # imports, caches
            floor(m, result, icub, Path(d) / "warm_floor.rrd")
            for _ in range(REPEAT):
                t0 = time.perf_counter()
                result = retarget(m, icub)
                pipe.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                path = log_retarget(result, icub, m, path=Path(d) / "run.rrd")
                log.append(time.perf_counter() - t0)
                low.append(floor(m, result, icub, Path(d) / "floor.rrd"))
            size = path.stat().st_size
        p, a, fl = statistics.median(pipe), statistics.median(log), statistics.median(low)
        raw = payload(m, result, icub)
        label = "with gaps" if gaps else "no gaps"
        print(f"  {label:9s} pipeline {1e3 * p:5.0f} ms, logging {1e3 * a:3.0f} ms "
              f"(+{100 * a / p:3.0f} %, {1e3 * min(log):3.0f}-{1e3 * max(log):3.0f} ms); .rrd "
              f"{size / 1e6:5.2f} MB = {size / raw:4.2f}x the float32 payload "
              f"({raw / 1e6:.2f} MB)")
        print(f"  {'':9s} Rerun's floor (one send_columns per entity of the same arrays) "
              f"{1e3 * fl:3.0f} ms: logging is {a / fl:4.2f}x it")
    print("  goal: at most +30 % of the pipeline's time, .rrd under 3x the payload")


if __name__ == "__main__":
    main()

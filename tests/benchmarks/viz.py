#!/usr/bin/env python3
"""`make bench`: what Rerun logging adds to a 4,000-frame retarget run (time and .rrd
size against the raw float32 payload of everything logged). Medians of REPEAT runs."""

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
    n += frames * (robot.pin_model.njoints - 1) * 7  # translation + quaternion per joint
    return 4 * n


REPEAT = 7


def main() -> None:
    icub = load_robot("icub")
    print(f"Rerun logging of a retarget run (4,000 frames x 44 markers, iCub), "
          f"medians of {REPEAT} runs")
    for gaps in (False, True):
        m = recording(gaps)
        result = retarget(m, icub)
        pipe, log = [], []
        with tempfile.TemporaryDirectory() as d:
            log_retarget(result, icub, m, path=Path(d) / "warm.rrd")  # imports, caches
            for _ in range(REPEAT):
                t0 = time.perf_counter()
                result = retarget(m, icub)
                pipe.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                path = log_retarget(result, icub, m, path=Path(d) / "run.rrd")
                log.append(time.perf_counter() - t0)
            size = path.stat().st_size
        p, a = statistics.median(pipe), statistics.median(log)
        raw = payload(m, result, icub)
        label = "with gaps" if gaps else "no gaps"
        print(f"  {label:9s} pipeline {1e3 * p:5.0f} ms, logging {1e3 * a:3.0f} ms "
              f"(+{100 * a / p:3.0f} %, {1e3 * min(log):3.0f}-{1e3 * max(log):3.0f} ms); .rrd "
              f"{size / 1e6:5.2f} MB = {size / raw:4.2f}x the float32 payload "
              f"({raw / 1e6:.2f} MB)")
    print("  goal: at most +30 % of the pipeline's time, .rrd under 3x the payload")


if __name__ == "__main__":
    main()

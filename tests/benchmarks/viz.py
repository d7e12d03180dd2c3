#!/usr/bin/env python3
"""`make bench`: what Rerun logging adds to a 4,000-frame retarget run (time and .rrd
size against the raw float32 payload of everything logged)."""

from __future__ import annotations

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
from mocaptk.viz.rerun_log import ROBOT_RATE  # noqa: E402


def payload(raw, result, robot) -> int:
    """Bytes of the logged values as float32: marker positions (raw + skeleton), joint
    angles of every stage and the robot's link origins."""
    n = 2 * int((~raw.missing).sum()) * 3
    n += sum(t.positions.size for t in result.stages.values())
    f = result.final
    src = f.source_time[np.isfinite(f.source_time)]
    frames = int(np.ceil((src[-1] - src[0]) * ROBOT_RATE))
    n += frames * robot.pin_model.njoints * 3
    return 4 * n


def main() -> None:
    icub = load_robot("icub")
    print("Rerun logging of a retarget run (4,000 frames x 44 markers, iCub)")
    for gaps in (False, True):
        m = recording(gaps)
        result = retarget(m, icub)
        with tempfile.TemporaryDirectory() as d:
            log_retarget(result, icub, m, path=Path(d) / "warm.rrd")  # imports, caches
            t0 = time.perf_counter()
            retarget(m, icub)
            pipe = time.perf_counter() - t0
            t0 = time.perf_counter()
            path = log_retarget(result, icub, m, path=Path(d) / "run.rrd")
            log = time.perf_counter() - t0
            size = path.stat().st_size
        raw = payload(m, result, icub)
        label = "with gaps" if gaps else "no gaps"
        print(f"  {label:9s} pipeline {1e3 * pipe:6.0f} ms, logging {1e3 * log:6.0f} ms "
              f"(+{100 * log / pipe:4.0f} %), .rrd {size / 1e6:5.2f} MB = "
              f"{size / raw:4.2f}x the float32 payload ({raw / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()

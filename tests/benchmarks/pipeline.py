#!/usr/bin/env python3
"""`make bench`: the whole off-line retarget pipeline, in-process, on a 4,000-frame x
44-marker recording (the sample's forward model run for 40 s at 100 Hz: 23 Plug-in Gait
upper-body markers plus 21 more on the trunk and head, 1 mm noise), with and without
occlusions, and the time of each stage (best of 3). Real time is the recording's 40 s."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "sample_data"))

import make_samples  # noqa: E402

from mocaptk.markers import Markers  # noqa: E402
from mocaptk.pipeline import retarget  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402


def recording(gaps: bool) -> Markers:
    rate = 100.0
    t = np.arange(4000) / rate
    labels, clean = make_samples.mocap_markers(t, make_samples.mocap_angles(t))
    rng = np.random.default_rng(1)
    extra = clean[:, [labels.index(s) for s in ("C7", "T10", "CLAV", "STRN", "RBAK", "LFHD",
                                               "RFHD")] * 3] + rng.normal(0, 0.05, (1, 21, 3))
    pos = np.concatenate([clean, extra], axis=1) + rng.normal(0, 0.001, (4000, 44, 3))
    names = list(labels) + [f"X{i:02d}" for i in range(21)]
    if gaps:
        miss, _ = make_samples.occlude(rng, 4000, names)
        pos[miss] = np.nan
    return Markers(pos, tuple(names), rate)


def main() -> None:
    icub = load_robot("icub")
    print("retarget pipeline, in-process (4,000 frames x 44 markers, 40 s at 100 Hz, iCub)")
    for gaps in (False, True):
        m = recording(gaps)
        retarget(m, icub)  # warm: imports, caches
        runs = []
        for _ in range(3):  # best of 3
            t0 = time.perf_counter()
            r = retarget(m, icub)
            runs.append((time.perf_counter() - t0, r))
        total, r = min(runs, key=lambda x: x[0])
        stages = ", ".join(f"{k} {1e3 * v:.0f}" for k, v in r.seconds.items())
        label = f"{100 * m.missing.mean():.1f} % missing" if gaps else "no gaps"
        print(f"  {label:15s} {1e3 * total:7.0f} ms = {40.0 / total:6.0f}x real time  "
              f"(ms: {stages})")


if __name__ == "__main__":
    main()

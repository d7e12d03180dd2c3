#!/usr/bin/env python3
"""`make bench`: the pose similarity's fit (shared GP-LVM and CCA on 50 anchors) and its
K-of-R evaluation on the two long full-body recordings retargeted to NAO (upper body, so
that the retarget is quick; goal: fit + evaluation of a 5,000-frame recording in under
10 s), best of REPEAT."""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.pipeline import retarget  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402
from mocaptk.similarity import similarity  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
REPEAT = 3


def main() -> None:
    nao = load_robot("nao")
    print(f"Pose similarity (shared GP-LVM + CCA, 50 anchors, K-of-R on frames 0.2 s apart), "
          f"NAO, best of {REPEAT}")
    for name in ("cmu_135_02", "hdm05_HDM_bd_05-01_01_120"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            raw = read_markers(DATA / f"{name}.c3d")
            res = retarget(raw, nao, config={"ik": {"upper_body": True}})
        runs = []
        for _ in range(REPEAT):
            t0 = time.perf_counter()
            rep = similarity(res.rebuilt, nao, res.final)
            runs.append((time.perf_counter() - t0, rep))
        best, rep = min(runs, key=lambda r: r[0])
        k = rep["table"]["gplvm"]["K=1,R=5"]
        print(f"  {name:26s} {rep['frames']:5d} frames: fit + evaluation {best:5.2f} s "
              f"(fit {rep['seconds']['fit']:.2f} s); K=1, R=5 {k:5.1f} % (CCA "
              f"{rep['table']['cca']['K=1,R=5']:5.1f} %, paper 61.86 %)")
    print("  goal: under 10 s for 5,000 frames")


if __name__ == "__main__":
    main()

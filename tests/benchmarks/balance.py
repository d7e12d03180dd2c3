#!/usr/bin/env python3
"""`make bench`: NAO's balanced retarget on real full-body recordings: the whole pipeline
against the capture's duration (x real time; goal 100x), the balance stage's share, and
what the exported samples keep (centre of mass 10 mm inside, ZMP inside). Unbalanced
(``--balance off``) beside it. Best of ``--repeat`` runs (default 2)."""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.pipeline import retarget  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
FILES = ("pycgm_Movement_trial", "cmu_135_02", "hdm05_HDM_bd_05-01_01_120")


def main(argv=()) -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--repeat", type=int, default=2)
    a = p.parse_args(argv)
    warnings.simplefilter("ignore")
    nao = load_robot("nao")
    print("NAO, balanced retarget (best of %d; x real time = capture duration / wall)" % a.repeat)
    for name in FILES:
        m = read_markers(DATA / f"{name}.c3d")
        capture = m.time[-1] - m.time[0]
        out = {}
        for mode in ("on", "off"):
            best = None
            for _ in range(a.repeat):
                t0 = time.perf_counter()
                res = retarget(m, nao, config={"balance": {"enabled": mode}})
                wall = time.perf_counter() - t0
                if best is None or wall < best[0]:
                    best = (wall, res)
            out[mode] = best
        wall, res = out["on"]
        e = res.fidelity["balance"]["exported_margin_mm"]
        bal = res.seconds.get("balance", 0.0)
        print(f"  {name:28s} {capture:5.1f} s captured: balanced {wall:6.2f} s = "
              f"{capture / wall:5.1f}x real time (balance stage {bal:5.2f} s, timing "
              f"{res.seconds.get('timing', 0.0):4.2f} s; goal 100x); unbalanced "
              f"{out['off'][0]:5.2f} s = {capture / out['off'][0]:5.1f}x")
        print(f"  {'':28s} exported: COM 10 mm inside on {100 * e['share_at_10mm']:5.1f} % "
              f"(min {e['min']:5.1f} mm), ZMP inside on {100 * e['zmp_share_inside']:5.1f} %; "
              f"playback {np.ptp(res.final.time) / capture:4.1f}x the capture")


if __name__ == "__main__":
    main(sys.argv[1:])

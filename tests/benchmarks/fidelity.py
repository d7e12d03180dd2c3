#!/usr/bin/env python3
"""`make bench`: how close the composed retarget output stays to the human, per mode, on
real recordings mocaptk was not tuned on (iCub), and the neutral-pose figures (NAO, Pepper).

Per recording and mode: the final pose error by forward kinematics against the markers
(median and 95th percentile over all frames, beside the IK clamped into the range; and
over the frames whose IK is inside the range), the playback ratio beside the bound the
velocity limits give, the share of the capture played at real time, and the pipeline's
wall-clock time.
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.pipeline import load_config, retarget  # noqa: E402
from mocaptk.pipeline.fidelity import on_capture_clock  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402

DATA = ROOT.parent / "shared" / "data"
FILES = [DATA / "c3d" / "btk_shd01.c3d", DATA / "c3d" / "pycgm_Movement_trial.c3d",
         ROOT / "sample_data" / "wave_figure8.c3d", DATA / "c3d" / "cmu_135_02.c3d"]


def _pooled(report, key):
    """Worst segment's figure ``key`` (final, clamped_ik or reachable_final)."""
    segs = report["segments"].values()
    med = [s[key]["median_deg"] for s in segs if np.isfinite(s[key]["median_deg"])]
    p95 = [s[key]["p95_deg"] for s in segs if np.isfinite(s[key]["p95_deg"])]
    return (max(med) if med else float("nan")), (max(p95) if p95 else float("nan"))


def icub_modes() -> None:
    icub = load_robot("icub")
    print("retarget fidelity, iCub (worst segment over both arms; deg)")
    print(f"  {'recording':24s} {'mode':7s} {'final med/p95':>14s} {'IK clamped':>11s} "
          f"{'reachable med/p95 (share)':>27s} {'playback':>9s} {'bound':>6s} "
          f"{'real time':>9s} {'ms':>6s}")
    for path in FILES:
        if not path.is_file():
            continue
        m = read_markers(path)
        for mode in ("pose", "timing"):
            cfg = load_config(preserve=mode)
            t0 = time.perf_counter()
            r = retarget(m, icub, config=cfg)
            ms = 1e3 * (time.perf_counter() - t0)
            rep = r.fidelity
            fm, fp = _pooled(rep, "final")
            cm, _ = _pooled(rep, "clamped_ik")
            rm, rp = _pooled(rep, "reachable_final")
            share = max(s["reachable_share"] for s in rep["segments"].values())
            tm = rep["timing"]
            print(f"  {path.stem:24s} {mode:7s} {fm:6.1f} / {fp:5.1f} {cm:11.1f} "
                  f"{rm:9.1f} / {rp:5.1f} ({100 * share:3.0f} %) "
                  f"{tm['playback_ratio']:8.2f}x {tm['bound_ratio']:5.2f}x "
                  f"{100 * tm['real_time_share']:8.0f}% {ms:6.0f}")


def neutral() -> None:
    print("neutral pose kept (median over the played frames, deg)")
    for path, robot, joints in (
            (DATA / "c3d" / "pycgm_Movement_trial.c3d", "nao", ("LAnklePitch", "RAnklePitch")),
            (ROOT / "sample_data" / "arm_head_exercise.mediapipe.json", "pepper",
             ("HipPitch",))):
        m = read_markers(path)
        for mode in ("pose", "timing"):
            r = retarget(m, load_robot(robot), config=load_config(preserve=mode))
            _, qf, keep = on_capture_clock(r.ik, r.final)
            figures = []
            for j in joints:
                a = np.degrees(np.median(r.ik.positions[keep, r.ik.joint_names.index(j)]))
                b = np.degrees(np.median(qf[:, r.final.joint_names.index(j)]))
                figures.append(f"{j} IK {a:6.1f} final {b:6.1f}")
            print(f"  {robot:6s} {path.stem:28s} {mode:7s} " + ";  ".join(figures))


def main() -> None:
    warnings.simplefilter("ignore")
    icub_modes()
    neutral()


if __name__ == "__main__":
    main()

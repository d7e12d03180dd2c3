#!/usr/bin/env python3
"""IK figures for `make bench`: analytic arm IK speed (arm-frames per second), the
numerical solver's speed, and Pepper's errors on the MediaPipe sample beside paper 000's
Table II. Run on its own with ``python tests/benchmarks/ik.py``."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(Path(__file__).parent))

from helpers.rotations import chain_directions  # noqa: E402
from run import best  # noqa: E402

from mocaptk.ik import arm_angles, arm_chain, solve_arm  # noqa: E402
from mocaptk.io import read_markers  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"


def main() -> None:
    icub = load_robot("icub")
    chain = arm_chain(icub, "left")
    T = 200_000
    t = np.linspace(0, 200, T)[:, None]
    rng = np.random.default_rng(0)
    mid, half = 0.5 * (chain.lower + chain.upper_limit), 0.5 * (chain.upper_limit - chain.lower)
    q = mid + 0.9 * half * np.sin(2 * np.pi * (rng.uniform(0.05, 0.5, 7) * t + rng.uniform(0, 1, 7)))
    d = chain_directions(chain, q)
    dt = best(lambda: solve_arm(chain, *d))
    print("Arm IK (iCub left arm, smooth motion through 90 % of every range)")
    print(f"  analytic, directions -> angles: {T / dt / 1e3:8.0f} k arm-frames/s "
          f"({T} frames in {1e3 * dt:.0f} ms; off-line: branch choice over the recording, "
          "blending)")
    dt = best(lambda: solve_arm(chain, *d, causal=True))
    print(f"  analytic, the per-frame kernel:  {T / dt / 1e3:8.0f} k arm-frames/s "
          f"({T} frames in {1e3 * dt:.0f} ms; causal, the real-time step looped; "
          "goal 1,000 k)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mk = read_markers(DATA / "pycgm_Movement_trial.c3d")
    from mocaptk.markers import Markers

    tiled = Markers(np.tile(mk.positions, (100, 1, 1)), mk.labels, mk.rate)
    dt = best(lambda: arm_angles(tiled, icub))
    print(f"  analytic, markers -> both arms:  {2 * tiled.n_frames / dt / 1e3:8.0f} k arm-frames/s "
          f"(pycgm_Movement_trial x 100: {tiled.n_frames} frames in {1e3 * dt:.0f} ms)")
    dt = best(lambda: arm_angles(mk, icub, solver="numerical"), repeat=1)
    print(f"  numerical (Pinocchio):           {2 * mk.n_frames / dt / 1e3:8.2f} k arm-frames/s "
          f"({mk.n_frames} frames, both arms, {1e3 * dt:.0f} ms)")
    pepper_table()


def pepper_table() -> None:
    from helpers.pepper_sample import PAPER_TABLE_II, sample_errors

    cols = {(s, m): sample_errors(s, m) for s in ("world", "image") for m in ("paper", "model")}
    print("\nPepper on sample_data/arm_head_exercise (mean absolute error, rad)")
    print(f"  {'joint':15s} {'world':>7s} {'world':>7s} {'image':>7s} {'image':>7s}   "
          f"{'paper 000 Table II':>18s}")
    print(f"  {'':15s} {'paper':>7s} {'model':>7s} {'paper':>7s} {'model':>7s}   "
          f"{'ex. 1':>8s} {'ex. 2':>8s}")
    for j, (e1, e2) in PAPER_TABLE_II.items():
        row = " ".join(f"{cols[k][j]:7.3f}" for k in (("world", "paper"), ("world", "model"),
                                                      ("image", "paper"), ("image", "model")))
        print(f"  {j:15s} {row}   {e1:8.2f} {e2:8.2f}")
    print("  (Table II compares commands with the real robot's sensors; here the truth is "
          "the\n   sample's forward model, an idealised Pepper arm without the model's "
          "9-degree elbow tilt)")


if __name__ == "__main__":
    main()

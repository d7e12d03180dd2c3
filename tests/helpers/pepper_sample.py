"""Pepper's angles on the MediaPipe sample against its ground truth, beside paper 000's
Table II (a test and `make bench` print the same figures)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from mocaptk.ik.pepper import pepper_angles
from mocaptk.io import read_markers

SAMPLES = Path(__file__).resolve().parents[2] / "sample_data"


PAPER_TABLE_II = {  # paper 000, mean absolute error (rad), Exercise 1 and 2
    "LShoulderPitch": (0.21, 0.08), "LShoulderRoll": (0.18, 0.23), "LElbowRoll": (0.09, 0.64),
    "LElbowYaw": (0.80, 0.23), "RShoulderPitch": (0.22, 0.07), "RShoulderRoll": (0.19, 0.24),
    "RElbowRoll": (0.12, 0.64), "RElbowYaw": (0.80, 0.33), "HeadYaw": (0.04, 0.13),
    "HeadPitch": (0.04, 0.04)}


def sample_errors(space, method):
    truth = pd.read_parquet(SAMPLES / "arm_head_exercise.truth.parquet")
    mk = read_markers(SAMPLES / "arm_head_exercise.mediapipe.json", space=space)
    tr = pepper_angles(mk, method=method, image_size=(1280, 720))
    idx = np.clip(np.searchsorted(truth.time.values, tr.time - 1e-3), 0, len(truth) - 1)
    ok = np.isfinite(tr.positions).all(1)
    return {j: float(np.mean(np.abs(tr.joint(j)[ok] - truth[j].values[idx[ok]])))
            for j in PAPER_TABLE_II}

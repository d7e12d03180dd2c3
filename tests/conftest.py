"""Shared paths and helpers. Real recordings are read in place from ../shared/data."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data"
C3D = DATA / "c3d"
MP = DATA / "mediapipe"
SAMPLES = ROOT / "sample_data"

if not DATA.is_dir():  # fail loudly: these tests are the ground truth of the readers
    raise RuntimeError(f"the shared test data is missing: expected {DATA}")


@pytest.fixture(scope="session")
def make_samples():
    """The sample-data generator module (its forward models are the ground truth)."""
    sys.path.insert(0, str(SAMPLES))
    import make_samples

    return make_samples

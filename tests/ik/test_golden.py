"""The IK on every real recording against its frozen outputs (tests/golden/make.py):
joint angles off-line and causal, iCub, Pepper and NAO, to 1e-12 rad, with the same NaN
pattern and the same flags (angles compared modulo 2 pi). A rewrite of the IK that is meant to change nothing must
pass this unchanged."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
sys.path.insert(0, str(GOLDEN))

import make  # noqa: E402

STORED = np.load(GOLDEN / "ik.npz")
CASES = dict(make.cases())


def test_every_stored_case_is_still_computed():
    keys = {k for k in STORED.files if not k.endswith("|flags")}
    assert keys and keys <= set(CASES), sorted(keys - set(CASES))
    # the set covers each robot off-line and causal, markers and landmarks
    for part in ("|icub|causal=False", "|icub|causal=True", "|nao|causal=True",
                 "|pepper_model|causal=True", "|image|pepper_model|causal=False"):
        assert any(part in k for k in keys), part


@pytest.mark.parametrize("key", sorted(k for k in STORED.files if not k.endswith("|flags")))
def test_ik_equals_golden(key):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        traj = CASES[key]()
    want = STORED[key]
    got = traj.positions[make.rows_of(traj.n_frames)]
    assert got.shape == want.shape
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    ok = np.isfinite(want)
    assert ok.any() or want.size == 0
    # the same angle: an angle on the wrap boundary (pi from its range's middle) may
    # come out as either end, so the difference is taken modulo 2 pi
    diff = (got[ok] - want[ok] + np.pi) % (2 * np.pi) - np.pi
    assert np.abs(diff).max(initial=0.0) < 1e-12
    flags = np.stack([traj.flags[k] for k in sorted(traj.flags)], 1)
    np.testing.assert_array_equal(flags, STORED[key + "|flags"])

"""The causal gap filler on real recordings with gaps against its frozen output
(tests/golden/filler.py), to 1e-12 m, with the same NaN pattern and fill codes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
sys.path.insert(0, str(GOLDEN))

import filler  # noqa: E402

from mocaptk.rebuild.causal import fill_causal  # noqa: E402

STORED = np.load(GOLDEN / "filler.npz")


@pytest.mark.parametrize("key,load", list(filler.cases()), ids=[k for k, _ in filler.cases()])
def test_causal_filler_equals_golden(key, load):
    m = load()
    f = fill_causal(m)
    assert (np.isnan(m.positions).any(2) & (f.filled_by > 0)).sum() > 50  # gaps were filled
    got = f.positions[filler.rows_of(f.n_frames)]
    want = STORED[key]
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    ok = np.isfinite(want)
    np.testing.assert_allclose(got[ok], want[ok], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(f.filled_by, STORED[key + "|codes"])

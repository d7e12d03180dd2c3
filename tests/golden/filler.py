#!/usr/bin/env python3
"""Freeze the causal gap filler's output on real recordings with gaps (``python
tests/golden/filler.py``) into ``tests/golden/filler.npz``;
``tests/rebuild/test_filler_golden.py`` checks the filler against it to 1e-12 m.
Regenerate only for a change meant to alter the fills, and say why in the commit."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.rebuild.causal import fill_causal  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
OUT = Path(__file__).with_name("filler.npz")
ROWS = 300


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(path)


def _cut(m):
    """pycgm_Movement_trial with gaps cut in: single markers, a whole arm for longer than
    the extrapolation limit, overlapping windows, a marker never seen at the start."""
    pos = m.positions.copy()
    col = {s.upper(): i for i, s in enumerate(m.labels)}
    for name, a, b in (("LELB", 40, 70), ("LWRA", 55, 60), ("RFIN", 0, 30), ("LFHD", 100, 140),
                       ("RBHD", 120, 126), ("T10", 200, 215)):
        pos[a:b, col[name]] = np.nan
    for name in ("RSHO", "RELB", "RWRA", "RWRB", "RFIN"):  # the whole right arm
        pos[150:260, col[name]] = np.nan
    return m.replace(positions=pos)


def cases():
    yield "wave_figure8", lambda: _read(ROOT / "sample_data" / "wave_figure8.c3d")
    yield "ktk_tennis_serve_nan", lambda: _read(DATA / "ktk_tennis_serve_nan.c3d")
    yield "pycgm_Movement_trial_cut", lambda: _cut(_read(DATA / "pycgm_Movement_trial.c3d"))


def rows_of(n: int) -> np.ndarray:
    return np.unique(np.linspace(0, n - 1, min(n, ROWS)).round().astype(int))


def compute() -> dict:
    out = {}
    for key, load in cases():
        f = fill_causal(load())
        r = rows_of(f.n_frames)
        out[key] = f.positions[r]
        out[key + "|codes"] = f.filled_by
    return out


if __name__ == "__main__":
    res = compute()
    np.savez_compressed(OUT, **res)
    print(f"{len(res) // 2} cases into {OUT} ({OUT.stat().st_size / 1e6:.2f} MB)")
    for k, v in res.items():
        print(f"  {k}: {v.shape}, NaN {np.isnan(v).mean() if v.dtype.kind == 'f' else '-'}")

"""The real-time filler: causal, continuous, fast enough to be real time."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SAMPLES
from helpers.rigid import head

from mocaptk import DataError
from mocaptk.io import read_markers
from mocaptk.rebuild import FILL_CODES, CausalFiller, fill_causal


def gappy_sample():
    m = read_markers(SAMPLES / "wave_figure8.c3d")
    return m


def test_output_at_t_never_depends_on_later_frames():
    m = gappy_sample()
    a = fill_causal(m).positions
    rng = np.random.default_rng(0)
    for t in (300, 1000, 1500):
        pos = m.positions.copy()
        later = pos[t + 1:]
        later += rng.normal(0, 0.05, later.shape)  # change every later frame ...
        later[rng.random(later.shape[:2]) < 0.3] = np.nan  # ... and its gaps
        b = fill_causal(m.replace(positions=pos)).positions
        np.testing.assert_array_equal(a[:t + 1], b[:t + 1])


def test_rigid_cluster_keeps_a_head_marker_exact():
    truth = head(T=300)
    pos = truth.positions.copy()
    pos[100:180, 2] = np.nan
    out = fill_causal(truth.replace(positions=pos))
    assert np.abs(out.positions - truth.positions).max() < 1e-9
    assert (out.filled_by[100:180, 2] == FILL_CODES["rigid"]).all()


def test_extrapolation_then_blend_back_without_a_jump():
    t = np.arange(400) / 100.0
    x = np.stack([0.3 * np.sin(2 * t), 0.2 * np.cos(3 * t), 0.1 * t], axis=1)
    pos = x[:, None, :].copy()
    pos[150:175, 0] = np.nan  # 0.25 s, no donors
    filler = CausalFiller(["M"], 100.0, markerset=None, blend=0.1)
    out = np.stack([filler.step(p) for p in pos])[:, 0]
    steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
    typical = np.linalg.norm(np.diff(x, axis=0), axis=1).max()
    assert steps.max() < 3 * typical  # no jump at the gap's start or end
    np.testing.assert_array_equal(out[:150], x[:150])
    np.testing.assert_allclose(out[186:], x[186:])  # blended back after 10 frames
    assert np.abs(out[150:175] - x[150:175]).max() < 0.1  # 0.25 s of a 0.6 m/s curve


def test_long_dropout_without_donors_becomes_nan():
    pos = np.zeros((200, 1, 3))
    pos[:, 0, 0] = np.linspace(0, 1, 200)
    pos[50:, 0] = np.nan
    f = CausalFiller(["M"], 100.0, markerset=None, max_gap="0.3s")
    out = np.stack([f.step(p) for p in pos])[:, 0]
    assert np.isfinite(out[:80]).all() and np.isnan(out[81:]).all()


def test_bad_frame_shape_is_refused():
    f = CausalFiller(["A", "B"], 100.0, markerset=None)
    with pytest.raises(DataError, match=r"\(2, 3\)"):
        f.step(np.zeros((3, 3)))


def test_the_whole_frame_path_equals_the_general_one():
    """The cheap path for whole frames must do exactly what the general step does."""

    class General(CausalFiller):
        def step(self, frame):
            self.state.steady[0] = False  # never take the whole-frame path
            return super().step(frame)

    m = gappy_sample()
    fast, slow = CausalFiller(m.labels, m.rate), General(m.labels, m.rate)
    used = 0
    for x in m.positions:
        used += bool(fast.state.steady[0]) and bool(np.isfinite(x).all())
        np.testing.assert_array_equal(fast.step(x), slow.step(x))
        np.testing.assert_array_equal(fast.filled, slow.filled)
    assert used > m.n_frames // 3  # the cheap path was taken


def test_a_subset_filler_gives_the_full_fillers_output_for_its_markers():
    m = gappy_sample()
    full = CausalFiller(m.labels, m.rate)
    want = [m.labels.index(s) for s in ("LELB", "LWRA", "RFIN")]
    sub, keep = full.subset(want)
    assert set(want) <= set(keep) and len(keep) < m.n_markers
    where = [list(keep).index(i) for i in want]
    for x in m.positions:
        np.testing.assert_array_equal(sub.step(x[keep])[where], full.step(x)[want])

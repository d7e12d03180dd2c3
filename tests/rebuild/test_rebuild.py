"""The combined rebuilder on synthetic truth and on real recordings."""

from __future__ import annotations

import numpy as np
from conftest import C3D, SAMPLES
from helpers.rigid import head

from mocaptk.io import read_markers, write_markers
from mocaptk.markers import Markers
from mocaptk.rebuild import FILL_CODES, rebuild, rigidity_flags
from mocaptk.rebuild.markerset import load_markerset


def test_rigid_rebuild_of_a_head_marker_is_exact():
    truth = head()
    pos = truth.positions.copy()
    pos[100:250, 2] = np.nan
    out, report = rebuild(truth.replace(positions=pos), method="rigid")
    assert report.markerset == "plugin_gait_upper"
    assert np.abs(out.positions - truth.positions).max() < 1e-9
    assert (out.filled_by[100:250, 2] == FILL_CODES["rigid"]).all()
    assert (out.filled_by[:, [0, 1, 3]] == 0).all()


def test_parallelogram_when_the_shape_cannot_be_learned():
    truth = head()
    pos = truth.positions.copy()
    pos[:200, 2] = np.nan  # LBHD missing until frame 200 ...
    pos[200:, 0] = np.nan  # ... then LFHD: never all four together
    out, report = rebuild(truth.replace(positions=pos), method="rigid")
    assert {f.method for f in report.fills} == {"parallelogram"}
    assert np.abs(out.positions - truth.positions).max() < 1e-9


def test_input_is_not_modified():
    m = head()
    pos = m.positions.copy()
    pos[10:20, 1] = np.nan
    gappy = m.replace(positions=pos)
    before = gappy.positions.copy()
    rebuild(gappy)
    np.testing.assert_array_equal(np.isnan(gappy.positions), np.isnan(before))


def test_progress_counts_every_gap_once_in_order():
    m = head()
    pos = m.positions.copy()
    for j, s in [(0, 10), (1, 40), (1, 90), (2, 15)]:
        pos[s:s + 12, j] = np.nan
    calls = []
    _, report = rebuild(m.replace(positions=pos), progress=lambda *a: calls.append(a))
    assert calls == [(i, 4) for i in range(1, 5)] and len(report.fills) == 4


def test_auto_beats_every_single_method_on_noisy_rigid_motion():
    clean = head(T=800, seed=2)
    noisy = head(T=800, noise=0.0005, seed=2)
    pos = noisy.positions.copy()
    for m, s, n in [(0, 20, 80), (1, 120, 100), (2, 230, 60), (3, 300, 90)]:
        pos[s:s + n, m] = np.nan
    gappy = noisy.replace(positions=pos)
    hole = np.isnan(pos[..., 0])

    def rmse(method):  # against the noise-free motion
        out, _ = rebuild(gappy, method=method, max_gap=None)
        return np.sqrt(np.mean(np.sum((out.positions[hole] - clean.positions[hole]) ** 2, 1)))

    auto, rigid = rmse("auto"), rmse("rigid")
    assert auto < 0.0015  # 0.5 mm noise per axis on the donors
    assert auto <= 0.8 * min(rmse("spline"), rmse("linear"))
    assert auto <= 1.05 * rigid


def resting_body(move: float, T=3000, rate=100.0, seed=1):
    """Five markers on one rigid body that rests (a slow drift of 1 cm), except for a
    0.4 s move of ``move`` metres and back at frames 1530-1570; the four donors are
    noisier (0.8 mm) than the fifth (0.2 mm), so on still stretches its own trajectory
    (a spline) fills it best."""
    rng = np.random.default_rng(seed)
    t = np.arange(T) / rate
    shape = np.array([[0, 0, 0], [0.12, 0, 0], [0, 0.1, 0], [0.05, 0.04, 0.09],
                      [0.08, 0.07, 0.03]])
    bump = np.zeros(T)
    bump[1530:1570] = move * 0.5 * (1 - np.cos(2 * np.pi * np.arange(40) / 40))
    centre = np.c_[0.01 * np.sin(0.2 * t) + bump, 0.01 * np.cos(0.15 * t) + 0.5 * bump,
                   np.ones(T)]
    noise = np.array([0.8, 0.8, 0.8, 0.8, 0.2]) * 1e-3
    return shape[None] + centre[:, None] + rng.normal(size=(T, 5, 3)) * noise[:, None]


def test_expected_error_grows_when_the_gap_moves_as_no_hidden_stretch_did():
    """The fifth marker is missing over the one fast move (frames 1500-1600): every
    stretch hidden to learn the weights is still, so they favour the spline, which
    cannot see the move; the donor fills follow it. The fill is then centimetres off,
    and the candidates' disagreement in the gap says so: the expected error is within
    0.5-2x of the actual one (without the disagreement it was 2.0 mm for 12.5 mm)."""
    for move, least in ((0.15, 0.005), (0.0, 0.0)):
        pos = resting_body(move)
        cut = pos.copy()
        cut[1500:1600, 4] = np.nan
        out, report = rebuild(Markers(cut, tuple("ABCDE"), 100.0), max_gap=None)
        (fill,) = [f for f in report.fills if f.marker == "E"]
        actual = np.sqrt(np.mean(np.sum((out.positions[1500:1600, 4] - pos[1500:1600, 4])
                                        ** 2, axis=1)))
        assert actual > least  # (the move makes the gap hard: > 5 mm)
        assert 0.5 <= actual / fill.expected_rmse <= 2.0, (move, actual, fill.expected_rmse)


def test_no_step_where_a_fill_meets_the_measurement():
    m = read_markers(C3D / "btk_shd01.c3d")
    j = m.index("LWRA")
    pos = m.positions.copy()
    pos[100:160, j] = np.nan
    out, _ = rebuild(m.replace(positions=pos), max_gap=None)
    x = out.positions[:, j]
    steps = np.linalg.norm(np.diff(x, axis=0), axis=1)
    typical = np.median(np.linalg.norm(np.diff(m.positions[:, j], axis=0), axis=1))
    assert steps[99] < 4 * typical and steps[159] < 4 * typical


def test_edge_cases_are_reported_not_crashed_on():
    m = head()
    pos = m.positions.copy()
    pos[:, 0] = np.nan           # LFHD never measured
    pos[50, :] = np.nan          # every marker missing in one frame
    pos[:15, 1] = np.nan         # a gap at the start ...
    pos[-15:, 3] = np.nan        # ... and one at the end
    out, report = rebuild(m.replace(positions=pos), markerset=None, method="spline")
    by = {(f.marker, f.start): f for f in report.fills}
    assert by[("LFHD", 0)].reason == "never measured"
    assert np.isnan(out.positions[:, 0]).all()
    # frame 50: the others were filled by interpolation
    assert np.isfinite(out.positions[50, 1:]).all()
    assert by[("RFHD", 0)].reason.startswith("at a trial end")
    assert np.isnan(out.positions[:15, 1]).all()
    assert report.left_missing()["never measured"] == 400
    out2, _ = rebuild(m.replace(positions=pos), markerset=None, method="spline",
                      extrapolate=True)
    assert np.isfinite(out2.positions[:15, 1]).all() and np.isfinite(out2.positions[-15:, 3]).all()
    # donor fills are not extrapolation: auto fills the trial ends from the other markers
    out3, rep3 = rebuild(m.replace(positions=pos))
    ends = {f.marker: f for f in rep3.fills if f.start == 0 or f.start + f.length == 400}
    assert ends["RFHD"].method and ends["RBHD"].method
    assert np.abs(out3.positions[:15, 1] - m.positions[:15, 1]).max() < 0.01


def test_max_gap_limits_interpolation_only():
    m = head()
    pos = m.positions.copy()
    pos[100:200, 1] = np.nan  # 1 s
    gappy = m.replace(positions=pos)
    _, rep = rebuild(gappy, method="spline", max_gap="0.5s")
    assert rep.fills[0].reason == "longer than max_gap, no donors"
    _, rep = rebuild(gappy, method="spline", max_gap="120f")
    assert rep.fills[0].method == "spline"
    out, rep = rebuild(gappy, max_gap=0.5)  # donors still fill it
    assert rep.fills[0].method in ("rigid", "combined")
    assert np.abs(out.positions - m.positions).max() < 1e-6


def test_tennis_serve_ground_truth_pair():
    """ktk_tennis_serve_nan.c3d is ktk_tennis_serve.c3d with 10 gaps cut into RSHO."""
    full = read_markers(C3D / "ktk_tennis_serve.c3d")
    gappy = read_markers(C3D / "ktk_tennis_serve_nan.c3d")
    hole = gappy.missing & ~full.missing
    assert hole.sum() == 145 and set(np.flatnonzero(hole.any(0))) == {gappy.index("RSHO")}
    out, report = rebuild(gappy, max_gap=None)
    err = np.linalg.norm(out.positions[hole] - full.positions[hole], axis=1)
    rmse = np.sqrt(np.mean(err ** 2))
    # linear interpolation of the same gaps, for scale
    j = gappy.index("RSHO")
    lin = []
    for f in report.fills:
        a, b = f.start - 1, f.start + f.length
        w = (np.arange(1, f.length + 1) / (f.length + 1))[:, None]
        lin.append((1 - w) * full.positions[a, j] + w * full.positions[b, j]
                   - full.positions[f.start:b, j])
    lin = np.sqrt(np.mean(np.sum(np.concatenate(lin) ** 2, 1)))
    assert rmse < 0.025 and rmse < 0.4 * lin
    assert len(report.fills) == 10 and all(f.method for f in report.fills)


def test_rigidity_check_flags_a_swap():
    m = head()
    pos = m.positions.copy()
    pos[200:230, [0, 3]] = pos[200:230, [3, 0]]  # LFHD and RBHD swapped
    flags = rigidity_flags(m.replace(positions=pos), load_markerset("plugin_gait_upper"))
    assert len(flags) == 1
    f = flags[0]
    assert (f.cluster, f.start, f.length) == ("head", 200, 30) and f.deviation > 0.03
    assert rigidity_flags(m, load_markerset("plugin_gait_upper")) == ()


def test_distance_constraint_keeps_the_finger_radius():
    m = read_markers(SAMPLES / "wave_figure8.c3d")
    out, report = rebuild(m)
    j, a, b = (m.index(s) for s in ("LFIN", "LWRA", "LWRB"))
    filled = m.missing[:, j]
    assert filled.any()
    o = (out.positions[:, a] + out.positions[:, b]) / 2
    r = np.linalg.norm(out.positions[:, j] - o, axis=1)
    seen = ~m.missing[:, [j, a, b]].any(axis=1)
    r_meas = np.interp(np.flatnonzero(filled), np.flatnonzero(seen), r[seen])
    assert np.abs(r[filled] - r_meas).max() <= 0.003 + 1e-9


def test_sample_rebuild_against_its_noise_free_truth(make_samples):
    m = read_markers(SAMPLES / "wave_figure8.c3d")
    out, report = rebuild(m)
    _, _, labels, truth = make_samples.clean_mocap()
    assert tuple(labels) == m.labels
    hole = m.missing
    err = np.linalg.norm(out.positions[hole] - truth[hole], axis=1)
    assert not out.missing.any()
    # measured: 5.4 mm RMSE, 1 mm noise on the samples around the gaps
    assert np.sqrt(np.mean(err ** 2)) < 0.0065 and err.max() < 0.04
    assert sum(report.filled_samples().values()) == hole.sum()


def test_filled_by_travels_into_parquet_csv_and_c3d(tmp_path):
    import ezc3d

    m = read_markers(SAMPLES / "wave_figure8.c3d")
    out, _ = rebuild(m)
    for ext in ("parquet", "csv"):
        back = read_markers(write_markers(out, tmp_path / f"w.{ext}"))
        names = np.vectorize(lambda c, fm=back.fill_methods: fm[int(c)])(back.filled_by)
        want = np.vectorize(lambda c: out.fill_methods[int(c)])(out.filled_by)
        np.testing.assert_array_equal(names, want)
    c = ezc3d.c3d(str(write_markers(out, tmp_path / "w.c3d")))
    res = c["data"]["meta_points"]["residuals"][0].T  # (T, M)
    assert (res[out.filled_by > 0] == 0).all()
    assert (res >= 0).all()

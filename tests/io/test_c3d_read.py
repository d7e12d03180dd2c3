"""C3D reading, checked against data/README.md, ezc3d and the independent c3d package."""

from __future__ import annotations

import shutil
import warnings

import c3d as c3dpkg
import numpy as np
import pytest
from conftest import C3D

from mocaptk.errors import FormatError, MocaptkWarning
from mocaptk.gaps import gap_runs, longest_gaps, runs
from mocaptk.io import read_markers
from mocaptk.io.c3d_read import read_c3d

# rate, frames, markers (model outputs excluded), longest gap: data/README.md, ezc3d
EXPECTED = {
    "btk_Gait_MotionAnalysis.c3d": (100, 487, 33, None),
    "btk_shd01.c3d": (250, 237, 27, 0),
    "c3dorg_Eb015pi_intel_int.c3d": (50, 450, 26, None),
    "c3dorg_Eb015vr_dec_real.c3d": (50, 450, 26, None),
    "c3dorg_Eb015si_sgi_int.c3d": (50, 450, 26, None),
    "ezc3d_Qualisys.c3d": (200, 340, 55, 0),
    "ezc3d_Vicon.c3d": (100, 580, 51, 71),
    "ktk_tennis_serve.c3d": (50, 1092, 39, 0),
    "ktk_tennis_serve_nan.c3d": (50, 1092, 39, 42),
    "pycgm_Movement_trial.c3d": (120, 323, 157, 176),
    "pycgm_Static_trial.c3d": (120, 498, 153, 264),
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_real_file_matches_readme(name):
    rate, frames, n, longest = EXPECTED[name]
    m = read_markers(C3D / name)
    assert (m.rate, m.n_frames, m.n_markers) == (rate, frames, n)
    assert m.positions.shape == (frames, n, 3)
    if longest is not None:
        assert longest_gaps(m.missing).max() == longest
    # metres: a human-sized capture volume, whatever the file's units
    assert 0.05 < np.nanmax(np.abs(m.positions)) < 20


@pytest.mark.parametrize("name", sorted(set(EXPECTED) - {"c3dorg_Eb015si_sgi_int.c3d"}))
def test_numpy_decoder_equals_ezc3d(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MocaptkWarning)
        fast = read_c3d(C3D / name)
        ref = read_c3d(C3D / name, engine="ezc3d")
    assert fast.labels == ref.labels
    np.testing.assert_array_equal(fast.missing, ref.missing)
    np.testing.assert_array_equal(fast.positions, ref.positions)
    np.testing.assert_array_equal(np.isnan(fast.residuals), np.isnan(ref.residuals))
    if fast.analog is not None:
        fmt = "UNSIGNED" if name == "btk_shd01.c3d" else "SIGNED"
        if fmt == "SIGNED":  # ezc3d reads UNSIGNED offsets as |int16| (see below)
            np.testing.assert_allclose(fast.analog.values, ref.analog.values, atol=1e-4)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_points_equal_independent_decoder(name):
    """The c3d package (pure Python, all processors) gives the same points and masks."""
    m = read_c3d(C3D / name, strip_subject=False)
    with open(C3D / name, "rb") as f:
        r = c3dpkg.Reader(f)
        frames = [p for _, p, _ in r.read_frames(copy=True)]
        labels = [s.strip() for s in r.point_labels]
    pts = np.stack(frames)  # (T, P, 5): x, y, z, residual, cameras
    idx = [labels.index(s) for s in m.labels if s in labels][: m.n_markers]
    assert len(idx) == m.n_markers or name == "btk_Gait_MotionAnalysis.c3d"
    if len(idx) == m.n_markers:
        invalid = (pts[:, idx, 3] < 0) | np.all(pts[:, idx, :3] == 0, axis=2)
        np.testing.assert_array_equal(invalid, m.missing)
        factor = {"mm": 1e-3, "m": 1.0}[m.units]
        # the c3d package hands back float32: agree to 1 micrometre
        np.testing.assert_allclose(m.positions[~invalid], pts[:, idx, :3][~invalid] * factor,
                                   atol=1e-6, rtol=0)


def test_unsigned_analog_matches_independent_decoder():
    """btk_shd01 stores ANALOG:FORMAT UNSIGNED: offsets are uint16, as the c3d package reads."""
    m = read_c3d(C3D / "btk_shd01.c3d")
    with open(C3D / "btk_shd01.c3d", "rb") as f:
        r = c3dpkg.Reader(f)
        an = np.concatenate([a.T for _, _, a in r.read_frames(copy=True)])
    np.testing.assert_allclose(m.analog.values, an, rtol=1e-6, atol=1e-6)
    assert m.analog.labels[:3] == ("Fx", "Fy", "Fz") and m.analog.rate == 1000


def test_three_encodings_identical():
    intel = read_markers(C3D / "c3dorg_Eb015pi_intel_int.c3d")
    dec = read_markers(C3D / "c3dorg_Eb015vr_dec_real.c3d")
    sgi = read_markers(C3D / "c3dorg_Eb015si_sgi_int.c3d")
    assert intel.labels == dec.labels == sgi.labels
    np.testing.assert_array_equal(intel.missing, dec.missing)
    np.testing.assert_array_equal(intel.missing, sgi.missing)
    assert intel.missing.any()
    np.testing.assert_array_equal(intel.positions, sgi.positions)
    # integer vs float storage: equal to the integer file's resolution (scale * 1 mm)
    np.testing.assert_allclose(intel.positions, dec.positions, atol=1e-6, equal_nan=True)
    np.testing.assert_allclose(intel.analog.values, sgi.analog.values)
    assert sgi.provenance["processor"] == "SGI/MIPS"


def test_ezc3d_route_refuses_sgi_clearly():
    with pytest.raises(FormatError, match="ezc3d cannot read"):
        read_c3d(C3D / "c3dorg_Eb015si_sgi_int.c3d", engine="ezc3d")


def test_tennis_pair_differs_only_in_rsho_gaps():
    full = read_markers(C3D / "ktk_tennis_serve.c3d")
    gaps = read_markers(C3D / "ktk_tennis_serve_nan.c3d")
    assert full.labels == gaps.labels and full.subject == gaps.subject == "Derrick"
    assert full.units == "m" and not full.missing.any()
    j = gaps.index("RSHO")
    others = np.ones(gaps.n_markers, bool)
    others[j] = False
    np.testing.assert_array_equal(full.positions[:, others], gaps.positions[:, others])
    seen = ~gaps.missing[:, j]
    np.testing.assert_array_equal(full.positions[seen, j], gaps.positions[seen, j])
    found = [(s, n) for m, s, n in gap_runs(gaps.missing) if m == j]
    assert len(found) == 10 and min(n for _, n in found) == 4 and max(n for _, n in found) == 42
    # one marker's runs of missing frames, as (start, stop): the same gaps
    assert runs(gaps.missing[:, j]) == [(s, s + n) for s, n in found]


def test_runs_of_a_mask():
    assert runs(np.array([1, 1, 0, 0, 1, 0, 1, 1, 1], bool)) == [(0, 2), (4, 5), (6, 9)]
    assert runs(np.zeros(4, bool)) == [] and runs(np.ones(3, bool)) == [(0, 3)]


def test_events_model_outputs_and_subject():
    q = read_markers(C3D / "ezc3d_Qualisys.c3d")
    assert len(q.events) == 7
    assert [e.label for e in q.events][:3] == ["LHS", "RTO", "RHS"]
    assert all(q.time[0] <= e.time <= q.time[-1] for e in q.events)
    mv = read_markers(C3D / "pycgm_Movement_trial.c3d")
    assert mv.outputs is not None and "LKneeAngles" in mv.outputs.labels
    assert "ANGLES" in mv.outputs.kinds and mv.outputs.units.get("ANGLES") == "deg"
    assert "LKneeAngles" not in mv.labels
    for lab in ("LSHO", "LELB", "LWRA", "LWRB", "LFIN", "RSHO", "RELB", "RWRA", "RWRB", "RFIN"):
        assert not mv.missing[:, mv.index(lab)].any(), lab  # README: arms complete
    assert mv.analog.values.shape == (323 * 9, 69) and mv.analog.rate == 1080
    shd = read_markers(C3D / "btk_shd01.c3d")
    assert shd.subject == "AbcdeFghijk" and "LSHO" in shd.labels
    assert shd.first_frame == 91 and shd.time[0] == pytest.approx(90 / 250)


def test_duplicate_labels_made_unique_with_warning():
    with pytest.warns(MocaptkWarning, match="duplicate label 'RKNE'"):
        m = read_c3d(C3D / "btk_Gait_MotionAnalysis.c3d")
    assert "RKNE" in m.labels and "RKNE_2" in m.labels
    assert 0.55 < m.missing.mean() < 0.65  # README: 60 % missing


def test_exact_zero_is_missing(make_samples):
    """The sample has Vicon real-time zeros with a valid residual: missing all the same."""
    import ezc3d

    path = make_samples.HERE / "wave_figure8.c3d"
    m = read_markers(path)
    c = ezc3d.c3d(str(path))
    xyz = c["data"]["points"][:3].transpose(2, 1, 0)
    res = c["data"]["meta_points"]["residuals"][0].T
    zeros = np.all(xyz == 0, axis=2) & (res >= 0)
    assert zeros.sum() == 32  # make_samples.py writes 32 such samples
    assert m.missing[zeros].all()
    np.testing.assert_array_equal(m.missing, zeros | (res < 0))


def test_header_promising_more_frames_than_stored(tmp_path):
    src = C3D / "btk_shd01.c3d"
    data = src.read_bytes()
    cut = tmp_path / "cut.c3d"
    per_frame = (4 * 27 + 24) * 4
    start = (11 - 1) * 512
    cut.write_bytes(data[: start + 100 * per_frame])
    full = read_markers(src)
    with pytest.warns(MocaptkWarning, match="declares 237 frames but the file holds 100"):
        m = read_markers(cut)
    assert m.n_frames == 100
    np.testing.assert_array_equal(m.positions, full.positions[:100])
    assert any("declares 237 frames" in n for n in m.provenance["notes"])


def test_more_than_255_points_use_labels2(tmp_path):
    from mocaptk.io import write_markers
    from mocaptk.markers import Markers

    rng = np.random.default_rng(1)
    labels = tuple(f"P{i:03d}" for i in range(300))
    pos = rng.uniform(-1, 1, (20, 300, 3))
    pos[3, 280] = np.nan
    out = tmp_path / "many.c3d"
    write_markers(Markers(pos, labels, 100.0, units="mm"), out)
    m = read_markers(out)
    assert m.labels == labels
    np.testing.assert_allclose(m.positions, pos, atol=1e-6, equal_nan=True)
    ref = read_c3d(out, engine="ezc3d")
    assert ref.labels == labels


@pytest.mark.parametrize("content,match", [
    (b"", "empty"),
    (b"frame,time,A_x,A_y,A_z\n1,0,1,2,3\n", "not a C3D file"),
    (bytes([2, 0x50]) + b"\x00" * 100, "too short|parameter section"),
    (bytes([2, 0x50]) + b"\x00" * 510 + bytes([1, 80, 9, 99]) + b"\x00" * 600, "processor"),
])
def test_bad_c3d_refused(tmp_path, content, match):
    p = tmp_path / "bad.c3d"
    p.write_bytes(content)
    with pytest.raises(FormatError, match=match) as exc:
        read_markers(p)
    assert str(p) in str(exc.value)


def test_truncated_parameter_section_refused(tmp_path):
    data = (C3D / "pycgm_Movement_trial.c3d").read_bytes()
    p = tmp_path / "trunc.c3d"
    p.write_bytes(data[:1300])
    with pytest.raises(FormatError):
        read_markers(p)


def test_copy_is_not_modified(tmp_path):
    src = tmp_path / "in.c3d"
    shutil.copy(C3D / "btk_shd01.c3d", src)
    before = src.read_bytes()
    read_markers(src)
    assert src.read_bytes() == before

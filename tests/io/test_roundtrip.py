"""Lossless round trips through every writer, checked by mocaptk and by outside readers."""

from __future__ import annotations

import c3d as c3dpkg
import numpy as np
import pytest
from conftest import C3D
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mocaptk.io import read_markers, write_markers
from mocaptk.markers import Event, Markers

FILES = ["pycgm_Movement_trial.c3d", "ezc3d_Qualisys.c3d", "ktk_tennis_serve_nan.c3d",
         "c3dorg_Eb015pi_intel_int.c3d", "btk_shd01.c3d"]


def assert_same(a: Markers, b: Markers, atol: float) -> None:
    assert b.labels == a.labels
    assert b.rate == pytest.approx(a.rate)
    assert b.first_frame == a.first_frame
    assert [(e.label, e.context) for e in b.events] == [(e.label, e.context) for e in a.events]
    np.testing.assert_allclose([e.time for e in b.events], [e.time for e in a.events], atol=1e-6)
    np.testing.assert_array_equal(b.missing, a.missing)
    np.testing.assert_allclose(b.positions, a.positions, atol=atol, rtol=0, equal_nan=True)
    assert b.subject == a.subject


@pytest.mark.parametrize("name", FILES)
@pytest.mark.parametrize("via", ["parquet", "trc", "csv", "c3d"])
def test_c3d_via_format_and_back(tmp_path, name, via):
    src = read_markers(C3D / name)
    mid = write_markers(src, tmp_path / f"mid.{via}")
    back = write_markers(read_markers(mid), tmp_path / "back.c3d")
    out = read_markers(back)
    assert_same(src, out, atol=5e-7)  # written C3D is float32 mm: 0.5 um at these ranges
    assert out.units == src.units


def test_c3d_keeps_outputs_and_analog(tmp_path):
    src = read_markers(C3D / "pycgm_Movement_trial.c3d")
    out = read_markers(write_markers(src, tmp_path / "o.c3d"))
    assert out.outputs.labels == src.outputs.labels and out.outputs.kinds == src.outputs.kinds
    np.testing.assert_array_equal(out.outputs.values, src.outputs.values)
    assert out.analog.labels == src.analog.labels and out.analog.rate == src.analog.rate
    np.testing.assert_allclose(out.analog.values, src.analog.values, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("name", FILES)
def test_written_c3d_reads_the_same_in_c3d_package(tmp_path, name):
    """Header and parameters agree: the strict, independent decoder reads our file."""
    src = read_markers(C3D / name)
    path = write_markers(src, tmp_path / "w.c3d")
    with open(path, "rb") as f:
        r = c3dpkg.Reader(f)
        assert r.point_rate == pytest.approx(src.rate)
        assert r.first_frame == src.first_frame
        pts = np.stack([p for _, p, _ in r.read_frames(copy=True)])
        labels = [s.strip().split(":")[-1] for s in r.point_labels][: src.n_markers]
    assert labels == list(src.labels)
    factor = {"mm": 1e-3, "m": 1.0}[src.units]
    invalid = pts[:, : src.n_markers, 3] < 0
    np.testing.assert_array_equal(invalid, src.missing)
    np.testing.assert_allclose(pts[:, : src.n_markers, :3][~invalid] * factor,
                               src.positions[~src.missing], atol=1e-6, rtol=0)


@pytest.mark.parametrize("name", ["pycgm_Movement_trial.c3d", "ktk_tennis_serve_nan.c3d"])
def test_trc_loads_in_opensim(tmp_path, name):
    opensim = pytest.importorskip("opensim")
    src = read_markers(C3D / name)
    path = write_markers(src, tmp_path / "o.trc")
    table = opensim.TimeSeriesTableVec3(str(path))
    assert table.getNumRows() == src.n_frames
    assert list(table.getColumnLabels()) == list(src.labels)
    assert table.getTableMetaDataAsString("Units") == src.units
    j = int(np.argmax(src.missing.sum(axis=0)))
    k = int(np.argmax(src.missing[:, j])) if src.missing.any() else 0
    factor = {"mm": 1000.0, "m": 1.0}[src.units]
    for i in (0, k, src.n_frames - 1):
        v = table.getRowAtIndex(i)[j]
        got = np.array([v.get(0), v.get(1), v.get(2)])
        if src.missing[i, j]:
            assert np.isnan(got).all()
        else:
            np.testing.assert_allclose(got, src.positions[i, j] * factor, atol=1e-9)


label = st.text(alphabet="ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_", min_size=1, max_size=8)


@st.composite
def random_markers(draw):
    T = draw(st.integers(1, 30))
    labels = draw(st.lists(label, min_size=1, max_size=6, unique=True))
    M = len(labels)
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    pos = np.round(rng.uniform(-3, 3, (T, M, 3)), 4)  # 0.1 mm grid, exact in float32 mm
    pos[rng.random((T, M)) < draw(st.floats(0, 0.5))] = np.nan
    rate = draw(st.sampled_from([50.0, 100.0, 120.0, 200.0, 250.0]))
    first = draw(st.integers(1, 500))
    events = tuple(Event(draw(label), draw(st.sampled_from(["Left", "Right", ""])),
                         float(np.round((first - 1 + draw(st.integers(0, T - 1))) / rate, 6)))
                   for _ in range(draw(st.integers(0, 3))))
    return Markers(pos, tuple(labels), rate, first_frame=first, units="mm", events=events,
                   subject=draw(st.sampled_from(["", "Sub01"])))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(m=random_markers(), via=st.sampled_from(["c3d", "trc", "csv", "parquet"]))
def test_random_markers_round_trip(tmp_path_factory, m, via):
    d = tmp_path_factory.mktemp("rt")
    out = read_markers(write_markers(m, d / f"x.{via}"))
    atol = 2e-7 if via == "c3d" else 1e-12  # C3D stores float32 millimetres
    assert_same(m, out, atol=atol)

"""JointTrajectory tables (wide CSV and Parquet) and the data types' validation."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import C3D

from mocaptk.errors import DataError
from mocaptk.io import read, read_markers, write_markers, write_trajectory
from mocaptk.markers import Markers
from mocaptk.trajectory import JointTrajectory


def traj():
    t = np.arange(50) / 100.0
    q = np.stack([np.sin(t), np.cos(t), t], axis=1)
    st = t.copy()
    st[:5] = np.nan
    return JointTrajectory(q, ("l_shoulder_pitch", "l_shoulder_roll", "l_elbow"), t, "icub",
                           velocities=np.gradient(q, t, axis=0), source_time=st,
                           flags={"singular": t > 0.4},
                           provenance={"source": "x.c3d", "stages": [{"ik": {"arm": "left"}}]})


@pytest.mark.parametrize("ext", ["csv", "parquet"])
def test_trajectory_round_trip(tmp_path, ext):
    a = traj()
    back = read(write_trajectory(a, tmp_path / f"t.{ext}"))
    assert isinstance(back, JointTrajectory)
    assert back.joint_names == a.joint_names and back.robot == "icub"
    np.testing.assert_array_equal(back.positions, a.positions)
    np.testing.assert_array_equal(back.velocities, a.velocities)
    assert back.accelerations is None
    np.testing.assert_array_equal(back.source_time, a.source_time)
    np.testing.assert_array_equal(back.flags["singular"], a.flags["singular"])
    assert back.provenance["stages"] == a.provenance["stages"]


def test_trajectory_parquet_is_wide_with_named_columns(tmp_path):
    t = pq.read_table(write_trajectory(traj(), tmp_path / "t.parquet"))
    assert t.column_names[:5] == ["time", "source_time", "l_shoulder_pitch", "l_shoulder_roll",
                                  "l_elbow"]
    assert "l_elbow.vel" in t.column_names and b"mocaptk" in t.schema.metadata


def test_markers_parquet_schema(tmp_path):
    m = read_markers(C3D / "ktk_tennis_serve_nan.c3d")
    t = pq.read_table(write_markers(m, tmp_path / "m.parquet"))
    assert t.schema.field("frame").type == "int32" and str(t.schema.field("time").type) == "double"
    assert str(t.schema.field("marker").type).startswith("dictionary")
    assert t.num_rows == m.n_frames * m.n_markers
    assert np.isnan(t.column("x").to_numpy()).sum() == m.missing.sum()


@pytest.mark.parametrize("unit,factor", [("cm", 100.0), ("m", 1.0), ("mm", 1000.0)])
def test_c3d_units_converted_both_ways(tmp_path, unit, factor):
    import ezc3d

    m = read_markers(C3D / "btk_shd01.c3d")
    out = write_markers(m, tmp_path / "u.c3d", units=unit)
    c = ezc3d.c3d(str(out))
    assert c["parameters"]["POINT"]["UNITS"]["value"][0] == unit
    np.testing.assert_allclose(c["data"]["points"][:3, 0, 0], m.positions[0, 0] * factor,
                               rtol=1e-6)
    back = read_markers(out)
    assert back.units == unit
    np.testing.assert_allclose(back.positions, m.positions, atol=1e-6)


def test_types_refuse_bad_shapes():
    with pytest.raises(DataError, match="shape"):
        Markers(np.zeros((3, 2)), ("a", "b"), 100.0)
    with pytest.raises(DataError, match="unique"):
        Markers(np.zeros((3, 2, 3)), ("a", "a"), 100.0)
    with pytest.raises(DataError, match="increasing"):
        JointTrajectory(np.zeros((3, 1)), ("j",), np.array([0.0, 0.0, 1.0]))
    m = Markers(np.zeros((3, 1, 3)), ("a",), 100.0)
    with pytest.raises(DataError, match="markers are: a"):
        m.marker("b")

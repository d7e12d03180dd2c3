"""Vicon Nexus CSV, TRC from other tools, and generic marker tables."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import C3D

from mocaptk.errors import FormatError
from mocaptk.io import detect, read_markers


def nexus_csv(m, path, subject="Sub"):
    """A Nexus-style Trajectories export of ``m`` (mm, empty cells for gaps)."""
    names = ",,".join(f"{subject}:{s}," for s in m.labels)
    lines = ["Trajectories", f"{m.rate:g}", ",," + names,
             "Frame,Sub Frame," + ",".join("X,Y,Z" for _ in m.labels),
             ",," + ",".join("mm,mm,mm" for _ in m.labels)]
    for i in range(m.n_frames):
        cells = ["" if np.isnan(v) else repr(float(v) * 1000) for v in m.positions[i].ravel()]
        lines.append(f"{m.first_frame + i},0," + ",".join(cells))
    lines += ["", "Model Outputs", "100"]
    path.write_text("Devices\n1000\n\n" + "\n".join(lines) + "\n")


def test_vicon_csv_matches_the_c3d(tmp_path):
    src = read_markers(C3D / "ktk_tennis_serve_nan.c3d")
    p = tmp_path / "nexus.csv"
    nexus_csv(src, p)
    assert detect(p) == "vicon-csv"
    m = read_markers(p)
    assert m.labels == src.labels and m.subject == "Sub" and m.rate == 50
    np.testing.assert_array_equal(m.missing, src.missing)
    np.testing.assert_allclose(m.positions, src.positions, atol=1e-12, equal_nan=True)


def test_foreign_trc(tmp_path):
    text = ("PathFileType\t4\t(X/Y/Z)\tw.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
            "OrigDataStartFrame\tOrigNumFrames\n60\t60\t2\t2\tmm\t60\t1\t2\n"
            "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n"
            "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.016667\t7\t8\t9\t\t\t\n")
    p = tmp_path / "w.trc"
    p.write_text(text)
    m = read_markers(p)
    assert m.labels == ("A", "B") and m.rate == 60 and m.units == "mm"
    np.testing.assert_allclose(m.positions[1, 0], [0.007, 0.008, 0.009])
    assert m.missing[1, 1] and not m.missing[0, 1]


def test_generic_table_with_units(tmp_path):
    p = tmp_path / "tri.csv"
    p.write_text("time,nose_x,nose_y,nose_z\n0,10,20,30\n0.02,11,21,31\n")
    m = read_markers(p, units="mm")
    assert m.rate == pytest.approx(50) and m.labels == ("nose",)
    np.testing.assert_allclose(m.positions[1, 0], [0.011, 0.021, 0.031])
    with pytest.raises(FormatError, match="no .name._x"):
        (tmp_path / "n.csv").write_text("a,b\n1,2\n")
        read_markers(tmp_path / "n.csv")

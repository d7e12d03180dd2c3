"""Subject prefixes and TRC headers that disagree with their data (issue 20)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import C3D

from mocaptk.errors import FormatError, MocaptkWarning
from mocaptk.io import read_markers, write_markers
from mocaptk.io.labels import split_subject


def test_only_a_prefix_on_every_label_is_a_subject():
    assert split_subject(["Foo:t_Marker2", "LASI"]) == (["Foo:t_Marker2", "LASI"], "")
    assert split_subject(["Bastian:LASI", "Bastian:RASI", "*0"]) == (
        ["LASI", "RASI", "*0"], "Bastian")
    assert split_subject(["LASI", "RASI"]) == (["LASI", "RASI"], "")


def trc_with(tmp_path, old: str, new: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "btk_shd01.c3d")
    path = write_markers(m, tmp_path / "t.trc")
    lines = path.read_text().split("\n")
    vals = lines[2].split("\t")
    keys = lines[1].split("\t")
    vals[keys.index(old)] = new
    lines[2] = "\t".join(vals)
    bad = tmp_path / "bad.trc"
    bad.write_text("\n".join(lines))
    return m, bad


def test_a_trc_whose_marker_count_disagrees_with_its_names_warns_and_reads_them(tmp_path):
    m, bad = trc_with(tmp_path, "NumMarkers", "0")
    with pytest.warns(MocaptkWarning, match="NumMarkers 0 disagrees with the 27 marker names"):
        got = read_markers(bad)
    assert got.n_markers == 27
    np.testing.assert_allclose(got.positions, m.positions, atol=1e-6, equal_nan=True)


@pytest.mark.parametrize("value", ["inf", "1e999", "nan", "-5", "0"])
def test_a_trc_with_an_absurd_rate_is_refused_naming_the_file(tmp_path, value):
    _, bad = trc_with(tmp_path, "DataRate", value)
    with pytest.raises(FormatError, match="bad.trc: "):
        read_markers(bad)

"""C3D files whose header and parameters disagree, or whose numbers are absurd: each is
read the self-consistent way with a warning naming both values, or refused with the file
named; never returned as plausible-looking garbage (issue 20's silently-wrong cases)."""

from __future__ import annotations

import struct
import warnings

import numpy as np
import pytest
from conftest import C3D

from mocaptk.errors import FormatError, MocaptkWarning
from mocaptk.io import read_markers

SOURCE = C3D / "btk_shd01.c3d"


def reference():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(SOURCE)


def patched(tmp_path, edits: dict, name="bad.c3d"):
    """A copy of btk_shd01.c3d with header words (1-based, 16-bit little-endian: Intel)
    set to new values."""
    data = bytearray(SOURCE.read_bytes())
    for word, value in edits.items():
        data[2 * (word - 1):2 * word] = struct.pack("<H", value)
    out = tmp_path / name
    out.write_bytes(bytes(data))
    return out


def words():
    return struct.unpack("<12H", SOURCE.read_bytes()[:24])


def test_a_header_point_count_that_disagrees_with_point_used_warns_and_reads_the_data(tmp_path):
    ref = reference()
    path = patched(tmp_path, {2: 3})  # the header says 3 points, POINT:USED 27
    with pytest.warns(MocaptkWarning, match="point count 3 disagrees with POINT:USED = 27"):
        m = read_markers(path)
    assert m.labels == ref.labels
    np.testing.assert_array_equal(np.isnan(m.positions), np.isnan(ref.positions))
    np.testing.assert_allclose(m.positions, ref.positions, equal_nan=True)


def test_a_data_start_off_by_blocks_warns_and_reads_from_the_parameters(tmp_path):
    ref = reference()
    path = patched(tmp_path, {9: words()[8] + 2})
    with pytest.warns(MocaptkWarning, match="data start"):
        m = read_markers(path)
    np.testing.assert_allclose(m.positions, ref.positions, equal_nan=True)
    assert np.nanmax(np.abs(m.positions)) < 10.0  # metres: no parameter bytes as data


def test_header_frames_that_disagree_with_point_frames_warn(tmp_path):
    w = words()
    path = patched(tmp_path, {5: w[4] - 10})
    with pytest.warns(MocaptkWarning, match="disagree with POINT:FRAMES"):
        read_markers(path)


def test_a_swapped_processor_byte_is_refused_not_read_as_6e_42_hz(tmp_path):
    data = bytearray(SOURCE.read_bytes())
    pstart = (data[0] - 1) * 512
    for proc in (85, 86):  # DEC, MIPS
        data[pstart + 3] = proc
        path = tmp_path / f"proc{proc}.c3d"
        path.write_bytes(bytes(data))
        with pytest.raises(FormatError, match=path.name):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                read_markers(path)


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_a_non_finite_point_scale_is_refused(tmp_path, value):
    import ezc3d

    c = ezc3d.c3d(str(SOURCE))
    c["parameters"]["POINT"]["SCALE"]["value"] = np.array([value])
    path = tmp_path / "scale.c3d"
    c.write(str(path))
    with pytest.raises(FormatError, match="scale.c3d: POINT:SCALE"):
        read_markers(path)


def test_infinite_long_frames_and_empty_text_dimensions_neither_crash_nor_hang(tmp_path):
    import ezc3d

    c = ezc3d.c3d(str(SOURCE))
    c.add_parameter("POINT", "LONG_FRAMES", [np.inf])
    path = tmp_path / "long.c3d"
    c.write(str(path))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(path)
    assert m.n_frames == reference().n_frames


def test_infinite_coordinates_are_missing_samples_with_a_warning(tmp_path):
    import ezc3d

    c = ezc3d.c3d(str(SOURCE))
    pts = c["data"]["points"]
    pts[0, 3, 10:12] = np.inf
    c["data"]["points"] = pts
    path = tmp_path / "inf.c3d"
    c.write(str(path))
    with pytest.warns(MocaptkWarning, match="inf.c3d: .* read as missing"):
        m = read_markers(path)
    assert not np.isinf(m.positions).any()
    assert np.isnan(m.positions[10:12, 3]).all()


def test_an_analog_count_that_disagrees_with_the_analog_parameters_warns(tmp_path):
    data = SOURCE.read_bytes()
    import mocaptk.io.c3d_binary as cb

    layout = cb.read_layout(data, SOURCE)
    if not layout.n_analog_per_frame:  # btk_shd01 has no analog: use pycgm's
        src = C3D / "pycgm_Movement_trial.c3d"
    else:
        src = SOURCE
    raw = bytearray(src.read_bytes())
    n = struct.unpack("<H", raw[4:6])[0]
    raw[4:6] = struct.pack("<H", n + 9)
    path = tmp_path / "analog.c3d"
    path.write_bytes(bytes(raw))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            read_markers(path)
        except FormatError as exc:  # refused is fine too, as long as it names the file
            assert "analog.c3d" in str(exc)
            return
    assert any("analog samples per frame" in str(w.message) for w in caught)


def test_a_text_parameter_with_no_width_and_many_dimensions_is_empty_at_once():
    """ndim >= 3, first dimension 0, the rest 255: 255^(ndim-1) empty strings before."""
    import time

    from mocaptk.io.c3d_binary import INTEL, _Decoder, _param_value

    t0 = time.perf_counter()
    assert _param_value(-1, (0, 255, 255, 255, 255), b"", _Decoder(INTEL)) == []
    assert time.perf_counter() - t0 < 1.0  # it used to build 255^4 strings


def test_a_broken_parameter_chain_says_what_it_dropped(tmp_path):
    """The chain cut before ANALOG's group (a zero name length there, as a corrupt
    write leaves): its parameters are named in the warning, not dropped silently."""
    data = bytearray(SOURCE.read_bytes())
    start = (data[0] - 1) * 512
    pos, cut = start + 4, None
    while True:
        n, gid = data[pos], data[pos + 1]
        if n == 0 or gid == 0:
            break
        n = n if n < 128 else 256 - n
        name = bytes(data[pos + 2:pos + 2 + n])
        if gid > 127 and name == b"ANALOG":
            cut = pos
            break
        pos = pos + 2 + n + struct.unpack("<h", data[pos + 2 + n:pos + 4 + n])[0]
    assert cut is not None
    data[cut] = 0
    path = tmp_path / "chain.c3d"
    path.write_bytes(bytes(data))
    with pytest.warns(MocaptkWarning, match="chain.c3d: the parameter chain ends .*broken chain"):
        try:
            read_markers(path)
        except FormatError as exc:
            assert "chain.c3d" in str(exc)

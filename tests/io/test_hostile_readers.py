"""Minimal reproducers of what fuzzing the readers found (issue 20), one per class: each is
read as valid data or refused with mocaptk's error naming the file; never a traceback,
a hang, a memory bomb or an infinite value."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from conftest import C3D, SAMPLES

from mocaptk.errors import FormatError, MocaptkWarning
from mocaptk.io import read_markers, write_markers


def frames_json(n=5, **extra):
    frame = [[0.1 * i, 0.2, 0.3, 0.9] for i in range(33)]
    return {"fps": 30, "frames": [frame] * n, **extra}


def write(tmp_path, name, obj):
    p = tmp_path / name
    p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return p


@pytest.mark.parametrize("text, why", [
    ("[" * 50_000 + "]" * 50_000, "nested too deeply"),
    ('{"fps": 1' + "0" * 400 + ', "frames": []}', ""),
    ('{"fps": "fast", "frames": [[[1, 2, 3, 1]]]}', ""),
])
def test_hostile_mediapipe_json_is_refused_naming_the_file(tmp_path, text, why):
    path = write(tmp_path, "mp.json", text)
    with pytest.raises(FormatError, match=f"mp.json: .*{why}"):
        read_markers(path)


def test_a2_frame_numbers_far_apart_are_refused_not_allocated(tmp_path):
    frame = [{"x": 0.1, "y": 0.2, "z": 0.3, "visibility": 0.9}] * 33
    obj = [{"frame": 0, "landmarks": frame}, {"frame": 10 ** 9, "landmarks": frame}]
    with pytest.raises(FormatError, match="mp.json: frame numbers run from 0 to 1000000000"):
        read_markers(write(tmp_path, "mp.json", obj))


def test_equal_timestamps_give_no_rate_from_them(tmp_path):
    res = {"pose_landmarks": [[{"x": 0.1, "y": 0.2, "z": 0.0, "visibility": 0.9}] * 33],
           "timestamp_ms": 5}
    path = write(tmp_path, "tasks.json", [res, res, res])
    with pytest.warns(MocaptkWarning, match="assumed"):
        m = read_markers(path)
    assert np.isfinite(m.rate) and m.rate > 0


def parquet(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(C3D / "btk_shd01.c3d")
    return m, write_markers(m, tmp_path / "m.parquet")


def rewrite(path, table, metadata=None):
    import pyarrow.parquet as pq

    if metadata is not None:
        table = table.replace_schema_metadata(metadata)
    pq.write_table(table, path)


def test_parquet_with_a_frame_number_of_a_billion_is_refused_not_allocated(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    _, path = parquet(tmp_path)
    t = pq.read_table(path)
    frame = t.column("frame").to_numpy().copy()
    frame[-1] = 10 ** 9
    rewrite(path, t.set_column(t.column_names.index("frame"), "frame", pa.array(frame)))
    with pytest.raises(FormatError, match="m.parquet: frame numbers run"):
        read_markers(path)


@pytest.mark.parametrize("meta", [b"[1, 2]", b"\"text\"", b"{"])
def test_parquet_metadata_that_is_not_an_object_is_refused(tmp_path, meta):
    import pyarrow.parquet as pq

    _, path = parquet(tmp_path)
    t = pq.read_table(path)
    rewrite(path, t, {b"mocaptk": meta})
    with pytest.raises(FormatError, match="m.parquet: .*metadata"):
        read_markers(path)


def test_a_corrupt_parquet_page_is_the_files_error(tmp_path):
    _, path = parquet(tmp_path)
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 64] = bytes(64)
    path.write_bytes(bytes(data))
    with pytest.raises(FormatError, match="m.parquet: "):
        read_markers(path)


@pytest.mark.parametrize("cell", ["1e999", "-inf", "1e300"])
def test_infinite_or_absurd_text_cells_are_missing_samples(tmp_path, cell):
    m, _ = parquet(tmp_path)
    path = write_markers(m, tmp_path / "m.csv")
    lines = path.read_text().split("\n")
    k = next(i for i, ln in enumerate(lines) if ln and ln[0].isdigit())
    cells = lines[k].split(",")
    cells[2] = cell
    lines[k] = ",".join(cells)
    path.write_text("\n".join(lines))
    with pytest.warns(MocaptkWarning, match="read as missing"):
        got = read_markers(path)
    assert not np.isinf(got.positions).any() and np.isnan(got.positions).any()


def test_the_sample_still_reads_cleanly():
    """The fixes refuse hostile files, not real ones."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", MocaptkWarning)
        read_markers(SAMPLES / "arm_head_exercise.mediapipe.json")


def test_parquet_frames_before_first_frame_are_refused_not_wrapped(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    _, path = parquet(tmp_path)
    t = pq.read_table(path)
    frame = t.column("frame").to_numpy().copy()
    frame[0] = frame.min() - 5
    rewrite(path, t.set_column(t.column_names.index("frame"), "frame", pa.array(frame)))
    with pytest.raises(FormatError, match="m.parquet: frame .* comes before first_frame"):
        read_markers(path)


# what the fuzzer found once the readers no longer turned every TypeError, KeyError and
# IndexError (bugs included) into "malformed file": each is now refused by a named check
@pytest.mark.parametrize("landmark, why", [
    ({"x": {"a": 1}, "y": 0.2}, "a landmark coordinate is a JSON dict"),
    (7, "a landmark is a JSON int"),
    ([0.1, [0.2], 0.3], "a landmark coordinate is a JSON list"),
])
def test_landmarks_of_the_wrong_json_type_are_refused(tmp_path, landmark, why):
    doc = frames_json()
    doc["frames"][2] = [list(p) for p in doc["frames"][2]]
    doc["frames"][2][5] = landmark
    with pytest.raises(FormatError, match=f"mp.json: {why}"):
        read_markers(write(tmp_path, "mp.json", doc))


@pytest.mark.parametrize("key, value, why", [
    ("provenance", 3.5, "'provenance' is a JSON float"),
    ("labels", ["LASI", 4], "'labels' must be a list of names"),
    ("events", [["Foot Strike", "Left"]], "events must be"),
])
def test_parquet_metadata_of_the_wrong_type_is_refused(tmp_path, key, value, why):
    import pyarrow.parquet as pq

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MocaptkWarning)
        m = read_markers(C3D / "btk_shd01.c3d")
    path = write_markers(m, tmp_path / "m.parquet")
    table = pq.read_table(path)
    meta = json.loads(table.schema.metadata[b"mocaptk"])
    meta[key] = value
    bad = tmp_path / "bad.parquet"
    pq.write_table(table.replace_schema_metadata({b"mocaptk": json.dumps(meta)}), bad)
    with pytest.raises(FormatError, match=f"bad.parquet: the mocaptk metadata.*{why}"):
        read_markers(bad)


def test_a_parameter_cut_at_its_header_is_refused(tmp_path):
    data = (C3D / "c3dorg_Eb015pi_intel_int.c3d").read_bytes()
    path = tmp_path / "cut.c3d"
    path.write_bytes(data[:3294])
    with pytest.raises(FormatError, match="cut.c3d: "):
        read_markers(path)

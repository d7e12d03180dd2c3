"""Mutants of real input files for the fuzz harness: byte flips, truncations, spliced
chunks, absurd numbers in text, structural changes to JSON, C3D headers and parameters,
and Parquet metadata. Deterministic for a given ``numpy`` generator."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"
SUFFIX = {"vicon-csv": ".csv", "c3d": ".c3d", "mediapipe": ".json", "pbtxt": ".pbtxt", "mp-csv": ".csv",
          "trc": ".trc", "csv": ".csv", "parquet": ".parquet", "trajectory": ".parquet"}
ABSURD = [b"1e999", b"-1e999", b"inf", b"-inf", b"nan", b"1" + b"0" * 400, b"-1", b"0",
          b"1e308", b"2e7", b"1000000000", b"-0", b"1e-320", b"9" * 30]
WEIRD = [None, "x", {}, [], 1e308, -1, 0, 10 ** 400, True, float("nan"), 2e7, "1e999",
         [[[]]], {"x": 1}]
NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def seeds(work: Path) -> list:
    """(name, format, bytes) of the real files and of what mocaptk writes from them."""
    from mocaptk.export import export
    from mocaptk.io import read_markers, write_markers
    from mocaptk.pipeline import retarget

    out = []
    for name in ("btk_shd01.c3d", "c3dorg_Eb015pi_intel_int.c3d", "c3dorg_Eb015vr_dec_real.c3d"):
        out.append((name, "c3d", (DATA / "c3d" / name).read_bytes()))
    out.append(("wave_figure8.c3d", "c3d", (ROOT / "sample_data" / "wave_figure8.c3d").read_bytes()))
    mp = DATA / "mediapipe"
    dance = json.loads((mp / "dance_pose_data.json").read_text())[:60]
    out.append(("dance_pose_data.json", "mediapipe", json.dumps(dance).encode()))
    world = json.loads((mp / "2dto3d_pose_world_data.json").read_text())
    world["frames"] = world["frames"][:60]
    out.append(("2dto3d_pose_world_data.json", "mediapipe", json.dumps(world).encode()))
    sample = json.loads((ROOT / "sample_data" / "arm_head_exercise.mediapipe.json").read_text())
    if isinstance(sample, dict) and isinstance(sample.get("frames"), list):
        sample["frames"] = sample["frames"][:40]
    elif isinstance(sample, list):
        sample = sample[:40]
    out.append(("arm_head_exercise.json", "mediapipe", json.dumps(sample).encode()))
    out.append(("pose_landmarks.pbtxt", "pbtxt",
                (mp / "mediapipe_testdata_pose_landmarks.pbtxt").read_bytes()))
    lines = (mp / "bodylang_poses_long.csv").read_bytes().splitlines(keepends=True)
    out.append(("bodylang_poses_long.csv", "mp-csv", b"".join(lines[:1 + 33 * 20])))
    m = read_markers(DATA / "c3d" / "btk_shd01.c3d")
    m = m.replace(positions=m.positions[:80], time=m.time[:80], residuals=None if
                  m.residuals is None else m.residuals[:80], filled_by=None, analog=None,
                  outputs=None, events=())
    for fmt, ext in (("trc", ".trc"), ("csv", ".csv"), ("parquet", ".parquet")):
        p = write_markers(m, work / f"seed{ext}", force=True)
        out.append((f"btk_shd01{ext}", fmt, p.read_bytes()))
    out.append(("btk_shd01.vicon.csv", "vicon-csv", _vicon_csv(m)))
    r = retarget(m, "icub")
    p = export(r.final, work / "seed.icub.parquet", r.limits, force=True)
    out.append(("btk_shd01.icub.parquet", "trajectory", Path(p).read_bytes()))
    return out


def _vicon_csv(m) -> bytes:
    """Vicon Nexus's Trajectories CSV of markers ``m`` (the layout mocaptk reads)."""
    n = m.n_markers
    names = ",".join(["", ""] + [x for lab in m.labels for x in (f"Subject:{lab}", "", "")])
    head = ",".join(["Frame", "Sub Frame"] + ["X", "Y", "Z"] * n)
    units = ",".join(["", ""] + ["mm"] * 3 * n)
    rows = []
    for i, frame in enumerate(m.positions * 1000.0):
        cells = ["" if not np.isfinite(v) else f"{v:.3f}" for v in frame.ravel()]
        rows.append(",".join([str(i + 1), "0"] + cells))
    return "\n".join(["Trajectories", f"{m.rate:g}", names, head, units, *rows, ""]).encode()


def flip(data: bytes, rng) -> tuple[bytes, str]:
    b = bytearray(data)
    k = int(rng.integers(1, 9))
    for _ in range(k):
        b[int(rng.integers(len(b)))] = int(rng.integers(256))
    return bytes(b), f"flip {k}"


def truncate(data: bytes, rng) -> tuple[bytes, str]:
    n = int(rng.integers(0, len(data)))
    return data[:n], f"truncate at {n}"


def splice(data: bytes, rng) -> tuple[bytes, str]:
    a = int(rng.integers(len(data)))
    b = min(len(data), a + int(rng.integers(1, 2048)))
    if rng.random() < 0.5:
        return data[:a] + data[b:], f"delete {a}-{b}"
    return data[:b] + data[a:b] + data[b:], f"repeat {a}-{b}"


def numbers(data: bytes, rng) -> tuple[bytes, str]:
    spans = [m.span() for m in NUMBER.finditer(data[:200_000])]
    if not spans:
        return flip(data, rng)
    picks = sorted({int(i) for i in rng.integers(len(spans), size=int(rng.integers(1, 4)))})
    out, last, what = [], 0, []
    for i in picks:
        a, b = spans[i]
        new = ABSURD[int(rng.integers(len(ABSURD)))]
        out += [data[last:a], new]
        last = b
        what.append(new[:8].decode())
    out.append(data[last:])
    return b"".join(out), "numbers " + ",".join(what)


def _walk(obj, rng, depth=0):
    """Replace one random node of a JSON structure with a weird value."""
    if isinstance(obj, list) and obj and (depth < 4 or rng.random() < 0.5):
        i = int(rng.integers(len(obj)))
        if rng.random() < 0.3 or not isinstance(obj[i], (list, dict)):
            obj[i] = WEIRD[int(rng.integers(len(WEIRD)))]
        else:
            _walk(obj[i], rng, depth + 1)
    elif isinstance(obj, dict) and obj:
        k = list(obj)[int(rng.integers(len(obj)))]
        if rng.random() < 0.3 or not isinstance(obj[k], (list, dict)):
            obj[k] = WEIRD[int(rng.integers(len(WEIRD)))]
        else:
            _walk(obj[k], rng, depth + 1)


def json_node(data: bytes, rng) -> tuple[bytes, str]:
    obj = json.loads(data)
    _walk(obj, rng)
    return json.dumps(obj, allow_nan=True).encode(), "json node"


def json_nest(data: bytes, rng) -> tuple[bytes, str]:
    k = int(rng.choice([1000, 10_000, 100_000]))
    return b"[" * k + b"]" * k, f"json nest {k}"


def c3d_header(data: bytes, rng) -> tuple[bytes, str]:
    b = bytearray(data)
    word = int(rng.integers(0, 12))
    value = [0, 1, 3, 0x7FFF, 0xFFFF, 51, 2][int(rng.integers(7))]
    b[2 * word:2 * word + 2] = int(value).to_bytes(2, "little")
    return bytes(b), f"header word {word + 1} = {value}"


def c3d_params(data: bytes, rng) -> tuple[bytes, str]:
    start = 512 * max(data[0] - 1, 1) if data else 512
    b = bytearray(data)
    for _ in range(int(rng.integers(1, 6))):
        i = min(len(b) - 1, start + int(rng.integers(0, 4096)))
        b[i] = [0, 255, 3, 127, 128][int(rng.integers(5))]
    return bytes(b), "parameter bytes"


def parquet_meta(data: bytes, rng, work: Path) -> tuple[bytes, str]:
    import pyarrow as pa
    import pyarrow.parquet as pq

    src = work / "meta_in.parquet"
    src.write_bytes(data)
    t = pq.read_table(src)
    md = dict(t.schema.metadata or {})
    try:
        meta = json.loads(md.get(b"mocaptk", b"{}"))
    except ValueError:
        meta = {}
    choice = int(rng.integers(4))
    if choice == 0:
        md[b"mocaptk"] = json.dumps(WEIRD[int(rng.integers(len(WEIRD)))]).encode()
        what = "metadata not an object"
    elif choice == 1 and isinstance(meta, dict) and meta:
        k = list(meta)[int(rng.integers(len(meta)))]
        meta[k] = WEIRD[int(rng.integers(len(WEIRD)))]
        md[b"mocaptk"] = json.dumps(meta).encode()
        what = f"metadata {k}"
    elif choice == 2 and "frame" in t.column_names:
        frame = t.column("frame").to_numpy().copy()
        frame[int(rng.integers(len(frame)))] = [10 ** 9, -5, 2 * 10 ** 7][int(rng.integers(3))]
        t = t.set_column(t.column_names.index("frame"), "frame", pa.array(frame))
        what = "frame number"
    else:
        cols = [c for c in t.column_names if c not in ("frame", "time")]
        c = cols[int(rng.integers(len(cols)))] if cols else t.column_names[0]
        arr = t.column(c).to_numpy(zero_copy_only=False).copy()
        if arr.dtype.kind == "f":
            arr[int(rng.integers(len(arr)))] = [np.inf, -np.inf, 1e308][int(rng.integers(3))]
        t = t.set_column(t.column_names.index(c), c, pa.array(arr))
        what = f"value in {c}"
    t = t.replace_schema_metadata(md)
    dst = work / "meta_out.parquet"
    pq.write_table(t, dst)
    return dst.read_bytes(), what


TEXT = ("mediapipe", "pbtxt", "mp-csv", "trc", "csv", "vicon-csv")


def mutant(seeds: list, rng, work: Path | None = None) -> tuple:
    """(seed name, format, mutated bytes, what was done) for one random mutant."""
    name, fmt, data = seeds[int(rng.integers(len(seeds)))]
    ops = [flip, truncate, splice]
    if fmt in TEXT:
        ops += [numbers, numbers, numbers]
    if fmt == "mediapipe":
        ops += [json_node, json_node, json_nest]
    if fmt == "c3d":
        ops += [c3d_header, c3d_header, c3d_params, c3d_params]
    if fmt in ("parquet", "trajectory") and work is not None:
        ops += [lambda d, r: parquet_meta(d, r, work)] * 3
    op = ops[int(rng.integers(len(ops)))]
    new, how = op(data, rng)
    return name, fmt, new, how

"""mocaptk's own tables: markers and joint trajectories as CSV and Parquet.

Markers in Parquet are a long table (``frame`` int32, ``time`` float64 s, ``marker``
dictionary string, ``x``, ``y``, ``z`` float64 metres, NaN when missing; ``residual``,
``visibility`` and ``filled_by`` when present); in CSV a wide one (``frame, time,
{label}_x, {label}_y, {label}_z``, empty cell when missing, then ``{label}_filled``
with the filling method's name, empty when measured, after a rebuild). Joint trajectories are wide
in both: ``time``, then one column per joint in radians, ``{joint}.vel`` and
``{joint}.acc`` when present, and ``source_time``. The rest of the metadata is JSON:
under the schema metadata key ``mocaptk`` in Parquet, on a first line ``# mocaptk: {...}``
in CSV (``pandas.read_csv(path, comment="#")`` skips it).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ..markers import Markers
from ..trajectory import JointTrajectory
from . import meta as metamod
from .units import canonical, to_metres

CSV_PREFIX = f"# {metamod.KEY}: "


# ---------------------------------------------------------------- markers, Parquet
def write_markers_parquet(m: Markers, path: str | Path) -> None:
    """Long table, one row per (frame, marker)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    T, M = m.n_frames, m.n_markers
    cols = {
        "frame": pa.array(np.repeat(m.first_frame + np.arange(T), M).astype(np.int32)),
        "time": pa.array(np.repeat(m.time, M)),
        "marker": pa.DictionaryArray.from_arrays(
            pa.array(np.tile(np.arange(M, dtype=np.int32), T)), pa.array(list(m.labels))),
        "x": pa.array(m.positions[..., 0].ravel()),
        "y": pa.array(m.positions[..., 1].ravel()),
        "z": pa.array(m.positions[..., 2].ravel()),
    }
    if m.residuals is not None:
        cols["residual"] = pa.array(m.residuals.ravel())
    if m.visibility is not None:
        cols["visibility"] = pa.array(m.visibility.ravel())
    if m.filled_by is not None:
        codes = m.filled_by.ravel().astype(np.int32)
        names = [m.fill_methods.get(i, "measured" if i == 0 else f"method{i}")
                 for i in range(int(codes.max(initial=0)) + 1)]
        cols["filled_by"] = pa.DictionaryArray.from_arrays(pa.array(codes), pa.array(names))
    table = pa.table(cols)
    table = table.replace_schema_metadata({metamod.KEY: metamod.dumps(metamod.markers_meta(m))})
    pq.write_table(table, path)


def _parquet_meta(path: Path) -> dict:
    import pyarrow.parquet as pq

    try:
        md = pq.read_schema(path).metadata or {}
    except Exception as exc:
        raise FormatError(f"unreadable Parquet file: {exc}", path=path) from None
    raw = md.get(metamod.KEY.encode())
    if not raw:
        return {}
    return metamod.loads(raw, path)


def _table(path: Path):
    """The whole Parquet table; a corrupt page is the file's error, not pyarrow's."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        return pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise FormatError(f"corrupt Parquet data: {str(exc)[:200]}", path=path) from None


def read_parquet(path: str | Path):
    """A mocaptk Parquet file: Markers or JointTrajectory, by its metadata."""
    path = Path(path)
    meta = _parquet_meta(path)
    if meta.get("kind") == "joint_trajectory":
        return _trajectory_from_columns(_table(path).to_pandas(), meta, path)
    if meta.get("kind") != "markers":
        raise FormatError("Parquet file without mocaptk metadata (key 'mocaptk'); "
                          "expected a file written by mocaptk", path=path)
    return _read_markers_parquet(path, meta)


def _read_markers_parquet(path: Path, meta: dict) -> Markers:
    from .checks import frame_span, integer
    from .checks import rate as checked_rate

    t = _table(path)
    labels = meta.get("labels")
    if not isinstance(labels, list) or not all(isinstance(x, str) for x in labels):
        raise FormatError("the mocaptk metadata has no list of marker labels", path=path)
    M = len(labels)
    missing = [c for c in ("frame", "marker", "x", "y", "z", "time") if c not in t.column_names]
    if missing:
        raise FormatError(f"marker table lacks columns: {', '.join(missing)}", path=path)
    frame = t.column("frame").to_numpy()
    if frame.dtype.kind == "f" and not np.isfinite(frame).all():
        raise FormatError("the frame column holds non-finite numbers", path=path)
    frame = frame.astype(np.int64)
    first = integer(meta.get("first_frame", frame.min() if frame.size else 1),
                    "first_frame", path, low=-2 ** 31, high=2 ** 31)
    if frame.size and frame.min() < first:
        raise FormatError(f"frame {int(frame.min())} comes before first_frame {first}",
                          path=path)
    T = frame_span(first, int(frame.max()), -(-frame.size // max(M, 1)), "frame numbers",
                   path) if frame.size else 0
    marker = t.column("marker").combine_chunks()
    pos_of = {s: i for i, s in enumerate(labels)}
    names = marker.dictionary.to_pylist() if hasattr(marker, "dictionary") else marker.to_pylist()
    unknown = sorted({str(n) for n in names if n not in pos_of})
    if unknown:
        raise FormatError(f"marker column names {', '.join(unknown[:5])}, not among the "
                          "metadata's labels", path=path)
    if hasattr(marker, "dictionary"):
        mi = np.array([pos_of[n] for n in names], dtype=np.int64)[marker.indices.to_numpy()]
    else:
        mi = np.array([pos_of[n] for n in names], dtype=np.int64)
    fi = frame - first
    pos = np.full((T, M, 3), np.nan)
    for k, c in enumerate("xyz"):
        pos[fi, mi, k] = t.column(c).to_numpy()
    time = np.full(T, np.nan)
    time[fi] = t.column("time").to_numpy()

    def opt(name):
        if name not in t.column_names:
            return None
        a = np.full((T, M), np.nan)
        a[fi, mi] = t.column(name).to_numpy()
        return a

    filled_by, methods = None, {}
    if "filled_by" in t.column_names:
        col = t.column("filled_by").combine_chunks()
        if not hasattr(col, "dictionary"):  # plain strings: encode them
            col = col.dictionary_encode()
        names = col.dictionary.to_pylist()
        filled_by = np.zeros((T, M), dtype=np.int8)
        filled_by[fi, mi] = col.indices.to_numpy()
        methods = dict(enumerate(names))
    return Markers(
        positions=pos, labels=tuple(labels), rate=checked_rate(meta.get("rate"), "rate", path),
        time=time if np.isfinite(time).all() else None, first_frame=first,
        units=meta.get("units", "m"), subject=meta.get("subject", ""),
        residuals=opt("residual"), visibility=opt("visibility"),
        events=metamod.events_from(meta), space=meta.get("space", "lab"),
        filled_by=filled_by, fill_methods=methods,
        provenance={"source": str(path), "format": "parquet", "reader": "mocaptk.table",
                    "layout": "mocaptk-markers-long", "origin": meta.get("source", ""),
                    "notes": []},
    )


# ---------------------------------------------------------------- markers, CSV
def write_markers_csv(m: Markers, path: str | Path) -> None:
    """Wide table, metres, empty cells for missing samples."""
    import pandas as pd

    T, M = m.n_frames, m.n_markers
    names = [f"{lab}_{c}" for lab in m.labels for c in "xyz"]
    df = pd.DataFrame(m.positions.reshape(T, 3 * M), columns=names)
    df.insert(0, "time", m.time)
    df.insert(0, "frame", m.first_frame + np.arange(T))
    if m.filled_by is not None:  # one text column per marker: the filling method, or empty
        names = np.array([m.fill_methods.get(int(c), f"method{c}") if c else ""
                          for c in range(int(m.filled_by.max(initial=0)) + 1)], dtype=object)
        filled = pd.DataFrame(names[m.filled_by.astype(np.int64)],
                              columns=[f"{lab}_filled" for lab in m.labels])
        df = pd.concat([df, filled], axis=1)
    with open(path, "w", newline="") as f:
        f.write(CSV_PREFIX + metamod.dumps(metamod.markers_meta(m)) + "\n")
        df.to_csv(f, index=False, na_rep="", lineterminator="\n")


_XYZ = re.compile(r"^(.*?)[_.:]?([xyzXYZ])$")


def read_csv_table(path: str | Path, *, units: str | None = None, rate: float | None = None):
    """A mocaptk CSV (markers or joint trajectory), or a generic ``{name}_x`` marker table."""
    import pandas as pd

    path = Path(path)
    with open(path, encoding="utf-8-sig") as f:
        first = f.readline()
    meta = {}
    if first.startswith(CSV_PREFIX):
        meta = metamod.loads(first[len(CSV_PREFIX):], path)
    try:
        df = pd.read_csv(path, comment="#" if meta else None, skiprows=1 if meta else 0)
    except Exception as exc:
        raise FormatError(f"unreadable CSV: {exc}", path=path) from None
    if meta.get("kind") == "joint_trajectory":
        return _trajectory_from_columns(df, meta, path)
    return _markers_from_wide(df, meta, path, units=units, rate=rate)


def _markers_from_wide(df, meta: dict, path: Path, *, units, rate) -> Markers:
    cols = list(df.columns)
    groups: dict[str, dict[str, str]] = {}
    for c in cols:
        m = _XYZ.match(str(c))
        if m and m.group(1) and str(c).lower() not in ("frame", "time"):
            groups.setdefault(m.group(1), {})[m.group(2).lower()] = c
    labels = [g for g, d in groups.items() if set(d) == {"x", "y", "z"}]
    if meta.get("labels"):
        labels = [s for s in meta["labels"] if set(groups.get(s, ())) >= {"x", "y", "z"}]
    if not labels:
        raise FormatError("CSV of no known layout: no {name}_x/_y/_z marker columns, not a "
                          "Vicon, TRC or MediaPipe file", path=path)
    notes = []
    T = len(df)
    pos = np.stack([df[[groups[s][c] for c in "xyz"]].to_numpy(dtype=np.float64)
                    for s in labels], axis=1) if T else np.zeros((0, len(labels), 3))
    unit = meta.get("units") if meta else units
    lower = {str(c).lower(): c for c in cols}
    time = df[lower["time"]].to_numpy(dtype=np.float64) if "time" in lower else None
    if meta:
        factor = 1.0  # mocaptk CSV is always metres; `units` records the source's
        unit = unit or "m"
    else:
        if unit is None:
            unit = "m"
            notes.append("no units in the file; assumed metres (pass --units)")
        factor = to_metres(unit, path=path)
        unit = canonical(unit)
    the_rate = meta.get("rate") or rate
    if the_rate is None and time is not None and T > 1:
        the_rate = float(1.0 / np.median(np.diff(time)))
        notes.append(f"rate {the_rate:.4g} Hz from the time column")
    if the_rate is None:
        raise FormatError("no rate: the table has no time column; pass --fps", path=path)
    first = int(df[lower["frame"]].iloc[0]) if "frame" in lower and T else meta.get("first_frame", 1)
    filled_by, methods = None, {}
    if all(f"{s}_filled" in df.columns for s in labels) and labels:
        text = df[[f"{s}_filled" for s in labels]].astype(object).fillna("").astype(str).to_numpy()
        names = ["measured"] + sorted(set(text.ravel()) - {""})
        code = {n: i for i, n in enumerate(names)}
        code[""] = 0
        filled_by = np.vectorize(code.__getitem__, otypes=[np.int8])(text) if T else None
        methods = dict(enumerate(names))
    return Markers(
        positions=pos * factor, labels=tuple(labels), rate=float(the_rate), time=time,
        first_frame=int(meta.get("first_frame", first)), units=unit,
        subject=meta.get("subject", ""), events=metamod.events_from(meta),
        space=meta.get("space", "lab"), filled_by=filled_by, fill_methods=methods,
        provenance={"source": str(path), "format": "csv", "reader": "mocaptk.table",
                    "layout": "mocaptk-markers-wide" if meta else "generic-marker-table",
                    "origin": meta.get("source", ""), "notes": notes},
    )


# ---------------------------------------------------------------- trajectories
def trajectory_meta(traj: JointTrajectory) -> dict:
    """Metadata of a joint-trajectory table."""
    return {"kind": "joint_trajectory", "robot": traj.robot,
            "joint_names": list(traj.joint_names), "units": "rad",
            "provenance": traj.provenance}


def trajectory_frame(traj: JointTrajectory):
    """The wide DataFrame written for a trajectory."""
    import pandas as pd

    data = {"time": traj.time}
    if traj.source_time is not None:
        data["source_time"] = traj.source_time
    for j, name in enumerate(traj.joint_names):
        data[name] = traj.positions[:, j]
    for arr, suffix in ((traj.velocities, "vel"), (traj.accelerations, "acc")):
        if arr is not None:
            for j, name in enumerate(traj.joint_names):
                data[f"{name}.{suffix}"] = arr[:, j]
    for key, flag in traj.flags.items():
        data[f"flag.{key}"] = np.asarray(flag, dtype=bool)
    return pd.DataFrame(data)


def write_trajectory_parquet(traj: JointTrajectory, path: str | Path) -> None:
    """Wide Parquet, metadata under the key ``mocaptk``."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(trajectory_frame(traj), preserve_index=False)
    table = table.replace_schema_metadata({metamod.KEY: metamod.dumps(trajectory_meta(traj))})
    pq.write_table(table, path)


def write_trajectory_csv(traj: JointTrajectory, path: str | Path) -> None:
    """Wide CSV, metadata on the first line."""
    with open(path, "w", newline="") as f:
        f.write(CSV_PREFIX + metamod.dumps(trajectory_meta(traj)) + "\n")
        trajectory_frame(traj).to_csv(f, index=False, lineterminator="\n")


def _trajectory_from_columns(df, meta: dict, path: Path) -> JointTrajectory:
    names = meta.get("joint_names")
    if not names:
        raise FormatError("the mocaptk metadata names no joints", path=path)
    missing = [n for n in ["time", *names] if n not in df.columns]
    if missing:
        raise FormatError(f"trajectory table lacks columns: {', '.join(missing)}", path=path)

    def block(suffix):
        cols = [f"{n}.{suffix}" for n in names]
        return df[cols].to_numpy(dtype=np.float64) if all(c in df.columns for c in cols) else None

    flags = {c[5:]: df[c].to_numpy(dtype=bool) for c in df.columns if str(c).startswith("flag.")}
    return JointTrajectory(
        positions=df[names].to_numpy(dtype=np.float64), joint_names=tuple(names),
        time=df["time"].to_numpy(dtype=np.float64), robot=meta.get("robot", ""),
        velocities=block("vel"), accelerations=block("acc"),
        source_time=df["source_time"].to_numpy(dtype=np.float64) if "source_time" in df else None,
        flags=flags, provenance={**(meta.get("provenance") or {}), "read_from": str(path)},
    )

"""The batch's output: one hive-partitioned Parquet dataset (``pandas.read_parquet(OUT)``
reads it whole), a row file per trial written as it finishes (``_rows/``), and the
manifest compiled from them (``_manifest.parquet``). Every file is written to a
temporary and renamed, so a killed batch leaves complete trials only; names starting
with ``_`` are not part of the dataset.

Schemas, the same for every trial of a command:

* markers (``convert``, ``clean``): ``frame`` int32, ``time`` s, ``marker``, ``x``, ``y``,
  ``z`` [m], ``filled_by`` (``measured`` or the method that filled the sample);
* joints (``ik``, ``retarget``): ``time`` s, ``source_time`` s (the capture instant it
  plays, NaN for approach and return moves), ``joint``, ``position`` [rad], ``velocity``
  [rad/s], ``acceleration`` [rad/s^2] (NaN where not computed).

Partitions: ``robot=`` (joints), ``subject=``, ``trial=``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_path

ROWS = "_rows"
MANIFEST = "_manifest.parquet"

#: the manifest's columns, in order
COLUMNS = ("path", "trial", "subject", "robot", "sha256", "options", "status", "error",
           "frames", "duration_s", "seconds", "worker", "output", "warnings", "warning",
           "worst_segment",
           "worst_segment_deg", "playback_ratio", "gaps_filled", "expected_error_mm")


def markers_table(m):
    import pyarrow as pa

    T, M = m.n_frames, m.n_markers
    if m.filled_by is not None:
        names = np.array([m.fill_methods.get(i, "measured" if i == 0 else f"method{i}")
                          for i in range(int(m.filled_by.max(initial=0)) + 1)], dtype=object)
        filled = names[m.filled_by.ravel()]
    else:
        filled = np.full(T * M, "measured", dtype=object)
    return pa.table({
        "frame": pa.array(np.repeat(m.first_frame + np.arange(T), M).astype(np.int32)),
        "time": pa.array(np.repeat(m.time, M).astype(np.float64)),
        "marker": pa.array(np.tile(np.array(m.labels, dtype=object), T), pa.string()),
        "x": pa.array(m.positions[..., 0].ravel()), "y": pa.array(m.positions[..., 1].ravel()),
        "z": pa.array(m.positions[..., 2].ravel()),
        "filled_by": pa.array(filled, pa.string())})


def joints_table(traj):
    import pyarrow as pa

    T, J = traj.n_frames, traj.n_joints

    def col(a):
        return pa.array((np.full((T, J), np.nan) if a is None else a).ravel())

    src = traj.source_time if traj.source_time is not None else traj.time
    return pa.table({
        "time": pa.array(np.repeat(traj.time, J)), "source_time": pa.array(np.repeat(src, J)),
        "joint": pa.array(np.tile(np.array(traj.joint_names, dtype=object), T), pa.string()),
        "position": col(traj.positions), "velocity": col(traj.velocities),
        "acceleration": col(traj.accelerations)})


def part_path(out_dir: Path, parts: dict) -> Path:
    """``OUT/key=value/.../part-0.parquet``."""
    p = Path(out_dir)
    for k, v in parts.items():
        p = p / f"{k}={v}"
    return p / "part-0.parquet"


def write_part(table, path: Path) -> None:
    import pyarrow.parquet as pq

    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def row_path(out_dir: Path, trial: str) -> Path:
    return Path(out_dir) / ROWS / f"{trial}.json"


def write_row(out_dir: Path, row: dict) -> None:
    path = row_path(out_dir, row["trial"])
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(row, default=str, allow_nan=True))


def read_rows(out_dir: Path) -> list[dict]:
    folder = Path(out_dir) / ROWS
    rows = []
    for p in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        try:
            rows.append(json.loads(p.read_text()))
        except (OSError, ValueError):
            continue  # a row being replaced: the next compile reads it
    return rows


def manifest_frame(rows: list[dict]):
    import pandas as pd

    df = pd.DataFrame([{k: r.get(k) for k in COLUMNS} for r in rows], columns=list(COLUMNS))
    for c in ("frames", "warnings"):
        df[c] = pd.to_numeric(df[c], errors="coerce").astype("Int64")
    for c in ("duration_s", "seconds", "worst_segment_deg", "playback_ratio",
              "expected_error_mm", "gaps_filled"):
        df[c] = pd.to_numeric(df[c], errors="coerce")
    return df.sort_values("path", kind="stable").reset_index(drop=True)


def write_manifest(out_dir: Path, rows: list[dict]):
    """``_manifest.parquet`` from ``rows``; returns the DataFrame."""
    df = manifest_frame(rows)
    path = Path(out_dir) / MANIFEST
    with atomic_path(path) as tmp:
        df.to_parquet(tmp, index=False)
    return df


def read_manifest(out_dir: Path):
    """The manifest: the row files (the truth while a batch runs), else the compiled one."""
    import pandas as pd

    rows = read_rows(out_dir)
    if rows:
        return manifest_frame(rows)
    path = Path(out_dir) / MANIFEST
    if path.exists():
        return pd.read_parquet(path)
    return manifest_frame([])


def worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().name)
    except (ImportError, ValueError):
        return f"local-{os.getpid()}"

"""The fit as a wide table, CSV or Parquet, written atomically: the columns of
:meth:`~mocaptk.dynamics.arm.ArmDynamics.columns` (SI units: rad, rad/s, rad/s^2, N m,
m, px), the metadata (source, body, camera, noise levels, the solver's report) as JSON
under the key ``mocaptk``: the Parquet schema's metadata, or a first line
``# mocaptk: {...}`` in CSV (``pandas.read_csv(path, comment="#")`` skips it)."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

from ..errors import UnsupportedFormatError
from ..io import meta as metamod
from ..io.atomic import atomic_path, check_output

FORMATS = {".csv": "csv", ".parquet": "parquet"}


def output_format(path) -> str:
    """``csv`` or ``parquet`` from the extension."""
    ext = Path(path).suffix.lower()
    if ext not in FORMATS:
        raise UnsupportedFormatError(f"the torques are written as .csv or .parquet, not "
                                     f"{ext or 'a file without extension'}", path=path)
    return FORMATS[ext]


def metadata(result, *, source=None, camera=None, noise=None) -> dict:
    """What the table's metadata says about how it was made."""
    out = {"kind": "arm_dynamics", "source": str(source) if source else None,
           "side": result.side, "frame": "camera (x right, y down, z forward)",
           "units": {"angles": "rad", "torques": "N m", "positions": "m",
                     "reprojection": "px"},
           "report": result.report}
    if camera is not None:
        out["camera"] = asdict(camera)
    if noise is not None:
        out["noise"] = asdict(noise)
    return metamod.json_safe(out)


def write_dynamics(result, path, *, force: bool = False, inputs=(), meta=None) -> Path:
    """Write ``result`` to ``path`` (.csv or .parquet); returns the path."""
    import pandas as pd

    fmt = output_format(path)
    out = check_output(path, inputs=inputs, force=force)
    df = pd.DataFrame(result.columns())
    text = metamod.dumps(meta or metadata(result))
    with atomic_path(out) as tmp:
        if fmt == "csv":
            with open(tmp, "w", newline="") as f:
                f.write(f"# {metamod.KEY}: {text}\n")
                df.to_csv(f, index=False, lineterminator="\n")
        else:
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.Table.from_pandas(df, preserve_index=False)
            pq.write_table(table.replace_schema_metadata({metamod.KEY: text}), tmp)
    return out

"""Read and write every supported format; the format is detected from the content.

>>> from mocaptk.io import read, write_markers          # doctest: +SKIP
>>> m = read("trial.c3d")                               # doctest: +SKIP
>>> write_markers(m, "trial.parquet")                   # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

from ..errors import FormatError, MocaptkError, UnsupportedFormatError
from ..markers import Markers
from ..trajectory import JointTrajectory
from .atomic import atomic_path, check_output

READ_FORMATS = ("c3d", "trc", "vicon-csv", "csv", "parquet", "mediapipe")
WRITE_EXTENSIONS = {".c3d": "c3d", ".trc": "trc", ".csv": "csv", ".parquet": "parquet",
                    ".pq": "parquet"}
_BINARY_EXT = {".c3d": "c3d", ".parquet": "parquet", ".pq": "parquet"}


def _sniff_text(head: str) -> str:
    s = head.lstrip("\ufeff").lstrip()
    first = s.split("\n", 1)[0].strip().strip(",")
    if first.startswith("PathFileType"):
        return "trc"
    if first in ("Trajectories", "Devices", "Model Outputs", "Joints", "Segments"):
        return "vicon-csv"
    if first.startswith("# mocaptk"):
        return "csv"
    if s[:1] in "[{":
        return "mediapipe"
    low = first.lower().replace(" ", "")
    if low.startswith("pose,landmark,") or ",x1,y1,z1,v1" in low:
        return "mediapipe"
    from .mediapipe import looks_like_pbtxt

    if looks_like_pbtxt(s):
        return "mediapipe"
    return "csv"


def detect(path: str | Path) -> str:
    """The format of ``path`` from its content: one of ``READ_FORMATS``.

    A file whose extension names one binary format and whose content is another thing
    (a CSV named ``.c3d``) is refused rather than guessed at.
    """
    path = Path(path)
    if not path.exists():
        raise FormatError("no such file or folder", path=path)
    if path.is_dir():
        if any(path.glob("*.json")):
            return "mediapipe"
        raise FormatError("is a folder without .json frame files (expected an OpenPose-"
                          "style MediaPipe folder)", path=path)
    with open(path, "rb") as f:
        head = f.read(4096)
    if not head:
        raise FormatError("file is empty", path=path)
    ext = path.suffix.lower()
    if head[:4] == b"PAR1":
        fmt = "parquet"
    elif len(head) >= 2 and head[1] == 0x50 and 2 <= head[0] <= 64 and (
            len(head) < 4 or b"\x00" in head[:512] or ext == ".c3d"):
        fmt = "c3d"
    else:
        try:
            text = head.decode("utf-8")
        except UnicodeDecodeError:
            try:
                text = head[:-3].decode("utf-8")
            except UnicodeDecodeError:
                raise FormatError("binary file of no known format; expected C3D, Parquet, "
                                  "TRC, Vicon CSV, mocaptk CSV or MediaPipe", path=path) from None
        if "\x00" in text:
            raise FormatError("binary file of no known format", path=path)
        fmt = _sniff_text(text)
    if ext in _BINARY_EXT and _BINARY_EXT[ext] != fmt:
        what = "text" if fmt not in _BINARY_EXT.values() else fmt
        raise FormatError(f"named {ext} but is not a {_BINARY_EXT[ext].upper()} file "
                          f"(its content looks like {what})", path=path)
    return fmt


def read(path: str | Path, *, fmt: str | None = None, space: str | None = None,
         fps: float | None = None, image_size: tuple[int, int] | None = None,
         mirror: bool = False, units: str | None = None) -> Markers | JointTrajectory:
    """Read any supported file; returns Markers, or a JointTrajectory for trajectory tables.

    Args:
        path: File (or OpenPose-style folder).
        fmt: Force a reader (one of ``READ_FORMATS``) instead of detecting it.
        space, fps, image_size, mirror: MediaPipe options (see
            :func:`mocaptk.io.mediapipe.read_mediapipe`); ``fps`` also sets the rate of a
            generic table that has no time column.
        units: Length unit of a generic marker table that does not state one.
    """
    path = Path(path)
    if fmt is None:
        fmt = detect(path)
    elif fmt not in READ_FORMATS:
        raise UnsupportedFormatError(f"unknown input format {fmt!r}; known: "
                                     f"{', '.join(READ_FORMATS)}", path=path)
    elif not path.exists():
        raise FormatError("no such file or folder", path=path)
    return _finite(_read(path, fmt, space=space, fps=fps, image_size=image_size,
                         mirror=mirror, units=units), path)


def _finite(data, path: Path):
    """Infinite (or absurdly large) coordinates are missing samples, never positions; a
    joint trajectory with any is refused."""
    import warnings

    import numpy as np

    from ..errors import MocaptkWarning
    from ..markers import Markers

    x = data.positions
    if not x.size:
        return data
    # two passes that skip NaN and allocate nothing; the mask only when they find one
    if max(float(np.fmax.reduce(x, axis=None)), -float(np.fmin.reduce(x, axis=None))) \
            <= ABSURD:
        return data
    with np.errstate(invalid="ignore"):
        bad = np.abs(x) > ABSURD
    if not isinstance(data, Markers):
        raise FormatError(f"{int(bad.sum())} infinite or absurd joint values", path=path)
    pos = x.copy()
    sample = bad.any(-1)
    pos[sample] = np.nan
    warnings.warn(f"{path}: {int(sample.sum())} samples with infinite or absurd coordinates "
                  f"(|x| > {ABSURD:g}) read as missing", MocaptkWarning, stacklevel=3)
    return data.replace(positions=pos)


ABSURD = 1e6  # [m] or [px]: no position a capture measures


def _read(path: Path, fmt: str, *, space, fps, image_size, mirror, units):
    try:
        if fmt == "c3d":
            from .c3d_read import read_c3d

            return read_c3d(path)
        if fmt == "trc":
            from .trc import read_trc

            return read_trc(path)
        if fmt == "vicon-csv":
            from .vicon_csv import read_vicon_csv

            return read_vicon_csv(path)
        if fmt == "parquet":
            from .table import read_parquet

            return read_parquet(path)
        if fmt == "mediapipe":
            from .mediapipe import read_mediapipe

            return read_mediapipe(path, space=space, fps=fps, image_size=image_size,
                                  mirror=mirror)
        from .table import read_csv_table

        return read_csv_table(path, units=units, rate=fps)
    except MocaptkError as exc:
        if exc.path:
            raise
        raise type(exc)(exc.message, path=path) from None  # the file, always
    except UnicodeDecodeError:
        raise FormatError(f"not a text file, cannot be read as {fmt}", path=path) from None
    except RecursionError:
        raise FormatError(f"nested too deeply to be a {fmt} file", path=path) from None
    except OverflowError as exc:
        raise FormatError(f"malformed {fmt} file: a number out of range ({exc})",
                          path=path) from None
    except ValueError as exc:  # a number or a field that does not parse
        raise FormatError(f"malformed {fmt} file: {exc}", path=path) from None


def read_markers(path: str | Path, **options) -> Markers:
    """Like :func:`read`, but refuses anything that is not marker data."""
    data = read(path, **options)
    if not isinstance(data, Markers):
        raise FormatError("holds a joint trajectory, not markers", path=path)
    return data


def output_format(path: str | Path, fmt: str | None = None) -> str:
    """Writer for ``path``: from ``fmt`` or the extension."""
    if fmt:
        if fmt not in set(WRITE_EXTENSIONS.values()):
            raise UnsupportedFormatError(f"unknown output format {fmt!r}; known: c3d, trc, "
                                         "csv, parquet", path=path)
        return fmt
    ext = Path(path).suffix.lower()
    if ext not in WRITE_EXTENSIONS:
        raise UnsupportedFormatError(
            f"cannot tell the output format from {ext or 'no extension'!r}; use one of "
            f"{', '.join(WRITE_EXTENSIONS)}", path=path)
    return WRITE_EXTENSIONS[ext]


def write_markers(markers: Markers, path: str | Path, *, fmt: str | None = None,
                  units: str | None = None, force: bool = False) -> Path:
    """Write markers; to a temporary file first, renamed into place when complete.

    Args:
        markers: The data.
        path: Destination; the format comes from its extension unless ``fmt`` is given.
        units: Length unit for C3D and TRC (default: the source's).
        force: Overwrite an existing file (never the input itself).
    """
    fmt = output_format(path, fmt)
    out = check_output(path, inputs=(markers.source or None,), force=force)
    with atomic_path(out) as tmp:
        if fmt == "c3d":
            from .c3d_write import write_c3d

            write_c3d(markers, tmp, units=units)
        elif fmt == "trc":
            from .trc import write_trc

            write_trc(markers, tmp, units=units)
        elif fmt == "csv":
            from .table import write_markers_csv

            write_markers_csv(markers, tmp)
        else:
            from .table import write_markers_parquet

            write_markers_parquet(markers, tmp)
    return out


def write_trajectory(traj: JointTrajectory, path: str | Path, *, fmt: str | None = None,
                     force: bool = False) -> Path:
    """Write a joint trajectory as CSV or Parquet (wide), atomically."""
    fmt = output_format(path, fmt)
    if fmt not in ("csv", "parquet"):
        raise UnsupportedFormatError("joint trajectories are written as .csv or .parquet",
                                     path=path)
    out = check_output(path, inputs=(traj.source or None,), force=force)
    from .table import write_trajectory_csv, write_trajectory_parquet

    with atomic_path(out) as tmp:
        (write_trajectory_csv if fmt == "csv" else write_trajectory_parquet)(traj, tmp)
    return out


__all__ = ["READ_FORMATS", "detect", "output_format", "read", "read_markers",
           "write_markers", "write_trajectory"]

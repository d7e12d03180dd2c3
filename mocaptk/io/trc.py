"""OpenSim TRC marker files (``PathFileType 4``, tab-separated).

OpenSim's own reader (``TimeSeriesTableVec3``) rejects a row whose trailing cells are
empty, so missing samples are written as ``NaN``, which it reads as missing. mocaptk's
metadata (events, subject, source units) rides in the free-text fourth field of the
first line, which OpenSim ignores.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..errors import FormatError, MocaptkWarning
from ..markers import Markers
from . import meta as metamod
from .checks import integer
from .checks import rate as checked_rate
from .units import canonical, to_metres


def write_trc(markers: Markers, path: str | Path, *, units: str | None = None) -> None:
    """Write a TRC file in ``units`` (default: the source's, else mm)."""
    unit = canonical(units or (markers.units if markers.units in ("mm", "cm", "m") else "mm"))
    k = 1.0 / to_metres(unit)
    T, M = markers.n_frames, markers.n_markers
    meta = metamod.markers_meta(markers)
    head = [
        f"PathFileType\t4\t(X/Y/Z)\t{Path(path).name} {metamod.KEY}={metamod.dumps(meta)}",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
        "OrigDataStartFrame\tOrigNumFrames",
        f"{markers.rate:.10g}\t{markers.rate:.10g}\t{T}\t{M}\t{unit}\t{markers.rate:.10g}\t"
        f"{markers.first_frame}\t{T}",
        "Frame#\tTime\t" + "\t".join(f"{lab}\t\t" for lab in markers.labels).rstrip("\t"),
        "\t\t" + "\t".join(f"X{i + 1}\tY{i + 1}\tZ{i + 1}" for i in range(M)),
        "",
    ]
    frames = markers.first_frame + np.arange(T)
    body = np.column_stack([frames, markers.time, (markers.positions * k).reshape(T, 3 * M)])
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(head) + "\n")
        np.savetxt(f, body, fmt=["%d"] + ["%.17g"] * (1 + 3 * M), delimiter="\t")


def read_trc(path: str | Path) -> Markers:
    """Read a TRC file (OpenSim's, mocaptk's, or another tool's)."""
    path = Path(path)
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    if len(lines) < 5 or not lines[0].startswith("PathFileType"):
        raise FormatError("not a TRC file (first line is not 'PathFileType ...')", path=path)
    meta = {}
    if f" {metamod.KEY}=" in lines[0]:
        try:
            meta = metamod.loads(lines[0].split(f" {metamod.KEY}=", 1)[1], path)
        except FormatError as exc:  # the extra is optional in a TRC: read without it
            warnings.warn(f"{path}: {exc.message}; read without it", MocaptkWarning,
                          stacklevel=3)
            meta = {}
    keys = lines[1].split("\t")
    vals = lines[2].split("\t")
    info = dict(zip([s.strip() for s in keys], [s.strip() for s in vals]))
    try:
        rate = checked_rate(info.get("DataRate") or info["CameraRate"], "DataRate", path)
        n_markers = integer(info["NumMarkers"], "NumMarkers", path, high=100_000)
        units = info.get("Units", "mm")
    except (KeyError, ValueError):
        raise FormatError("TRC header line 3 lacks DataRate/NumMarkers", path=path) from None
    names = [s.strip() for s in lines[3].split("\t")[2:] if s.strip()]
    if len(names) < n_markers:
        raise FormatError(f"TRC names {len(names)} markers, header says {n_markers}", path=path)
    if n_markers <= 0 or len(names) > n_markers:
        if n_markers <= 0 and not names:
            raise FormatError("TRC file without markers (NumMarkers 0, no names)", path=path)

        note = (f"the header's NumMarkers {n_markers} disagrees with the {len(names)} "
                f"marker names; read {len(names)}")
        warnings.warn(f"{path}: {note}", MocaptkWarning, stacklevel=3)
        n_markers = len(names)
    names = names[:n_markers]
    rows = [ln for ln in lines[5:] if ln.strip()]
    ncol = 2 + 3 * n_markers
    data = np.full((len(rows), ncol), np.nan)
    for i, ln in enumerate(rows):
        cells = ln.split("\t")
        for j, c in enumerate(cells[:ncol]):
            c = c.strip()
            if c:
                try:
                    data[i, j] = float(c)
                except ValueError:
                    raise FormatError(f"line {i + 6}: {c!r} is not a number", path=path) from None
    factor = to_metres(units, path=path)
    pos = data[:, 2:].reshape(len(rows), n_markers, 3) * factor
    first = int(data[0, 0]) if len(rows) and np.isfinite(data[0, 0]) else 1
    labels = meta.get("labels") or names  # mocaptk's metadata keeps labels with any spaces
    if len(labels) != n_markers:
        labels = names
    return Markers(
        positions=pos, labels=tuple(labels),
        rate=rate, time=data[:, 1] if np.isfinite(data[:, 1]).all() else None,
        first_frame=first, units=canonical(units), subject=meta.get("subject", ""),
        events=metamod.events_from(meta), space=meta.get("space", "lab"),
        provenance={"source": str(path), "format": "trc", "reader": "mocaptk.trc",
                    "layout": "trc-4", "notes": []},
    )

"""Vicon Nexus CSV exports: the ``Trajectories`` section.

Layout: a line ``Trajectories``, the rate, a line of ``Subject:Marker`` names every third
column, ``Frame,Sub Frame,X,Y,Z,...``, a units line, then one row per frame; empty cells
are missing samples. Other sections (``Devices``, ``Model Outputs``) may come before or
after and are skipped.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ..markers import Markers
from .checks import integer
from .checks import rate as checked_rate
from .labels import make_unique, split_subject
from .units import canonical, to_metres


def read_vicon_csv(path: str | Path, *, strip_subject: bool = True) -> Markers:
    """Read the Trajectories section of a Vicon Nexus CSV export."""
    path = Path(path)
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    try:
        start = next(i for i, ln in enumerate(lines) if ln.strip().strip(",") == "Trajectories")
    except StopIteration:
        raise FormatError("Vicon CSV without a 'Trajectories' section", path=path) from None
    try:
        rate = checked_rate(lines[start + 1].split(",")[0], "the Trajectories rate", path)
        names_row = next(csv.reader([lines[start + 2]]))
        header = next(csv.reader([lines[start + 3]]))
        units_row = next(csv.reader([lines[start + 4]]))
    except (IndexError, ValueError):
        raise FormatError("Trajectories section is truncated (rate, names, header, units)",
                          path=path) from None
    if [h.strip() for h in header[:2]] != ["Frame", "Sub Frame"]:
        raise FormatError("Trajectories header must start with 'Frame,Sub Frame'", path=path)
    labels = [names_row[j].strip() for j in range(2, len(header), 3) if j < len(names_row)]
    n = len(labels)
    body = []
    for ln in lines[start + 5:]:
        if not ln.strip().strip(","):
            break
        body.append(ln)
    rows = list(csv.reader(io.StringIO("\n".join(body))))
    data = np.full((len(rows), 2 + 3 * n), np.nan)
    for i, r in enumerate(rows):
        for j, c in enumerate(r[: 2 + 3 * n]):
            c = c.strip()
            if c:
                try:
                    data[i, j] = float(c)
                except ValueError:
                    raise FormatError(f"line {start + 6 + i}: {c!r} is not a number",
                                      path=path) from None
    unit = next((u.strip() for u in units_row[2:] if u.strip()), "mm")
    factor = to_metres(unit, path=path)
    subject = ""
    if strip_subject:
        labels, subject = split_subject(labels)
    labels, notes = make_unique(labels, path=path)
    pos = data[:, 2:].reshape(len(rows), n, 3) * factor
    first = integer(data[0, 0], "the first frame number", path, low=-2 ** 31,
                    high=2 ** 31) if len(rows) and np.isfinite(data[0, 0]) else 1
    return Markers(
        positions=pos, labels=tuple(labels), rate=rate, first_frame=first,
        units=canonical(unit), subject=subject,
        provenance={"source": str(path), "format": "vicon-csv", "reader": "mocaptk.vicon_csv",
                    "layout": "nexus-trajectories", "notes": notes},
    )

"""Write :class:`~mocaptk.markers.Markers` to C3D with ezc3d.

The file is built from scratch (never by editing a parsed one), so header and parameters
agree: float storage with ``POINT:SCALE = -1`` in both, which independent decoders such
as the ``c3d`` package check. Missing samples get residual -1; units of origin are
restored unless ``units`` says otherwise; the subject prefix is put back on the labels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import DataError
from ..markers import Markers
from .c3d_read import UNIT_PARAM
from .units import canonical, to_metres


def write_c3d(markers: Markers, path: str | Path, *, units: str | None = None) -> None:
    """Write ``markers`` to ``path`` (call through :func:`mocaptk.io.write_markers`).

    Args:
        markers: The data; lab-space markers (image landmarks have no length unit).
        path: Destination, ending in ``.c3d``.
        units: Length unit of the file (default: the source's, else mm).
    """
    import ezc3d

    if markers.space in ("image", "pixels"):
        raise DataError("image-space landmarks have no length unit; C3D needs world "
                        "coordinates (read with --space world)")
    unit = canonical(units or (markers.units if markers.units in ("mm", "cm", "m") else "mm"))
    factor = 1.0 / to_metres(unit)
    T = markers.n_frames
    prefix = f"{markers.subject}:" if markers.subject else ""
    labels = [prefix + s for s in markers.labels]
    xyz = markers.positions * factor
    res = markers.residuals * factor if markers.residuals is not None else np.zeros(xyz.shape[:2])
    res = np.where(np.isnan(res), 0.0, res)
    out = markers.outputs
    if out is not None and out.values.shape[0] == T:
        labels += [prefix + s for s in out.labels]
        xyz = np.concatenate([xyz, out.values], axis=1)
        res = np.concatenate([res, np.zeros(out.values.shape[:2])], axis=1)
    missing = np.isnan(xyz).any(axis=2)
    res = np.where(missing, -1.0, res)
    pts = np.ones((4, len(labels), T))
    pts[:3] = np.where(missing[..., None], 0.0, xyz).transpose(2, 1, 0)

    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [float(markers.rate)]
    c["parameters"]["POINT"]["LABELS"]["value"] = labels
    c["parameters"]["POINT"]["DESCRIPTIONS"]["value"] = [""] * len(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = [unit]
    c["parameters"]["POINT"]["SCALE"]["value"] = [-1.0]
    if out is not None and out.values.shape[0] == T:
        for kind in dict.fromkeys(out.kinds):
            names = [prefix + s for s, k in zip(out.labels, out.kinds) if k == kind]
            c.add_parameter("POINT", kind, names)
            if kind in out.units and kind in UNIT_PARAM and out.units[kind]:
                c.add_parameter("POINT", UNIT_PARAM[kind], [out.units[kind]])
    if markers.subject:
        c.add_parameter("SUBJECTS", "NAMES", [markers.subject])
        c.add_parameter("SUBJECTS", "USED", [1])
    c["header"]["points"]["first_frame"] = int(markers.first_frame) - 1
    c["data"]["points"] = pts
    c["data"]["meta_points"]["residuals"] = res.T[None]
    c["data"]["meta_points"]["camera_masks"] = np.zeros((7, len(labels), T), dtype=bool)

    an = markers.analog
    if an is not None and an.values.size and T:
        per_frame = an.values.shape[0] // T
        if per_frame * T == an.values.shape[0] and per_frame >= 1:
            c["parameters"]["ANALOG"]["RATE"]["value"] = [float(markers.rate * per_frame)]
            c["parameters"]["ANALOG"]["LABELS"]["value"] = list(an.labels)
            c["parameters"]["ANALOG"]["DESCRIPTIONS"]["value"] = [""] * len(an.labels)
            c["parameters"]["ANALOG"]["UNITS"]["value"] = (
                list(an.units) if len(an.units) == len(an.labels) else [""] * len(an.labels))
            c["parameters"]["ANALOG"]["SCALE"]["value"] = [1.0] * len(an.labels)
            c["parameters"]["ANALOG"]["OFFSET"]["value"] = [0] * len(an.labels)
            c["parameters"]["ANALOG"]["GEN_SCALE"]["value"] = [1.0]
            c["data"]["analogs"] = an.values.T[None].astype(np.float64)
    for ev in markers.events:
        minutes = float(np.floor(ev.time / 60.0))
        c.add_event(time=[minutes, ev.time - 60.0 * minutes], context=ev.context,
                    label=ev.label, subject=markers.subject)
    c.write(str(path))

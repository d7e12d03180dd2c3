"""Read C3D files into :class:`~mocaptk.markers.Markers`.

Quirks handled (all seen in real files): labels beyond 255 points in ``LABELS2``,
``LABELS3``...; duplicate labels; units mm / cm / m; missing samples as a negative
residual or as an exact (0, 0, 0); event times as (minutes, seconds); model outputs
(``POINT:ANGLES`` etc.) stored as points; header frame counts that overflow or promise
more frames than the file holds; Intel, DEC and SGI/MIPS processors.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FormatError, MocaptkError
from ..markers import Analog, Event, Markers, PointChannels
from . import c3d_binary as cb
from .labels import make_unique, split_subject
from .units import canonical, to_metres

OUTPUT_KINDS = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS",
                "MODELED_MARKERS")
UNIT_PARAM = {"ANGLES": "ANGLE_UNITS", "FORCES": "FORCE_UNITS", "MOMENTS": "MOMENT_UNITS",
               "POWERS": "POWER_UNITS", "SCALARS": "SCALAR_UNITS",
               "MODELED_MARKERS": "MODELED_MARKER_UNITS"}


def _strings(v) -> list[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return [v] if v else []
    return [str(s) for s in v]


def _numbered(group: dict, base: str) -> list[str]:
    """BASE, BASE2, BASE3... concatenated (C3D splits lists of more than 255 items)."""
    out = _strings(group[base].value) if base in group else []
    k = 2
    while f"{base}{k}" in group:
        out += _strings(group[f"{base}{k}"].value)
        k += 1
    return out


def _floats(group: dict, base: str, n: int, default: float) -> np.ndarray:
    vals: list[float] = []
    k = 1
    name = base
    while name in group:
        vals += [float(x) for x in np.atleast_1d(group[name].value).ravel()]
        k += 1
        name = f"{base}{k}"
    arr = np.full(n, default, dtype=np.float64)
    arr[: min(n, len(vals))] = vals[:n]
    return arr


def read_c3d(path: str | Path, *, strip_subject: bool = True, engine: str = "numpy") -> Markers:
    """Read a C3D file.

    Args:
        path: The file.
        strip_subject: Remove a shared ``Subject:`` label prefix (kept in ``subject``).
        engine: ``"numpy"`` (fast, all processor types) or ``"ezc3d"`` (the reference
            decoder; refuses SGI/MIPS files).

    Returns:
        Markers in metres, NaN where missing, with events, model outputs and analog.
    """
    path = Path(path)
    data = path.read_bytes()
    layout = cb.read_layout(data, path)
    cb.validate(layout, len(data), path)
    point = layout.parameters.get("POINT")
    if point is None:
        raise FormatError("C3D file has no POINT parameter group", path=path)
    first, n_frames = cb.frame_count(layout, cb.available_frames(data, layout))
    if engine == "numpy":
        block = cb.decode_frames(data, layout, n_frames, path)
        xyz, residual, raw_analog = block.xyz, block.residual, block.analog
        analog_scaled = False
    elif engine == "ezc3d":
        xyz, residual, raw_analog = _decode_with_ezc3d(path)
        analog_scaled = True
        n_frames = xyz.shape[0]
    else:
        raise MocaptkError(f"engine must be 'numpy' or 'ezc3d', not {engine!r}")

    rate = cb.as_float(layout.get("POINT", "RATE"), layout.header_rate) or layout.header_rate
    if not rate or rate <= 0:
        raise FormatError("C3D file has no valid frame rate (POINT:RATE)", path=path)
    units_raw = _strings(layout.get("POINT", "UNITS")) or ["mm"]
    units = canonical(units_raw[0]) if units_raw[0].strip() else "mm"
    factor = to_metres(units, path=path)

    n_pts = layout.n_points
    labels = _numbered(point, "LABELS")[:n_pts]
    labels += [""] * (n_pts - len(labels))
    # exact (0, 0, 0) is how Vicon's real-time engine writes a missing marker
    # (and some exporters write NaN coordinates beside a valid residual word)
    x, y, z = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    bad = ((x == 0.0) & (y == 0.0) & (z == 0.0)) | np.isnan(x + y + z)
    np.copyto(xyz, np.nan, where=bad[..., None])
    residual[bad] = np.nan

    output_of: dict[str, str] = {}
    for kind in OUTPUT_KINDS:
        for lab in _strings(layout.get("POINT", kind)):
            output_of.setdefault(lab.strip(), kind)
    is_output = np.array([lab.strip() in output_of for lab in labels], dtype=bool)
    mk = np.flatnonzero(~is_output)
    out_idx = np.flatnonzero(is_output)

    mlabels, subject = (split_subject([labels[i].strip() for i in mk]) if strip_subject
                        else ([labels[i].strip() for i in mk], ""))
    mlabels, notes = make_unique(mlabels, path=path)
    outputs = None
    if out_idx.size:
        olabels, _ = split_subject([labels[i].strip() for i in out_idx]) if strip_subject \
            else ([labels[i].strip() for i in out_idx], "")
        olabels, more = make_unique(olabels, path=path)
        notes += more
        kinds = tuple(output_of[labels[i].strip()] for i in out_idx)
        ounits = {k: (_strings(layout.get("POINT", UNIT_PARAM[k])) or [""])[0]
                  for k in set(kinds) if k in UNIT_PARAM}
        # xyz[:, out_idx] is already a copy (fancy indexing)
        outputs = PointChannels(values=xyz[:, out_idx], labels=tuple(olabels),
                                kinds=kinds, units=ounits)

    analog = _analog(layout, raw_analog, n_frames, rate, scaled=analog_scaled)
    layout_name = f"c3d-{layout.processor_name.split('/')[-1].lower()}-" + (
        "float" if layout.point_scale < 0 else "int")
    if out_idx.size == 0:  # no model outputs: no fancy-indexing copies
        pos, res = xyz, residual
    else:
        pos, res = xyz[:, mk], residual[:, mk]
    if factor != 1.0:
        pos *= factor
        res *= factor
    return Markers(
        positions=pos,
        labels=tuple(mlabels),
        rate=rate,
        first_frame=first,
        units=units,
        subject=subject,
        residuals=res,
        events=tuple(_events(layout)),
        outputs=outputs,
        analog=analog,
        provenance={
            "source": str(path),
            "format": "c3d",
            "reader": f"mocaptk.c3d ({engine})",
            "layout": layout_name,
            "processor": layout.processor_name,
            "notes": layout.notes + notes,
            "parameters": {"MANUFACTURER": {k: str(p.value) for k, p in
                                            layout.parameters.get("MANUFACTURER", {}).items()},
                           # the subject's measurements (Plug-in Gait: widths in mm)
                           "PROCESSING": _numbers(layout.parameters.get("PROCESSING", {}))},
        },
    )


def _events(layout: cb.C3DLayout) -> list[Event]:
    ev = layout.parameters.get("EVENT")
    if not ev or "TIMES" not in ev:
        return []
    n = cb.as_int(ev["USED"].value if "USED" in ev else None, 0)
    times = np.asarray(ev["TIMES"].value, dtype=np.float64).reshape(-1, 2)
    labels = _numbered(ev, "LABELS")
    contexts = _numbered(ev, "CONTEXTS")
    n = min(n or len(times), len(times))
    return [Event(label=labels[i] if i < len(labels) else "",
                  context=contexts[i] if i < len(contexts) else "",
                  time=float(times[i, 0] * 60.0 + times[i, 1])) for i in range(n)]


def _analog(layout: cb.C3DLayout, raw: np.ndarray, n_frames: int, rate: float, *,
            scaled: bool = False) -> Analog | None:
    group = layout.parameters.get("ANALOG")
    n_total = layout.n_analog_per_frame
    if not group or n_total == 0 or raw.size == 0:
        return None
    used = cb.as_int(group["USED"].value if "USED" in group else None, 0)
    if used <= 0:
        return None
    per_frame = n_total // used
    raw = raw[: n_frames * per_frame * used].reshape(-1, used)
    fmt = (_strings(layout.get("ANALOG", "FORMAT")) or ["SIGNED"])[0].strip().upper()
    offset = _floats(group, "OFFSET", used, 0.0)
    if fmt == "UNSIGNED" and not scaled and np.all(np.mod(raw, 1) == 0):
        # samples and offsets are unsigned 16-bit words stored in int16 slots
        raw = np.mod(raw, 65536)
        offset = np.mod(offset, 65536)
    scale = _floats(group, "SCALE", used, 1.0)
    gen = cb.as_float(group["GEN_SCALE"].value if "GEN_SCALE" in group else None, 1.0)
    values = raw if scaled else (raw - offset) * gen * scale
    labels = _numbered(group, "LABELS")[:used]
    labels += [f"A{i + 1:03d}" for i in range(len(labels), used)]
    units = _numbered(group, "UNITS")[:used]
    arate = cb.as_float(group["RATE"].value if "RATE" in group else None, rate * per_frame)
    labels, _ = make_unique(labels, path=layout.source, what="analog channel")
    return Analog(values=values, labels=tuple(labels),
                  rate=arate, units=tuple(units))


def _decode_with_ezc3d(path: Path):
    """The reference route: ezc3d's own decode (analog values come back scaled)."""
    import ezc3d

    try:
        c = ezc3d.c3d(str(path))
    except Exception as exc:  # ezc3d raises RuntimeError/IOError with a message
        raise FormatError(f"ezc3d cannot read this file: {exc}", path=path) from None
    pts = np.asarray(c["data"]["points"], dtype=np.float64)  # (4, M, T)
    xyz = pts[:3].transpose(2, 1, 0).copy()  # (T, M, 3)
    res = np.asarray(c["data"]["meta_points"]["residuals"], dtype=np.float64)[0].T.copy()
    invalid = np.isnan(xyz).any(axis=2) | (res < 0)
    xyz[invalid] = np.nan
    res[invalid] = np.nan
    an = np.asarray(c["data"]["analogs"], dtype=np.float64)  # (1, C, N)
    raw = an[0].T.reshape(-1) if an.size else np.empty(0)
    return xyz, res, raw


def _numbers(group: dict) -> dict:
    """The parameters of ``group`` that hold one finite number: name -> float."""
    out = {}
    for k, p in group.items():
        v = np.asarray(p.value).ravel() if not isinstance(p.value, str) else None
        if v is not None and v.size == 1 and v.dtype.kind in "fiu" and np.isfinite(v[0]):
            out[k] = float(v[0])
    return out

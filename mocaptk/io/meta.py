"""The metadata that mocaptk's own CSV, Parquet and TRC files carry, as JSON."""

from __future__ import annotations

import json
import math

import numpy as np

from ..errors import FormatError
from ..markers import Event, Markers

KEY = "mocaptk"


def markers_meta(m: Markers) -> dict:
    """Everything a table does not hold in its columns."""
    return {
        "kind": "markers",
        "rate": m.rate,
        "labels": list(m.labels),
        "first_frame": int(m.first_frame),
        "units": m.units,
        "subject": m.subject,
        "space": m.space,
        "events": [[e.label, e.context, e.time] for e in m.events],
        "fill_methods": {str(k): v for k, v in m.fill_methods.items()},
        "source": m.source,
        "layout": m.provenance.get("layout", ""),
        "format": m.provenance.get("format", ""),
        "provenance": m.provenance,
    }


#: the type each key of mocaptk's metadata must have
SCHEMA = {"kind": str, "labels": list, "joint_names": list, "rate": (int, float),
          "first_frame": int, "units": str, "subject": str, "space": str, "events": list,
          "fill_methods": dict, "source": str, "layout": str, "format": str,
          "provenance": dict, "robot": str}


def loads(text, path) -> dict:
    """mocaptk's metadata from its JSON text, every known key checked against
    :data:`SCHEMA` (names lists of strings, events lists of [label, context, time]):
    a FormatError naming the file and the key otherwise."""
    try:
        meta = json.loads(text)
    except (ValueError, RecursionError):
        raise FormatError("the mocaptk metadata is not valid JSON", path=path) from None
    if not isinstance(meta, dict):
        raise FormatError(f"the mocaptk metadata is a JSON {type(meta).__name__}, not an "
                          "object", path=path)
    for key, kind in SCHEMA.items():
        v = meta.get(key)
        if v is not None and (not isinstance(v, kind) or isinstance(v, bool)):
            raise FormatError(f"the mocaptk metadata's {key!r} is a JSON "
                              f"{type(v).__name__}", path=path)
    for key in ("labels", "joint_names"):
        if not all(isinstance(x, str) for x in meta.get(key) or []):
            raise FormatError(f"the mocaptk metadata's {key!r} must be a list of names",
                              path=path)
    for e in meta.get("events") or []:
        if not (isinstance(e, list) and len(e) == 3 and isinstance(e[2], (int, float))):
            raise FormatError("the mocaptk metadata's events must be [label, context, time]",
                              path=path)
    return meta


def events_from(meta: dict) -> tuple[Event, ...]:
    """Events back from ``markers_meta``'s list form."""
    return tuple(Event(str(a), str(b), float(c)) for a, b, c in meta.get("events") or [])


def json_safe(x):
    """``x`` with every NaN or infinite float (nested in dicts, lists, tuples) replaced by
    None: JSON has no NaN."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def dumps(meta: dict) -> str:
    """Compact JSON (NaN-free: ``None`` stands for missing)."""
    return json.dumps(meta, separators=(",", ":"), default=_default)


def _default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)

"""The metadata that mocaptk's own CSV, Parquet and TRC files carry, as JSON."""

from __future__ import annotations

import json

import numpy as np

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


def events_from(meta: dict) -> tuple[Event, ...]:
    """Events back from ``markers_meta``'s list form."""
    return tuple(Event(str(a), str(b), float(c)) for a, b, c in meta.get("events", []))


def dumps(meta: dict) -> str:
    """Compact JSON (NaN-free: ``None`` stands for missing)."""
    return json.dumps(meta, separators=(",", ":"), default=_default)


def _default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)

"""Length units: names found in real files, and their factor to metres."""

from __future__ import annotations

from ..errors import FormatError

_TO_METRES = {
    "m": 1.0, "meter": 1.0, "meters": 1.0, "metre": 1.0, "metres": 1.0,
    "cm": 0.01, "centimeter": 0.01, "centimeters": 0.01,
    "mm": 0.001, "millimeter": 0.001, "millimeters": 0.001, "millimetre": 0.001,
}


def to_metres(unit: str, *, path=None) -> float:
    """Factor that turns a length in ``unit`` into metres."""
    key = unit.strip().lower()
    if key not in _TO_METRES:
        raise FormatError(
            f"unknown length unit {unit!r}; expected one of mm, cm, m", path=path
        )
    return _TO_METRES[key]


def canonical(unit: str) -> str:
    """``"millimeters"`` -> ``"mm"`` and so on."""
    return {1.0: "m", 0.01: "cm", 0.001: "mm"}[to_metres(unit)]

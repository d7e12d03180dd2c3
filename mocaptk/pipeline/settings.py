"""The retarget configuration as typed, checked values: what :func:`.retarget.retarget`
and :meth:`mocaptk.realtime.RealtimeRetargeter.from_config` read, so that no stage
spells a key as a string.

One section a dataclass, its fields the template's keys (:mod:`.config`; a test keeps the
two equal). :func:`settings` resolves a configuration dict (defaults, mode, preset, the
caller's values) and checks every value's type and every choice before any work is
done.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..errors import ConfigError
from .config import resolve


@dataclass(frozen=True)
class Retarget:
    preserve: str
    preset: str


@dataclass(frozen=True)
class Rebuild:
    enabled: bool
    method: str
    max_gap: str  # or a number of seconds

    @property
    def gap_limit(self):
        """``max_gap`` for the rebuilder: None for no limit."""
        return None if str(self.max_gap).lower() in ("none", "") else self.max_gap


@dataclass(frozen=True)
class Denoise:
    cutoff_hz: float


@dataclass(frozen=True)
class IK:
    arm: str
    solver: str
    method: str
    shoulder_offset: float
    elbow_width: float
    base: str
    tip: str
    upper_body: bool


@dataclass(frozen=True)
class Limits:
    position: str
    velocity: str


@dataclass(frozen=True)
class Smooth:
    filter: str
    cutoff_hz: float
    order: int
    taps: int
    zero_phase: bool


@dataclass(frozen=True)
class Scale:
    method: str
    human: str


@dataclass(frozen=True)
class Saturate:
    enabled: bool
    knee_deg: float

    @property
    def knee(self) -> float:
        return math.radians(self.knee_deg)


@dataclass(frozen=True)
class Pollard:
    enabled: bool
    direction: str
    ks: float
    acceleration: bool


@dataclass(frozen=True)
class Guard:
    margin_deg: float

    @property
    def margin(self) -> float:
        return math.radians(self.margin_deg)


@dataclass(frozen=True)
class Balance:
    enabled: str  # auto | on | off (true and false are taken for on and off)
    margin_mm: float
    zmp_margin_mm: float
    threshold_mm: float
    foot_speed_mps: float
    hold_feet: bool
    land_ms: float


@dataclass(frozen=True)
class Timing:
    method: str
    timing: str
    rate_hz: float
    decimate: int


@dataclass(frozen=True)
class Moves:
    home: bool


@dataclass(frozen=True)
class Export:
    rates: bool


@dataclass(frozen=True)
class Settings:
    """A whole retarget configuration, one attribute a section."""

    retarget: Retarget
    rebuild: Rebuild
    denoise: Denoise
    ik: IK
    limits: Limits
    smooth: Smooth
    scale: Scale
    saturate: Saturate
    pollard: Pollard
    guard: Guard
    balance: Balance
    timing: Timing
    moves: Moves
    export: Export


# the values a choice may take, checked before any work is done
CHOICES = {("retarget", "preserve"): ("pose", "timing"),
           ("rebuild", "method"): ("auto", "spline", "rigid", "lowrank", "linear"),
           ("ik", "arm"): ("left", "right", "both"),
           ("ik", "solver"): ("auto", "analytic", "numerical"),
           ("ik", "method"): ("model", "paper"),
           ("smooth", "filter"): ("butterworth", "moving_average", "none"),
           ("scale", "method"): ("cosine", "none"),
           ("scale", "human"): ("table", "recording"),
           ("pollard", "direction"): ("both", "forward", "backward"),
           ("timing", "method"): ("toppra", "decimate", "none"),
           ("timing", "timing"): ("human", "optimal"),
           ("balance", "enabled"): ("auto", "on", "off")}


# fields that take a number or a string ("0.5s", "none")
EITHER = {("rebuild", "max_gap")}


def _value(kind, v, where: str):
    """``v`` as the field's type (an int where a float is asked for is taken)."""
    if kind is float and isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    if kind is str and v is None:
        return ""
    if isinstance(v, kind) and not (kind is int and isinstance(v, bool)):
        return v
    what = {str: "a string", bool: "true or false", int: "a whole number",
            float: "a number"}[kind]
    raise ConfigError(f"{where} must be {what}, not {v!r}")


def typed(cfg: dict, where: str = "retarget configuration") -> Settings:
    """A resolved configuration dict as :class:`Settings`, every value checked."""
    sections = {}
    hints = {f.name: f.type for f in dataclasses.fields(Settings)}
    for name, cls_name in hints.items():
        cls = globals()[cls_name]
        values = {}
        for f in dataclasses.fields(cls):
            kind = {"str": str, "bool": bool, "int": int, "float": float}[f.type]
            v = cfg[name][f.name]
            if (name, f.name) == ("balance", "enabled") and isinstance(v, bool):
                v = "on" if v else "off"
            if not ((name, f.name) in EITHER and isinstance(v, (int, float))
                    and not isinstance(v, bool)):
                v = _value(kind, v, f"{where}: [{name}] {f.name}")
            allowed = CHOICES.get((name, f.name))
            if allowed is not None and v not in allowed:
                raise ConfigError(f"{where}: [{name}] {f.name} must be one of "
                                  f"{', '.join(allowed)}, not {v!r}")
            values[f.name] = v
        sections[name] = cls(**values)
    return Settings(**sections)


def settings(*overrides: dict, where: str = "retarget configuration") -> Settings:
    """:func:`.config.resolve` of ``overrides``, typed and checked."""
    return typed(resolve(*overrides, where=where), where)

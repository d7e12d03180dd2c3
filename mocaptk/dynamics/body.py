"""The arm's segments: lengths, masses, centres of mass and inertias (paper 003; SPEC
section 9).

Masses, centres of mass and radii of gyration are de Leva's (1996) adjustment of
Zatsiorsky-Seluyanov's tables, as fractions of body mass and of segment length. The
upper arm runs from the shoulder joint centre (SJC) to the elbow's (EJC); the forearm
from EJC to the wrist's (WJC); the hand from WJC to the third metacarpale (MET3), rigid
on the forearm, so the model's distal segment is forearm + hand (their combined mass,
centre of mass and inertia about it, by the parallel-axis theorem).

Radii of gyration are given about three axes, in the order de Leva gives them:
sagittal, transverse, longitudinal. In the model's segment frame (x along the segment,
z the elbow's flexion axis) that is y, z, x.

A ``body.toml`` overrides any value::

    [upper_arm]
    length = 0.29      # [m]
    mass = 2.1         # [kg]
    com = 0.577        # fraction of the length from the proximal joint
    gyration = [0.285, 0.269, 0.158]   # fractions of the length

    [forearm]          # with the hand
    mass = 1.7
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import ConfigError, DataError

SEXES = ("male", "female")
MASS_RANGE = (20.0, 250.0)  # [kg] a body mass outside it is taken for a typo

# de Leva (1996), Table 4: mass [% body mass], CoM [% length from the proximal end],
# radii of gyration [% length] (sagittal, transverse, longitudinal), mean length [mm]
DE_LEVA = {
    "male": {
        "upper_arm": (2.71, 57.72, (28.5, 26.9, 15.8), 281.7),
        "forearm": (1.62, 45.74, (27.6, 26.5, 12.1), 268.9),
        "hand": (0.61, 79.00, (62.8, 51.3, 40.1), 86.2),
    },
    "female": {
        "upper_arm": (2.55, 57.54, (27.8, 26.0, 14.8), 275.1),
        "forearm": (1.38, 45.59, (26.1, 25.7, 9.4), 264.3),
        "hand": (0.56, 74.74, (53.1, 45.4, 33.5), 78.0),
    },
}
SEGMENTS = ("upper_arm", "forearm")
KEYS = ("length", "mass", "com", "gyration")


@dataclass(frozen=True)
class Segment:
    """One rigid segment along its x axis.

    Attributes:
        length: Proximal to distal joint centre, in [m].
        mass: In [kg].
        com: Centre of mass as a fraction of ``length`` from the proximal joint.
        gyration: Radii of gyration about the sagittal, transverse and longitudinal
            axes, as fractions of ``length``. Shape (3,).
    """

    length: float
    mass: float
    com: float
    gyration: tuple

    def inertia(self) -> np.ndarray:
        """Rotational inertia about the centre of mass in the segment frame (x along the
        segment, z the flexion axis), in [kg m^2]. Shape (3, 3)."""
        sag, trans, lon = (self.mass * (r * self.length) ** 2 for r in self.gyration)
        return np.diag([lon, sag, trans])


@dataclass(frozen=True)
class ArmBody:
    """The two segments of the arm model: ``upper_arm`` and ``forearm`` (with the
    hand)."""

    upper_arm: Segment
    forearm: Segment
    sex: str
    body_mass: float

    @property
    def length(self) -> float:
        """Shoulder to wrist, straight, in [m]."""
        return self.upper_arm.length + self.forearm.length


def _segment(sex: str, name: str, mass: float, length: float) -> Segment:
    m, com, gyr, _ = DE_LEVA[sex][name]
    return Segment(length, mass * m / 100.0, com / 100.0, tuple(g / 100.0 for g in gyr))


def forearm_with_hand(forearm: Segment, hand: Segment) -> Segment:
    """``forearm`` and ``hand`` (rigid, on its axis, starting at its end) as one segment
    of ``forearm.length``: combined mass, centre of mass and radii of gyration about it."""
    L = forearm.length
    m = forearm.mass + hand.mass
    x_f, x_h = forearm.com * L, L + hand.com * hand.length
    x = (forearm.mass * x_f + hand.mass * x_h) / m
    gyr = []
    for k in range(3):
        inertia = (forearm.mass * (forearm.gyration[k] * L) ** 2
                   + hand.mass * (hand.gyration[k] * hand.length) ** 2)
        if k < 2:  # the axes across the segment: parallel-axis terms
            inertia += forearm.mass * (x_f - x) ** 2 + hand.mass * (x_h - x) ** 2
        gyr.append(math.sqrt(inertia / m) / L)
    return Segment(L, m, x / L, tuple(gyr))


def arm_body(*, mass: float = 70.0, sex: str = "male", upper_arm: float | None = None,
             forearm: float | None = None, overrides: dict | None = None,
             source: str | None = None) -> ArmBody:
    """The arm of a person of ``mass`` [kg] and ``sex``, de Leva's tables.

    Args:
        upper_arm: Shoulder-to-elbow length [m] (default: de Leva's mean).
        forearm: Elbow-to-wrist length [m]; the hand is scaled with it.
        overrides: ``{"upper_arm": {...}, "forearm": {...}}`` with any of ``length``,
            ``mass``, ``com``, ``gyration`` (see the module): they replace the computed
            values (the forearm's: forearm with the hand).
        source: The file the overrides came from, for errors.
    """
    if sex not in SEXES:
        raise ConfigError(f"sex must be one of {', '.join(SEXES)}, not {sex!r}")
    lo, hi = MASS_RANGE
    if not lo <= mass <= hi:
        raise ConfigError(f"body mass {mass:g} kg is outside a human range [{lo:g}, "
                          f"{hi:g}] kg (is it in pounds or grams?)")
    table = DE_LEVA[sex]
    L1 = upper_arm if upper_arm is not None else table["upper_arm"][3] / 1000.0
    L2 = forearm if forearm is not None else table["forearm"][3] / 1000.0
    for name, L in (("upper arm", L1), ("forearm", L2)):
        if not (np.isfinite(L) and 0.05 <= L <= 0.8):
            raise DataError(f"{name} length {L:.3f} m is not a human one (0.05 to 0.8 m)")
    hand_length = L2 * table["hand"][3] / table["forearm"][3]
    seg = {"upper_arm": _segment(sex, "upper_arm", mass, L1),
           "forearm": forearm_with_hand(_segment(sex, "forearm", mass, L2),
                                        _segment(sex, "hand", mass, hand_length))}
    for name, values in (overrides or {}).items():
        seg[name] = _override(seg, name, values, source)
    return ArmBody(seg["upper_arm"], seg["forearm"], sex, float(mass))


def _override(seg: dict, name: str, values, source) -> Segment:
    where = f" in {source}" if source else ""
    if name not in SEGMENTS:
        raise ConfigError(f"unknown table [{name}]{where}; the tables are "
                          f"{', '.join(f'[{s}]' for s in SEGMENTS)}")
    if not isinstance(values, dict):
        raise ConfigError(f"[{name}]{where} must be a table of {', '.join(KEYS)}")
    out = {}
    for key, v in values.items():
        if key not in KEYS:
            raise ConfigError(f"unknown key {name}.{key}{where}; the keys are "
                              f"{', '.join(KEYS)}")
        if key == "gyration":
            ok = isinstance(v, list) and len(v) == 3 and all(
                isinstance(x, (int, float)) and 0 < x < 1 for x in v)
            if not ok:
                raise ConfigError(f"{name}.gyration{where} must be three fractions of the "
                                  f"length in (0, 1), not {v!r}")
            out[key] = tuple(float(x) for x in v)
            continue
        limits = {"length": (0.05, 0.8), "mass": (0.05, 20.0), "com": (0.0, 1.0)}[key]
        if not isinstance(v, (int, float)) or not limits[0] < v < limits[1]:
            raise ConfigError(f"{name}.{key}{where} must be a number in ({limits[0]:g}, "
                              f"{limits[1]:g}), not {v!r}")
        out[key] = float(v)
    return replace(seg[name], **out)


def read_body(path: str | Path) -> dict:
    """The tables of a ``body.toml`` (see the module), checked when they are applied."""
    path = Path(path)
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError("no such body file", path=path) from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML: {exc}", path=path) from None

"""Joint limits of a robot: position, velocity, acceleration and jerk, each with its source.

``robots/<name>/limits.toml`` holds one or more *profiles* per quantity
(``[position.model]``, ``[position.paper]``, ``[velocity.controller]``...); each profile
states its ``source`` and ``unit`` and gives one value (or a ``[lower, upper]`` pair for
positions) per joint, or ``all = value``. The first profile of each quantity is the
default.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import MocaptkError

QUANTITIES = ("position", "velocity", "acceleration", "jerk")
_SCALE = {"rad": 1.0, "deg": math.pi / 180.0, "rad/s": 1.0, "deg/s": math.pi / 180.0,
          "rad/s^2": 1.0, "deg/s^2": math.pi / 180.0, "rad/s^3": 1.0,
          "deg/s^3": math.pi / 180.0}


class Limits(NamedTuple):
    """Per-joint limits, SI units.

    Attributes:
        joint_names: J names.
        lower: Lowest position, [rad]. Shape (J,).
        upper: Highest position, [rad]. Shape (J,).
        velocity: Highest speed, [rad]/[s]. Shape (J,).
        acceleration: Highest acceleration, [rad]/[s^2]. Shape (J,).
        jerk: Highest jerk, [rad]/[s^3]. Shape (J,).
        sources: quantity -> (profile name, source text).
    """

    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    sources: dict

    def select(self, names) -> Limits:
        """The limits of some joints, in the order given."""
        idx = [self.index(n) for n in names]
        return Limits(tuple(names), self.lower[idx], self.upper[idx], self.velocity[idx],
                      self.acceleration[idx], self.jerk[idx], self.sources)

    def index(self, name: str) -> int:
        """Position of a joint; the error lists the valid names."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise MocaptkError(f"no joint {name!r}; joints are: "
                               f"{', '.join(self.joint_names)}") from None

    def outside(self, q: np.ndarray, *, tol: float = 1e-9) -> np.ndarray:
        """Where positions ``q`` (T, J) leave the range, (T, J) bool."""
        return (q < self.lower - tol) | (q > self.upper + tol)


def profiles(table: dict, quantity: str) -> list[str]:
    """Names of the profiles of one quantity, default first."""
    return list(table.get(quantity, {}))


def _profile_values(table: dict, quantity: str, profile: str | None, names, where: str):
    options = table.get(quantity, {})
    if not options:
        raise MocaptkError(f"{where}: no [{quantity}.*] profile")
    if profile is None:
        profile = next(iter(options))
    if profile not in options:
        raise MocaptkError(f"{where}: no {quantity} profile {profile!r}; profiles are: "
                           f"{', '.join(options)}")
    p = options[profile]
    unit = p.get("unit", "rad" if quantity == "position" else "rad/s")
    if unit not in _SCALE:
        raise MocaptkError(f"{where}: [{quantity}.{profile}] unit {unit!r} is not one of "
                           f"{', '.join(_SCALE)}")
    scale = _SCALE[unit]
    values = []
    for n in names:
        v = p.get(n, p.get("all"))
        if v is None:
            raise MocaptkError(f"{where}: [{quantity}.{profile}] has no value for joint {n!r}")
        values.append(np.asarray(v, dtype=float) * scale)
    return np.array(values), (profile, p.get("source", ""))


def load_limits(table: dict, names, *, position: str | None = None,
                velocity: str | None = None, acceleration: str | None = None,
                jerk: str | None = None, where: str = "limits.toml") -> Limits:
    """Limits of joints ``names`` from a parsed limits table, with chosen profiles."""
    names = tuple(names)
    chosen = {"position": position, "velocity": velocity, "acceleration": acceleration,
              "jerk": jerk}
    values, sources = {}, {}
    for q in QUANTITIES:
        values[q], sources[q] = _profile_values(table, q, chosen[q], names, where)
    pos = values["position"]
    if pos.ndim != 2 or pos.shape[1] != 2 or np.any(pos[:, 0] > pos[:, 1]):
        raise MocaptkError(f"{where}: position limits must be [lower, upper] pairs")
    for q in QUANTITIES[1:]:
        if np.any(values[q] <= 0):
            raise MocaptkError(f"{where}: {q} limits must be positive")
    return Limits(names, pos[:, 0].copy(), pos[:, 1].copy(), values["velocity"],
                  values["acceleration"], values["jerk"], sources)

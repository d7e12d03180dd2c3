"""A robot's retarget map (``robots/<name>/retarget.toml``): its ``kind``, which says
which IK drives it, and the keys that kind reads. Validated on load, so that a typo in a
custom robot's map is an error naming the key and the ones allowed, not a silent
default.

Kinds:

* ``arm7``: 7-DoF arms by the frame-chain IK (iCub, any URDF arm): ``[thorax]``,
  ``[arms.left|right]`` with ``joints``, ``hand``, ``hand_axis``, ``bar``;
* ``pepper-like``: Pepper's vector angles from landmarks or markers: ``[body]``,
  ``[arms.*]`` with ``joints``, ``upper``, ``fore``; ``[head]``, ``[hip]``;
* ``nao-like``: NAO's whole body: as ``pepper-like`` without ``[hip]``, with ``[legs.*]``,
  ``[zero]`` (joints held at 0), ``[tied]`` (joints that copy another) and ``[balance]``
  (``soles``, ``left_polygon``, ``right_polygon``, ``weights``: :mod:`mocaptk.balance`)
  and ``[physics]`` (the physics check's servos: :mod:`mocaptk.balance.physics`).

Every kind may have ``[human_range]`` (cosine scaling) and ``[home]`` (the neutral pose).
"""

from __future__ import annotations

from ..errors import ConfigError

KINDS = ("arm7", "pepper-like", "nao-like")
COMMON = {"kind", "human_range", "home"}
SECTIONS = {
    "arm7": COMMON | {"thorax", "arms"},
    "pepper-like": COMMON | {"body", "arms", "head", "hip"},
    "nao-like": COMMON | {"body", "arms", "legs", "head", "zero", "tied", "balance",
                          "physics"},
}
ARM_KEYS = {"arm7": {"joints", "hand", "hand_axis", "bar"},
            "pepper-like": {"joints", "upper", "fore"}, "nao-like": {"joints", "upper", "fore"}}
SUB_KEYS = {"thorax": {"axes"}, "body": {"axes"}, "head": {"joints"}, "hip": {"joints"},
            "zero": {"joints"},
            "balance": {"soles", "left_polygon", "right_polygon", "weights", "torque_share"},
            "physics": {"timestep", "friction", "fall_tilt_deg", "fall_height", "stiff",
                        "compliant"}}
SIDES = ("left", "right")


def kind_of(retarget: dict) -> str:
    """The map's kind (``arm7`` when it names none: a bare URDF arm)."""
    return str(retarget.get("kind", "arm7"))


def validate(retarget: dict, where: str) -> dict:
    """``retarget`` checked against its kind's keys; returns it."""
    kind = kind_of(retarget)
    if kind not in KINDS:
        raise ConfigError(f"{where}: kind must be one of {', '.join(KINDS)}, not {kind!r}")
    allowed = SECTIONS[kind]
    for key, value in retarget.items():
        if key not in allowed:
            raise ConfigError(f"{where}: a map of kind {kind} has no [{key}]; it has: "
                               f"{', '.join(sorted(allowed))}")
        if key in SUB_KEYS and isinstance(value, dict):
            bad = set(value) - SUB_KEYS[key]
            if bad:
                raise ConfigError(f"{where}: [{key}] has no {sorted(bad)[0]!r}; it has: "
                                   f"{', '.join(sorted(SUB_KEYS[key]))}")
    for group in ("arms", "legs"):
        for side, spec in (retarget.get(group) or {}).items():
            if side not in SIDES:
                raise ConfigError(f"{where}: [{group}.{side}]: the sides are left and right")
            keys = ARM_KEYS[kind] if group == "arms" else {"joints"}
            bad = set(spec) - keys
            if bad:
                raise ConfigError(f"{where}: [{group}.{side}] has no {sorted(bad)[0]!r}; "
                                   f"it has: {', '.join(sorted(keys))}")
    return retarget

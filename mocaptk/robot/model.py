"""A robot: its kinematic model (URDF, read by yourdfpy and Pinocchio), limits and
retarget map.

Built-in robots live in ``robots/<name>/`` (``model.toml``, the URDF written from it,
``limits.toml``, ``retarget.toml``). Any other URDF works too: its limits then come from
the URDF itself, and an arm is chosen with a base and a tip link.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import MocaptkError
from ..resources import data_dir
from .limits import Limits, load_limits

# Acceleration and jerk when a URDF is all there is (URDF has no field for them).
URDF_ACCELERATION = 10.0   # [rad]/[s^2]
URDF_JERK = 100.0          # [rad]/[s^3]


def builtin_robots() -> list[str]:
    """Names of the robots shipped in ``robots/``."""
    base = data_dir("robots")
    return sorted(p.name for p in base.iterdir() if (p / "model.toml").is_file())


def _toml(path: Path) -> dict:
    from ..resources import read_toml

    return read_toml(path, "robot description file")


@dataclass(frozen=True)
class Robot:
    """One robot's model, limits and retarget map.

    Attributes:
        name: ``"icub"``, ``"pepper"``, ``"nao"`` or the URDF's robot name.
        urdf: Path of the URDF.
        joint_names: The actuated joints, in the URDF's order (mimic joints left out).
        retarget: The parsed ``retarget.toml`` (empty for a bare URDF).
        limit_table: The parsed ``limits.toml`` (built from the URDF for a bare URDF).
    """

    name: str
    urdf: Path
    joint_names: tuple[str, ...]
    retarget: dict = field(default_factory=dict, repr=False)
    limit_table: dict = field(default_factory=dict, repr=False)

    def limits(self, *, position: str | None = None, velocity: str | None = None,
               acceleration: str | None = None, jerk: str | None = None,
               joints=None) -> Limits:
        """Limits of the robot's joints (or of ``joints``), default profiles unless named."""
        full = load_limits(self.limit_table, self.joint_names, position=position,
                           velocity=velocity, acceleration=acceleration, jerk=jerk,
                           where=f"robot {self.name!r} limits")
        return full if joints is None else full.select(joints)

    @property
    def kind(self) -> str:
        """Which IK drives the robot: ``arm7``, ``pepper-like`` or ``nao-like``
        (:mod:`~mocaptk.robot.retarget_map`; a bare URDF is an ``arm7``)."""
        from .retarget_map import kind_of

        return kind_of(self.retarget)

    @functools.cached_property
    def cache(self) -> dict:
        """Derived geometry computed once per robot (the IK's arm chains, ...)."""
        return {}

    @functools.cached_property
    def pin_model(self):
        """The Pinocchio model of the whole URDF (fixed base)."""
        import pinocchio as pin

        try:
            return pin.buildModelFromUrdf(str(self.urdf))
        except Exception as exc:  # noqa: BLE001 - Pinocchio raises many C++ error types
            raise MocaptkError(f"Pinocchio cannot read it: {exc}", path=self.urdf) from None

    def reduced_model(self, joints, q_locked: dict | None = None):
        """Pinocchio model with only ``joints`` free (in that order); every other joint is
        locked at ``q_locked`` (default 0 or the nearest limit)."""
        import pinocchio as pin

        m = self.pin_model
        missing = [j for j in joints if not m.existJointName(j)]
        if missing:
            raise MocaptkError(f"robot {self.name!r} has no joint {missing[0]!r}; joints are: "
                               f"{', '.join(self.joint_names)}")
        q0 = pin.neutral(m)
        lock = []
        for jid in range(1, m.njoints):
            name = m.names[jid]
            if name in joints:
                continue
            lock.append(jid)
            jm = m.joints[jid]
            if jm.nq == 1:
                v = (q_locked or {}).get(name, 0.0)
                lo, hi = m.lowerPositionLimit[jm.idx_q], m.upperPositionLimit[jm.idx_q]
                q0[jm.idx_q] = min(max(v, lo), hi) if lo < hi else v
        red = pin.buildReducedModel(m, lock, q0)
        order = [red.names[i] for i in range(1, red.njoints)]
        if order != list(joints):
            raise MocaptkError(f"robot {self.name!r}: joints {list(joints)} are not in the "
                               f"model's order {order}")
        return red


def joint_axis(model, data, jid: int) -> np.ndarray:
    """World direction of joint ``jid``'s axis in the configuration ``data`` holds (after
    Pinocchio's forward kinematics). Pinocchio stores an axis for a revolute joint about
    an arbitrary axis and encodes x, y or z in the joint type otherwise."""
    joint = model.joints[jid].extract()
    local = (np.asarray(joint.axis) if hasattr(joint, "axis")
             else np.eye(3)["XYZ".index(model.joints[jid].shortname()[-1])])
    return data.oMi[jid].rotation @ local


def _urdf_limits(urdf_path: Path):
    """(joint names, a limits table) from a URDF's own <limit> tags, via yourdfpy."""
    import yourdfpy

    try:
        u = yourdfpy.URDF.load(str(urdf_path), load_meshes=False, build_scene_graph=False,
                               build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # noqa: BLE001 - lxml, yourdfpy and OS errors alike
        raise MocaptkError(f"not a readable URDF: {exc}", path=urdf_path) from None
    names, pos, vel = [], {}, {}
    for j in u.robot.joints:
        if j.type not in ("revolute", "continuous", "prismatic") or j.mimic is not None:
            continue
        names.append(j.name)
        lim = j.limit
        if j.type == "continuous" or lim is None or lim.lower is None or lim.upper is None:
            pos[j.name] = [-np.pi, np.pi] if j.type == "continuous" else [0.0, 0.0]
        else:
            pos[j.name] = [float(lim.lower), float(lim.upper)]
        vel[j.name] = float(lim.velocity) if lim is not None and lim.velocity else 1.0
    src = f"the URDF's <limit> tags ({urdf_path.name})"
    table = {
        "position": {"urdf": {"source": src, "unit": "rad", **pos}},
        "velocity": {"urdf": {"source": src, "unit": "rad/s", **vel}},
        "acceleration": {"urdf": {"source": "URDF has none: mocaptk's default",
                                  "unit": "rad/s^2", "all": URDF_ACCELERATION}},
        "jerk": {"urdf": {"source": "URDF has none: mocaptk's default", "unit": "rad/s^3",
                          "all": URDF_JERK}},
    }
    return u.robot.name, tuple(names), table


@functools.cache
def load_robot(name_or_path: str) -> Robot:
    """A built-in robot by name (``icub``, ``pepper``, ``nao``), a robot folder, or a URDF.

    Raises:
        MocaptkError: unknown name (the message lists the built-in robots), unreadable
            files, limits missing for a joint.
    """
    key = str(name_or_path)
    path = Path(key)
    if path.suffix.lower() == ".urdf":
        if not path.is_file():
            raise MocaptkError("no such URDF file", path=path)
        robot_name, names, table = _urdf_limits(path)
        return Robot(robot_name or path.stem, path.resolve(), names, {}, table)
    folder = path if path.is_dir() else data_dir("robots") / key.lower()
    if not (folder / "model.toml").is_file():
        raise MocaptkError(f"unknown robot {key!r}: built-in robots are "
                           f"{', '.join(builtin_robots())}, or give a URDF file")
    desc = _toml(folder / "model.toml")
    urdf = folder / f"{desc['name']}.urdf"
    if not urdf.is_file():
        raise MocaptkError("missing (write it with mocaptk.robot.describe)", path=urdf)
    _, names, _ = _urdf_limits(urdf)
    table = _toml(folder / "limits.toml")
    retarget = _toml(folder / "retarget.toml") if (folder / "retarget.toml").is_file() else {}
    from .retarget_map import validate

    validate(retarget, str(folder / "retarget.toml"))
    return Robot(desc["name"], urdf, names, retarget, table)


def write_urdf(folder: Path) -> str:
    """The URDF text that ``folder/model.toml`` and ``limits.toml`` describe."""
    from .describe import urdf_text

    desc = _toml(folder / "model.toml")
    table = _toml(folder / "limits.toml")
    names = _description_joints(desc)
    return urdf_text(desc, load_limits(table, names, where=str(folder / "limits.toml")))


def _description_joints(desc: dict) -> list[str]:
    if "trunk" in desc:
        names = [r["joint"] for r in desc["trunk"]]
        for b in desc["branches"].values():
            names += [r["joint"] for r in b["rows"]]
        return names
    return [j["name"] for j in desc["joints"] if j.get("type", "revolute") != "fixed"]

"""Write a robot's URDF from its declarative description (``robots/<name>/model.toml``).

Two kinds of description:

* ``trunk`` + ``branches`` of standard Denavit-Hartenberg rows (iCub: iKin's table). A
  DH row ``Rz(q + offset) Tz(d) Tx(a) Rx(alpha)`` becomes a revolute joint about its own
  z axis whose origin is the previous row's fixed part ``Tz(d) Tx(a) Rx(alpha)`` times
  ``Rz(offset)`` (the offset commutes with the joint rotation).
* ``joints``: explicit URDF joints (origin, axis, limits) and ``links`` (mass, centre of
  mass, inertia), for robots whose makers publish them that way (Pepper, NAO).

Position limits come from the robot's default position profile in ``limits.toml``;
velocity limits from its default velocity profile.

Visual geometry, for viewers (no meshes): with a ``[visual]`` table, each link gets a
capsule (a cylinder and a sphere at each end, ``radius``) along the offset to each of its
child joints, so limbs, hands and shanks are drawn as the model measures them; and the
``shapes`` it lists (torso, head, feet, Pepper's base: boxes, spheres or cylinders, each
in its link's frame, their sizes and sources stated in the file).
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import MocaptkError


def _rad(row: dict, key: str) -> float:
    if f"{key}_deg" in row:
        return math.radians(float(row[f"{key}_deg"]))
    return float(row.get(key, 0.0))


def dh_tail(row: dict) -> np.ndarray:
    """The fixed part ``Tz(d) Tx(a) Rx(alpha)`` of a DH row, 4x4."""
    a, d, al = float(row.get("a", 0.0)), float(row.get("d", 0.0)), _rad(row, "alpha")
    ca, sa = math.cos(al), math.sin(al)
    return np.array([[1, 0, 0, a], [0, ca, -sa, 0], [0, sa, ca, d], [0, 0, 0, 1.0]])


def rot_z(angle: float) -> np.ndarray:
    """4x4 rotation about z."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def rpy(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:  # gimbal lock: put everything in yaw
        return 0.0, pitch, math.atan2(-R[0, 1], R[1, 1])
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def _fmt(values) -> str:
    return " ".join(f"{v:.12g}" if abs(v) > 1e-15 else "0" for v in values)


def _origin(T: np.ndarray) -> str:
    return f'<origin xyz="{_fmt(T[:3, 3])}" rpy="{_fmt(rpy(T[:3, :3]))}"/>'


LIMB_RGBA = (1.0, 0.63, 0.16, 1.0)  # orange: the links along the chain
BODY_RGBA = (0.82, 0.84, 0.88, 1.0)  # light grey: torso, head, feet, base


def _visual(geometry: str, T: np.ndarray, rgba) -> str:
    return (f"    <visual>\n      {_origin(T)}\n      <geometry>{geometry}</geometry>\n"
            f'      <material name="mocaptk_{"limb" if rgba == LIMB_RGBA else "body"}">'
            f'<color rgba="{_fmt(rgba)}"/></material>\n    </visual>')


def _z_onto(v: np.ndarray) -> np.ndarray:
    """4x4 rotation taking +z onto the unit vector ``v`` (the shortest one)."""
    T = np.eye(4)
    c = float(v[2])
    axis = np.cross([0.0, 0.0, 1.0], v)
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        T[:3, :3] = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
        return T
    k = axis / s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    T[:3, :3] = np.eye(3) + s * K + (1 - c) * K @ K
    return T


def link_visuals(name: str, bones: list[np.ndarray], visual: dict) -> list[str]:
    """The ``<visual>`` elements of link ``name``: a capsule along each bone (the offset
    to a child joint) and the shapes ``visual.shapes`` declares for it."""
    out = []
    r = float(visual.get("radius", 0.0))
    if r > 0 and any(np.linalg.norm(b) > 1e-3 for b in bones):
        out.append(_visual(f'<sphere radius="{r:.12g}"/>', np.eye(4), LIMB_RGBA))
    for b in bones:
        n = float(np.linalg.norm(b))
        if r <= 0 or n <= 1e-3:
            continue
        T = _z_onto(b / n)
        T[:3, 3] = 0.5 * b
        out.append(_visual(f'<cylinder radius="{r:.12g}" length="{n:.12g}"/>', T, LIMB_RGBA))
        T = np.eye(4)
        T[:3, 3] = b
        out.append(_visual(f'<sphere radius="{r:.12g}"/>', T, LIMB_RGBA))
    for shape in visual.get("shapes", ()):
        if shape["link"] != name:
            continue
        T = np.eye(4)
        T[:3, 3] = shape.get("xyz", [0.0, 0.0, 0.0])
        if "box" in shape:
            geometry = f'<box size="{_fmt(shape["box"])}"/>'
        elif "sphere" in shape:
            geometry = f'<sphere radius="{float(shape["sphere"]):.12g}"/>'
        elif "cylinder" in shape:
            radius, length = shape["cylinder"]
            geometry = f'<cylinder radius="{radius:.12g}" length="{length:.12g}"/>'
        else:
            raise MocaptkError(f"visual shape of link {name!r} is none of box, sphere, "
                               "cylinder")
        out.append(_visual(geometry, T, BODY_RGBA))
    return out


def _link(name: str, inertial: dict | None = None, visuals: list[str] = ()) -> str:
    if not inertial and not visuals:
        return f"  <link name={quoteattr(name)}/>"
    lines = [f"  <link name={quoteattr(name)}>"]
    if inertial:
        ixx, ixy, ixz, iyy, iyz, izz = inertial["inertia"]
        com = inertial.get("com", [0.0, 0.0, 0.0])
        lines.append("    <inertial>\n"
                     f'      <origin xyz="{_fmt(com)}" rpy="0 0 0"/>\n'
                     f'      <mass value="{inertial["mass"]:.12g}"/>\n'
                     f'      <inertia ixx="{ixx:.12g}" ixy="{ixy:.12g}" ixz="{ixz:.12g}" '
                     f'iyy="{iyy:.12g}" iyz="{iyz:.12g}" izz="{izz:.12g}"/>\n'
                     "    </inertial>")
    lines += list(visuals)
    lines.append("  </link>")
    return "\n".join(lines)


def _joint(name, parent, child, origin: np.ndarray, *, axis=(0, 0, 1), limit=None,
           kind="revolute") -> str:
    lines = [f"  <joint name={quoteattr(name)} type=\"{kind}\">", f"    {_origin(origin)}",
             f"    <parent link={quoteattr(parent)}/>", f"    <child link={quoteattr(child)}/>"]
    if kind != "fixed":
        lines.append(f'    <axis xyz="{_fmt(axis)}"/>')
        lo, hi, vel, effort = limit
        lines.append(f'    <limit lower="{lo:.12g}" upper="{hi:.12g}" velocity="{vel:.12g}" '
                     f'effort="{effort:.12g}"/>')
    lines.append("  </joint>")
    return "\n".join(lines)


def urdf_text(model: dict, limits) -> str:
    """The URDF of a description; ``limits`` is the robot's default :class:`Limits`."""
    name = model["name"]

    def limit(joint: str):
        try:
            i = limits.joint_names.index(joint)
        except ValueError:
            raise MocaptkError(f"robot {name!r}: joint {joint!r} has no position limits "
                               "in limits.toml") from None
        return (limits.lower[i], limits.upper[i], limits.velocity[i],
                float(model.get("effort", {}).get(joint, 10.0)))

    body = [(f'<?xml version="1.0"?>\n<!-- Written by mocaptk.robot.describe from '
             f'robots/{name}/model.toml: do not edit by hand. -->\n<robot name="{name}">')]
    if "trunk" in model:
        items = _dh_body(model, limit)
    elif "joints" in model:
        items = _explicit_body(model, limit)
    else:
        raise MocaptkError(f"robot {name!r}: model.toml has neither DH rows nor joints")
    bones: dict[str, list] = {}  # link -> offsets of its child joints
    for item in items:
        if item[0] == "joint":
            bones.setdefault(item[1], []).append(item[2])
    visual = model.get("visual", {})
    for item in items:
        if item[0] == "link":
            body.append(_link(item[1], item[2], link_visuals(item[1], bones.get(item[1], []),
                                                             visual)))
        else:
            body.append(item[3])
    body.append("</robot>\n")
    return "\n".join(body)


def _item(name, parent, child, origin: np.ndarray, **kw) -> tuple:
    """A joint as ("joint", parent link, offset of its origin (3,), URDF text)."""
    return "joint", parent, np.array(origin[:3, 3]), _joint(name, parent, child, origin, **kw)


def _dh_body(model: dict, limit) -> list[str]:
    root = model["root"]
    out = [("link", root, None)]
    tail = np.eye(4)
    tail[:3, :3] = np.asarray(model.get("base_rotation", np.eye(3)), dtype=float)
    parent = root
    for row in model["trunk"]:
        dh = row.get("dh")
        origin = tail @ rot_z(_rad(dh, "offset")) if dh else tail
        out += [("link", row["child"], None), _item(row["joint"], parent, row["child"], origin,
                                                   limit=limit(row["joint"]))]
        tail = dh_tail(dh) if dh else np.eye(4)
        parent = row["child"]
    trunk_end, trunk_tail = parent, tail
    for branch in model["branches"].values():
        first = branch["first"]
        tail = trunk_tail @ rot_z(_rad(first, "offset")) @ dh_tail(first)
        parent = trunk_end
        frames = {j: f for f, j in branch.get("dh_frames", {}).items()}
        for row in branch["rows"]:
            origin = tail @ rot_z(_rad(row, "offset"))
            out += [("link", row["child"], None), _item(row["joint"], parent, row["child"], origin,
                                                       limit=limit(row["joint"]))]
            tail, parent = dh_tail(row), row["child"]
            if row["joint"] in frames:  # the DH frame after this row, as iKin numbers it
                f = frames[row["joint"]]
                out += [("link", f, None), _item(f + "_fixed_joint", parent, f, tail, kind="fixed")]
        out += [("link", branch["end"], None), _item(branch["end"] + "_fixed_joint", parent,
                                             branch["end"], tail, kind="fixed")]
    return out


def _explicit_body(model: dict, limit) -> list[str]:
    links = model.get("links", {})
    out = [("link", model["root"], links.get(model["root"]))]
    for j in model["joints"]:
        T = np.eye(4)
        r, p, y = j.get("rpy", [0.0, 0.0, 0.0])
        cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                                  math.cos(y), math.sin(y))
        T[:3, :3] = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                              [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                              [-sp, cp * sr, cp * cr]])
        T[:3, 3] = j.get("xyz", [0.0, 0.0, 0.0])
        kind = j.get("type", "revolute")
        out.append(("link", j["child"], links.get(j["child"])))
        out.append(_item(j["name"], j["parent"], j["child"], T, axis=j.get("axis", (0, 0, 1)),
                          limit=limit(j["name"]) if kind != "fixed" else None, kind=kind))
    return out

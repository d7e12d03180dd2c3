"""Robot meshes for the viewer, read with trimesh (the optional ``robots`` extra).

Rerun's URDF importer reads glTF, OBJ and STL meshes, but not the Collada (.dae) files
most published robot descriptions ship (it reports "instance_geometry references unknown
geometry" and draws nothing). So mocaptk reads a URDF's mesh visuals itself:

* a plain URDF robot's own mesh visuals (:func:`own_meshes`);
* for a built-in robot whose ``model.toml`` names a reference model
  (``[visual] meshes``, iCub: example-robot-data's iCub), that model's meshes carried onto
  mocaptk's links (:func:`reference_meshes`): each mesh hangs from the nearest joint the
  two models share, at the offset their forward kinematics give at zero.

Each mesh becomes a :class:`MeshVisual`: triangles in the frame of one of mocaptk's links.
Without trimesh, or without the reference package, there are none, and the viewer keeps
the URDF's own simple geometry.
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import re
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import MocaptkWarning

MESH_RGB = (200, 205, 215)


class MeshVisual(NamedTuple):
    """One mesh in the frame of link ``frame``: vertices (n, 3) [m], triangles (m, 3)."""

    frame: str
    name: str
    vertices: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray


def available() -> bool:
    """Whether trimesh (and pycollada, for .dae) can be imported."""
    return all(importlib.util.find_spec(m) is not None for m in ("trimesh", "collada"))


@functools.lru_cache(maxsize=16)
def _package_root(package: str) -> Path | None:
    """The folder named ``package`` (a ``package://`` name) that an installed
    distribution of that name ships with a ``package.xml`` (a ROS package's marker, as
    example-robot-data installs it), or None."""
    try:
        dist = importlib.metadata.distribution(package)
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        parts = Path(str(f)).parts
        if len(parts) >= 2 and parts[-2] == package and parts[-1] == "package.xml":
            return Path(dist.locate_file(f)).parent
    return None


def _resolve(filename: str, urdf: Path) -> Path | None:
    """A URDF mesh filename as a path: ``package://pkg/rest`` through the installed
    package's folder or the URDF's own ancestors, ``file://`` and relative paths
    against the URDF."""
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].partition("/")
        for base in [_package_root(package)] + [p for p in urdf.parents if p.name == package]:
            if base is not None and (base / rest).is_file():
                return base / rest
        return None
    path = Path(filename.removeprefix("file://"))
    path = path if path.is_absolute() else urdf.parent / path
    return path if path.is_file() else None


#: Rotations taking a Collada file's declared up axis onto z (the URDF's up), as ROS
#: viewers read them: a Y_UP file is turned +90 deg about x, an X_UP one -90 deg about y.
UP_AXIS = {"Z_UP": np.eye(3), "Y_UP": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
           "X_UP": np.array([[0, 0, -1.0], [0, 1, 0], [1, 0, 0]])}


def _collada_asset(path: str) -> tuple[np.ndarray, float]:
    """(the rotation that puts a mesh file's up axis on z, its length unit in metres):
    Collada's ``<up_axis>`` and ``<unit meter>`` (trimesh applies neither); other
    formats are taken as they are, in metres."""
    if not path.lower().endswith(".dae"):
        return np.eye(3), 1.0
    with open(path, "rb") as f:
        head = f.read(65536).decode("utf-8", "replace")
    asset = re.search(r"<asset>.*?</asset>", head, re.S)
    head = asset.group(0) if asset else head
    up = re.search(r"<up_axis>\s*([XYZ]_UP)\s*</up_axis>", head)
    unit = re.search(r"<unit\b[^>]*\bmeter\s*=\s*[\"']([0-9.eE+-]+)[\"']", head)
    return (UP_AXIS[up.group(1)] if up else np.eye(3)), (float(unit.group(1)) if unit else 1.0)


@functools.lru_cache(maxsize=64)
def _mesh(path: str, mtime_ns: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices [m], triangles and vertex normals of a mesh file, z up (cached per
    process and file version)."""
    import trimesh

    mesh = trimesh.load(path, force="mesh")
    up, metre = _collada_asset(path)
    return (metre * np.asarray(mesh.vertices, float) @ up.T,
            np.asarray(mesh.faces, np.uint32), np.asarray(mesh.vertex_normals, float) @ up.T)


def read_mesh(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_mesh` of the file as it is now."""
    return _mesh(str(path), Path(path).stat().st_mtime_ns)


def _mesh_visuals(urdf: Path):
    """(link, mesh path, 4x4 origin, scale (3,)) of every mesh visual of a URDF, and its
    joints as {child link: (joint name, parent link)}."""
    import yourdfpy

    u = yourdfpy.URDF.load(str(urdf), load_meshes=False, build_scene_graph=False,
                           load_collision_meshes=False)
    out = []
    for link in u.robot.links:
        for v in link.visuals:
            mesh = v.geometry.mesh if v.geometry is not None else None
            if mesh is None:
                continue
            path = _resolve(mesh.filename, urdf)
            if path is not None:
                scale = np.ones(3) if mesh.scale is None else np.broadcast_to(mesh.scale, 3)
                origin = np.eye(4) if v.origin is None else np.asarray(v.origin, float)
                out.append((link.name, path, origin, np.asarray(scale, float)))
    joints = {j.child: (j.name, j.parent) for j in u.robot.joints}
    return out, joints


def _load(items, place) -> list[MeshVisual]:
    """The meshes of ``items`` placed by ``place(link) -> (our frame, 4x4)``; a mesh that
    cannot be read is left out with a warning (the link keeps no geometry)."""
    out = []
    for k, (link, path, origin, scale) in enumerate(items):
        frame, T = place(link)
        if frame is None:
            continue
        try:
            v, f, n = read_mesh(path)
        except Exception as exc:  # noqa: BLE001 - trimesh and pycollada raise many kinds
            warnings.warn(MocaptkWarning(f"{path}: mesh not drawn: {exc}"), stacklevel=2)
            continue
        M = T @ origin
        R = M[:3, :3]
        verts = (v * scale) @ R.T + M[:3, 3]
        normals = (n / scale) @ R.T  # the inverse transpose of R diag(scale)
        normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        if np.prod(scale) < 0:  # mirrored: keep the triangles facing out
            f = f[:, ::-1]
        out.append(MeshVisual(frame, f"{link}_{k}", verts, f, normals))
    return out


def own_meshes(robot) -> list[MeshVisual]:
    """A URDF's own mesh visuals, each in its own link's frame."""
    if not available():
        return []
    items, _ = _mesh_visuals(Path(robot.urdf))
    return _load(items, lambda link: (link, np.eye(4)))


def reference_meshes(robot, spec: dict) -> list[MeshVisual]:
    """The meshes of the reference model ``spec`` names (``package``, ``urdf`` inside
    it, ``root``: the link both models share as their base), carried onto ``robot``'s
    links. Empty when the package or trimesh is missing."""
    import pinocchio as pin

    if not available():
        return []
    root = _package_root(spec["package"])
    urdf = root / spec["urdf"] if root is not None else None
    if urdf is None or not urdf.is_file():
        return []
    items, joints = _mesh_visuals(urdf)
    ours = robot.pin_model
    theirs = pin.buildModelFromUrdf(str(urdf))
    d_ours, d_theirs = ours.createData(), theirs.createData()
    pin.framesForwardKinematics(ours, d_ours, pin.neutral(ours))
    pin.framesForwardKinematics(theirs, d_theirs, pin.neutral(theirs))
    base = d_theirs.oMf[theirs.getFrameId(spec["root"])].inverse()
    child_of = {}  # our joint name -> our child link
    for f in ours.frames:
        if f.type == pin.FrameType.BODY and f.parentJoint > 0:
            child_of.setdefault(ours.names[f.parentJoint], f.name)

    def place(link):
        at = link  # walk up their tree to the nearest joint both models have
        while at in joints and joints[at][0] not in child_of:
            at = joints[at][1]
        frame = child_of[joints[at][0]] if at in joints else spec["root"]
        if not ours.existFrame(frame) or not theirs.existFrame(link):
            return None, None
        ours_f = d_ours.oMf[ours.getFrameId(frame)]
        theirs_f = base * d_theirs.oMf[theirs.getFrameId(link)]
        return frame, (ours_f.inverse() * theirs_f).homogeneous

    return _load(items, place)


class RobotMeshes(NamedTuple):
    """The meshes to draw a robot with, and whether they replace all of its URDF's
    visuals (a reference model's meshes) or only its mesh visuals (its own)."""

    meshes: list
    replace_all: bool


_CACHE: dict[tuple, RobotMeshes] = {}


def robot_meshes(robot) -> RobotMeshes:
    """The meshes to draw ``robot`` with: for a built-in robot, those of the reference
    model its ``model.toml`` names (none if it names none); for a plain URDF, its own.
    Read once per process and version of the URDF."""
    import tomllib

    urdf = Path(robot.urdf)
    key = (str(urdf), urdf.stat().st_mtime_ns)
    if key not in _CACHE:
        desc = urdf.with_name("model.toml")
        if desc.is_file():
            spec = tomllib.loads(desc.read_text()).get("visual", {}).get("meshes")
            ref = reference_meshes(robot, spec) if spec else []
            found = RobotMeshes(ref, bool(ref))  # none found: the URDF's own visuals stay
        else:
            found = RobotMeshes(own_meshes(robot), False)
        _CACHE.clear()  # one robot at a time: the last one's meshes
        _CACHE[key] = found
    return _CACHE[key]

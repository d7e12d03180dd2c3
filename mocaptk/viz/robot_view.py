"""The robot in the viewer, through Rerun's own URDF support (:mod:`rerun.urdf`).

The model is logged once, static: its links' visual geometry under ``/robot/<name>/``
(each in its link's named transform frame), and every joint's transform at zero in
``/robot/tf_static``. The root link's frame hangs from ``/robot``, whose own transform
stands the robot beside the person (:mod:`.scene`). Each joint a trajectory drives gets
its transform per pose in ``/robot/joints/<joint>``, computed by Rerun from the angles
(:meth:`UrdfTree.compute_joint_transform_batches`), sent in columns.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROBOT_RATE = 30.0  # [Hz] robot poses per second of capture (the viewer needs no more)
ROOT = "/robot"
TF_STATIC = "/robot/tf_static"
JOINTS = "/robot/joints"
MOVING = ("revolute", "continuous", "prismatic")
#: Archetypes the URDF loader draws a link's geometry with, and which take a fill mode.
GEOMETRY = ("Boxes3D", "Cylinders3D", "Ellipsoids3D", "Capsules3D", "Mesh3D", "Asset3D")
SOLID = ("Boxes3D", "Cylinders3D", "Ellipsoids3D", "Capsules3D")
_MESH_BATCHES: dict = {}  # the last robot's meshes as static columns (they never change)


LINK_RADIUS = 0.025  # capsules drawn for a URDF without visuals, in the robot's size


def viewer_urdf(robot, meshes=(), *, replace_all: bool = False) -> str:
    """The URDF text the viewer loads: ``robot``'s, without collision geometry; without
    any visual when ``replace_all`` (a reference model's ``meshes`` replace them,
    :mod:`.meshes`), and without its mesh visuals in any case (Rerun cannot read
    Collada, nor resolve ``package://``: ``meshes`` holds them, read by trimesh); with
    capsules along its links (drawn as :mod:`mocaptk.robot.describe` draws them) when no
    visual is left and there are no meshes."""
    import xml.etree.ElementTree as ET

    from ..robot.describe import link_visuals

    root = ET.fromstring(Path(robot.urdf).read_bytes())
    links = root.findall("link")
    for link in links:
        for el in link.findall("collision"):
            link.remove(el)
        for el in link.findall("visual"):  # meshes only through trimesh (:mod:`.meshes`)
            if replace_all or el.find("geometry/mesh") is not None:
                link.remove(el)
    if not meshes and not any(link.find("visual") is not None for link in links):
        bones: dict[str, list] = {}
        for joint in root.findall("joint"):
            origin = joint.find("origin")
            xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
            bones.setdefault(joint.find("parent").get("link"), []).append(
                np.array([float(v) for v in xyz.split()]))
        radius = LINK_RADIUS * size(robot.pin_model)
        for link in links:
            for text in link_visuals(link.get("name"), bones.get(link.get("name"), []),
                                     {"radius": radius}):
                link.append(ET.fromstring(text))
    return ET.tostring(root, encoding="unicode")


def urdf_tree(robot, meshes=(), *, replace_all: bool = False):
    """``robot``'s URDF as Rerun's :class:`~rerun.urdf.UrdfTree` (:func:`viewer_urdf`),
    its geometry under ``/robot`` and its static transforms in :data:`TF_STATIC`."""
    import tempfile

    from rerun.urdf import UrdfTree

    with tempfile.TemporaryDirectory(prefix="mocaptk-urdf-") as d:
        path = Path(d) / Path(robot.urdf).name  # beside nothing: no mesh to resolve
        path.write_text(viewer_urdf(robot, meshes, replace_all=replace_all),
                        encoding="utf-8")
        return UrdfTree.from_file_path(str(path), entity_path_prefix=ROOT.strip("/"),
                                       static_transform_entity_path=TF_STATIC)


def moving_joints(tree) -> set[str]:
    """Names of the joints of ``tree`` that move (revolute, continuous, prismatic)."""
    return {j.name for j in tree.joints() if j.joint_type in MOVING}


def log_model(rr, rec, tree, drive: set[str], drive_colour, meshes=()) -> None:
    """Log ``tree`` (geometry and static transforms) once, static; hang its root link
    from ``/robot``; draw its primitives solid, and the links moved by the joints in
    ``drive`` (the ones the person's segments drive) in ``drive_colour``; and
    ``meshes`` (:mod:`.meshes`), if any, which :func:`urdf_tree` then left out of the
    tree."""
    from .arrow import send, static_columns
    from .meshes import MESH_RGB

    chunks = tree.stream().to_chunks()
    rec.send_chunks(chunks)
    rec.log(f"{ROOT}/root", rr.Transform3D(parent_frame=f"tf#{ROOT}",
                                           child_frame=tree.root_link().name), static=True)
    driven_links, driven = set(), set()
    for name in drive:
        joint = tree.get_joint_by_name(name)
        if joint is not None:
            link = tree.get_joint_child(joint)
            driven_links.add(link.name)
            driven.update(tree.get_visual_geometry_paths(link))
    if meshes:
        key = (frozenset(driven_links), tuple(drive_colour))
        cached = _MESH_BATCHES.get("batch")
        if cached is None or cached[0] is not meshes or cached[1] != key:
            # the same meshes (held here, so never another list at the same address) and
            # colours: the same columns
            _MESH_BATCHES["batch"] = (meshes, key, static_columns({
                f"{ROOT}/meshes/{m.name}": [
                    rr.Mesh3D(vertex_positions=m.vertices, triangle_indices=m.triangles,
                              vertex_normals=m.normals, albedo_factor=drive_colour
                              if m.frame in driven_links else MESH_RGB),
                    rr.CoordinateFrame(m.frame)] for m in meshes}))
        send(rec, *_MESH_BATCHES["batch"][2], static=True)
    kind = {}
    for ch in chunks:
        names = " ".join(ch.to_record_batch().schema.names)
        found = next((a for a in GEOMETRY if f"{a}:" in names), None)
        if found:
            kind[ch.entity_path] = found
    for path, archetype in kind.items():
        fields = {}
        if archetype in SOLID:
            fields["fill_mode"] = rr.components.FillMode.Solid
        if path in driven and archetype != "Asset3D":
            fields["albedo_factor" if archetype == "Mesh3D" else "colors"] = [drive_colour]
        if fields:
            rec.log(path, getattr(rr, archetype).from_fields(**fields), static=True)


def joint_transforms(tree, names: list[str], Q: np.ndarray) -> dict:
    """Per joint of ``names``, its transform at the angles ``Q[:, k]`` (n, k), as Rerun
    computes it: ``{joint: (translation (n, 3), quaternion xyzw (n, 4), parent frame,
    child frame)}``."""
    import pyarrow as pa

    n, k = Q.shape
    if n == 0 or k == 0:
        return {}
    offsets = pa.array(np.arange(0, n * k + 1, k, dtype=np.int32))
    out = tree.compute_joint_transform_batches(
        pa.ListArray.from_arrays(offsets, pa.array(np.tile(np.array(names, dtype=object), n))),
        pa.ListArray.from_arrays(offsets, pa.array(np.ascontiguousarray(Q, float).ravel())),
        clamp=False).flatten()
    t = out.field("translation").flatten().to_numpy().reshape(n, k, 3)
    q = out.field("quaternion").flatten().to_numpy().reshape(n, k, 4)
    parent, child = out.field("parent_frame"), out.field("child_frame")
    return {name: (t[:, j], q[:, j], parent[j].as_py(), child[j].as_py())
            for j, name in enumerate(names)}


def _neutral_joints(model) -> np.ndarray:
    """The positions (n, 3) of a model's joints at its neutral pose (Pinocchio FK)."""
    import pinocchio as pin

    d = model.createData()
    pin.forwardKinematics(model, d, pin.neutral(model))
    return np.array([M.translation for M in d.oMi.tolist()])


def eye(model) -> tuple[list, list]:
    """A camera in front of the robot (+x, REP 103) and a little above, framing its joints
    at the neutral pose."""
    pts = _neutral_joints(model)
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    reach = max(float(np.ptp(pts, axis=0).max()), 0.3)
    return (centre + reach * np.array([1.6, 0.9, 0.5])).tolist(), centre.tolist()


def size(model) -> float:
    """The robot's size [m]: the largest extent of its joints at the neutral pose."""
    return max(float(np.ptp(_neutral_joints(model), axis=0).max()), 0.1)


def poses(traj, moving: set[str]):
    """The robot's poses to log from a joint trajectory, ROBOT_RATE a second of capture:
    (capture instants (n,), the robot's own clock at them or None, the driven joints
    [(column in traj, joint name)] of those in ``moving``, their angles (n, k)). A
    re-timed trajectory is sampled at capture instants through its ``source_time``;
    frames without angles are left out."""
    src = traj.source_time
    body = np.isfinite(src) if src is not None else np.ones(traj.n_frames, bool)
    if src is not None and body.sum() > 1:
        s_b, t_b = src[body], traj.time[body]
        capture = np.arange(s_b[0], s_b[-1], 1.0 / ROBOT_RATE)
        played = np.interp(capture, s_b, t_b)
    else:
        capture = np.arange(traj.time[0], traj.time[-1], 1.0 / ROBOT_RATE)
        played = None
    driven = [(j, n) for j, n in enumerate(traj.joint_names) if n in moving]
    when = played if played is not None else capture
    if len(when) == 0 or not driven:
        return capture[:0], None, driven, np.zeros((0, len(driven)))
    Q = np.stack([np.interp(when, traj.time, traj.positions[:, j]) for j, _ in driven], 1)
    pose = np.isfinite(Q).all(axis=1)  # frames without angles show no robot
    return capture[pose], None if played is None else played[pose], driven, Q[pose]

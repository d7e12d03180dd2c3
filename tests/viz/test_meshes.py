"""Robot meshes in the viewer: example-robot-data's iCub meshes carried onto mocaptk's
iCub links, a plain URDF's own meshes, and the capsules a URDF without visuals gets."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from helpers.robots import erd, random_pair

from mocaptk.robot import load_robot
from mocaptk.viz import meshes
from mocaptk.viz.robot_view import urdf_tree, viewer_urdf


def test_icub_meshes_follow_both_models_at_any_pose():
    """A mesh hung from one of mocaptk's links must sit where example-robot-data's own
    model puts it (its link's FK times its visual origin), at random poses, not only at
    zero where the offsets were measured: within 1 mm (the models differ by 0.16 mm)."""
    icub = load_robot("icub")
    found, replace_all = meshes.robot_meshes(icub)
    assert replace_all and len(found) == 28  # every visual of the reference iCub, legs and head included
    ref_urdf = erd("icub_description/robots/icub.urdf")
    items, _ = meshes._mesh_visuals(ref_urdf)
    raw = {f"{link}_{k}": (link, path, origin) for k, (link, path, origin, _) in
           enumerate(items)}
    m, d = icub.pin_model, icub.pin_model.createData()
    ref = pin.buildModelFromUrdf(str(ref_urdf))
    rd = ref.createData()
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(5):
        q, qr = random_pair(icub, ref, rng)
        pin.framesForwardKinematics(m, d, q)
        pin.framesForwardKinematics(ref, rd, qr)
        base = rd.oMf[ref.getFrameId("root_link")].inverse()
        for mesh in found:
            link, path, origin = raw[mesh.name]
            ours = d.oMf[m.getFrameId(mesh.frame)]
            a = mesh.vertices[::50] @ ours.rotation.T + ours.translation
            T = (base * rd.oMf[ref.getFrameId(link)]).homogeneous @ origin
            v = meshes.read_mesh(path)[0][::50]
            b = v @ T[:3, :3].T + T[:3, 3]
            worst = max(worst, float(np.abs(a - b).max()))
    assert worst < 1e-3


def test_collada_up_axis_is_turned_onto_z():
    """iCub's Collada files declare Y_UP: read as ROS viewers do, the chest sits on the
    waist (above the torso joints, z 0.032 in the root frame, centred over them), the
    head above it and the feet far below. Read as they are, the chest lies 0.1 m behind
    the waist and reaches below it."""
    icub = load_robot("icub")
    chest = erd("icub_description/meshes/upmc/visual/icub_chest.dae")
    up, metre = meshes._collada_asset(str(chest))
    np.testing.assert_allclose(up @ [0, 1, 0], [0, 0, 1])
    assert metre == 1.0
    m, d = icub.pin_model, icub.pin_model.createData()
    pin.framesForwardKinematics(m, d, pin.neutral(m))

    def extent(name):
        mesh = next(x for x in meshes.robot_meshes(icub).meshes if x.name.startswith(name))
        M = d.oMf[m.getFrameId(mesh.frame)]
        v = mesh.vertices @ M.rotation.T + M.translation
        return v.min(axis=0), v.max(axis=0)

    lo, hi = extent("chest")
    assert lo[2] > 0.03 and abs(0.5 * (lo[0] + hi[0])) < 0.05
    head_lo, _ = extent("head")
    assert head_lo[2] > hi[2] - 0.01
    foot_lo, foot_hi = extent("l_foot")
    assert foot_hi[2] < lo[2] - 0.3  # the feet far below the torso


def test_a_plain_urdf_uses_its_own_meshes_or_else_capsules(monkeypatch):
    """Franka Panda (a plain URDF with Collada visuals): with trimesh, its own meshes,
    one per visual, each in its link's frame, and no visual left for Rerun's importer
    (it cannot read them); without trimesh, capsules from each joint to the next."""
    import yourdfpy

    panda = load_robot(str(erd("panda_description/urdf/panda.urdf")))
    u = yourdfpy.URDF.load(str(panda.urdf), load_meshes=False, build_scene_graph=False)
    with_mesh = [link.name for link in u.robot.links for v in link.visuals
                 if v.geometry.mesh is not None]
    found = meshes.own_meshes(panda)
    assert [x.frame for x in found] == with_mesh and len(found) >= 8
    assert "<visual" not in viewer_urdf(panda, found)
    assert urdf_tree(panda, found).get_visual_geometry_paths("panda_link3") == []
    monkeypatch.setattr(meshes, "available", lambda: False)
    assert meshes.own_meshes(panda) == []
    text = viewer_urdf(panda, [])
    assert "<mesh" not in text and "<collision" not in text
    assert text.count("<cylinder") >= 7  # a capsule along each link of the arm
    tree = urdf_tree(panda, [])
    assert tree.get_visual_geometry_paths("panda_link3")


@pytest.mark.parametrize("name", ["nao", "pepper"])
def test_built_in_robots_without_reference_meshes_keep_their_geometry(name):
    robot = load_robot(name)
    assert meshes.robot_meshes(robot) == ([], False)  # nothing replaces their own visuals
    tree = urdf_tree(robot, [])
    assert tree.get_visual_geometry_paths("torso") and tree.get_visual_geometry_paths("Head")


def test_collada_units_and_x_up(tmp_path):
    """A Collada file in millimetres with x up: read in metres, x turned onto z."""
    dae = tmp_path / "part.dae"
    dae.write_text('<?xml version="1.0"?><COLLADA><asset><unit name="millimeter" '
                   'meter="0.001"/><up_axis>X_UP</up_axis></asset></COLLADA>')
    up, metre = meshes._collada_asset(str(dae))
    assert metre == 0.001
    np.testing.assert_allclose(up @ [1, 0, 0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(up @ up.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(up) == pytest.approx(1.0)


def test_a_urdf_keeps_its_primitives_beside_its_own_meshes(tmp_path):
    """Only mesh visuals go through trimesh: a box beside them stays for Rerun's own
    importer, and a broken mesh file is left out with a warning, not an error."""
    from types import SimpleNamespace

    good = erd("panda_description/meshes/visual/link0.dae")
    urdf = tmp_path / "two.urdf"
    (tmp_path / "broken.dae").write_text("not a mesh")
    urdf.write_text(f"""<?xml version="1.0"?>
<robot name="two">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
    <visual><geometry><mesh filename="{good}"/></geometry></visual></link>
  <link name="tip"><visual><geometry><mesh filename="broken.dae"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>""")
    robot = SimpleNamespace(urdf=urdf, pin_model=None)
    with pytest.warns(Warning, match="broken.dae: mesh not drawn"):
        found = meshes.own_meshes(robot)
    assert [m.frame for m in found] == ["base"]
    text = viewer_urdf(robot, found)
    assert "<box" in text and "<mesh" not in text
    assert "<box" not in viewer_urdf(robot, found, replace_all=True)

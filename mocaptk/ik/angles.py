"""One entry point: markers -> joint trajectory for any supported robot."""

from __future__ import annotations

from ..markers import Markers
from ..trajectory import JointTrajectory


def joint_angles(markers: Markers, robot="icub", *, arm: str = "both",
                 solver: str = "auto", method: str = "model", base: str | None = None,
                 tip: str | None = None, image_size=None, shoulder_offset: float = 0.0,
                 elbow_width: float = 0.0, position_limits: str | None = None,
                 upper_body: bool = False) -> JointTrajectory:
    """Joint angles of ``robot`` (a name, a robot folder, a URDF path or a Robot).

    By the robot's ``kind`` (:mod:`~mocaptk.robot.retarget_map`): ``pepper-like``,
    :func:`~mocaptk.ik.pepper.pepper_angles` (``method``, ``image_size``); ``nao-like``,
    :func:`~mocaptk.ik.nao.nao_angles` (``upper_body``: the arms and head only, the legs
    held standing); ``arm7`` (iCub and URDF arms):
    :func:`~mocaptk.ik.arm.arm_angles` (``arm``, ``solver``, Plug-in Gait
    measurements; a URDF needs ``base`` and ``tip`` links).
    """
    from ..robot import load_robot
    from ..robot.chain import one_arm

    rob = load_robot(robot) if isinstance(robot, str) else robot
    if rob.kind == "pepper-like":
        from .pepper import pepper_angles

        return pepper_angles(markers, rob, method=method, image_size=image_size)
    if rob.kind == "nao-like":
        from .nao import nao_angles

        return nao_angles(markers, rob, legs=not upper_body)
    from .arm import arm_angles

    if not rob.retarget.get("arms"):
        rob, arm = one_arm(rob, base, tip, arm)
    return arm_angles(markers, rob, arm=arm, solver=solver, shoulder_offset=shoulder_offset,
                      elbow_width=elbow_width, position_limits=position_limits)

"""An arm of any URDF, picked by a base and a tip link, with a default retarget map.

The joints between ``base`` and ``tip`` must be 7 revolute joints (shoulder 3, elbow 1,
forearm 1, wrist 2); the hand vector points from the wrist to ``tip``, the wrist bar lies
along the first wrist axis. The thorax maps onto the base frame by ``thorax_axes``; the
default is ROS REP 103 (x forward, y left, z up): thorax x (left) = +y, y (back) = -x,
z (up) = +z.
"""

from __future__ import annotations

import dataclasses

from ..errors import MocaptkError
from .model import Robot

REP103 = {"x": "+y", "y": "-x", "z": "+z"}


def urdf_arm(robot: Robot, *, base: str, tip: str, side: str = "left",
             thorax_axes: dict | None = None) -> Robot:
    """A copy of ``robot`` whose retarget map has one 7-joint arm from ``base`` to ``tip``."""
    import pinocchio as pin

    m = robot.pin_model
    frames = {f.name for f in m.frames if f.type == pin.FrameType.BODY}
    for link in (base, tip):
        if link not in frames:
            raise MocaptkError(f"no link {link!r}; links are: "
                               f"{', '.join(sorted(frames))}", path=robot.urdf)
    body = pin.FrameType.BODY
    jid = m.frames[m.getFrameId(tip, body)].parentJoint
    stop = m.frames[m.getFrameId(base, body)].parentJoint
    chain = []
    while jid > 0 and jid != stop:
        chain.append(m.names[jid])
        jid = m.parents[jid]
    if jid != stop:
        raise MocaptkError(f"link {tip!r} does not hang below {base!r}", path=robot.urdf)
    chain = [j for j in chain[::-1] if j in robot.joint_names]
    if len(chain) != 7:
        raise MocaptkError(f"{len(chain)} joints between {base!r} and {tip!r} "
                           f"({', '.join(chain)}); the arm solvers need 7", path=robot.urdf)
    retarget = {"thorax": {"axes": dict(thorax_axes or REP103)},
                "arms": {side: {"joints": chain, "hand": tip,
                                "bar": {"axis": chain[5], "sign": 1}}}}
    return dataclasses.replace(robot, retarget=retarget)


def one_arm(robot: Robot, base: str | None, tip: str | None, arm: str = "both"):
    """A plain URDF ``robot`` (no arms in its retarget map) as a one-arm robot for the IK:
    its 7 joints from ``base`` to ``tip``, driven by the ``arm`` side's markers (``both``:
    the left). Returns (the robot, the side)."""
    if not (base and tip):
        raise MocaptkError("a URDF arm needs its base and tip links "
                           "(--base LINK --tip LINK)", path=robot.urdf)
    side = "left" if arm == "both" else arm
    return urdf_arm(robot, base=base, tip=tip, side=side), side

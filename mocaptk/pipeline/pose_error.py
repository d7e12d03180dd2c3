"""Pose error: the robot's segment directions by forward kinematics against the human's.

For a 7-DoF arm (iCub, URDF arms) the robot's upper arm, forearm and hand directions are
the zero-pose link directions of its :class:`~mocaptk.robot.arm_chain.ArmChain` carried through
the product of exponentials ``R1(q1) ... Rk(qk)`` (root axes); the human's are the
marker segments in the thorax frame (SPEC section 3), expressed in the same root axes.
The error of a segment is the angle between the two, in degrees, per frame.

Pepper's and NAO's arms: upper arm and forearm (:func:`~mocaptk.robot.arm_chain.arm4_geometry`);
NAO's legs: thigh and shank (:func:`~mocaptk.robot.arm_chain.leg_geometry`), in the torso frame
(NAO's trunk is its root frame, and its head angles are relative to the first half second
of the recording, so neither has a direction to compare).

The same forward kinematics through Pinocchio (joint placements, not these rotations)
checks this module in the tests.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError, MocaptkError
from ..ik.frames import unit
from ..ik.kernels.links import link_angles
from ..robot.arm_chain import arm4_geometry, arm_chain, body_axes, leg_geometry


def human_arm_directions(vec, chain) -> dict:
    """The human's segment directions (T, 3) from :class:`~mocaptk.ik.segments.ArmVectors`
    (thorax frame), in the robot's root axes."""
    R = chain.thorax_to_root
    return {"upper_arm": vec.upper @ R.T, "forearm": vec.fore @ R.T, "hand": vec.hand @ R.T}


def _arms(markers, robot, *, shoulder_offset: float, elbow_width: float, image_size,
          limits, legs: bool = True) -> list:
    """Per arm: (joint names, axes (n, 3), lower, upper, [(segment, zero-pose link
    direction, joints before it, human direction (T, 3) in root axes)])."""
    out = []
    if robot.kind in ("pepper-like", "nao-like"):
        from ..ik import nao, pepper

        seg = (pepper.arm_segments(markers, image_size=image_size)
               if robot.kind == "pepper-like"
               else nao.arm_segments(markers, legs))
        R = body_axes(robot)
        parts = [(seg, arm4_geometry, ("upper_arm", "forearm"), (2, 4))]
        if robot.kind == "nao-like" and "legs" in robot.retarget and legs:
            parts.append((nao.leg_segments(markers), leg_geometry, ("thigh", "shank"),
                          (2, 3)))
        for human, geometry, names, depth in parts:
            for side in ("left", "right"):
                joints, axes, p_a, p_b = geometry(robot, side)
                lim = limits.select(joints)
                a, b = (unit(v) @ R.T for v in human[side])
                out.append((side, joints, axes, lim.lower, lim.upper,
                            [(names[0], p_a, depth[0], a), (names[1], p_b, depth[1], b)]))
        return out
    from ..ik.segments import arm_vectors

    for side in robot.retarget.get("arms", {}):
        try:
            vec = arm_vectors(markers, side, shoulder_offset=shoulder_offset,
                              elbow_width=elbow_width)
        except DataError:  # an arm the recording has no markers for is not reported
            continue
        ch = arm_chain(robot, side, limits=limits)
        hum = human_arm_directions(vec, ch)
        out.append((side, ch.joints, ch.axes, ch.lower, ch.upper_limit,
                    [("upper_arm", ch.upper, 3, hum["upper_arm"]),
                     ("forearm", ch.fore, 4, hum["forearm"]), ("hand", ch.hand, 7, hum["hand"])]))
    return out


def follows_legs(robot, traj) -> bool:
    """Whether ``traj``'s legs follow the person's: a NAO trajectory retargeted with its
    legs (not upper body only); any other robot's, by default."""
    if robot.kind != "nao-like":
        return True
    from ..ik.nao import has_legs

    return has_legs(traj)


def human_segments(markers, robot, *, legs: bool = True, shoulder_offset: float = 0.0,
                   elbow_width: float = 0.0, image_size=None) -> dict:
    """The person's segment directions that drive ``robot`` (unit, (T, 3), in the robot's
    root axes): ``{"left_upper_arm": ..., "left_forearm": ..., ...}``, with NAO's thighs
    and shanks when ``legs``. Empty when the robot's arms are of no kind this module
    knows."""
    arms = _arms(markers, robot, shoulder_offset=shoulder_offset, elbow_width=elbow_width,
                 image_size=image_size, limits=robot.limits(), legs=legs)
    return {f"{side}_{name}": unit(h) for side, _, _, _, _, segs in arms
            for name, _, _, h in segs}


def segment_errors(markers, robot, ik, limits, *, shoulder_offset: float = 0.0,
                   elbow_width: float = 0.0, image_size=None):
    """A ``segments`` callable for :func:`~mocaptk.pipeline.fidelity.fidelity`: per arm
    segment (``left_upper_arm``, ...), the pose error [deg] of the IK, of the IK clamped
    into the range and of the final angles against ``markers`` (the human's segments),
    and the reachable frames (the arm's IK inside the range, not fitted into it out of
    reach). None when the robot's arms
    are not of a kind this module knows."""
    try:
        legs = follows_legs(robot, ik)
        arms = _arms(markers, robot, shoulder_offset=shoulder_offset, elbow_width=elbow_width,
                     image_size=image_size, limits=limits, legs=legs)
    except MocaptkError:  # an input these segments cannot be read from: no segment figures
        return None
    if not arms:
        return None
    frame = np.clip(np.searchsorted(markers.time, ik.time - 1e-9), 0, markers.n_frames - 1)

    def fn(keep, q_ik, q_final, final_names):
        rows = frame[keep]
        out = {}
        for side, joints, axes, lo, hi, segs in arms:
            if not all(j in final_names for j in joints):
                continue
            qi = q_ik[:, [ik.joint_names.index(j) for j in joints]]
            qf = q_final[:, [final_names.index(j) for j in joints]]
            qc = np.clip(qi, lo, hi)
            reach = ((qi >= lo) & (qi <= hi)).all(1)
            if f"{side}_out_of_reach" in ik.flags:  # fitted inside the range: not reached
                reach &= ~np.asarray(ik.flags[f"{side}_out_of_reach"], bool)[keep]
            links = [(link, n) for _, link, n, _ in segs]
            human = [h[rows] for _, _, _, h in segs]
            err = {k: np.degrees(link_angles(axes, q, links, human))
                   for k, q in (("ik", qi), ("clamped_ik", qc), ("final", qf))}
            for li, (name, _, _, _) in enumerate(segs):
                out[f"{side}_{name}"] = {k: e[:, li] for k, e in err.items()}
                out[f"{side}_{name}"]["reachable"] = reach
        return out

    return fn

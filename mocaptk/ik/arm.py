"""Markers -> arm joint angles of a robot (iCub, or any 7-joint arm of a URDF).

>>> from mocaptk.io import read_markers                      # doctest: +SKIP
>>> traj = arm_angles(read_markers("trial.c3d"), "icub")    # doctest: +SKIP
>>> traj.joint("l_elbow")                                   # doctest: +SKIP
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import MocaptkError, MocaptkWarning
from ..markers import Markers
from ..trajectory import JointTrajectory
from ..robot.arm_chain import ArmChain, arm_chain, pattern_problems
from .arm7 import SINGULAR_DEG, solve_arm
from .result import trajectory
from .segments import both_arm_vectors

SOLVERS = ("auto", "analytic", "numerical")


def _sides(arm: str) -> tuple[str, ...]:
    if arm == "both":
        return ("left", "right")
    if arm in ("left", "right"):
        return (arm,)
    raise MocaptkError(f"arm must be left, right or both, not {arm!r}")


def arm_angles(markers: Markers, robot="icub", *, arm: str = "both",
               solver: str = "auto", shoulder_offset: float = 0.0,
               elbow_width: float = 0.0, position_limits: str | None = None,
               singular_deg: float = SINGULAR_DEG, causal: bool = False,
               reach: bool = True) -> JointTrajectory:
    """Arm joint angles of ``robot`` from Plug-in Gait upper-body markers.

    Args:
        markers: Needs LSHO, RSHO, T10, STRN and, per arm, SHO, ELB, WRA, WRB, FIN.
        robot: A :class:`~mocaptk.robot.Robot` or a name/path for
            :func:`~mocaptk.robot.load_robot`.
        arm: ``"left"``, ``"right"`` or ``"both"``.
        solver: ``"analytic"`` (frame chain, vectorised), ``"numerical"`` (Pinocchio
            task-priority least squares, frame by frame), or ``"auto"``: analytic where
            the arm's joint pattern fits it, numerical otherwise (with a warning).
        shoulder_offset, elbow_width: Plug-in Gait subject measurements, [m]; 0 uses
            the markers themselves as joint centres (paper 001).
        position_limits: Position-limit profile for the range flags and branch choice.
        singular_deg: Angle [deg] below which a pose counts as singular.
        causal: Hold an angle undefined at a singular pose from the last good frame
            instead of interpolating across (what a real-time system can do).
        reach: Where no exact solution lies inside the ranges (out of reach), take the
            pose inside them whose upper arm, forearm, wrist bar and hand point nearest
            the person's (:func:`~mocaptk.ik.kernels.arm7.reach`; flags
            ``left_out_of_reach``, ...); False keeps the exact solution outside them.

    Returns:
        The trajectory (joint angles in radians, not clamped) with flags ``singular``
        (an angle was taken, or off-line partly taken, from the neighbouring frames),
        ``branch`` (a subproblem changed solution since the previous frame),
        ``input_jump`` (a segment direction turned by over 30 degrees in one frame) and
        ``out_of_range`` (some joint outside the robot's range), one per frame, and
        per-arm flags.
    """
    from ..robot import load_robot

    if solver not in SOLVERS:
        raise MocaptkError(f"solver must be one of {', '.join(SOLVERS)}, not {solver!r}")
    rob = load_robot(robot) if isinstance(robot, str) else robot
    limits = rob.limits(position=position_limits)
    cols, names, flags = [], [], {}
    vectors = both_arm_vectors(markers, _sides(arm), shoulder_offset=shoulder_offset,
                               elbow_width=elbow_width)
    for side in _sides(arm):
        chain = arm_chain(rob, side, limits=limits)
        vec = vectors[side]
        q, f = solve_chain(rob, chain, vec.upper, vec.fore, vec.bar, vec.hand,
                           solver=solver, singular_deg=singular_deg, causal=causal,
                           reach=reach)
        cols.append(q)
        names += chain.joints
        for k, v in f.items():
            flags[f"{side}_{k}"] = v
    q = np.concatenate(cols, axis=1)
    singular = np.any([flags[f"{s}_singular"] for s in _sides(arm)], axis=0)
    for k in ("branch", "input_jump"):
        flags[k] = np.any([flags[f"{s}_{k}"] for s in _sides(arm)], axis=0)
    return trajectory(markers, rob, names, q, limits, singular=singular, flags=flags,
                      stage={"arm": arm, "solver": solver, "shoulder_offset": shoulder_offset,
                             "elbow_width": elbow_width, "causal": causal, "reach": reach,
                             "position_limits": limits.sources["position"][0],
                             "singular_deg": singular_deg})


def solve_chain(rob, chain: ArmChain, upper, fore, bar, hand, *, solver="auto",
                singular_deg: float = SINGULAR_DEG, causal: bool = False,
                reach: bool = True):
    """(q (T, 7), flags) from thorax-frame directions with the chosen solver."""
    problems = pattern_problems(chain)
    if solver == "analytic" and problems:
        raise MocaptkError(f"robot {rob.name!r}: the analytic solver does not fit this arm "
                           f"({'; '.join(problems)}); use the numerical solver")
    if solver == "auto" and problems:
        warnings.warn(f"robot {rob.name!r}: {'; '.join(problems)}: using the numerical "
                      "solver", MocaptkWarning, stacklevel=3)
        solver = "numerical"
    # (the numerical solver's poses are its own: no nearest pose inside the ranges)
    qa, flags = solve_arm(chain, upper, fore, bar, hand, singular_deg=singular_deg,
                          causal=causal, reach=reach and solver != "numerical")
    if solver in ("analytic", "auto"):
        return qa, flags
    from .numerical import ArmSolver

    return ArmSolver(rob, chain).solve(upper, fore, bar, hand), flags

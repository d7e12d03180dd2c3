"""``mocaptk ik IN --robot R -o OUT``: joint angles of a robot from markers or landmarks."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ..io import output_format, write_trajectory
from .options import add_input_robot_output, add_rerun_options, read_recording

HELP = "joint angles of a robot (icub, pepper, nao or a URDF arm) from markers or landmarks"


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_input_robot_output(p, "output joint trajectory: .csv or .parquet (time, then one "
                              "column per joint in radians, then flag.* columns)")
    p.add_argument("--arm", default="both", choices=("left", "right", "both"),
                   help="arms to solve, iCub or URDF arm (default both)")
    p.add_argument("--solver", default="auto", choices=("auto", "analytic", "numerical"),
                   help="arm solver: auto (the analytic frame chain where the arm's joint "
                        "pattern fits it, else numerical; default), analytic, or numerical "
                        "(Pinocchio)")
    p.add_argument("--method", default="model", choices=("model", "paper"),
                   help="Pepper: exact inverse of the robot model (default) or paper 000's "
                        "vector angles with the three-valued elbow yaw")
    p.add_argument("--upper-body", action="store_true",
                   help="NAO: the arms and head only, the legs held standing (a recording "
                        "without leg markers)")
    p.add_argument("--base", metavar="LINK", help="URDF arm: the link the arm hangs from")
    p.add_argument("--tip", metavar="LINK", help="URDF arm: the hand link")
    p.add_argument("--shoulder-offset", type=float, default=0.0, metavar="M",
                   help="Plug-in Gait shoulder offset in metres (default 0: SJC = LSHO)")
    p.add_argument("--elbow-width", type=float, default=0.0, metavar="M",
                   help="Plug-in Gait elbow width in metres (default 0: EJC = LELB)")
    p.add_argument("--limits", metavar="PROFILE",
                   help="position-limit profile for the out-of-range flags (mocaptk robots "
                        "NAME lists them)")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    add_rerun_options(p)


def compute(data, args: argparse.Namespace):
    """The joint trajectory of ``data`` with the command's options (also each trial of
    ``mocaptk batch ik``)."""
    from ..ik import joint_angles

    return joint_angles(data, args.robot, arm=args.arm, solver=args.solver,
                        method=args.method, base=args.base, tip=args.tip,
                        image_size=tuple(args.image_size) if args.image_size else None,
                        shoulder_offset=args.shoulder_offset, elbow_width=args.elbow_width,
                        position_limits=args.limits,
                        upper_body=getattr(args, "upper_body", False))


def run(args: argparse.Namespace) -> int:
    output_format(args.output, None)
    data, rrd, spawn = read_recording(args, "ik", outputs=[args.output])
    traj = compute(data, args)
    out = write_trajectory(traj, args.output, force=args.force)
    if rrd or spawn:
        from ..robot import load_robot
        from ..viz import log_trajectory

        log_trajectory(traj, load_robot(args.robot), path=rrd, spawn=spawn, markers=data)
    print(summary(traj), file=sys.stderr)
    print(f"wrote {out} ({traj.n_frames} frames x {traj.n_joints} joints of {traj.robot}, "
          "radians)", file=sys.stderr)
    return 0


def summary(traj) -> str:
    """Frames flagged, and the joints most often outside the robot's range."""
    from ..robot import load_robot

    n = traj.n_frames
    lines = []
    for key in ("missing", "singular", "out_of_range"):
        k = int(np.count_nonzero(traj.flags.get(key, [])))
        lines.append(f"{key.replace('_', ' ')}: {k} of {n} frames ({100.0 * k / max(n, 1):.1f} %)")
    try:
        lim = load_robot(traj.robot).limits(joints=traj.joint_names)
    except Exception:  # noqa: BLE001 - a URDF robot named only in the file: no table
        return "\n".join(lines)
    outside = lim.outside(np.nan_to_num(traj.positions)).mean(axis=0)
    worst = [(traj.joint_names[j], outside[j]) for j in np.argsort(-outside)[:3] if outside[j]]
    if worst:
        lines.append("most often outside the range: " + ", ".join(
            f"{name} {100 * share:.0f} %" for name, share in worst))
    return "\n".join(lines)

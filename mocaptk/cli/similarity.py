"""``mocaptk similarity HUMAN ROBOT_TRAJECTORY``: how alike the person's poses and the
robot's are, in a shared latent space learned on paired anchor poses (paper 002 section
3), with the paper's K-of-R table beside its Table 4."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..similarity.evaluate import N_ANCHORS, STEP

HELP = ("pose similarity of a person (markers) and a robot trajectory: shared GP-LVM "
        "distance and the K-of-R table beside paper 002's")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", metavar="HUMAN", help="the person: markers or landmarks")
    p.add_argument("trajectory", metavar="ROBOT_TRAJECTORY",
                   help="the robot's trajectory exported from that recording (.csv, "
                        ".parquet), re-timed or not")
    p.add_argument("--robot", metavar="NAME|PATH",
                   help="the trajectory's robot (default: the one named in the file)")
    p.add_argument("--shoulder-offset", type=float, default=0.0, metavar="M",
                   help="as given to ik/retarget: the shoulder centre this far below the "
                        "shoulder marker (Plug-in Gait arms; default 0)")
    p.add_argument("--elbow-width", type=float, default=0.0, metavar="M",
                   help="as given to ik/retarget: the elbow's width (default 0)")
    p.add_argument("--anchors", type=int, default=N_ANCHORS, metavar="N",
                   help="paired anchor poses to fit on, by farthest-point sampling (default "
                        "50, as in the paper)")
    p.add_argument("--step", type=float, default=STEP, metavar="S",
                   help="seconds between the frames the K-of-R table compares (default "
                        "0.2, the paper's Data 450; 0: every frame)")
    p.add_argument("--seed", type=int, default=0, help="the fit's seed (default 0)")
    p.add_argument("--report", metavar="JSON", help="write the result as JSON")
    p.add_argument("--force", action="store_true", help="overwrite the report")


def run(args: argparse.Namespace) -> int:
    from ..errors import MocaptkError
    from ..io import read
    from ..io.atomic import atomic_path, check_output
    from ..io.meta import json_safe
    from ..rebuild import rebuild
    from ..robot import load_robot
    from ..similarity import report_text, similarity
    from ..trajectory import JointTrajectory
    from .options import read_recording

    if args.anchors < 3 or args.step < 0:
        raise MocaptkError(f"--anchors must be 3 or more (not {args.anchors}) and --step "
                           f"0 or more (not {args.step})")
    if args.report:  # never over either input, nor an existing report without --force
        check_output(args.report, inputs=(args.input, args.trajectory), force=args.force)
    data, _, _ = read_recording(args, "similarity")
    traj = read(args.trajectory)
    if not isinstance(traj, JointTrajectory):
        raise MocaptkError("not a joint trajectory (mocaptk retarget or ik writes one)",
                           path=args.trajectory)
    robot = load_robot(args.robot or traj.robot)
    if data.has_gaps:  # as retarget does before its IK
        data, _ = rebuild(data)
    report = similarity(data, robot, traj, n_anchors=args.anchors, step=args.step,
                        seed=args.seed, shoulder_offset=args.shoulder_offset,
                        elbow_width=args.elbow_width,
                        image_size=tuple(args.image_size) if args.image_size else None)
    print(report_text(report))
    if args.report:
        body = {"human": str(args.input), "trajectory": str(args.trajectory),
                "robot": robot.name, **report}
        with atomic_path(Path(args.report)) as tmp:
            Path(tmp).write_text(json.dumps(json_safe(body), indent=1, allow_nan=False))
    print(f"fit and evaluation in {report['seconds']['total']:.2f} s", file=sys.stderr)
    return 0

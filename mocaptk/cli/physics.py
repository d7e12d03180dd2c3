"""``mocaptk physics TRAJECTORY --robot nao``: does the robot stay standing when it plays
the trajectory? A MuJoCo simulation (the ``physics`` extra)."""

from __future__ import annotations

import argparse
import json

HELP = "simulate a robot playing an exported trajectory in MuJoCo: does it fall, and when"
READS = False


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("trajectory", help="an exported trajectory (.csv or .parquet)")
    p.add_argument("--robot", default="nao", metavar="nao|PATH",
                   help="a robot with a [balance] table (its soles; default nao)")
    p.add_argument("--servo", choices=("stiff", "compliant"), default="stiff",
                   help="stiff (default): position servos that hold within 0.1 deg up to the "
                        "joints' torque limits; compliant: the gain, damping and friction "
                        "HULKs identified on NAO V6 (see robots/nao/retarget.toml)")
    p.add_argument("--settle", type=float, default=1.0, metavar="S",
                   help="seconds the first pose is held before and the last one after "
                        "(default 1)")
    p.add_argument("--report", metavar="JSON", help="write the result as JSON")
    p.add_argument("--force", action="store_true", help="overwrite the report")


def run(args: argparse.Namespace) -> int:
    from ..balance.physics import simulate
    from ..errors import MocaptkError
    from ..io import read
    from ..io.atomic import atomic_path, check_output
    from ..robot import load_robot
    from ..trajectory import JointTrajectory

    if args.report:
        check_output(args.report, inputs=(args.trajectory,), force=args.force)
    if args.settle < 0:
        raise MocaptkError(f"--settle must be 0 or more, not {args.settle}")
    traj = read(args.trajectory)
    if not isinstance(traj, JointTrajectory):
        raise MocaptkError("not a joint trajectory (mocaptk retarget or ik writes one)",
                           path=args.trajectory)
    robot = load_robot(args.robot)
    res = simulate(traj, robot, settle=args.settle, servo=args.servo)
    print(f"{args.trajectory}: {res.summary()} ({args.servo} servos; simulated "
          f"{res.simulated_s:.1f} s in {res.seconds:.1f} s)")
    if args.report:
        body = json.dumps({"trajectory": str(args.trajectory), "robot": robot.name,
                           "servo": args.servo, **res.as_dict()}, indent=2)
        with atomic_path(args.report) as tmp:
            tmp.write_text(body + "\n")
    return 1 if res.fell else 0

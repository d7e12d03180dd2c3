"""``mocaptk robots [NAME]``: the robots, their joints and limits."""

from __future__ import annotations

import argparse
import math

from ..robot import builtin_robots, load_robot

READS = False  # no recording to read: no reader options
HELP = "list the robots, or one robot's joints and limits with their sources"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("robot", nargs="?", help="icub, pepper, nao, a robot folder or a URDF")
    p.add_argument("--position", metavar="PROFILE", help="position-limit profile to show")
    p.add_argument("--velocity", metavar="PROFILE", help="velocity-limit profile to show")


def run(args: argparse.Namespace) -> int:
    if not args.robot:
        for name in builtin_robots():
            r = load_robot(name)
            table = r.limit_table
            desc = _description(r)
            print(f"{name:8s} {len(r.joint_names):3d} joints  {desc}")
            print(f"{'':8s} profiles: position {', '.join(table.get('position', {}))}; "
                  f"velocity {', '.join(table.get('velocity', {}))}")
        print("\nAny other arm: --robot path/to/robot.urdf --base LINK --tip LINK")
        return 0
    r = load_robot(args.robot)
    lim = r.limits(position=args.position, velocity=args.velocity)
    print(f"{r.name}: {len(r.joint_names)} joints ({r.urdf})")
    print(f"{'joint':18s} {'lower':>8s} {'upper':>8s} {'velocity':>9s} {'accel':>8s} "
          f"{'jerk':>8s}")
    print(f"{'':18s} {'deg':>8s} {'deg':>8s} {'deg/s':>9s} {'deg/s2':>8s} {'deg/s3':>8s}")
    for i, j in enumerate(lim.joint_names):
        print(f"{j:18s} {math.degrees(lim.lower[i]):8.1f} {math.degrees(lim.upper[i]):8.1f} "
              f"{math.degrees(lim.velocity[i]):9.1f} {math.degrees(lim.acceleration[i]):8.0f} "
              f"{math.degrees(lim.jerk[i]):8.0f}")
    print("\nsources:")
    for q, (profile, src) in lim.sources.items():
        print(f"  {q} [{profile}]: {src}")
    return 0


def _description(robot) -> str:
    from pathlib import Path

    from ..resources import read_toml

    path = Path(robot.urdf).parent / "model.toml"
    return read_toml(path, "robot description file").get("description", "") \
        if path.is_file() else ""

"""``mocaptk view FILE``: any readable input in the Rerun viewer (or saved with --rrd)."""

from __future__ import annotations

import argparse
import sys

from ..errors import MocaptkError
from ..io import read
from ..markers import Markers
from .options import add_rerun_options, reader_kwargs, rerun_target

HELP = "show a recording, landmarks or an exported trajectory (with its robot) in Rerun"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="markers, landmarks, or a joint trajectory (CSV/Parquet)")
    p.add_argument("--robot", metavar="NAME|PATH",
                   help="robot of a trajectory (default: the one named in the file)")
    p.add_argument("--markerset", default="auto", help="marker set for the skeleton")
    p.add_argument("--force", action="store_true", help="overwrite an existing --rrd")
    add_rerun_options(p)


def run(args: argparse.Namespace) -> int:
    from ..viz import log_markers, log_trajectory
    rrd, spawn = rerun_target(args, inputs=[args.input])
    if not rrd and not spawn:
        spawn = True  # nothing asked: show it
    data = read(args.input, **reader_kwargs(args))
    if isinstance(data, Markers):
        out = log_markers(data, path=rrd, spawn=spawn, markerset=args.markerset)
    else:
        from ..robot import load_robot

        name = args.robot or data.robot
        try:
            robot = load_robot(name) if name else None
        except MocaptkError:
            robot = None
            print(f"mocaptk: warning: robot {name!r} unknown: showing the joints only",
                  file=sys.stderr)
        out = log_trajectory(data, robot, path=rrd, spawn=spawn,
                             stage="retimed" if data.source_time is not None else "ik")
    if out:
        print(f"wrote {out}", file=sys.stderr)
    return 0

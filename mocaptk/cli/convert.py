"""``mocaptk convert IN OUT``: any readable input to any writable output."""

from __future__ import annotations

import argparse
import sys

from ..io import output_format, read, write_markers, write_trajectory
from ..markers import Markers
from .options import reader_kwargs

HELP = "convert between C3D, TRC, CSV, Parquet (and read MediaPipe, Vicon CSV)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="input file (or OpenPose-style folder)")
    p.add_argument("output", help="output file: .c3d, .trc, .csv or .parquet")
    p.add_argument("--to", dest="to_fmt", metavar="FORMAT",
                   help="output format instead of the extension's: c3d, trc, csv, parquet")
    p.add_argument("--units", help="length unit written to C3D/TRC (default: the source's)")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")


def run(args: argparse.Namespace) -> int:
    output_format(args.output, args.to_fmt)  # fail before reading a large input
    data = read(args.input, **reader_kwargs(args))
    if isinstance(data, Markers):
        out = write_markers(data, args.output, fmt=args.to_fmt, units=args.units,
                            force=args.force)
        what = f"{data.n_frames} frames x {data.n_markers} markers"
    else:
        out = write_trajectory(data, args.output, fmt=args.to_fmt, force=args.force)
        what = f"{data.n_frames} samples x {data.n_joints} joints"
    print(f"wrote {out} ({what})", file=sys.stderr)
    return 0

"""The options and steps several commands share: the input, robot and output arguments,
the reader's options, the Rerun recording, and reading the recording with its outputs
checked first."""

from __future__ import annotations

import argparse


def add_input_robot_output(p: argparse.ArgumentParser, output_help: str) -> None:
    """The arguments every robot command starts with: input, --robot, -o."""
    p.add_argument("input", help="marker or landmark file (C3D, TRC, CSV, Parquet, MediaPipe)")
    p.add_argument("--robot", default="icub", metavar="icub|pepper|nao|PATH",
                   help="a built-in robot, a robot folder or a URDF file (default icub)")
    p.add_argument("-o", "--output", required=True, help=output_help)


def add_reader_options(p: argparse.ArgumentParser) -> None:
    """Options every reading command takes."""
    g = p.add_argument_group("reading")
    g.add_argument("--from", dest="fmt", metavar="FORMAT",
                   help="input format instead of detecting it: c3d, trc, vicon-csv, csv, "
                        "parquet, mediapipe")
    g.add_argument("--fps", type=float, help="frame rate where the file has none (MediaPipe)")
    g.add_argument("--space", choices=("world", "image"),
                   help="MediaPipe landmark space (default: world when present)")
    g.add_argument("--image-size", type=int, nargs=2, metavar=("W", "H"),
                   help="image size in pixels: image landmarks are then in pixels")
    g.add_argument("--mirror", action="store_true",
                   help="undo a mirrored (selfie) video: swap left and right")
    g.add_argument("--in-units", dest="in_units", metavar="UNIT",
                   help="length unit of a generic marker table that states none (mm, cm, m)")


def add_rerun_options(p: argparse.ArgumentParser) -> None:
    """``--rrd`` and ``--spawn``, for the commands that can show their work in Rerun."""
    g = p.add_argument_group("Rerun viewer")
    g.add_argument("--rrd", metavar="FILE", help="save a Rerun recording of every stage")
    g.add_argument("--spawn", action="store_true", help="open the Rerun viewer on it")


def rerun_target(args: argparse.Namespace, inputs=()):
    """(path or None, spawn) from the options; refuses to overwrite an input."""
    from ..io.atomic import check_output

    path = getattr(args, "rrd", None)
    if path:
        check_output(path, inputs=inputs, force=getattr(args, "force", False))
    return path, bool(getattr(args, "spawn", False))


def read_recording(args: argparse.Namespace, command: str, *, outputs=()):
    """Check the outputs (nothing overwritten without --force, never the input), then
    read the input as markers or landmarks; returns (markers, rrd path, spawn)."""
    from ..errors import DataError
    from ..io import read
    from ..io.atomic import check_output
    from ..markers import Markers

    for out in outputs:
        if out:
            check_output(out, inputs=[args.input], force=args.force)
    rrd, spawn = rerun_target(args, inputs=[args.input])
    data = read(args.input, **reader_kwargs(args))
    if not isinstance(data, Markers):
        raise DataError(f"{command} needs marker or landmark data; this file holds a joint "
                        "trajectory", path=args.input)
    return data, rrd, spawn


def reader_kwargs(args: argparse.Namespace) -> dict:
    """The library's reader options from parsed arguments."""
    return {"fmt": args.fmt, "fps": args.fps, "space": args.space,
            "image_size": tuple(args.image_size) if args.image_size else None,
            "mirror": args.mirror, "units": args.in_units}

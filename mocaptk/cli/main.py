"""Argument parsing, warnings and errors for every sub-command.

Errors become one line ``mocaptk: error: FILE: what is wrong`` and exit status 2;
warnings become ``mocaptk: warning: ...`` lines on standard error.
"""

from __future__ import annotations

import argparse
import sys
import warnings

from .. import __version__
from ..errors import MocaptkError, MocaptkWarning
from . import clean, config, convert, ik, info, retarget, robots, stream, view

COMMANDS = {"info": info, "convert": convert, "clean": clean, "ik": ik, "robots": robots,
            "retarget": retarget, "config": config, "view": view, "stream": stream}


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


def build_parser() -> argparse.ArgumentParser:
    """The full parser, with one sub-parser per command."""
    parser = argparse.ArgumentParser(
        prog="mocaptk", description="Motion capture to robot motion: read, clean, convert, "
                                   "joint angles, retarget.")
    parser.add_argument("--version", action="version", version=f"mocaptk {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, mod in COMMANDS.items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        if getattr(mod, "READS", True):  # commands that read a recording
            add_reader_options(p)
        p.set_defaults(run=mod.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status."""
    args = build_parser().parse_args(argv)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MocaptkWarning)
        try:
            status = args.run(args)
        except MocaptkError as exc:
            _flush(caught)
            print(f"mocaptk: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("mocaptk: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:  # `mocaptk info f | head`: the reader left, not an error
            import os

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
    _flush(caught)
    return status or 0


def _flush(caught) -> None:
    for w in caught:
        if issubclass(w.category, MocaptkWarning):
            print(f"mocaptk: warning: {w.message}", file=sys.stderr)

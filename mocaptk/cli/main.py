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
from . import (batch, clean, config, convert, dynamics, ik, info, physics, retarget, robots,
               similarity, stream, summary, view)
from .options import add_reader_options

COMMANDS = {"info": info, "convert": convert, "clean": clean, "ik": ik, "robots": robots,
            "retarget": retarget, "config": config, "view": view, "stream": stream,
            "batch": batch, "summary": summary, "dynamics": dynamics,
            "physics": physics, "similarity": similarity}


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
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["batch"]:  # its own parser: the command's options follow its inputs
        args = batch.parse(argv[1:])
    else:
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

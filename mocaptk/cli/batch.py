"""``mocaptk batch COMMAND INPUTS... -o OUT_DIR [options]``: a whole database of trials
into one Parquet dataset, and ``mocaptk summary OUT_DIR``."""

from __future__ import annotations

import argparse
import sys

HELP = "run convert, clean, ik or retarget on many trials into one Parquet dataset (Dask)"
USAGE = ("mocaptk batch {convert,clean,ik,retarget} INPUTS... -o OUT_DIR [--workers N] "
         "[--scheduler ADDRESS] [--resume] [--fail-fast] [--no-progress] [command options]")


READS = False  # the command's own reader options are among its options


def add_arguments(p: argparse.ArgumentParser) -> None:
    """For ``mocaptk --help`` only: ``mocaptk batch ...`` is parsed by :func:`parse`."""
    p.add_argument("rest", nargs=argparse.REMAINDER, help=USAGE)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mocaptk batch", usage=USAGE, description=HELP + (
        ". INPUTS are files, folders (searched recursively) or globs; the command's own "
        "options (mocaptk COMMAND --help) follow, e.g. --robot pepper. The dataset is "
        "hive-partitioned (robot=/subject=/trial=), with _manifest.parquet one row per "
        "input. Exit status 1 if any trial failed."), add_help=True)
    p.add_argument("command", choices=("convert", "clean", "ik", "retarget"))
    p.add_argument("-o", "--output", required=True, metavar="OUT_DIR",
                   help="the dataset folder (created; trials already there are replaced)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: one per core; 0: in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--resume", action="store_true",
                   help="skip the inputs whose SHA-256 and options match an ok row")
    p.add_argument("--fail-fast", action="store_true", help="stop at the first failed trial")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def parse(argv) -> argparse.Namespace:
    """The batch's options; INPUTS are the words after COMMAND up to the first option,
    everything the batch does not know is the command's."""
    argv = list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        _parser().parse_args(["--help"])
    cmd, rest = argv[0], argv[1:]
    n = next((i for i, a in enumerate(rest) if a.startswith("-")), len(rest))
    inputs, rest = rest[:n], rest[n:]
    args, extra = _parser().parse_known_args([cmd] + rest)
    if not inputs:
        _parser().error("no INPUTS: give files, folders or globs after the command")
    args.inputs, args.extra = inputs, extra
    args.run = run
    return args


def run(args: argparse.Namespace) -> int:
    from ..batch import run as run_batch
    from ..batch.summary import failures

    df = run_batch(args.command, args.inputs, args.output, scheduler=args.scheduler,
                   workers=args.workers, resume=args.resume, fail_fast=args.fail_fast,
                   progress=not args.no_progress, argv=args.extra)
    counts = df["status"].value_counts()
    print(f"{args.command}: {len(df)} trials: {int(counts.get('ok', 0))} ok, "
          f"{int(counts.get('skipped', 0))} skipped, {int(counts.get('failed', 0))} failed "
          f"-> {args.output}", file=sys.stderr)
    table = failures(df)
    if table:
        print(table, file=sys.stderr)
    return 1 if (df["status"] == "failed").any() else 0

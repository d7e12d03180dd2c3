"""``mocaptk summary OUT_DIR``: what a batch's dataset holds."""

from __future__ import annotations

import argparse

HELP = "trials, hours of motion, failures and per-robot fidelity of a batch's dataset"
READS = False


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("folder", metavar="OUT_DIR", help="the folder mocaptk batch wrote")


def run(args: argparse.Namespace) -> int:
    from ..batch.summary import summary

    print(summary(args.folder))
    return 0

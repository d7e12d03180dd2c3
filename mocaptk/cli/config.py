"""``mocaptk config init [PATH]``: write the commented configuration of ``retarget``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..io.atomic import atomic_path, check_output

READS = False  # no recording to read: no reader options
HELP = "write a commented retarget.toml with every parameter and its default"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=("init",), help="init: write the template")
    p.add_argument("path", nargs="?", default="retarget.toml",
                   help="where to write it (default retarget.toml; - for standard output)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")


def run(args: argparse.Namespace) -> int:
    from ..pipeline import TEMPLATE

    if args.path == "-":
        sys.stdout.write(TEMPLATE)
        return 0
    out = check_output(args.path, force=args.force)
    with atomic_path(out) as tmp:
        Path(tmp).write_text(TEMPLATE)
    print(f"wrote {out}", file=sys.stderr)
    return 0

#!/usr/bin/env python3
"""Run the mocaptk command line from a checkout: ``python cli.py info FILE``."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mocaptk.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())

"""Reference robot files."""

from __future__ import annotations

import importlib.metadata
from pathlib import Path


def erd(path: str) -> Path:
    """A file of the example-robot-data package (it has no Python module)."""
    dist = importlib.metadata.distribution("example-robot-data")
    for f in dist.files:
        if str(f).endswith(path):
            return Path(dist.locate_file(f))
    raise FileNotFoundError(path)

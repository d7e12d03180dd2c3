"""Where the compiled kernels (numba, ``cache=True``) are kept, set before any is
defined.

numba keys a cached kernel on its own source file only: a kernel whose callee in another
file changed would load stale machine code. So the cache lives in a folder named after a
hash of every kernel source file and mocaptk's version: any change to any of them starts
a fresh folder. The folder is under ``NUMBA_CACHE_DIR`` when that is set, else under the
user's cache directory (``$XDG_CACHE_HOME`` or ``~/.cache`` on Linux, ``~/Library/Caches``
on macOS, ``%LOCALAPPDATA%`` on Windows), so an installed wheel in a read-only
site-packages caches too. The first run compiles (seconds); later runs load (a fraction
of a second).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

#: the files that define compiled kernels, relative to the package
SOURCES = ("ik/kernels/*.py", "ik/branch.py", "adapt/kernels.py", "balance/kernels.py",
           "rebuild/kernels.py", "rebuild/polar.py", "timing/kernels.py")


def _user_cache() -> Path:
    if sys.platform == "win32":
        return Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local"))
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")


def folder(version: str) -> Path:
    """The cache folder for this mocaptk's kernels."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256(version.encode())
    for pattern in SOURCES:
        for p in sorted(root.glob(pattern)):
            h.update(p.name.encode())
            h.update(p.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR")
    if base and Path(base).name.startswith("kernels-"):  # set by configure() already
        base = str(Path(base).parent)
    base = Path(base) if base else _user_cache() / "mocaptk"
    return base / f"kernels-{h.hexdigest()[:16]}"


def configure(version: str) -> Path:
    """Point numba's cache at :func:`folder` (before any kernel is compiled), without
    importing numba when it is not imported yet (commands that compile nothing do not
    pay for it). This is numba's own setting, for the whole process."""
    path = folder(version)
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = str(path)
    else:
        os.environ["NUMBA_CACHE_DIR"] = str(path)
    return path

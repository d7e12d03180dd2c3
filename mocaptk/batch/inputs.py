"""The trials of a batch: files, folders searched recursively, or globs, each with a
unique trial name for the dataset's partitions."""

from __future__ import annotations

import glob
import hashlib
from pathlib import Path

from ..errors import MocaptkError

#: the endings a folder is searched for
EXTENSIONS = (".c3d", ".trc", ".csv", ".parquet", ".json", ".pbtxt")


def expand(inputs) -> list[Path]:
    """Every input file, sorted, each once: files as given, folders searched recursively
    for :data:`EXTENSIONS`, other arguments as globs (``**`` recursive)."""
    out = []
    for item in inputs:
        p = Path(item)
        if p.is_dir():
            out += [f for f in sorted(p.rglob("*")) if f.is_file()
                    and f.suffix.lower() in EXTENSIONS and not f.name.startswith(".")]
        elif p.is_file():
            out.append(p)
        else:
            hits = sorted(Path(h) for h in glob.glob(str(item), recursive=True))
            if not hits:
                raise MocaptkError(f"no such file, folder or match: {item}")
            out += [h for h in hits if h.is_file()]
    seen, unique = set(), []
    for p in out:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            unique.append(p)
    return unique


def safe(text: str) -> str:
    """A partition value: letters, digits, ``-``, ``_`` and ``.`` (others become ``_``)."""
    s = "".join(c if c.isalnum() or c in "-_." else "_" for c in str(text)).strip("._")
    return s or "unknown"


def trial_names(paths) -> list[str]:
    """A unique, path-safe trial name per input: its stem, with its folder (then a short
    hash of its path) where two inputs share one."""
    names = [safe(p.stem) for p in paths]
    for level in ("parent", "hash"):
        count = {}
        for n in names:
            count[n] = count.get(n, 0) + 1
        if all(c == 1 for c in count.values()):
            break
        for i, p in enumerate(paths):
            if count[names[i]] > 1:
                names[i] = (safe(f"{p.parent.name}__{p.stem}") if level == "parent" else
                            f"{names[i]}-{hashlib.sha1(str(p.resolve()).encode()).hexdigest()[:8]}")
    return names


def sha256(path: Path) -> str:
    """The file's SHA-256 (a folder input: of its files' names and contents)."""
    h = hashlib.sha256()
    files = sorted(path.rglob("*")) if path.is_dir() else [path]
    for f in files:
        if f.is_file():
            h.update(f.name.encode())
            with open(f, "rb") as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    h.update(block)
    return h.hexdigest()

"""Write outputs safely: to a temporary file beside the target, then rename."""

from __future__ import annotations

import contextlib
import glob
import os
import re
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

from ..errors import OutputExistsError, SameFileError


def check_output(out: str | Path, *, inputs: tuple = (), force: bool = False) -> Path:
    """Refuse to overwrite an input, or an existing file unless ``force``."""
    out = Path(out)
    for src in inputs:
        if src is None:
            continue
        src = Path(src)
        if out.exists() and src.exists() and os.path.samefile(out, src):
            raise SameFileError("output is the input file; choose another name", path=out)
        if out.resolve() == src.resolve():
            raise SameFileError("output is the input file; choose another name", path=out)
    if out.exists() and not force:
        raise OutputExistsError("exists; pass --force (force=True) to overwrite", path=out)
    if out.exists() and out.is_dir():
        raise OutputExistsError("is a directory", path=out)
    return out


STALE_S = 3600.0  # a temporary without a process id this old is debris


def _umask() -> int:
    """The process's umask (reading it means setting it: set it straight back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process
        return True
    return True


def remove_stale(out: Path) -> list[Path]:
    """Remove the temporaries an earlier write to ``out`` left behind when it was killed
    (its process is gone, or, for a name without a process id, an hour has passed)."""
    parent = out.parent if str(out.parent) else Path(".")
    pattern = re.compile(rf"^\.{re.escape(out.stem)}\.part-(?:(\d+)-)?.*{re.escape(out.suffix)}$")
    removed = []
    for p in parent.glob(f".{glob.escape(out.stem)}.part-*"):
        m = pattern.match(p.name)
        if not m:
            continue
        pid = m.group(1)
        try:
            stale = (not _alive(int(pid))) if pid else (
                time.time() - p.stat().st_mtime > STALE_S)
            if stale:
                p.unlink()
                removed.append(p)
        except OSError:
            continue
    return removed


@contextlib.contextmanager
def atomic_path(out: str | Path) -> Iterator[Path]:
    """Yield a temporary path in the target's folder; rename it onto ``out`` on success.

    On any exception the temporary file is removed and ``out`` is left as it was; a
    temporary that a killed earlier write left behind is removed first.
    """
    out = Path(out)
    parent = out.parent if str(out.parent) else Path(".")
    remove_stale(out)
    # keep the target's suffix last: some writers (ezc3d) append their own otherwise; the
    # writer's process id in the name tells a later write whether it is still in use
    fd, tmp = tempfile.mkstemp(prefix=f".{out.stem}.part-{os.getpid()}-", suffix=out.suffix,
                               dir=parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        # mkstemp makes the file private (0600): give it the mode any new file gets
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, out)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise

"""Write outputs safely: to a temporary file beside the target, then rename."""

from __future__ import annotations

import contextlib
import os
import tempfile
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


@contextlib.contextmanager
def atomic_path(out: str | Path) -> Iterator[Path]:
    """Yield a temporary path in the target's folder; rename it onto ``out`` on success.

    On any exception the temporary file is removed and ``out`` is left as it was.
    """
    out = Path(out)
    parent = out.parent if str(out.parent) else Path(".")
    # keep the target's suffix last: some writers (ezc3d) append their own otherwise
    fd, tmp = tempfile.mkstemp(prefix=f".{out.stem}.part-", suffix=out.suffix, dir=parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.replace(tmp, out)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise

"""Find the declarative data folders (``formats/``, ``robots/``) wherever mocaptk runs.

An installed wheel carries them inside the package (``mocaptk/formats``); a checkout or
an editable install has them at the top of the repository, beside ``mocaptk/``.
"""

from __future__ import annotations

import functools
import tomllib
from pathlib import Path

from .errors import MocaptkError

_PKG = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Path of the ``formats`` or ``robots`` folder."""
    for base in (_PKG / name, _PKG.parent / name):
        if base.is_dir():
            return base
    raise MocaptkError(f"mocaptk's {name}/ folder is missing from the installation ({_PKG})")


@functools.cache
def load_toml(relative: str) -> dict:
    """Parse ``formats/<relative>`` (cached; treat the result as read-only)."""
    path = data_dir("formats") / relative
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise MocaptkError(f"missing definition file {path}") from None

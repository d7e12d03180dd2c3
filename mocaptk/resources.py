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


def read_toml(path: str | Path, what: str = "file") -> dict:
    """Parse one TOML file; a missing file or invalid TOML is a
    :class:`~mocaptk.errors.ConfigError` naming it (``what`` says what it should be)."""
    from .errors import ConfigError

    path = Path(path)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"no such {what}", path=path) from None
    except IsADirectoryError:
        raise ConfigError(f"is a folder, not a {what}", path=path) from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML: {exc}", path=path) from None
    except UnicodeDecodeError:
        raise ConfigError("not a text file", path=path) from None


@functools.cache
def load_toml(relative: str) -> dict:
    """Parse ``formats/<relative>`` (cached; treat the result as read-only)."""
    return read_toml(data_dir("formats") / relative, "definition file")

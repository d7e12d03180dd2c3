"""Every error mocaptk raises is a :class:`MocaptkError`.

The CLI turns one into a single line ``mocaptk: error: FILE: what is wrong`` and exit
status 2; library users can catch the base class or the specific subclass.
"""

from __future__ import annotations

from pathlib import Path


class MocaptkError(Exception):
    """Base class of mocaptk's errors.

    Args:
        message: What is wrong, in words a user can act on.
        path: The file the problem is about, when there is one.
    """

    def __init__(self, message: str, *, path: str | Path | None = None) -> None:
        self.message = message
        self.path = None if path is None else str(path)
        super().__init__(f"{self.path}: {message}" if self.path else message)


class FormatError(MocaptkError):
    """An input file is unreadable, of no known layout, or internally inconsistent."""


class UnsupportedFormatError(FormatError):
    """An input or output format that mocaptk does not handle (names the ones it does)."""


class OutputExistsError(MocaptkError):
    """The output file exists and overwriting was not asked for."""


class SameFileError(MocaptkError):
    """The output would overwrite the input."""


class ConfigError(MocaptkError):
    """A configuration or definition file (TOML) that is missing, not valid TOML, or has
    unknown keys."""


class DataError(MocaptkError):
    """The data itself is unusable for the requested operation (shape, NaN, units)."""


class MissingMarkersError(DataError):
    """The recording lacks markers (or landmarks) that a stage needs; the message names
    them. ``retarget`` raises it before the gap rebuild starts."""


class MocaptkWarning(UserWarning):
    """A recoverable oddity in the input (duplicate labels, assumed frame rate, ...)."""

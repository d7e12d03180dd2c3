"""The one place where numbers read from a file become counts, sizes, indices and
rates. A file is untrusted: every such number is checked against what the file can
hold before anything is allocated, and refused with the file named."""

from __future__ import annotations

import math

from ..errors import FormatError

MAX_SPAN_FACTOR = 16  # frame numbers may skip frames, not span 16x more than are present


def integer(value, what: str, path, *, low: int = 0, high: int | None = None) -> int:
    """``value`` as an int in ``[low, high]``: finite, integral, in range."""
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise FormatError(f"{what} must be a whole number, not {str(value)[:40]!r}",
                          path=path) from None
    if not math.isfinite(x) or x != int(x):
        raise FormatError(f"{what} must be a whole number, not {str(value)[:40]}", path=path)
    n = int(x)
    if n < low or (high is not None and n > high):
        rng = f"{low}..{high}" if high is not None else f">= {low}"
        raise FormatError(f"{what} is {n}, outside {rng}", path=path)
    return n


def number(value, what: str, path) -> float:
    """A finite number from the file."""
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise FormatError(f"{what} must be a number, not {str(value)[:40]!r}",
                          path=path) from None
    if not math.isfinite(x):
        raise FormatError(f"{what} must be finite, not {x}", path=path)
    return x


def rate(value, what: str, path) -> float:
    """A sampling rate [Hz]: finite and positive."""
    x = number(value, f"{what} (Hz)", path)
    if x <= 0:
        raise FormatError(f"{what} must be a positive number of Hz, not {x}", path=path)
    return x


def frame_span(first: int, last: int, present: int, what: str, path) -> int:
    """The number of frames ``first..last`` spans, checked against the ``present`` frames
    the file holds (a corrupt frame number would otherwise allocate gigabytes)."""
    span = last - first + 1
    if span < 0 or span > MAX_SPAN_FACTOR * max(present, 1) + 1000:
        raise FormatError(f"{what} run from {first} to {last}, {span} frames, but the file "
                          f"holds {present}: a corrupt frame number", path=path)
    return span

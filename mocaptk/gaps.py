"""Runs of missing samples ("gaps"), found with array operations over all markers, and
runs of True in one mask."""

from __future__ import annotations

import numpy as np


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of every run of True in a 1-D boolean ``mask``, in order (``stop``
    past the run's last index)."""
    edges = np.flatnonzero(np.diff(np.r_[0, np.asarray(mask).astype(np.int8), 0]))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2])]


def gap_runs(missing: np.ndarray) -> list[tuple[int, int, int]]:
    """Every gap in a (T, M) boolean mask as (marker, start frame index, length)."""
    T, M = missing.shape
    padded = np.zeros((T + 2, M), dtype=np.int8)
    padded[1:-1] = missing
    d = np.diff(padded, axis=0)
    s_t, s_m = np.nonzero(d == 1)
    e_t, e_m = np.nonzero(d == -1)
    so = np.lexsort((s_t, s_m))
    eo = np.lexsort((e_t, e_m))
    return [(int(m), int(s), int(e - s)) for m, s, e in zip(s_m[so], s_t[so], e_t[eo])]


def longest_gaps(missing: np.ndarray) -> np.ndarray:
    """Length in frames of the longest gap of each marker, shape (M,)."""
    out = np.zeros(missing.shape[1], dtype=np.int64)
    for m, _, n in gap_runs(missing):
        out[m] = max(out[m], n)
    return out

"""Butterworth low-pass designs, cached: the pipeline designs the same few for every trial
(a batch: thousands of times), and scipy takes about 0.35 ms a design."""

from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=64)
def _design(order: int, cutoff: float, rate: float) -> np.ndarray:
    from scipy import signal

    return signal.butter(order, cutoff, fs=rate, output="sos")


def lowpass_sos(order: int, cutoff: float, rate: float) -> np.ndarray:
    """scipy's ``butter(order, cutoff, fs=rate, output="sos")``, a copy of the cached
    design (scipy's filters want a writable array)."""
    return _design(int(order), float(cutoff), float(rate)).copy()

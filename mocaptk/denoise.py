"""Marker noise removal before the IK: a zero-lag Butterworth low-pass of the positions.

Biomechanics practice (Winter; Vicon's and Visual3D's pipelines) filters marker
trajectories, not joint angles, at about 6 Hz: the joint angles are non-linear in the
markers, and a short segment (the hand: wrist centre to finger marker, a few cm) turns
millimetres of noise into tens of degrees of direction, which no later filter undoes once
an angle has wrapped or an IK branch has flipped. Each marker is filtered over each run
of frames where it is seen (gaps stay gaps); a run too short to pad is left as it is.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from .butter import lowpass_sos
from .errors import MocaptkError
from .gaps import runs
from .markers import Markers

CUTOFF_HZ = 6.0
ORDER = 2  # forward-backward: 4th order in effect, as the biomechanics default


def lowpass(markers: Markers, *, cutoff: float = CUTOFF_HZ, order: int = ORDER,
            columns=None) -> Markers:
    """``markers`` low-passed at ``cutoff`` [Hz] (Butterworth, forward and backward: no
    lag); NaN samples stay NaN. ``columns``: only these markers (the ones the IK reads),
    the others as they were."""
    rate = float(markers.rate)
    if not 0 < cutoff < rate / 2:
        raise MocaptkError(f"marker cut-off {cutoff} Hz must lie between 0 and half the "
                           f"rate ({rate / 2:.1f} Hz)", path=markers.source or None)
    sos = lowpass_sos(order, cutoff, rate)
    pad = 3 * (2 * len(sos) + 1)
    cols = np.arange(markers.n_markers) if columns is None else np.asarray(sorted(columns),
                                                                          dtype=int)
    out = markers.positions.copy()
    x = out[:, cols]
    ok = np.isfinite(x).all(2)
    if ok.all():
        if len(x) > pad:
            out[:, cols] = signal.sosfiltfilt(sos, x, axis=0, padlen=pad)
    else:
        for k, m in enumerate(cols):
            for a, b in runs(ok[:, k]):
                if b - a > pad:
                    out[a:b, m] = signal.sosfiltfilt(sos, x[a:b, k], axis=0, padlen=pad)
    return markers.with_stage("denoise", {
        "filter": "butterworth", "cutoff_hz": cutoff, "order": order, "zero_phase": True,
        "markers": [markers.labels[i] for i in cols] if columns is not None else "all"},
        positions=out)

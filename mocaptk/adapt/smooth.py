"""Smoothing of joint trajectories (SPEC section 4, paper 001 eq. 24).

* :func:`moving_average`: paper 001's Direct Form II filter, ``a = [1]``,
  ``b = [1/taps] * taps`` (a 4-tap moving average, lag 1.5 frames when causal). Off-line
  the zero-phase version (forward and backward, ``scipy.signal.filtfilt``) is the default.
* :class:`MovingAverage`: the causal filter for real time, one frame at a time, its state
  carried between calls (``scipy.signal.lfilter`` with ``zi``).
* :func:`butterworth`: zero-lag low-pass (4th order, 6 Hz by default: biomechanics
  practice), ``scipy.signal.butter`` + ``filtfilt``.

No NaN in, none out: a trajectory with holes is refused (see ``split_finite``).
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from ..butter import lowpass_sos
from ..errors import MocaptkError
from ..trajectory import JointTrajectory


def _pad(n: int, taps: int) -> int:
    return max(0, min(3 * taps, n - 1))


def moving_average(traj: JointTrajectory, *, taps: int = 4,
                   zero_phase: bool = True) -> JointTrajectory:
    """The ``taps``-tap moving average of every joint (causal when ``zero_phase=False``:
    the first frames start from the first value, as a filter at rest on it). One tap
    returns the trajectory unchanged."""
    if taps < 1:
        raise MocaptkError(f"taps must be at least 1, not {taps}")
    traj.require_finite("smoothing")
    b, a = np.full(taps, 1.0 / taps), np.array([1.0])
    q = traj.positions
    if taps == 1:  # a one-tap average is the signal itself (scipy refuses it)
        out = q.copy()
    elif zero_phase:
        out = signal.filtfilt(b, a, q, axis=0, padlen=_pad(len(q), taps)) if len(q) > 1 else q
    else:
        zi = signal.lfilter_zi(b, a)[:, None] * q[:1]
        out, _ = signal.lfilter(b, a, q, axis=0, zi=zi)
    return traj.with_stage("smooth", {"filter": "moving_average", "taps": taps,
                                       "zero_phase": zero_phase}, positions=out)


def butterworth(traj: JointTrajectory, *, cutoff: float = 6.0, order: int = 4) -> JointTrajectory:
    """Zero-lag Butterworth low-pass at ``cutoff`` [Hz] (forward-backward: the magnitude
    response is squared, so the -3 dB point sits a little below ``cutoff``)."""
    traj.require_finite("smoothing")
    rate = traj.rate
    if not 0 < cutoff < rate / 2:
        raise MocaptkError(f"cutoff {cutoff} Hz must lie between 0 and half the rate "
                           f"({rate / 2:.1f} Hz)")
    sos = lowpass_sos(order, cutoff, rate)
    q = traj.positions
    out = signal.sosfiltfilt(sos, q, axis=0, padlen=_pad(len(q), 3 * order)) if len(q) > 1 else q
    return traj.with_stage("smooth", {"filter": "butterworth", "cutoff_hz": cutoff,
                                       "order": order}, positions=out)


class MovingAverage:
    """Causal moving average for streaming, per joint; state carried between frames.

    >>> f = MovingAverage(n_joints=2)
    >>> f.step(np.array([1.0, 2.0]))    # the first frame primes the state
    array([1., 2.])
    """

    def __init__(self, n_joints: int, *, taps: int = 4):
        self.b = np.full(taps, 1.0 / taps)
        self._b_mid = self.b[1:-1, None]
        self.zi = None
        self.n = n_joints

    def step(self, q: np.ndarray) -> np.ndarray:
        """The filtered frame, shape (J,): a new array. The same arithmetic as
        ``lfilter`` (transposed direct form II) on one sample, without its call cost."""
        q = np.asarray(q, dtype=float).reshape(self.n)
        if len(self.b) == 1:
            return q.copy()
        z = self.zi
        if z is None:
            z = self.zi = signal.lfilter_zi(self.b, [1.0])[:, None] * q
        out = self.b[0] * q + z[0]
        z[:-1] = self._b_mid * q + z[1:]
        z[-1] = self.b[-1] * q
        return out

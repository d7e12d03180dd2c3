"""Real-time gap filling (paper 001, on-line mode): only the past is known.

:class:`CausalFiller` is fed one frame at a time. A marker that disappears is placed
from the visible markers of its cluster when at least three are seen (their shape taken
from the last frame where the whole cluster was seen), else extrapolated from its last
samples with a velocity that decays, so a long dropout does not fly off. When the
marker comes back, the output does not jump to it: the difference between the estimate
and the measurement fades out over ``blend`` seconds. Nothing here looks ahead: the
output for frame t depends on frames up to t only. The step is one compiled kernel
(:func:`.kernels.causal_step`), the same off-line and in real time.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError
from ..markers import Markers
from .combine import frames_of, resolve_markerset
from .kernels import causal_step, new_state
from .report import FILL_CODES


class CausalFiller:
    """Stateful on-line filler for a fixed list of markers.

    Args:
        labels: The marker labels, in the order of the frames fed to :meth:`step`.
        rate: Frame rate in [Hz].
        markerset: Supplies the clusters used as rigid donors: ``"auto"``, a name, a
            path, a :class:`~mocaptk.rebuild.markerset.MarkerSet`, or None.
        blend: Time over which a returning marker's estimate fades onto the
            measurement, in [s].
        damping: Time constant of the decay of the extrapolation velocity, in [s].
        max_gap: Longest extrapolation (without donors) before the output is NaN:
            seconds or a string such as ``"0.5s"``; None for no limit.
        smoothing: Weight of the newest frame in the velocity estimate, in (0, 1].
    """

    def __init__(self, labels, rate: float, *, markerset="auto", blend: float = 0.1,
                 damping: float = 0.2, max_gap="0.5s", smoothing: float = 0.5) -> None:
        self.labels = tuple(labels)
        self.rate = float(rate)
        M = len(self.labels)
        ms = resolve_markerset(markerset, self.labels)
        clusters = []
        if ms is not None:
            cols = ms.match(self.labels)
            for cl in ms.clusters:
                idx = [cols[s] for s in cl.markers if s in cols]
                if len(idx) >= 4:  # a target plus at least three donors
                    clusters.append(idx)
        self._members = np.zeros((len(clusters), M), dtype=bool)
        for c, idx in enumerate(clusters):
            self._members[c, idx] = True
        self._blend_frames = max(1, int(round(blend * self.rate)))
        self._decay = float(np.exp(-1.0 / (damping * self.rate))) if damping > 0 else 0.0
        gap = frames_of(max_gap, self.rate)
        self._max_gap_frames = -1 if gap is None else int(gap)
        self._alpha = float(smoothing)
        self._markerset = ms
        self.markerset = ms.name if ms else None
        self._options = {"blend": blend, "damping": damping, "max_gap": max_gap,
                         "smoothing": smoothing}
        self._measured = np.zeros(M, dtype=np.int8)
        self._measured.flags.writeable = False
        self.reset()

    def subset(self, columns) -> tuple[CausalFiller, np.ndarray]:
        """A filler for just the markers ``columns`` need: those columns and every member
        of a cluster that holds one of them (its rigid donors). Its output for those
        markers is this filler's, at the cost of the markers kept. Returns the filler and
        the columns it keeps (sorted), to take from each frame."""
        need = np.zeros(len(self.labels), dtype=bool)
        need[list(columns)] = True
        if self._members.shape[0]:
            need |= self._members[self._members[:, need].any(axis=1)].any(axis=0)
        keep = np.flatnonzero(need)
        sub = CausalFiller([self.labels[i] for i in keep], self.rate,
                           markerset=self._markerset, **self._options)
        return sub, keep

    def reset(self) -> None:
        """Forget the past (start of a new take)."""
        self.state = new_state(len(self.labels), self._members.shape[0])
        self.filled = self._measured

    def warm(self) -> None:
        """Compile (or load from the cache) the step's kernel on a missing frame; the
        filler's state is left as it was."""
        state, filled = self.state, self.filled
        self.state = new_state(len(self.labels), self._members.shape[0])
        self.step(np.full((len(self.labels), 3), np.nan))
        self.state, self.filled = state, filled

    def step(self, frame: np.ndarray) -> np.ndarray:
        """Take one frame, shape (M, 3) in metres with NaN where missing; return it filled.

        The codes of what filled each marker (see :data:`FILL_CODES`: 0 measured,
        ``causal`` extrapolated or blending back, ``rigid`` from its cluster) are left
        in :attr:`filled`. A marker never seen yet, or lost for longer than ``max_gap``
        with no donors, stays NaN.
        """
        x = np.ascontiguousarray(frame, dtype=np.float64)
        if x.shape != self.state.last.shape:
            raise DataError(f"frame must have shape {self.state.last.shape}, got {x.shape}")
        out = np.empty_like(x)
        codes = np.empty(x.shape[0], dtype=np.int8)
        causal_step(x, out, codes, *self.state, self._members, self._blend_frames,
                    self._decay, self._max_gap_frames, self._alpha)
        self.filled = codes
        return out


def fill_causal(markers: Markers, **options) -> Markers:
    """Run a :class:`CausalFiller` over a recording, as a real-time system would see it.

    Args:
        markers: The recording.
        **options: Passed to :class:`CausalFiller`.

    Returns:
        The filled markers, ``filled_by`` set from the filler's codes.
    """
    filler = CausalFiller(markers.labels, markers.rate, **options)
    out = np.empty_like(markers.positions)
    codes = np.zeros(markers.positions.shape[:2], dtype=np.int8)
    for t in range(markers.n_frames):
        out[t] = filler.step(markers.positions[t])
        codes[t] = filler.filled
    return markers.replace(
        positions=out, filled_by=codes, fill_methods={v: k for k, v in FILL_CODES.items()},
    ).with_stage("rebuild", {"method": "causal", "markerset": filler.markerset})

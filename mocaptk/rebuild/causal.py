"""Real-time gap filling (paper 001, on-line mode): only the past is known.

:class:`CausalFiller` is fed one frame at a time. A marker that disappears is placed
from the visible markers of its cluster when at least three are seen (their shape taken
from the last frame where the whole cluster was seen), else extrapolated from its last
samples with a velocity that decays, so a long dropout does not fly off. When the
marker comes back, the output does not jump to it: the difference between the estimate
and the measurement fades out over ``blend`` seconds. Nothing here looks ahead: the
output for frame t depends on frames up to t only.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError
from ..markers import Markers
from .combine import frames_of, resolve_markerset
from .report import FILL_CODES
from .rigid import kabsch

_MEASURED, _CAUSAL, _RIGID = 0, FILL_CODES["causal"], FILL_CODES["rigid"]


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
        self._max_gap = frames_of(max_gap, self.rate)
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
        M, C = len(self.labels), self._members.shape[0]
        self._last = np.full((M, 3), np.nan)  # last output
        self._prev = np.full((M, 3), np.nan)  # last measurement
        self._prev_seen = np.zeros(M, dtype=bool)
        self._vel = np.zeros((M, 3))
        self._gap = np.zeros(M, dtype=np.int64)  # frames missing so far
        self._offset = np.zeros((M, 3))
        self._blend_left = np.zeros(M, dtype=np.int64)
        self._ref = np.full((C, M, 3), np.nan)  # last frame each cluster was whole
        self._ref_age = np.zeros(C, dtype=np.int64)  # frames since then
        self._rigid_offset = np.zeros((M, 3))
        self.filled = self._measured
        self._steady = False  # last frame whole and nothing blending back

    def step(self, frame: np.ndarray) -> np.ndarray:
        """Take one frame, shape (M, 3) in metres with NaN where missing; return it filled.

        The codes of what filled each marker (see :data:`FILL_CODES`: 0 measured,
        ``causal`` extrapolated or blending back, ``rigid`` from its cluster) are left
        in :attr:`filled`. A marker never seen yet, or lost for longer than ``max_gap``
        with no donors, stays NaN.
        """
        x = np.asarray(frame, dtype=np.float64)
        if x.shape != self._last.shape:
            raise DataError(f"frame must have shape {self._last.shape}, got {x.shape}")
        if self._steady and np.isfinite(x).all():
            return self._step_whole(x)
        seen = np.isfinite(x).all(axis=1)
        out = x.copy()
        codes = np.zeros(len(self.labels), dtype=np.int8)
        both = seen & self._prev_seen
        if both.any():
            a = self._alpha
            self._vel[both] = (1 - a) * self._vel[both] + a * (x[both] - self._prev[both])
        miss = ~seen
        if miss.any():
            self._fill_missing(x, seen, miss, out, codes)
        back = seen & (self._gap > 0)
        if back.any():  # a marker returns: start fading this frame's estimate onto it
            est = self._last[back] + self._vel[back] * self._decay
            was_rigid = self.filled[back] == _RIGID
            if was_rigid.any():
                i = np.flatnonzero(back)[was_rigid]
                r, _ = self._rigid(i, x, seen & ~back)
                fine = np.isfinite(r).all(axis=1)
                est[np.flatnonzero(was_rigid)[fine]] = r[fine] + self._rigid_offset[i[fine]]
            self._offset[back] = np.where(np.isfinite(est), est - x[back], 0.0)
            self._blend_left[back] = self._blend_frames
            self._vel[back] = 0.0  # the next velocity comes from measurements only
        fading = seen & (self._blend_left > 0)
        if fading.any():
            k = (self._blend_left[fading] / (self._blend_frames + 1))[:, None]
            out[fading] = x[fading] + k * self._offset[fading]
            codes[fading] = _CAUSAL
            self._blend_left[fading] -= 1
        if self._members.shape[0]:
            whole = ~(self._members & miss[None, :]).any(axis=1)
            self._ref_age += 1
            if whole.any():
                self._ref[whole] = x[None, :, :]
                self._ref_age[whole] = 0
        self._gap = np.where(seen, 0, self._gap + 1)
        self._prev = np.where(seen[:, None], x, self._prev)
        self._prev_seen = seen
        self._last = out
        self.filled = codes
        self._steady = bool(seen.all()) and not self._blend_left.any()
        return out

    def _step_whole(self, x: np.ndarray) -> np.ndarray:
        """:meth:`step` when this frame and the last are whole and nothing blends back:
        the same updates, without the masks (the common case, kept cheap for real time)."""
        a = self._alpha
        self._vel = (1 - a) * self._vel + a * (x - self._prev)
        if self._members.shape[0]:
            self._ref[:] = x[None, :, :]
            self._ref_age[:] = 0
        self._prev = self._last = x.copy()
        self.filled = self._measured
        return x.copy()

    def _fill_missing(self, x, seen, miss, out, codes) -> None:
        idx = np.flatnonzero(miss)
        est, clusters = self._rigid(idx, x, seen)
        rigid = np.zeros(len(self.labels), dtype=bool)
        ok = np.isfinite(est).all(axis=1)
        if ok.any():
            i, c = idx[ok], clusters[ok]
            # A cluster whole in the previous frame has that frame as its shape: no offset.
            new = (self.filled[i] != _RIGID) & (self._ref_age[c] > 0)
            self._rigid_offset[i[self.filled[i] != _RIGID]] = 0.0
            if new.any():
                # Carry the cluster's deformation at the last frame, so the switch does
                # not jump: the same cluster placed the marker there with this error.
                last = self._last
                prev, _ = self._rigid(i[new], last, np.isfinite(last).all(axis=1),
                                      clusters=c[new])
                off = last[i[new]] - prev
                self._rigid_offset[i[new]] = np.where(np.isfinite(off), off, 0.0)
            out[i] = est[ok] + self._rigid_offset[i]
            codes[i] = _RIGID
            rigid[i] = True
        extra = miss & ~rigid
        if extra.any():
            self._vel[extra] *= self._decay
            e = self._last[extra] + self._vel[extra]
            if self._max_gap is not None:
                e[self._gap[extra] >= self._max_gap] = np.nan
            out[extra] = e
            codes[extra] = np.where(np.isfinite(e).all(axis=1), _CAUSAL, 0)
        self._blend_left[miss] = 0

    def _rigid(self, idx, x, seen, clusters=None):
        """Rigid estimates of markers ``idx`` in frame ``x``, all in one batched fit.

        Each marker uses its cluster with the most visible donors (at least three), or
        the given ``clusters``. Returns (K, 3) estimates, NaN where none is possible,
        and the clusters used (-1 for none).
        """
        K = idx.size
        est = np.full((K, 3), np.nan)
        if self._members.shape[0] == 0 or K == 0:
            return est, np.full(K, -1)
        if clusters is None:
            have = self._members & seen[None, :]  # (C, M)
            count = have.sum(axis=1)
            usable = self._members[:, idx] & np.isfinite(self._ref[:, idx, 0])  # (C, K)
            score = np.where(usable, count[:, None], -1)
            clusters = np.argmax(score, axis=0)
            clusters[score[clusters, np.arange(K)] < 3] = -1
        good = clusters >= 0
        if not good.any():
            return est, clusters
        i, c = idx[good], clusters[good]
        w = (self._members[c] & seen[None, :]).astype(float)  # (k, M)
        w[np.arange(i.size), i] = 0.0
        enough = w.sum(axis=1) >= 3
        if not enough.any():
            clusters[good] = -1
            return est, clusters
        ref = self._ref[c]
        R, t = kabsch(ref, np.broadcast_to(x, ref.shape), w)
        got = np.einsum("kij,kj->ki", R, ref[np.arange(i.size), i]) + t
        got[~enough] = np.nan
        est[good] = got
        return est, clusters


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

"""What is missing and what looks wrong, before anything is filled.

"Model validity" (SPEC section 1): per marker the missing fraction and every gap.
"Body model rigidity": frames where a rigid cluster's pairwise distances leave their
usual values, which is how a marker swap or a mislabel shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..gaps import gap_runs
from ..markers import Markers
from .markerset import MarkerSet


@dataclass(frozen=True)
class MarkerGaps:
    """Missing samples of one marker.

    Attributes:
        label: The marker.
        missing_fraction: Missing frames over all frames, in [0, 1].
        gaps: ``(start, length)`` of every gap, start as a 0-based frame index.
    """

    label: str
    missing_fraction: float
    gaps: tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class RigidityFlag:
    """A run of frames where a rigid cluster deformed.

    Attributes:
        cluster: The cluster's name.
        start: First flagged frame (0-based index).
        length: Number of frames.
        pair: The two labels whose distance moved most.
        deviation: Largest departure of that distance from its median, in [m].
    """

    cluster: str
    start: int
    length: int
    pair: tuple[str, str]
    deviation: float


def marker_gaps(markers: Markers) -> tuple[MarkerGaps, ...]:
    """Missing fraction and gaps of every marker."""
    missing = markers.missing
    runs: dict[int, list] = {}
    for m, s, n in gap_runs(missing):
        runs.setdefault(m, []).append((s, n))
    frac = missing.mean(axis=0) if markers.n_frames else np.zeros(markers.n_markers)
    return tuple(MarkerGaps(lab, float(frac[i]), tuple(runs.get(i, ())))
                 for i, lab in enumerate(markers.labels))


def rigidity_flags(markers: Markers, markerset: MarkerSet | None, *,
                   tolerance: float = 0.01) -> tuple[RigidityFlag, ...]:
    """Runs of frames where a rigid cluster's pairwise distances leave their median.

    Args:
        markers: The data.
        markerset: Supplies the clusters; only those declared ``rigid`` are checked.
        tolerance: Allowed departure of a distance from its median, in [m].
    """
    if markerset is None:
        return ()
    cols = markerset.match(markers.labels)
    flags = []
    for cl in markerset.clusters:
        present = [m for m in cl.markers if m in cols]
        if not cl.rigid or len(present) < 2:
            continue
        idx = [cols[m] for m in present]
        a, b = np.triu_indices(len(idx), 1)
        p = markers.positions[:, idx]
        d = np.linalg.norm(p[:, a] - p[:, b], axis=-1)  # (T, pairs)
        ok = np.isfinite(d).any(axis=0)
        dev = np.zeros_like(d)
        if ok.any():
            dev[:, ok] = np.abs(d[:, ok] - np.nanmedian(d[:, ok], axis=0))
        dev = np.where(np.isfinite(dev), dev, 0.0)
        bad = (dev > tolerance).any(axis=1)
        for _, s, n in gap_runs(bad[:, None]):
            k = int(np.argmax(dev[s:s + n].max(axis=0)))
            flags.append(RigidityFlag(cl.name, s, n, (present[a[k]], present[b[k]]),
                                      float(dev[s:s + n, k].max())))
    return tuple(flags)

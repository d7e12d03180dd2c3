"""The combined rebuilder: every gap filled by the methods its length and donors allow.

For each gap the candidates are the continuity splines (gaps up to ``max_gap``, from
both sides), the rigid fill from cluster donors (or the parallelogram rule when the
cluster's shape cannot be learned), the low-rank fill from correlated neighbours, and,
for gaps of 24 frames or more where the marker's own cluster cannot place it (a whole
limb occluded) and for every gap of 60 frames or more, the kinematic and whole-body fills of
:mod:`.kinematic`. Each candidate is made to meet the measured samples beside the gap,
so nothing steps. They are then averaged with weights learned on the trial itself, per
gap (in the spirit of Tits et al. 2018): stretches of the same marker and length, where
it was measured, are hidden in that gap's situation, every candidate fills them, and
their errors there give the weights and the fill's expected accuracy
(:mod:`.solver`).
"""

from __future__ import annotations

import re

import numpy as np

from ..errors import DataError
from ..gaps import gap_runs
from ..markers import Markers
from .detect import marker_gaps, rigidity_flags
from .distance import constrain_distance, reference_radius
from .markerset import MarkerSet, choose_markerset, load_markerset
from .report import FILL_CODES, METHODS, RebuildReport
from .solver import GapSolver

#: The candidates each ``method`` tries; a candidate's name before ":" is its family,
#: the code written into ``filled_by``.
_CANDIDATES = {
    "auto": ("spline:smooth", "spline:cubic", "spline:quintic", "rigid:ends", "rigid:mean",
             "parallelogram", "lowrank", "kinematic", "body"),
    "spline": ("spline:smooth",), "rigid": ("rigid:ends", "parallelogram"),
    "lowrank": ("lowrank",), "linear": ("linear",),
}
def frames_of(value, rate: float) -> int | None:
    """A duration as a number of frames.

    Args:
        value: None (no limit); a number of seconds; or a string: ``"0.5s"``,
            ``"250ms"``, ``"40"`` or ``"40f"`` (frames).
        rate: Frame rate in [Hz].
    """
    if value is None:
        return None
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        seconds = float(value)
    else:
        m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*(s|ms|f|frames?)?\s*", str(value))
        if not m:
            raise DataError(f"cannot read the duration {value!r}: give seconds ('0.5s'), "
                            "milliseconds ('250ms') or frames ('40' or '40f')")
        number, unit = float(m.group(1)), m.group(2) or "f"
        if unit.startswith("f"):
            return int(number)
        seconds = number / 1000.0 if unit == "ms" else number
    if seconds < 0:
        raise DataError(f"a duration cannot be negative: {value!r}")
    return int(round(seconds * rate))


def resolve_markerset(markerset, labels) -> MarkerSet | None:
    """``"auto"`` (best built-in match), None, a name, a path or a :class:`MarkerSet`."""
    if markerset is None or isinstance(markerset, MarkerSet):
        return markerset
    if markerset == "auto":
        return choose_markerset(labels)
    if markerset == "none":
        return None
    return load_markerset(markerset)


def rebuild(markers: Markers, *, markerset="auto", method: str = "auto",
            max_gap="0.5s", max_donor_gap=None, degree: int = 3,
            extrapolate: bool = False, constraints: bool = True, cv_windows: int = 4,
            rigidity_tolerance: float = 0.01,
            progress=None) -> tuple[Markers, RebuildReport]:
    """Fill the gaps of ``markers``; the input is not modified.

    Args:
        markers: The recording.
        markerset: ``"auto"`` (the built-in set that matches the labels), a built-in
            name, a path to a TOML marker set, a :class:`MarkerSet`, or None (donors
            chosen from the data only).
        method: ``"auto"`` (the weighted combination), or one family alone:
            ``"spline"``, ``"rigid"`` (with the parallelogram rule), ``"lowrank"``,
            ``"linear"``.
        max_gap: Longest gap bridged by continuity (spline, linear): seconds, or a
            string such as ``"0.5s"`` or ``"40f"``; None for no limit.
        max_donor_gap: Longest gap filled from other markers (rigid, low-rank); None
            (the default) for no limit, since their error does not grow with length.
        degree: Spline degree, 3 or 5.
        extrapolate: Let the spline extend the trajectory at the trial's ends.
        constraints: Apply the marker set's distance constraints to filled samples.
        cv_windows: Measured stretches hidden per gap to weigh the methods and
            estimate the expected error (at most 2 for a single ``method``).
        rigidity_tolerance: Allowed change of a rigid cluster's distances, in [m].
        progress: Called as ``progress(done, total)`` after each gap (a long trial
            takes a while: 30,000 frames x 44 markers with 5 % missing, 3,177 gaps,
            about 25 s).

    Returns:
        The rebuilt markers (``filled_by`` marks every filled sample; filled samples
        get residual 0, the C3D code for an interpolated point) and the report.
    """
    if method not in METHODS:
        raise DataError(f"unknown rebuild method {method!r}; choose from {', '.join(METHODS)}")
    ms = resolve_markerset(markerset, markers.labels)
    params = {"markerset": ms.name if ms else None, "method": method,
              "max_gap": str(max_gap) if max_gap is not None else None,
              "max_donor_gap": str(max_donor_gap) if max_donor_gap is not None else None,
              "degree": degree, "extrapolate": extrapolate, "constraints": constraints}
    solver = GapSolver(markers, ms, wanted=_CANDIDATES[method], degree=degree,
                     extrapolate=extrapolate, max_gap=frames_of(max_gap, markers.rate),
                     max_donor_gap=frames_of(max_donor_gap, markers.rate),
                     # One family alone needs them only for its expected error.
                     cv_windows=cv_windows if method == "auto" else min(cv_windows, 2))
    out = markers.positions.copy()
    codes, table = _initial_codes(markers)
    fills = []
    runs = gap_runs(~solver.seen)
    for m, s, n in runs:
        fill, values = solver.fill(m, s, s + n)
        fills.append(fill)
        if progress is not None:
            progress(len(fills), len(runs))
        if values is not None:
            done = np.isfinite(values).all(axis=1)
            out[s:s + n, m][done] = values[done]
            codes[s:s + n, m][done] = table[fill.method]
    adjusted = _apply_constraints(markers, ms, out, codes, solver.seen) if constraints else {}
    residuals = markers.residuals
    if residuals is not None:
        residuals = np.where(np.isnan(residuals) & (codes > 0), 0.0, residuals)
    report = RebuildReport(
        markerset=ms.name if ms else None, params=params, markers=marker_gaps(markers),
        rigidity=rigidity_flags(markers, ms, tolerance=rigidity_tolerance),
        fills=tuple(fills), distance_adjusted=adjusted)
    rebuilt = markers.replace(
        positions=out, residuals=residuals, filled_by=codes,
        fill_methods={code: name for name, code in sorted(table.items(), key=lambda kv: kv[1])},
    ).with_stage("rebuild", {**params, "filled_samples": report.filled_samples(),
                               "left_missing": report.left_missing()})
    return rebuilt, report


def _initial_codes(markers: Markers) -> tuple[np.ndarray, dict[str, int]]:
    """``filled_by`` of the input re-coded onto :data:`FILL_CODES`, and the code table
    (the standard codes plus any names an earlier tool used)."""
    table = dict(FILL_CODES)
    codes = np.zeros((markers.n_frames, markers.n_markers), dtype=np.int8)
    if markers.filled_by is None:
        return codes, table
    for code in np.unique(markers.filled_by):
        name = markers.fill_methods.get(int(code), "measured" if code == 0 else f"method{code}")
        table.setdefault(name, max(16, max(table.values()) + 1))
        codes[markers.filled_by == code] = table[name]
    return codes, table


def _apply_constraints(markers, ms, out, codes, seen) -> dict[str, int]:
    if ms is None:
        return {}
    cols = ms.match(markers.labels)
    adjusted = {}
    for dc in ms.distances:
        if dc.marker not in cols or not all(c in cols for c in dc.centre):
            continue
        j, centre = cols[dc.marker], [cols[c] for c in dc.centre]
        filled = np.flatnonzero((codes[:, j] > 0) & ~seen[:, j])  # this run's fills only
        r0 = reference_radius(markers.positions, seen, j, centre, frames=filled)
        if r0 is None or filled.size == 0:
            continue
        o = out[filled][:, centre].mean(axis=1)
        new = constrain_distance(out[filled, j], o, r0, dc.eps)
        moved = np.linalg.norm(new - out[filled, j], axis=1) > 1e-12
        out[filled, j] = np.where(np.isfinite(new), new, out[filled, j])
        if moved.any():
            adjusted[markers.labels[j]] = int(moved.sum())
    return adjusted

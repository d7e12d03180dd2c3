"""What a rebuild did, gap by gap, in a form for people (a table) and for files (JSON)."""

from __future__ import annotations

import dataclasses
from collections import Counter
from dataclasses import dataclass, field

from .detect import MarkerGaps, RigidityFlag

#: Stable codes of ``Markers.filled_by``; 0 is a measured sample.
FILL_CODES = {"measured": 0, "linear": 1, "spline": 2, "rigid": 3, "parallelogram": 4,
              "lowrank": 5, "combined": 6, "causal": 7, "kinematic": 8,
              "body": 9}


#: The ``method`` choices of :func:`~mocaptk.rebuild.rebuild`.
METHODS = ("auto", "spline", "rigid", "lowrank", "linear")

@dataclass(frozen=True)
class GapFill:
    """The outcome for one gap.

    Attributes:
        marker: Label of the marker.
        start: First missing frame (0-based index).
        length: Missing frames.
        method: What filled it (a key of :data:`FILL_CODES`), or ``""`` if left missing.
        weights: Method -> weight in a combined fill (sums to 1).
        expected_rmse: Cross-validated error of the fill in [m]: the RMS distance
            (3D) to the truth on stretches of the same length where the marker was
            seen, hidden in the gap's own situation (see :mod:`.solver`), each filled
            with the weights learned on the others; the geometric mean over the
            stretches, corrected by how much more the candidates disagree in the gap
            than on the stretches, at least the marker's noise floor. The typical
            size, not a bound. None when there was no such stretch (or for gaps of
            one or two frames).
        donors: Labels of the markers the fill was built from.
        unfilled: Frames of the gap left missing (donors too few in those frames).
        reason: Why the gap, or part of it, was left missing (empty when filled).
    """

    marker: str
    start: int
    length: int
    method: str = ""
    weights: dict[str, float] = field(default_factory=dict)
    expected_rmse: float | None = None
    donors: tuple[str, ...] = ()
    unfilled: int = 0
    reason: str = ""


@dataclass(frozen=True)
class RebuildReport:
    """Everything found and done by :func:`mocaptk.rebuild.rebuild`.

    Attributes:
        markerset: Name of the marker set applied, or None.
        params: The options used.
        markers: Per marker, the missing fraction and gaps before filling.
        rigidity: Frames where a rigid cluster deformed (possible swaps).
        fills: One entry per gap.
        distance_adjusted: Marker -> filled samples moved by a distance constraint.
    """

    markerset: str | None
    params: dict
    markers: tuple[MarkerGaps, ...]
    rigidity: tuple[RigidityFlag, ...]
    fills: tuple[GapFill, ...]
    distance_adjusted: dict[str, int] = field(default_factory=dict)

    def filled_samples(self) -> dict[str, int]:
        """Method -> samples it filled."""
        c = Counter()
        for f in self.fills:
            if f.method:
                c[f.method] += f.length - f.unfilled
        return dict(c)

    def left_missing(self) -> dict[str, int]:
        """Reason -> samples left missing for it."""
        c = Counter()
        for f in self.fills:
            if not f.method:
                c[f.reason] += f.length
            elif f.unfilled:
                c[f.reason] += f.unfilled
        return dict(c)

    def expected_errors(self) -> list[float]:
        """The cross-validated expected errors [m] of the filled gaps, sorted."""
        return sorted(f.expected_rmse for f in self.fills
                      if f.method and f.expected_rmse is not None)

    def summary(self) -> str:
        """A short table for a terminal."""
        total = sum(f.length for f in self.fills)
        lines = [f"marker set: {self.markerset or 'none (donors chosen from the data)'}",
                 f"gaps: {len(self.fills)} in {sum(1 for m in self.markers if m.gaps)} "
                 f"markers, {total} missing samples"]
        for title, counts, key in (("filled by", self.filled_samples(), "method"),
                                   ("left missing", self.left_missing(), "reason")):
            if counts:
                lines.append(f"  {title:<24}{'gaps':>6}{'samples':>9}")
            for name, n in sorted(counts.items(), key=lambda kv: -kv[1]):
                gaps = sum(1 for f in self.fills if getattr(f, key) == name)
                lines.append(f"  {name:<24}{gaps:>6}{n:>9}")
        rm = self.expected_errors()
        if rm:
            lines.append(f"expected error of the fills (cross-validated 3D RMSE, typical "
                         f"sizes, not bounds): median {1000 * rm[len(rm) // 2]:.1f} mm, "
                         f"worst {1000 * rm[-1]:.1f} mm")
        for marker, n in self.distance_adjusted.items():
            lines.append(f"distance constraint moved {n} filled samples of {marker}")
        if self.rigidity:
            lines.append(f"rigidity: {len(self.rigidity)} runs of frames where a rigid "
                         "cluster deformed (possible marker swaps):")
            for r in self.rigidity[:10]:
                lines.append(f"  {r.cluster}: frames {r.start}-{r.start + r.length - 1}, "
                             f"{r.pair[0]}-{r.pair[1]} off by {1000 * r.deviation:.0f} mm")
            if len(self.rigidity) > 10:
                lines.append(f"  ... and {len(self.rigidity) - 10} more (see the report)")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready form (distances in metres, frames as 0-based indices)."""
        d = dataclasses.asdict(self)
        d["filled_samples"] = self.filled_samples()
        d["left_missing"] = self.left_missing()
        return d

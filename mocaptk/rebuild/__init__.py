"""Marker-gap rebuilding (paper 001, section 3; SPEC sections 1-2).

Pure functions over :class:`~mocaptk.markers.Markers`: :func:`rebuild` fills every gap
with the best combination of continuity, rigid and low-rank fills and returns the new
markers with a :class:`RebuildReport`; :class:`CausalFiller` does the same in real time,
one frame at a time. The single methods are exposed for users who want one of them.
"""

from .causal import CausalFiller, fill_causal
from .combine import METHODS, frames_of, rebuild, resolve_markerset
from .continuity import fill_cubic_global, fill_linear, fill_spline
from .detect import MarkerGaps, RigidityFlag, marker_gaps, rigidity_flags
from .distance import constrain_distance, reference_radius
from .lowrank import LowRankModel, fill_lowrank, fit_lowrank
from .markerset import (Cluster, DistanceConstraint, MarkerSet, builtin_markersets,
                        choose_markerset, load_markerset)
from .report import FILL_CODES, GapFill, RebuildReport
from .rigid import donor_ranking, fill_parallelogram, fill_rigid, kabsch, place

__all__ = [
    "FILL_CODES", "METHODS", "CausalFiller", "fill_causal", "Cluster", "DistanceConstraint", "GapFill",
    "LowRankModel", "MarkerGaps", "MarkerSet", "RebuildReport", "RigidityFlag",
    "builtin_markersets", "choose_markerset", "constrain_distance", "donor_ranking",
    "fill_cubic_global", "fill_linear", "fill_lowrank", "fill_parallelogram", "fill_rigid",
    "fill_spline", "fit_lowrank", "frames_of", "kabsch", "load_markerset", "marker_gaps",
    "place", "rebuild", "reference_radius", "resolve_markerset", "rigidity_flags",
]

"""Marker-gap rebuilding (paper 001, section 3; SPEC sections 1-2).

Pure functions over :class:`~mocaptk.markers.Markers`: :func:`rebuild` fills every gap
with the best combination of continuity, rigid and low-rank fills and returns the new
markers with a :class:`RebuildReport`; :class:`CausalFiller` does the same in real time,
one frame at a time. The single methods are exposed for users who want one of them.
"""

import importlib

#: Where each public name lives; a module is imported on first use (PEP 562), so that
#: ``mocaptk --help`` and ``mocaptk info`` do not pay for scipy.interpolate and numba.
_WHERE = {
    ".causal": ("CausalFiller", "fill_causal"),
    ".combine": ("frames_of", "rebuild", "resolve_markerset"),
    ".continuity": ("fill_cubic_global", "fill_linear", "fill_spline"),
    ".detect": ("MarkerGaps", "RigidityFlag", "marker_gaps", "rigidity_flags"),
    ".distance": ("constrain_distance", "reference_radius"),
    ".lowrank": ("LowRankModel", "fill_lowrank", "fit_lowrank"),
    ".markerset": ("Cluster", "DistanceConstraint", "MarkerSet", "builtin_markersets",
                   "choose_markerset", "load_markerset"),
    ".report": ("FILL_CODES", "METHODS", "GapFill", "RebuildReport"),
    ".rigid": ("donor_ranking", "fill_parallelogram", "fill_rigid", "kabsch", "place"),
}
_MODULE = {name: mod for mod, names in _WHERE.items() for name in names}


def __getattr__(name: str):
    if name not in _MODULE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_MODULE[name], __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_MODULE))


__all__ = sorted(_MODULE)

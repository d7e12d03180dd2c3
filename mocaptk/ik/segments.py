"""An arm's segment directions from Plug-in Gait markers in a recording: the markers
found by the marker set's rules, then :mod:`.kernels.markers` frame by frame (the thorax
frame, the joint centres, the upper arm, forearm, wrist bar and hand; SPEC section 3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import MissingMarkersError
from ..markers import Markers
from ..rebuild.markerset import load_markerset
from .kernels.markers import arm_all

ARM_MARKERS = ("SHO", "ELB", "WRA", "WRB", "FIN")
THORAX_MARKERS = ("LSHO", "RSHO", "T10", "STRN")


def marker_columns(labels, names, *, markerset: str = "plugin_gait_upper"):
    """(name -> column in ``labels``, names not found), matching by the marker set's
    rules (case, aliases) and, for names outside the set, by case alone."""
    found = load_markerset(markerset).match(labels)
    column = {s.upper(): i for i, s in enumerate(labels)}
    cols = {n: found.get(n, column.get(n.upper())) for n in names}
    return {n: i for n, i in cols.items() if i is not None}, [n for n, i in cols.items()
                                                            if i is None]


def pick(markers: Markers, names, *, markerset: str = "plugin_gait_upper") -> dict:
    """Positions (T, 3) of the named markers, matched by the marker set's rules (case,
    aliases). Raises a MissingMarkersError naming the source and the missing labels."""
    cols, missing = marker_columns(markers.labels, names, markerset=markerset)
    if missing:
        raise MissingMarkersError(f"joint angles need markers {', '.join(missing)}, which are not "
                        f"among {', '.join(markers.labels)}", path=markers.source or None)
    return {n: markers.positions[:, i, :] for n, i in cols.items()}


@dataclass(frozen=True)
class ArmVectors:
    """Segment directions of one arm, unit, expressed in the thorax frame. Shape (T, 3).

    Attributes:
        upper: Shoulder to elbow centre.
        fore: Elbow to wrist centre.
        bar: Ulnar to radial wrist marker (LWRB -> LWRA).
        hand: Wrist centre to the finger marker.
        thorax: The thorax frame, (T, 3, 3), lab axes.
        centres: Lab positions (T, 3) of ``shoulder``, ``elbow``, ``wrist``, ``finger``.
    """

    upper: np.ndarray
    fore: np.ndarray
    bar: np.ndarray
    hand: np.ndarray
    thorax: np.ndarray
    centres: dict


def arm_marker_names(letters: str = "LR") -> tuple:
    """The thorax markers and those of the arms ``letters`` (``"L"``, ``"R"``, ``"LR"``)."""
    return THORAX_MARKERS + tuple(s + n for s in letters for n in ARM_MARKERS)


def both_arm_vectors(markers: Markers, sides=("left", "right"), *,
                     shoulder_offset: float = 0.0, elbow_width: float = 0.0) -> dict:
    """:func:`arm_vectors` of several arms, the markers looked up once: side ->
    ArmVectors."""
    letters = [{"left": "L", "right": "R"}[side] for side in sides]
    mk = pick(markers, arm_marker_names(letters))
    return {side: segment_vectors(mk, s, shoulder_offset=shoulder_offset,
                                  elbow_width=elbow_width)
            for side, s in zip(sides, letters)}


def arm_vectors(markers: Markers, side: str, *, shoulder_offset: float = 0.0,
                elbow_width: float = 0.0) -> ArmVectors:
    """The four segment directions of the ``"left"`` or ``"right"`` arm.

    Args:
        shoulder_offset: Plug-in Gait's shoulder offset, [m] (0: SJC = the marker).
        elbow_width: Plug-in Gait's elbow width, [m] (0: EJC = the marker).
    """
    s = {"left": "L", "right": "R"}[side]
    mk = pick(markers, arm_marker_names(s))
    return segment_vectors(mk, s, shoulder_offset=shoulder_offset, elbow_width=elbow_width)


def segment_vectors(mk: dict, s: str, *, shoulder_offset: float = 0.0,
                    elbow_width: float = 0.0) -> ArmVectors:
    """:class:`ArmVectors` of arm ``s`` (``"L"`` or ``"R"``) from marker positions
    ``mk`` (name -> (T, 3)): the thorax markers and that arm's."""
    P = np.stack([mk[n] for n in THORAX_MARKERS] + [mk[s + n] for n in ARM_MARKERS], axis=1)
    D, F0, C = arm_all(np.ascontiguousarray(P, dtype=np.float64), float(shoulder_offset),
                       float(elbow_width), 1.0 if s == "L" else -1.0)
    return ArmVectors(D[:, 0], D[:, 1], D[:, 2], D[:, 3], F0,
                      {"shoulder": C[:, 0], "elbow": C[:, 1], "wrist": C[:, 2],
                       "finger": mk[s + "FIN"]})

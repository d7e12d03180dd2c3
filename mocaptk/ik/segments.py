"""Segment frames and vectors from Plug-in Gait markers (SPEC section 3, paper 001 eq. 4-7,
13 with its typo fixed).

Thorax frame F0 (columns, lab axes): x = unit(LSHO - RSHO) to the subject's left,
z = unit(x cross (T10 - STRN)) up, y = z cross x backward.

Arm vectors (lab axes): upper arm EJC - SJC, forearm WJC - EJC, wrist bar LWRA - LWRB
(radial minus ulnar), hand LFIN - WJC, where WJC = (LWRA + LWRB) / 2 and, by default,
SJC = LSHO and EJC = LELB (the paper's vectors). With subject measurements, as Plug-in
Gait does: SJC = LSHO moved ``shoulder_offset`` down the thorax z axis, and EJC the point
``elbow_width / 2`` medial of LELB on the plane of SJC, EJC, WJC (Plug-in Gait's chord
rule, solved in closed form).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError
from ..markers import Markers
from ..rebuild.markerset import load_markerset
from .subproblems import dot, unit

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
    aliases). Raises a DataError naming the source and the missing labels."""
    cols, missing = marker_columns(markers.labels, names, markerset=markerset)
    if missing:
        src = markers.source or "the markers"
        raise DataError(f"{src}: joint angles need markers {', '.join(missing)}, which are "
                        f"not among {', '.join(markers.labels)}")
    return {n: markers.positions[:, i, :] for n, i in cols.items()}


def to_frame(F: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors ``v`` (T, 3), lab axes, in the frames ``F`` (T, 3, 3) (columns the axes)."""
    return np.einsum("tji,tj->ti", F, v)


def thorax_frame(lsho, rsho, t10, strn) -> np.ndarray:
    """F0 per frame, shape (T, 3, 3): columns x (left), y (back), z (up) in lab axes."""
    x = unit(lsho - rsho)
    z = unit(np.cross(x, t10 - strn))
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=-1)


def chord_centre(marker, proximal, distal, radius: float, lateral_sign: float):
    """Elbow centre ``radius`` from ``marker`` on the plane through the line
    proximal-distal, with ``marker - centre`` normal to that plane (Plug-in Gait's chord).

    ``lateral_sign`` +1 for the left arm, -1 for the right: the marker lies on the side of
    ``(distal - centre) x (centre - proximal)`` times the sign.
    """
    if radius <= 0:
        return marker
    line = unit(distal - proximal)
    foot = proximal + dot(marker - proximal, line)[..., None] * line
    d_vec = marker - foot
    d = np.linalg.norm(d_vec, axis=-1)
    e1 = d_vec / np.where(d > 1e-12, d, np.nan)[..., None]
    e2 = np.cross(line, e1)
    s = np.clip(radius / np.where(d > 1e-12, d, np.nan), -1.0, 1.0)
    cphi = np.sqrt(1.0 - s * s)
    best, score = None, None
    for sign in (1.0, -1.0):
        c = cphi[..., None] * e1 + (sign * s)[..., None] * e2
        centre = foot + (d * cphi)[..., None] * c
        side = dot(marker - centre, np.cross(distal - centre, centre - proximal)) * lateral_sign
        if best is None:
            best, score = centre, side
        else:
            best = np.where((side > score)[..., None], centre, best)
    return best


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
    """:func:`arm_vectors` of several arms, the markers looked up and the thorax frame
    built once: side -> ArmVectors."""
    letters = [{"left": "L", "right": "R"}[side] for side in sides]
    mk = pick(markers, arm_marker_names(letters))
    F0 = thorax_frame(mk["LSHO"], mk["RSHO"], mk["T10"], mk["STRN"])
    return {side: segment_vectors(mk, s, shoulder_offset=shoulder_offset,
                                  elbow_width=elbow_width, thorax=F0)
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
                    elbow_width: float = 0.0, thorax: np.ndarray | None = None) -> ArmVectors:
    """:class:`ArmVectors` of arm ``s`` (``"L"`` or ``"R"``) from marker positions
    ``mk`` (name -> (T, 3)): the thorax markers and that arm's (``thorax``: their frame,
    when already built)."""
    F0 = thorax if thorax is not None else thorax_frame(mk["LSHO"], mk["RSHO"], mk["T10"],
                                                         mk["STRN"])
    sjc = mk[s + "SHO"] - shoulder_offset * F0[..., 2]
    wjc = 0.5 * (mk[s + "WRA"] + mk[s + "WRB"])
    ejc = chord_centre(mk[s + "ELB"], sjc, wjc, 0.5 * elbow_width, 1.0 if s == "L" else -1.0)
    return ArmVectors(*(to_frame(F0, unit(v)) for v in (
        ejc - sjc, wjc - ejc, mk[s + "WRA"] - mk[s + "WRB"], mk[s + "FIN"] - wjc)), F0,
        {"shoulder": sjc, "elbow": ejc, "wrist": wjc, "finger": mk[s + "FIN"]})

"""Hip, knee and ankle joint centres from raw full-body markers, for the marker sets most
recordings use (issue 14; NAO's legs):

* Vicon Plug-in Gait: ``LASI RASI`` and ``LPSI RPSI`` (or ``SACR``), ``LTHI LKNE LTIB
  LANK``, the right side alike;
* the CMU / HDM05 41-marker set: the waist markers ``LFWT RFWT`` (front, about the
  ASIS) and ``LBWT RBWT`` (back, about the PSIS), ``LTHI LKNE LSHN LANK``.

**Hip**: Harrington et al. (2007), from the pelvis width PW (ASIS to ASIS) and depth PD
(mid-ASIS to mid-PSIS), in the pelvis frame at mid-ASIS (x forward, y up, z to the right,
ISB): ``x = -0.24 PD - 9.9 mm``, ``y = -0.30 PW - 10.9 mm``, ``z = +-(0.33 PW + 7.3 mm)``.
The regression is for the bony landmarks; the CMU set's waist markers sit near them,
so its hips are an approximation.

**Knee and ankle**: Plug-in Gait's chord function. The centre J lies in the plane of the
proximal centre A, the wand marker W and the lateral marker M, ``width / 2 + marker
radius`` from M, with the angle A-J-M a right angle, on the side of the line A-M away
from the (lateral) wand: the knee from (hip, THI, KNE) and the knee width, the ankle from
(knee, TIB or SHN, ANK) and the ankle width.

Widths come from the recording when Vicon stored the subject's measurements (C3D
``PROCESSING:LKneeWidth`` ...), else from :class:`LegMeasures`' defaults.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import MissingMarkersError

MARKER_RADIUS = 0.007  # [m] 14 mm markers
SIDES = ("L", "R")


@dataclass(frozen=True)
class LegMeasures:
    """Subject measurements, in [m], per side (``"L"``, ``"R"``)."""

    knee_width: tuple = (0.105, 0.105)
    ankle_width: tuple = (0.075, 0.075)
    marker_radius: float = MARKER_RADIUS
    source: str = "defaults"

    @classmethod
    def of(cls, markers) -> LegMeasures:
        """The recording's own measurements (Vicon's ``PROCESSING`` parameters, in mm:
        ``LKneeWidth``, ``RKneeWidth``, ``LAnkleWidth``, ``RAnkleWidth``,
        ``MarkerDiameter``) where it has them, each value on its own; the defaults for
        the others."""
        proc = ((markers.provenance or {}).get("parameters") or {}).get("PROCESSING") or {}
        proc = {k.upper(): v for k, v in proc.items()}
        d = cls()

        def width(key, default, lo=0.03, hi=0.3):
            try:
                v = float(proc[key]) / 1000.0
            except (KeyError, TypeError, ValueError):
                return default, False
            return (v, True) if lo < v < hi else (default, False)

        knee = [width(f"{s}KNEEWIDTH", d.knee_width[i]) for i, s in enumerate(SIDES)]
        ankle = [width(f"{s}ANKLEWIDTH", d.ankle_width[i]) for i, s in enumerate(SIDES)]
        diameter, has_d = width("MARKERDIAMETER", 2 * d.marker_radius, 0.003, 0.05)
        found = sum(f for _, f in knee + ankle) + has_d
        if not found:
            return d
        source = ("the recording's PROCESSING parameters" if found == 5 else
                  f"{found} of 5 from the recording's PROCESSING parameters, the rest defaults")
        return cls(tuple(v for v, _ in knee), tuple(v for v, _ in ankle), diameter / 2,
                   source)


# marker set -> the roles' markers (per side, without the L/R prefix, or pairs)
MARKER_SETS = {
    "Plug-in Gait": {"asis": "ASI", "psis": ("PSI", "SACR"), "thigh": "THI", "knee": "KNE",
                     "shank": "TIB", "ankle": "ANK"},
    "CMU/HDM05": {"asis": "FWT", "psis": ("BWT", None), "thigh": "THI", "knee": "KNE",
                  "shank": "SHN", "ankle": "ANK"},
}


def leg_markers(labels) -> tuple[str, list]:
    """(marker set's name, the markers it needs) for ``labels``; a :class:`MissingMarkersError`
    that names what is missing when no set is complete."""
    have = {s.upper() for s in labels}
    best = None
    for name, roles in MARKER_SETS.items():
        need = _names(roles, have)
        missing = [n for n in need if n not in have]
        if not missing:
            return name, need
        if best is None or len(missing) < len(best[2]):
            best = (name, need, missing)
    name, _, missing = best
    raise MissingMarkersError(f"no leg markers to place the hips, knees and ankles: the "
                              f"nearest set, {name}, lacks {', '.join(missing)}")


def _names(roles: dict, have: set) -> list:
    out = []
    for s in SIDES:
        out += [s + roles[r] for r in ("asis", "thigh", "knee", "shank", "ankle")]
    pair, single = roles["psis"]
    if all(s + pair in have for s in SIDES) or single is None:
        out += [s + pair for s in SIDES]
    else:
        out.append(single)
    return out


def _unit(v: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.linalg.norm(v, axis=-1, keepdims=True)


def hip_centres(lasi, rasi, psis_mid) -> tuple[np.ndarray, np.ndarray]:
    """Left and right hip centres (T, 3) [m], Harrington et al. (2007)."""
    origin = 0.5 * (lasi + rasi)
    z = _unit(rasi - lasi)                     # to the right
    back = origin - psis_mid
    x = _unit(back - np.sum(back * z, -1, keepdims=True) * z)  # forward
    y = np.cross(z, x)                         # up
    pw = np.linalg.norm(rasi - lasi, axis=-1, keepdims=True)
    pd = np.linalg.norm(back, axis=-1, keepdims=True)
    fwd, up, lat = -0.24 * pd - 0.0099, -0.30 * pw - 0.0109, 0.33 * pw + 0.0073
    base = origin + fwd * x + up * y
    return base - lat * z, base + lat * z


def chord(proximal, wand, marker, offset) -> np.ndarray:
    """Plug-in Gait's chord function (see the module): the joint centre (T, 3)."""
    axis = proximal - marker
    d = np.linalg.norm(axis, axis=-1, keepdims=True)
    u = _unit(axis)
    w = wand - marker
    v = _unit(w - np.sum(w * u, -1, keepdims=True) * u)  # in the plane, toward the wand
    a = offset ** 2 / d
    b = np.sqrt(np.maximum(offset ** 2 - a ** 2, 0.0))
    return marker + a * u - b * v


def leg_centres(points: dict, measures: LegMeasures | None = None) -> dict:
    """``{"L": (hip, knee, ankle), "R": ...}`` (T, 3) [m] from the raw markers ``points``
    (label -> (T, 3), any case), of either marker set."""
    pts = {k.upper(): v for k, v in points.items()}
    name, _ = leg_markers(pts)
    roles = MARKER_SETS[name]
    m = measures or LegMeasures()
    pair, single = roles["psis"]
    psis = (0.5 * (pts["L" + pair] + pts["R" + pair]) if "L" + pair in pts and "R" + pair
            in pts else pts[single])
    hips = hip_centres(pts["L" + roles["asis"]], pts["R" + roles["asis"]], psis)
    out = {}
    for i, s in enumerate(SIDES):
        knee = chord(hips[i], pts[s + roles["thigh"]], pts[s + roles["knee"]],
                     m.knee_width[i] / 2 + m.marker_radius)
        ankle = chord(knee, pts[s + roles["shank"]], pts[s + roles["ankle"]],
                      m.ankle_width[i] / 2 + m.marker_radius)
        out[s] = (hips[i], knee, ankle)
    return out

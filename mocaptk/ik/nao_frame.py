"""NAO's whole-body angles from one frame of a 3D skeleton, in plain floats (the
real-time step; see :mod:`.frame_math`): the same steps as :func:`.nao.nao_angles`."""

from __future__ import annotations

import math

from .frame_math import diff, in_frame, mat_vec, mean2, unit
from .nao import _MP, PIG
from .pepper_frame import _W


def skeleton_frame(rows, col: dict, space: str) -> dict:
    """Skeleton points (3-tuples, body-like axes) of one frame: ``col`` maps the names of
    :data:`.nao._MP` (world landmarks) or :data:`PIG` (lab markers) to row indices."""
    if space == "world":
        return {k: mat_vec(_W, rows[col[v]]) for k, v in _MP.items()}
    g = {n: rows[col[n]] for n in PIG}
    p = {"lear": mean2(g["LBHD"], g["LFHD"]), "rear": mean2(g["RBHD"], g["RFHD"]),
         "nose": mean2(g["LFHD"], g["RFHD"])}
    for s in ("L", "R"):
        k = s.lower()
        p.update({k + "sho": g[s + "SHO"], k + "elb": g[s + "ELB"],
                  k + "wri": mean2(g[s + "WRA"], g[s + "WRB"]), k + "hip": g[s + "FEP"],
                  k + "kne": g[s + "FEO"], k + "ank": g[s + "TIO"], k + "hee": g[s + "HEE"],
                  k + "toe": g[s + "TOE"]})
    return p


def torso_frame(p: dict) -> tuple:
    """``body_frame`` of the shoulders and the shoulder-minus-hip direction: axes
    (x forward, y left, z up)."""
    ls, rs, lh, rh = p["lsho"], p["rsho"], p["lhip"], p["rhip"]
    up = tuple(0.5 * (ls[i] + rs[i] - lh[i] - rh[i]) for i in range(3))
    y = unit(diff(ls, rs))
    d = up[0] * y[0] + up[1] * y[1] + up[2] * y[2]
    z = unit((up[0] - d * y[0], up[1] - d * y[1], up[2] - d * y[2]))
    x = (y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0])
    return x, y, z


def leg_frame(F, hip, knee, ankle, heel, toe) -> list:
    """``nao._leg`` of one frame: HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll."""
    t = unit(in_frame(F, diff(knee, hip)))
    s = unit(in_frame(F, diff(ankle, knee)))
    f = unit(in_frame(F, diff(toe, heel)))
    roll = math.atan2(t[1], -t[2])
    pitch = math.atan2(-t[0], math.hypot(t[1], t[2]))

    def ry_t(a, v):  # Ry(a)^T v
        c, sn = math.cos(a), math.sin(a)
        return (c * v[0] - sn * v[2], v[1], sn * v[0] + c * v[2])

    def rx_t(a, v):  # Rx(a)^T v
        c, sn = math.cos(a), math.sin(a)
        return (v[0], c * v[1] + sn * v[2], -sn * v[1] + c * v[2])

    s1 = ry_t(pitch, rx_t(roll, s))
    knee_a = math.atan2(-s1[0], -s1[2])
    f1 = ry_t(knee_a, ry_t(pitch, rx_t(roll, f)))
    return [roll, pitch, knee_a, math.atan2(-f1[2], f1[0]), -roll]


def head_frame(F, p: dict) -> tuple[float, float]:
    """(HeadYaw, the nose's elevation) of one frame: HeadPitch is the elevation's
    initial-pose value (world landmarks; 0 from markers) minus it."""
    n = unit(in_frame(F, diff(p["nose"], mean2(p["lear"], p["rear"]))))
    return math.atan2(n[1], n[0]), math.atan2(n[2], math.hypot(n[0], n[1]))

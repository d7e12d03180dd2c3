"""Pepper's arm, head and hip angles from one frame of MediaPipe world landmarks, in
plain floats (the real-time step; see :mod:`.frame_math`): :func:`world_parts_frame` is
:func:`.pepper.world_parts` and :func:`solve_arm4_frame` is
``solve_arm4(..., causal=True, prev=...)`` on one frame, step for step."""

from __future__ import annotations

import math
from typing import NamedTuple

from .arm7 import SINGULAR_DEG
from .frame_math import (
    _NAN,
    cross,
    diff,
    dot,
    finite,
    held,
    in_frame,
    mat_vec,
    mean2,
    norm,
    pick,
    rotate,
    sub1_angle,
    sub2,
    unit,
    wrap,
)
from .pepper import _WORLD_TO_BODY, ELBOW_YAW_DEG


class Arm4(NamedTuple):
    """A pitch-roll-yaw-roll arm's constants (:func:`.pepper.arm4_geometry`, its limits)."""

    w: tuple  # 4 zero-pose axes
    upper: tuple
    fore: tuple
    pair01: tuple  # (c12, n, n . n) of axes 1-2
    pair23: tuple  # of axes 3-4
    joints: tuple  # per joint (lo, hi, centre, span)
    mid: tuple


def arm4(axes, p_u, p_f, lower, upper) -> Arm4:
    """:class:`Arm4` from the arrays of ``arm4_geometry`` and the joints' limits."""
    w = tuple(tuple(float(x) for x in a) for a in axes)

    def pair(a, b):
        n = cross(a, b)
        return dot(a, b), n, dot(n, n)

    lo, hi = [float(x) for x in lower], [float(x) for x in upper]
    return Arm4(w, tuple(map(float, p_u)), tuple(map(float, p_f)), pair(w[0], w[1]),
                pair(w[2], w[3]),
                tuple((a, b, 0.5 * (a + b), max(b - a, 1e-9)) for a, b in zip(lo, hi)),
                tuple(0.5 * (a + b) for a, b in zip(lo, hi)))


def solve_arm4_frame(g: Arm4, u, f, prev=None, singular_deg: float = SINGULAR_DEG):
    """The arm's 4 angles (list) from body-frame unit directions ``u``, ``f`` (3-tuples);
    undefined angles held from ``prev``; all NaN where a direction is missing."""
    if not (finite(u) and finite(f)):
        return [_NAN] * 4
    w, mid, jt = g.w, g.mid, g.joints
    s_thr = math.sin(math.radians(singular_deg))
    c12, n, nn = g.pair01
    q1s, q2s, c1 = sub2(w[0], w[1], c12, n, nn, g.upper, u)
    q0, q1 = pick(q1s, q2s, jt[:2], mid[:2])
    if c1 < s_thr:  # the upper arm along the first axis
        q0 = held(prev, 0, mid[0])
        q1 = wrap(sub1_angle(w[1], g.upper, rotate(w[0], -q0, u)), mid[1])
    fb = rotate(w[1], -q1, rotate(w[0], -q0, f))
    c34, n, nn = g.pair23
    q3s, q4s, c3 = sub2(w[2], w[3], c34, n, nn, g.fore, fb)
    q2, q3 = pick(q3s, q4s, jt[2:], mid[2:])
    if c3 < math.sin(math.radians(max(singular_deg, ELBOW_YAW_DEG))):  # a straight elbow
        q2 = held(prev, 2, mid[2])
        q3 = wrap(sub1_angle(w[3], g.fore, rotate(w[2], -q2, fb)), mid[3])
    return [q0, q1, q2, q3]


_W = tuple(tuple(float(x) for x in r) for r in _WORLD_TO_BODY)


def body_points(rows, col: dict) -> dict:
    """Landmarks ``name -> row`` of a frame (lists, world axes) in body axes."""
    return {k: mat_vec(_W, rows[i]) for k, i in col.items()}


def world_parts_frame(body: dict) -> dict:
    """:func:`.pepper.world_parts` of one frame (landmarks name -> 3-tuple, body axes):
    ``seg`` side -> (upper arm, forearm) in the body frame, and the raw ``yaw``,
    ``elev``, ``roll``, ``pitch`` floats."""
    ls, rs = body["left_shoulder"], body["right_shoulder"]
    torso = diff(mean2(ls, rs), mean2(body["left_hip"], body["right_hip"]))
    y = unit(diff(ls, rs))
    d = dot(torso, y)
    z = unit((torso[0] - d * y[0], torso[1] - d * y[1], torso[2] - d * y[2]))
    F = (cross(y, z), y, z)
    nose = in_frame(F, diff(body["nose"], mean2(body["left_ear"], body["right_ear"])))
    length = norm(torso)
    up = (torso[0] / length, torso[1] / length, torso[2] / length) if length else (_NAN,) * 3
    seg = {}
    for side in ("left", "right"):
        s, e, wr = (body[f"{side}_{k}"] for k in ("shoulder", "elbow", "wrist"))
        seg[side] = (in_frame(F, diff(e, s)), in_frame(F, diff(wr, e)))
    return {"seg": seg, "yaw": math.atan2(nose[1], nose[0]),
            "elev": math.atan2(nose[2], math.hypot(nose[0], nose[1])),
            "roll": math.atan2(-up[1], up[2]), "pitch": math.atan2(up[0], up[2])}


# ------------------------------------------------------------ image landmarks
def image_raw(rows, col: dict, scale) -> dict:
    """What one frame of image landmarks gives before the initial pose is known
    (:func:`.pepper._world_points` and ``_segments``, image branch): the landmarks'
    pixel x, y (z is not used: depth comes from the template), the squared image
    lengths of the four arm segments, and the head and trunk measures whose initial-pose
    medians the angles are read against."""
    sx, sy = scale
    xy = {k: (rows[i][0] * sx, rows[i][1] * sy) for k, i in col.items()}
    d2 = []
    for side in ("left", "right"):
        for a, b in (("shoulder", "elbow"), ("elbow", "wrist")):
            pa, pb = xy[f"{side}_{a}"], xy[f"{side}_{b}"]
            d2.append((pb[0] - pa[0]) ** 2 + (pb[1] - pa[1]) ** 2)
    flat = {k: mat_vec(_W, (x, y, 0.0)) for k, (x, y) in xy.items()}
    ls, rs = flat["left_shoulder"], flat["right_shoulder"]
    sh_mid = mean2(ls, rs)
    torso = diff(sh_mid, mean2(flat["left_hip"], flat["right_hip"]))
    d = diff(flat["nose"], sh_mid)
    return {"xy": xy, "d2": d2, "width": norm(diff(ls, rs)), "dy": d[1], "dz": d[2],
            "lw": norm(diff(flat["left_hip"], flat["right_hip"])), "lt": norm(torso),
            "lean": torso[1]}


#: the template quantities of the image path (``d2`` is four of them)
IMAGE_TEMPLATE = ("d2_0", "d2_1", "d2_2", "d2_3", "width", "dy", "dz", "lw", "lt")


def image_template_values(raw: dict) -> dict:
    """``raw``'s values of :data:`IMAGE_TEMPLATE`."""
    out = {f"d2_{k}": v for k, v in enumerate(raw["d2"])}
    out.update({k: raw[k] for k in ("width", "dy", "dz", "lw", "lt")})
    return out


def image_parts_frame(raw: dict, template: dict) -> dict:
    """The arm segments (body frame), head yaw and pitch and hip roll and pitch of one
    frame of image landmarks, given the initial-pose medians ``template`` (keys of
    :data:`IMAGE_TEMPLATE`)."""
    from .pepper import HEAD_RADIUS

    xy = raw["xy"]
    pts = {k: (x, y, 0.0) for k, (x, y) in xy.items()}
    for s, side in enumerate(("left", "right")):  # depth: the arm in front of the body
        z = 0.0
        for n, (a, b) in enumerate((("shoulder", "elbow"), ("elbow", "wrist"))):
            d2 = raw["d2"][2 * s + n]
            length = math.sqrt(template[f"d2_{2 * s + n}"])
            z = z - math.sqrt(max(length * length - d2, 0.0))
            x, y = xy[f"{side}_{b}"]
            pts[f"{side}_{b}"] = (x, y, z)
    body = {k: mat_vec(_W, p) for k, p in pts.items()}
    y = unit(diff(body["left_shoulder"], body["right_shoulder"]))
    z = unit((0.0 - y[2] * y[0], 0.0 - y[2] * y[1], 1.0 - y[2] * y[2]))
    F = (cross(y, z), y, z)
    seg = {}
    for side in ("left", "right"):
        s, e, wr = (body[f"{side}_{k}"] for k in ("shoulder", "elbow", "wrist"))
        seg[side] = (in_frame(F, diff(e, s)), in_frame(F, diff(wr, e)))
    r = HEAD_RADIUS * template["width"]
    dy, dz = raw["dy"] - template["dy"], raw["dz"] - template["dz"]
    lean = raw["lean"]
    sign = _NAN if math.isnan(lean) else (lean > 0) - (lean < 0)
    return {"seg": seg, "head": (_asin_clip(_div(dy, r)), -_asin_clip(_div(dz, r))),
            "hip": (-sign * _acos_clip(_div(raw["lw"], template["lw"])),
                    _acos_clip(_div(raw["lt"], template["lt"])))}


def _div(a, b):
    """``a / b`` as numpy divides: by zero gives +-inf (0/0 NaN), not an exception."""
    if b:
        return a / b
    return _NAN if a == 0 or math.isnan(a) else math.copysign(math.inf, a) * math.copysign(1, b)


def _asin_clip(x):
    return _NAN if math.isnan(x) else math.asin(max(-1.0, min(x, 1.0)))


def _acos_clip(x):
    return _NAN if math.isnan(x) else math.acos(max(-1.0, min(x, 1.0)))

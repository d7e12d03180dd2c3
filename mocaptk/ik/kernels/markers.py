"""Plug-in Gait markers to an arm's segment directions, one frame at a time, compiled
(SPEC section 3, paper 001 eq. 4-7 and 13 with its typo fixed).

Thorax frame F0 (lab axes): x = unit(LSHO - RSHO) to the subject's left, z = unit(x
cross (T10 - STRN)) up, y = z cross x backward. Arm vectors: upper arm EJC - SJC, forearm
WJC - EJC, wrist bar WRA - WRB (radial minus ulnar), hand FIN - WJC, with WJC the wrist
markers' midpoint, SJC = SHO moved ``shoulder_offset`` down F0's z axis and EJC the
point ``elbow_width / 2`` medial of ELB on the plane of SJC, EJC, WJC (Plug-in Gait's
chord rule, solved in closed form); with both measurements 0, SJC = SHO and EJC = ELB
(the paper's vectors).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .vec import NAN, add, cross, dot, in_axes, mean2, norm, row, scale, sub, unit

@njit(cache=True)
def thorax_axes(lsho, rsho, t10, strn):
    """F0's axes x (left), y (back), z (up) in lab axes."""
    x = unit(sub(lsho, rsho))
    z = unit(cross(x, sub(t10, strn)))
    return x, cross(z, x), z


@njit(cache=True)
def chord_centre(marker, proximal, distal, radius, lateral):
    """The joint centre ``radius`` from ``marker`` on the plane through the line
    proximal-distal, with ``marker - centre`` normal to that plane; of the two, the
    one with the marker on the side of ``(distal - centre) x (centre - proximal)``
    times ``lateral`` (+1 left arm, -1 right). ``radius <= 0``: the marker."""
    if radius <= 0.0:
        return marker
    line = unit(sub(distal, proximal))
    foot = add(proximal, scale(dot(sub(marker, proximal), line), line))
    dv = sub(marker, foot)
    d = norm(dv)
    if not d > 1e-12:
        return (NAN, NAN, NAN)
    e1 = scale(1.0 / d, dv)
    e2 = cross(line, e1)
    s = min(max(radius / d, -1.0), 1.0)
    cphi = math.sqrt(1.0 - s * s)
    best = add(foot, scale(d * cphi, add(scale(cphi, e1), scale(s, e2))))
    score = dot(sub(marker, best), cross(sub(distal, best), sub(best, proximal))) * lateral
    other = add(foot, scale(d * cphi, add(scale(cphi, e1), scale(-s, e2))))
    side = dot(sub(marker, other), cross(sub(distal, other), sub(other, proximal))) * lateral
    return other if side > score else best


@njit(cache=True)
def arm(x, y, z, sho, elb, wra, wrb, fin, shoulder_offset, elbow_width, lateral):
    """(upper arm, forearm, wrist bar, hand) unit, in the thorax frame (axes ``x``,
    ``y``, ``z``), and the shoulder, elbow and wrist centres (lab)."""
    sjc = sub(sho, scale(shoulder_offset, z))
    wjc = mean2(wra, wrb)
    ejc = chord_centre(elb, sjc, wjc, 0.5 * elbow_width, lateral)
    return ((in_axes(x, y, z, unit(sub(ejc, sjc))), in_axes(x, y, z, unit(sub(wjc, ejc))),
             in_axes(x, y, z, unit(sub(wra, wrb))), in_axes(x, y, z, unit(sub(fin, wjc)))),
            (sjc, ejc, wjc))


@njit(cache=True)
def arm_all(P, shoulder_offset, elbow_width, lateral):
    """:func:`arm` of every frame, the markers ``P`` (T, 9, 3) LSHO, RSHO, T10, STRN and the arm's
    SHO, ELB, WRA, WRB, FIN:
    (directions (T, 4, 3), thorax frames (T, 3, 3) with the axes as columns, centres
    (T, 3, 3): shoulder, elbow, wrist)."""
    T = P.shape[0]
    D, F0, C = np.empty((T, 4, 3)), np.empty((T, 3, 3)), np.empty((T, 3, 3))
    for t in range(T):
        p = P[t]
        x, y, z = thorax_axes(row(p, 0), row(p, 1), row(p, 2), row(p, 3))
        dirs, centres = arm(x, y, z, row(p, 4), row(p, 5), row(p, 6), row(p, 7), row(p, 8),
                            shoulder_offset, elbow_width, lateral)
        for k in range(3):
            F0[t, k, 0], F0[t, k, 1], F0[t, k, 2] = x[k], y[k], z[k]
        for i in range(4):
            D[t, i, 0], D[t, i, 1], D[t, i, 2] = dirs[i]
        for i in range(3):
            C[t, i, 0], C[t, i, 1], C[t, i, 2] = centres[i]
    return D, F0, C


@njit(cache=True)
def thorax_all(P):
    """:func:`thorax_axes` of every frame, ``P`` (T, 4, 3) LSHO, RSHO, T10, STRN: the
    frames (T, 3, 3), axes as columns."""
    T = P.shape[0]
    F0 = np.empty((T, 3, 3))
    for t in range(T):
        p = P[t]
        x, y, z = thorax_axes(row(p, 0), row(p, 1), row(p, 2), row(p, 3))
        for k in range(3):
            F0[t, k, 0], F0[t, k, 1], F0[t, k, 2] = x[k], y[k], z[k]
    return F0

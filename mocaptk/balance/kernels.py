"""The balance correction's per-iteration step, compiled (numba): from the kinematics
Pinocchio computed at a pose (the centre of mass and its Jacobian, both soles' placements
and Jacobians), the support polygon, the centre of mass's margin in it, the rows the pose
must meet (the margin, the other sole flat on the floor or clear of it) and one weighted
least-norm step (SPEC eq. 6) toward them. :func:`.correct.correct_pose` loops it.

Frames: everything is expressed in the anchor sole's frame (the floor is its x-y plane);
Jacobians are Pinocchio's ``LOCAL_WORLD_ALIGNED`` ones, in the configuration's velocity
coordinates; ``iv`` picks the joints' columns.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: what the other foot must do
LIFTED, FLAT = 0, 1


@njit(cache=True)
def _skew_mul(v, J):  # pragma: no cover - compiled
    """skew(v) @ J for J (3, n)."""
    out = np.empty_like(J)
    out[0] = -v[2] * J[1] + v[1] * J[2]
    out[1] = v[2] * J[0] - v[0] * J[2]
    out[2] = -v[1] * J[0] + v[0] * J[1]
    return out


@njit(cache=True)
def hull_ccw(pts):  # pragma: no cover - compiled
    """The convex hull (K, 2) of a few points (N, 2), counter-clockwise (Andrew's
    monotone chain)."""
    n = pts.shape[0]
    p = pts.copy()
    for i in range(1, n):  # insertion sort by (x, y): eight points
        j = i
        while j > 0 and (p[j - 1, 0] > p[j, 0] or (p[j - 1, 0] == p[j, 0] and p[j - 1, 1] > p[j, 1])):
            a0, a1 = p[j, 0], p[j, 1]
            p[j, 0], p[j, 1] = p[j - 1, 0], p[j - 1, 1]
            p[j - 1, 0], p[j - 1, 1] = a0, a1
            j -= 1
    out = np.empty((2 * n, 2))
    k = 0
    for i in range(n):  # lower
        while k >= 2 and ((out[k - 1, 0] - out[k - 2, 0]) * (p[i, 1] - out[k - 2, 1])
                          - (out[k - 1, 1] - out[k - 2, 1]) * (p[i, 0] - out[k - 2, 0])) <= 0:
            k -= 1
        out[k] = p[i]
        k += 1
    lower = k
    for i in range(n - 2, -1, -1):  # upper
        while k > lower and ((out[k - 1, 0] - out[k - 2, 0]) * (p[i, 1] - out[k - 2, 1])
                             - (out[k - 1, 1] - out[k - 2, 1]) * (p[i, 0] - out[k - 2, 0])) <= 0:
            k -= 1
        out[k] = p[i]
        k += 1
    return out[:k - 1].copy()


@njit(cache=True)
def _distances(poly, x, y):  # pragma: no cover - compiled
    """Signed distances (K,) of (x, y) to each edge of a counter-clockwise polygon
    (positive inside)."""
    K = poly.shape[0]
    d = np.empty(K)
    for i in range(K):
        j = (i + 1) % K
        ex, ey = poly[j, 0] - poly[i, 0], poly[j, 1] - poly[i, 1]
        L = np.hypot(ex, ey)
        # an edge between two (nearly) coincident corners has no direction: left out
        d[i] = ((x - poly[i, 0]) * -ey + (y - poly[i, 1]) * ex) / L if L > 1e-9 else np.inf
    return d


@njit(cache=True)
def polygon_margin(poly, x, y):  # pragma: no cover - compiled
    """:func:`.com.margin` of (x, y) in ``poly``."""
    return _distances(poly, x, y).min()


@njit(cache=True)
def inside_target(poly, x, y, margin_m):  # pragma: no cover - compiled
    """:func:`.com.inside_point`: the point on the way from (x, y) to the polygon's
    centroid nearest to it that lies ``margin_m`` inside (the centroid if none does)."""
    K = poly.shape[0]
    cx, cy = poly[:, 0].mean(), poly[:, 1].mean()
    d0 = _distances(poly, x, y)
    if d0.min() >= margin_m:
        return x, y
    u = 0.0
    for i in range(K):
        if d0[i] < margin_m:
            j = (i + 1) % K
            ex, ey = poly[j, 0] - poly[i, 0], poly[j, 1] - poly[i, 1]
            L = np.hypot(ex, ey)
            rate = ((cx - x) * -ey + (cy - y) * ex) / L if L > 1e-9 else 0.0
            a = (margin_m - d0[i]) / rate if rate > 0 else np.inf
            u = max(u, a)
    if not u <= 1.0:
        return cx, cy
    return x + u * (cx - x), y + u * (cy - y)


@njit(cache=True)
def weighted_step(q, J, e, free, w_inv, lower, upper, max_step):  # pragma: no cover
    """``q`` after one weighted least-norm step (eq. 6) toward ``J`` (k, n) dq = ``e``
    (k,) over the ``free`` joints (weights' inverses ``w_inv`` (n_free,)), its largest
    joint change capped at ``max_step``, inside [``lower``, ``upper``]."""
    idx = np.flatnonzero(free)
    Jf = J[:, idx]
    JW = Jf * w_inv[None, :]
    A = JW @ Jf.T
    # numpy's default cut-off (rcond=None): the rows can be dependent (four corners)
    x = np.linalg.lstsq(A, e, rcond=np.finfo(np.float64).eps * max(A.shape[0], A.shape[1]))[0]
    s = JW.T @ x
    big = np.abs(s).max() if s.size else 0.0
    if big > max_step:
        s = s * (max_step / big)
    out = q.copy()
    for k in range(idx.size):
        out[idx[k]] += s[k]
    for i in range(q.shape[0]):  # every joint inside its range, moved or not
        out[i] = min(max(out[i], lower[i]), upper[i])
    return out


@njit(cache=True)
def knee_band(R, p, knee, reach):  # pragma: no cover - compiled
    """The x range (lo, hi) in the sole frame (rotation ``R``, origin ``p``) within
    ``reach`` of the ``knee`` (3,) along the sole (:meth:`.com.Body.knee_band`)."""
    kx = R[0, 0] * (knee[0] - p[0]) + R[1, 0] * (knee[1] - p[1]) + R[2, 0] * (knee[2] - p[2])
    return kx - reach, kx + reach


@njit(cache=True)
def _knee_cut(rect, R, p, knee, reach, least):  # pragma: no cover - compiled
    """``rect`` (4, 2) of :func:`.com._corners` cut to :func:`knee_band` (at least
    ``least`` wide: where they do not meet, that much of the rectangle's edge nearest
    the band)."""
    b0, b1 = knee_band(R, p, knee, reach)
    x0, x1 = rect[0, 0], rect[1, 0]
    lo, hi = max(x0, b0), min(x1, b1)
    if hi - lo < least:
        c = min(max(0.5 * (b0 + b1), x0 + 0.5 * least), x1 - 0.5 * least)
        lo, hi = c - 0.5 * least, c + 0.5 * least
    y0, y1 = rect[0, 1], rect[2, 1]
    out = np.empty((4, 2))
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = lo, y0, hi, y0
    out[2, 0], out[2, 1], out[3, 0], out[3, 1] = hi, y1, lo, y1
    return out


@njit(cache=True)
def frame_step(q, c, Jcom, Ra, pa, Ja, Ro, po, Jo, knees, iv, rects, mode, par, free,
               w_inv, lower, upper, apply):  # pragma: no cover - compiled
    """One iteration of :func:`.correct.correct_pose` at ``q`` (n,), from the kinematics
    there (:meth:`.com.Body.kinematics`: the centre of mass and its Jacobian, each
    sole's rotation, origin and Jacobian, the anchor's first; ``knees`` (2, 3), the
    anchor's and the other's knee). ``rects`` (3, 4, 2): the anchor's rectangle, the
    other's (where the centre of mass may stand over them) and the other sole's own
    corners. ``mode`` (4,) ints: ``both`` (the polygon is the hull of both soles, else
    the anchor's rectangle), ``other`` (:data:`FLAT`: the other sole flat on the floor,
    or :data:`LIFTED`: its corners ``clear`` above it), ``hold`` (the other sole's place
    on the floor, ``hx``, ``hy``, heading ``hyaw`` in the anchor's frame, is held too,
    within ``hold_tol``), ``kneed`` (the two rectangles cut to where their knees can
    hold the body up: ``reach_a`` and ``reach_o`` either side, along the sole). ``par``
    (11,): margin_m, aim, flat_tol, clear, max_step, hx, hy, hyaw, hold_tol, reach_a,
    reach_o. Returns (the next pose, the centre of mass's margin at
    ``q``, whether ``q`` already met every row). With ``apply`` False only the margin."""
    both, other, hold = mode[0] != 0, mode[1], mode[2] != 0
    margin_m, aim, flat_tol, clear, max_step = par[0], par[1], par[2], par[3], par[4]
    hx, hy, hyaw, hold_tol = par[5], par[6], par[7], par[8]
    rect_a, rect_o, foot_o = rects[0], rects[1], rects[2]
    if mode[3] != 0:  # the knees' bands, at this pose
        rect_a = _knee_cut(rect_a, Ra, pa, knees[0], par[9], 0.002)
        rect_o = _knee_cut(rect_o, Ro, po, knees[1], par[10], 0.002)
    # the centre of mass in the anchor sole's frame, and its Jacobian
    r = c - pa
    cs = Ra.T @ r
    Jc = Ra.T @ (Jcom - Ja[:3] + _skew_mul(r, Ja[3:]))
    # the other sole relative to the anchor's
    rel_R = Ra.T @ Ro
    d = po - pa
    rel_p = Ra.T @ d
    if both:
        pts = np.empty((8, 2))
        for k in range(4):
            pts[k] = rect_a[k]
            pts[4 + k, 0] = rel_R[0, 0] * rect_o[k, 0] + rel_R[0, 1] * rect_o[k, 1] + rel_p[0]
            pts[4 + k, 1] = rel_R[1, 0] * rect_o[k, 0] + rel_R[1, 1] * rect_o[k, 1] + rel_p[1]
        poly = hull_ccw(pts)
    else:
        poly = rect_a
    m = polygon_margin(poly, cs[0], cs[1])
    if not apply:
        return q, m, True
    n = iv.shape[0]
    rows = np.empty((12, n))
    err = np.empty(12)
    k = 0
    if m < margin_m:
        tx, ty = inside_target(poly, cs[0], cs[1], margin_m + aim)
        for i in range(n):
            rows[0, i], rows[1, i] = Jc[0, iv[i]], Jc[1, iv[i]]
        err[0], err[1] = tx - cs[0], ty - cs[1]
        k = 2
    Jv = Ra.T @ (Jo[:3] - Ja[:3] + _skew_mul(d, Ja[3:]))
    Jw = Ra.T @ (Jo[3:] - Ja[3:])
    if other == FLAT:
        nrm = rel_R[:, 2].copy()
        flat0, flat1, flat2 = rel_p[2], nrm[0], nrm[1]
        if max(abs(flat0), abs(flat1), abs(flat2)) > flat_tol or k > 0:
            SJ = _skew_mul(nrm, Jw)
            for i in range(n):
                rows[k, i] = Jv[2, iv[i]]
                rows[k + 1, i] = -SJ[0, iv[i]]
                rows[k + 2, i] = -SJ[1, iv[i]]
            err[k], err[k + 1], err[k + 2] = -flat0, -flat1, -flat2
            k += 3
    else:
        for c4 in range(4):  # the sole's own corners, not only the part it stands on
            rx = rel_R[0, 0] * foot_o[c4, 0] + rel_R[0, 1] * foot_o[c4, 1]
            ry = rel_R[1, 0] * foot_o[c4, 0] + rel_R[1, 1] * foot_o[c4, 1]
            rz = rel_R[2, 0] * foot_o[c4, 0] + rel_R[2, 1] * foot_o[c4, 1]
            h = rel_p[2] + rz
            if h < clear - 1e-4:
                for i in range(n):
                    rows[k, i] = Jv[2, iv[i]] + ry * Jw[0, iv[i]] - rx * Jw[1, iv[i]]
                err[k] = clear - h
                k += 1
    if hold:  # the other sole's place on the floor: x, y and its heading
        yaw = math.atan2(rel_R[1, 0], rel_R[0, 0])
        ex, ey = hx - rel_p[0], hy - rel_p[1]
        eyaw = math.atan2(math.sin(hyaw - yaw), math.cos(hyaw - yaw))
        if max(abs(ex), abs(ey), abs(eyaw) * 0.1) > hold_tol or k > 0:
            for i in range(n):
                rows[k, i] = Jv[0, iv[i]]
                rows[k + 1, i] = Jv[1, iv[i]]
                rows[k + 2, i] = Jw[2, iv[i]]
            err[k], err[k + 1], err[k + 2] = ex, ey, eyaw
            k += 3
    if k == 0:
        return q, m, True
    return weighted_step(q, rows[:k], err[:k], free, w_inv, lower, upper, max_step), m, False


@njit(cache=True)
def hull_margins_loop(points, p):  # pragma: no cover - compiled
    """:func:`polygon_margin` of each point ``p`` (T, 2) in the convex hull of its own
    ``points`` (T, K, 2)."""
    T = points.shape[0]
    out = np.empty(T)
    for t in range(T):
        out[t] = polygon_margin(hull_ccw(points[t]), p[t, 0], p[t, 1])
    return out

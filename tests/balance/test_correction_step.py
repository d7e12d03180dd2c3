"""The compiled correction step (mocaptk.balance.kernels) against a plain numpy statement
of the same iteration (the code it replaced): the polygon by Qhull (of the soles' parts
the ankles and knees hold the body over), the margin from its half-planes, the rows
from Body's own Jacobians, the step by numpy's lstsq. The same
poses, in every mode (both feet, one leg with the other down, one leg with the other
lifted), from random NAO poses; and the degenerate polygons."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from mocaptk.balance import correct
from mocaptk.balance.com import anchor_of, hull, inside_point, margin
from mocaptk.robot import load_robot

NAO = load_robot("nao")


def _rects(body):
    """Each sole's rectangle, its x cut to within the knee's reach of that leg's knee
    (along the sole, at the pose of the last update); at least 2 mm of it kept."""
    out = {}
    for side, rect in body.rects.items():
        k = body.data.oMf[body.soles[side]].actInv(body.data.oMi[body.knees[side]].translation)
        x0, x1 = rect[:, 0].min(), rect[:, 0].max()
        r = body.knee_reach[side]
        lo, hi = max(x0, k[0] - r), min(x1, k[0] + r)
        if hi - lo < 0.002:
            c = np.clip(k[0], x0 + 0.001, x1 - 0.001)
            lo, hi = c - 0.001, c + 0.001
        (y0, y1) = rect[:, 1].min(), rect[:, 1].max()
        out[side] = np.array([[lo, y0], [hi, y0], [hi, y1], [lo, y1]])
    return out


def _poly(body, support, anchor):
    """The support polygon by Qhull (counter-clockwise)."""
    rects = _rects(body)
    if support != "both":
        return rects[anchor]
    other, rel = body._relative(anchor)
    corners = np.hstack([rects[other], np.zeros((4, 1))]) @ rel.rotation.T + rel.translation
    pts = np.vstack([rects[anchor], corners[:, :2]])
    return pts[ConvexHull(pts).vertices]


def _margin(poly, p):
    eq = ConvexHull(poly).equations
    return -np.max(eq[:, :2] @ p + eq[:, 2])


def _target(poly, p, m):
    """The point on the way to the centroid that is ``m`` inside (the old numpy code)."""
    e = np.roll(poly, -1, axis=0) - poly
    n = np.stack([-e[:, 1], e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
    centre = poly.mean(axis=0)
    d0 = ((p - poly) * n).sum(axis=1)
    if d0.min() >= m:
        return p
    rate = ((centre - p) * n).sum(axis=1)
    need = d0 < m
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(need & (rate > 0), (m - d0) / rate, np.where(need, np.inf, 0.0))
    u = float(alpha.max())
    return centre if not u <= 1.0 else p + u * (centre - p)


def reference(body, angles, support, weights, free, lower, upper, other_down):
    anchor = anchor_of(support)
    q = angles.copy()
    w_inv = 1.0 / weights[free]
    m = -np.inf
    for _ in range(correct.ITERATIONS):
        body.update(q)
        c, Jc = body.com_in_sole(anchor)
        poly = _poly(body, support, anchor)
        m = _margin(poly, c[:2])
        rows, err = [], []
        if m < correct.MARGIN:
            rows.append(Jc[:2])
            err.append(_target(poly, c[:2], correct.MARGIN + correct.AIM) - c[:2])
        if support == "both" or other_down:
            flat, Jf = body.other_sole(anchor)
            if np.abs(flat).max() > correct.FLAT_TOL or rows:
                rows.append(Jf)
                err.append(-flat)
        else:
            h, Jh = body.other_corners(anchor)
            low = h < correct.CLEAR - 1e-4
            if low.any():
                rows.append(Jh[low])
                err.append(correct.CLEAR - h[low])
        if not rows:
            break
        J = np.vstack(rows)[:, free]
        JW = J * w_inv
        step = np.zeros_like(q)
        step[free] = JW.T @ np.linalg.lstsq(JW @ J.T, np.concatenate(err), rcond=None)[0]
        big = np.abs(step).max()
        if big > correct.MAX_STEP:
            step *= correct.MAX_STEP / big
        q = np.clip(q + step, lower, upper)
    else:
        body.update(q)
        c, _ = body.com_in_sole(anchor)
        m = _margin(_poly(body, support, anchor), c[:2])
    return q, m


@pytest.mark.parametrize(("support", "other_down"),
                         [("both", True), ("left", True), ("right", False), ("left", False)])
def test_the_compiled_step_gives_the_numpy_iterations_poses(support, other_down):
    body, weights, free, lower, upper = correct.setup(NAO, list(NAO.joint_names),
                                                      NAO.limits())
    rng = np.random.default_rng(11)
    lo, hi = np.where(np.isfinite(lower), lower, -1.0), np.where(np.isfinite(upper), upper, 1.0)
    moved = 0
    for _ in range(15):
        start = lo + (hi - lo) * rng.uniform(0.3, 0.7, size=len(lo))
        got, m = correct.correct_pose(body, start, support, weights=weights, free=free,
                                      lower=lower, upper=upper, other_down=other_down)
        want, m_ref = reference(body, start, support, weights, free, lower, upper, other_down)
        assert np.abs(got - want).max() < 1e-9
        assert m == pytest.approx(m_ref, abs=1e-9)
        moved += np.abs(got - start).max() > 1e-3
    assert moved >= 10  # the poses needed correcting: the comparison is of real steps


def test_every_joint_stays_in_its_range_moved_or_not():
    from mocaptk.balance.kernels import weighted_step

    q = np.array([5.0, 0.0, -3.0])
    out = weighted_step(q, np.array([[0.0, 1.0, 0.0]]), np.array([0.1]),
                        np.array([False, True, False]), np.array([1.0]),
                        np.full(3, -1.0), np.full(3, 1.0), 0.15)
    assert out.tolist() == pytest.approx([1.0, 0.1, -1.0])


def test_degenerate_polygons():
    """Coincident and collinear corners (two soles side by side, a corner repeated):
    the hull's margins are the square's (an edge of no length is no edge, a collinear
    corner is left out), and a point that cannot be brought far enough inside goes to
    the centroid."""
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    pts = np.vstack([square, square + 1e-12, [[0.5, 0.0], [1.0, 0.5]]])
    h = hull(pts)
    assert not any(np.allclose(p, [0.5, 0.0]) or np.allclose(p, [1.0, 0.5]) for p in h)
    for p in np.random.default_rng(2).uniform(-0.5, 1.5, size=(200, 2)):
        assert margin(h, p) == pytest.approx(_margin(square, p), abs=1e-9)
    repeated = np.vstack([square[:1], square])  # a zero-length edge
    assert margin(repeated, np.array([0.25, 0.5])) == pytest.approx(0.25)
    assert np.allclose(inside_point(square, np.array([2.0, 0.5]), 0.6), square.mean(axis=0))
    assert np.allclose(inside_point(square, np.array([2.0, 0.5]), 0.25), [0.75, 0.5])

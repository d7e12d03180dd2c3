"""The fills for whole-limb occlusions: exact answers on synthetic chains, and a real one."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import C3D
from scipy.spatial.transform import Rotation

from mocaptk.io import read_markers
from mocaptk.markers import Markers
from mocaptk.rebuild import rebuild
from mocaptk.rebuild.continuity import fill_cubic_global, fill_linear
from mocaptk.rebuild.kinematic import fill_body, fill_kinematic, fit_body, ridge_gcv


def segment_in_motion(T=600, seed=0):
    """Four markers on a rigid segment that turns and travels, and a fifth on a child
    segment turning about the first marker at a constant rate (a fixed radius)."""
    rng = np.random.default_rng(seed)
    t = np.arange(T) / 100.0
    R = Rotation.from_rotvec(0.9 * np.sin(np.c_[0.7 * t, 1.1 * t + 1, 0.5 * t + 2])).as_matrix()
    centre = np.c_[0.4 * t, 0.2 * np.sin(t), 1.0 + 0.1 * np.cos(2 * t)]
    shape = rng.normal(0, 0.08, (4, 3))
    pos = np.empty((T, 5, 3))
    pos[:, :4] = np.einsum("tij,nj->tni", R, shape) + centre[:, None]
    # Child: 0.3 m from marker 0, turning in the segment's frame at 1 rad/s.
    a = 1.0 * t
    local = shape[0] + 0.3 * np.c_[np.cos(a), np.sin(a), np.zeros(T)]
    pos[:, 4] = np.einsum("tij,tj->ti", R, local) + centre
    return pos


def test_ridge_gcv_recovers_a_linear_map():
    rng = np.random.default_rng(3)
    X = rng.normal(size=(500, 12))
    B = rng.normal(size=(12, 3))
    Y = X @ B + 1e-4 * rng.normal(size=(500, 3))
    X, Y = X - X.mean(0), Y - Y.mean(0)
    np.testing.assert_allclose(ridge_gcv(X, Y), B, atol=1e-4)


def test_ridge_gcv_damps_collinear_predictors():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(400, 1))
    X = np.hstack([x, x + 1e-9 * rng.normal(size=(400, 1))])  # two copies of one signal
    Y = 2 * x + 0.01 * rng.normal(size=(400, 1))
    X, Y = X - X.mean(0), Y - Y.mean(0)
    coef = ridge_gcv(X, Y)
    assert np.all(np.abs(coef) < 5)  # least squares would blow up here
    assert abs(coef.sum() - 2) < 0.01


def test_kinematic_fill_is_exact_for_a_marker_fixed_in_its_parent():
    pos = segment_in_motion()
    seen = np.ones(pos.shape[:2], bool)
    seen[200:320, 3] = False  # marker 3 moves rigidly with 0, 1, 2
    f = fill_kinematic(pos, seen, 3, [0, 1, 2], 200, 320)
    assert np.abs(f - pos[200:320, 3]).max() < 1e-9


def test_kinematic_fill_holds_the_segment_length_of_a_turning_child():
    pos = segment_in_motion()
    seen = np.ones(pos.shape[:2], bool)
    s, e = 200, 260
    seen[s:e, 4] = False
    f = fill_kinematic(pos, seen, 4, [0, 1, 2, 3], s, e)
    r = np.linalg.norm(f - pos[s:e, 0], axis=1)
    np.testing.assert_allclose(r, 0.3, atol=1e-9)  # the radius is the same at both ends
    # 0.6 rad of turning in the gap: bridged in the parent's frame, within 3 mm; in the
    # room the marker also travels with the parent and a straight line misses by more.
    assert np.abs(f - pos[s:e, 4]).max() < 0.003
    line = fill_linear(pos[:, 4], seen[:, 4], s, e)
    assert np.abs(line - pos[s:e, 4]).max() > 5 * np.abs(f - pos[s:e, 4]).max()


def bending_arm(T=400):
    """Shoulder (0), elbow (1) and a wrist marker (2) of an arm travelling and turning,
    its elbow a hinge bending 30 -> 130 deg and back, and a marker (3) fixed on the
    forearm off its axis (a forearm cluster)."""
    t = np.arange(T) / 100.0
    R = Rotation.from_rotvec(0.6 * np.sin(np.c_[0.8 * t, 0.5 * t + 1, 0.3 * t])).as_matrix()
    shoulder = np.c_[0.3 * t, 0.1 * np.sin(t), 1.4 + 0.05 * np.cos(t)]
    bend = np.radians(80 - 50 * np.cos(1.5 * t))
    elbow_l = np.array([0.0, 0.0, -0.3])
    axis = np.c_[np.sin(bend), np.zeros(T), -np.cos(bend)]  # the forearm, in the arm plane x-z
    side = np.array([0.0, 1.0, 0.0])  # the hinge axis
    local = np.stack([np.zeros((T, 3)), np.broadcast_to(elbow_l, (T, 3)),
                      elbow_l + 0.25 * axis,
                      elbow_l + 0.15 * axis + 0.04 * side + 0.03 * np.cross(side, axis)],
                     axis=1)
    return np.einsum("tij,tnj->tni", R, local) + shoulder[:, None]


def test_kinematic_fill_follows_the_anchor_segment_while_the_joint_above_bends():
    pos = bending_arm()
    seen = np.ones(pos.shape[:2], bool)
    s, e = 150, 230  # the elbow bends 111 -> 130 -> 128 deg in the gap
    seen[s:e, 3] = False
    f = fill_kinematic(pos, seen, 3, [2, 1, 0], s, e)  # wrist, elbow, shoulder
    # Fixed in the wrist-elbow-shoulder frame, whatever the elbow does: exact. A frame
    # fitted to the three markers' shape would turn halfway with the upper arm.
    assert np.abs(f - pos[s:e, 3]).max() < 1e-9
    line = fill_linear(pos[:, 3], seen[:, 3], s, e)
    assert np.abs(line - pos[s:e, 3]).max() > 0.01


def test_body_fill_learns_a_marker_from_the_others_in_their_frame():
    pos = segment_in_motion(T=800)
    seen = np.ones(pos.shape[:2], bool)
    seen[300:500, 4] = False  # the child is gone for 2 s
    model = fit_body(pos, seen, 4, [0, 1, 2, 3], [0, 1, 2, 3])
    f = fill_body(model, pos, seen, 300, 500)
    # Its position in the parent's frame is not a function of the parent's own markers
    # (it turns on its own, and they are constant in that frame): the model learns no
    # coefficients from them, only the child's mean place, and the fill stays within
    # the circle's diameter of the truth.
    assert np.abs(model.coef).max() < 1e-9
    err = np.linalg.norm(f - pos[300:500, 4], axis=1)
    assert err.max() < 0.6


def test_body_fill_is_exact_when_the_marker_is_a_linear_function_of_the_visible():
    pos = segment_in_motion(T=800)
    pos = np.concatenate([pos, (0.3 * pos[:, [4]] + 0.7 * pos[:, [1]])], axis=1)
    seen = np.ones(pos.shape[:2], bool)
    seen[300:500, 5] = False
    model = fit_body(pos, seen, 5, [0, 1, 2, 3, 4], [0, 1, 2, 3])
    f = fill_body(model, pos, seen, 300, 500)
    assert np.abs(f - pos[300:500, 5]).max() < 1e-6


@pytest.fixture(scope="module")
def cmu():
    return read_markers(C3D / "cmu_135_02.c3d")


def test_a_whole_arm_occlusion_on_a_real_recording(cmu):
    """cmu_135_02 has no gaps: the elbow, forearm, both wrist markers and the finger of
    the left arm are cut out together for 1.7 s (200 frames, windows shifted against each
    other), where the rigid donors of every one of them are gone, at five moments of
    the trial. Only the shoulder and upper-arm markers of that arm are left."""
    arm = ["LELB", "LFRM", "LWRA", "LWRB", "LFIN"]
    cuts = [(cmu.index(s), t + d) for t in (600, 1300, 2000, 3000, 4200)
            for s, d in zip(arm, (0, 20, -15, 35, 10))]
    pos = cmu.positions.copy()
    for c, s in cuts:
        pos[s:s + 200, c] = np.nan
    cut = cmu.replace(positions=pos)
    out, report = rebuild(cut, max_gap=None)
    seen = ~cut.missing
    fills = {(f.marker, f.start): f for f in report.fills}
    ours, best = [], []
    for c, s in cuts:
        truth = cmu.positions[s:s + 200, c]
        e = np.linalg.norm(out.positions[s:s + 200, c] - truth, axis=1)
        ours.append(e)
        base = [np.linalg.norm(f(pos[:, c], seen[:, c], s, s + 200) - truth, axis=1)
                for f in (fill_linear, fill_cubic_global)]
        best.append(min(base, key=lambda b: np.mean(b ** 2)))
        f = fills[(cmu.labels[c], s)]
        rmse = np.sqrt(np.mean(e ** 2))
        # The expected error is honest: never three times below the actual one.
        assert f.method and f.expected_rmse is not None
        assert rmse < 3 * f.expected_rmse, (f.marker, s, rmse, f.expected_rmse)
    rmse = np.sqrt(np.mean(np.concatenate(ours) ** 2))
    assert rmse < 0.5 * np.sqrt(np.mean(np.concatenate(best) ** 2))
    # The elbow, next to the visible upper arm, is found within 5 cm at every moment.
    elbow = [np.sqrt(np.mean(e ** 2)) for (c, _), e in zip(cuts, ours) if c == cmu.index("LELB")]
    assert max(elbow) < 0.05
    assert {"body", "kinematic"} & {k for f in report.fills for k, w in f.weights.items()
                                    if w > 0.05}


def test_body_and_kinematic_are_left_out_where_they_cannot_help():
    """Short gaps with a complete rigid cluster do not pay for the whole-body fits."""
    pos = segment_in_motion(T=400)
    pos[100:110, 3] = np.nan
    out, report = rebuild(Markers(pos, tuple("ABCDE"), 100.0), max_gap=None)
    (f,) = report.fills
    assert not {"body", "kinematic"} & set(f.weights)
    assert np.abs(out.positions[100:110, 3] - segment_in_motion(T=400)[100:110, 3]).max() < 1e-3

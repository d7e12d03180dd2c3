"""The per-frame (plain float) arm IK equals the vectorised one, frame by frame, in the
well-posed and in every singular case, and the per-frame segment directions equal
``segment_vectors`` on a real recording."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import DATA

from mocaptk.ik.arm7 import arm_chain, solve_arm
from mocaptk.ik.arm7_frame import frame_chain, segment_frame, solve_arm_frame, thorax_axes
from mocaptk.ik.segments import ARM_MARKERS, THORAX_MARKERS, pick, segment_vectors
from mocaptk.io import read_markers
from mocaptk.robot import load_robot


def _poses(chain, n, rng):
    """Random segment directions (thorax frame) with every singular case mixed in:
    straight arms, the upper arm along the first shoulder axis, the hand along the first
    wrist axis (reached through the forearm), a missing direction."""
    v = [rng.normal(size=(n, 3)) for _ in range(4)]
    to_thorax = chain.thorax_to_root.T
    k = n // 6
    v[1][:k] = v[0][:k] + 1e-4 * rng.normal(size=(k, 3))  # straight arm
    v[0][k:2 * k] = chain.axes[0] @ to_thorax.T + 1e-4 * rng.normal(size=(k, 3))
    v[3][2 * k:3 * k] = v[2][2 * k:3 * k] * 0 + chain.axes[5] @ to_thorax.T  # hand along w6
    v[2][3 * k:3 * k + 5] = np.nan  # a missing wrist bar
    v[3][3 * k + 5:3 * k + 10] = 0.0  # a zero-length hand vector
    return v


@pytest.mark.parametrize("side", ["left", "right"])
def test_frame_ik_equals_the_vectorised_ik(side):
    chain = arm_chain(load_robot("icub"), side)
    fc = frame_chain(chain)
    rng = np.random.default_rng(7)
    vecs = _poses(chain, 3000, rng)
    _, flags = solve_arm(chain, *vecs)
    for kind in ("straight_arm", "shoulder_singular", "wrist_singular"):
        assert flags[kind].sum() > 50, kind  # every singular branch is exercised
    prev = None
    for t in range(3000):
        rows = [v[t:t + 1] for v in vecs]
        want, _ = solve_arm(chain, *rows, causal=True, prev=prev)
        got = np.array(solve_arm_frame(fc, *(tuple(r[0]) for r in rows), prev=prev))
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want[0]), err_msg=str(t))
        np.testing.assert_allclose(got, want[0], rtol=0, atol=1e-9, err_msg=str(t))
        if np.isfinite(want[0]).all():
            prev = want[0]


def test_frame_segments_equal_segment_vectors():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_markers(DATA / "c3d" / "pycgm_Movement_trial.c3d")
    names = THORAX_MARKERS + tuple(s + n for s in "LR" for n in ARM_MARKERS)
    mk = pick(m, names)
    for s in "LR":
        want = segment_vectors(mk, s, shoulder_offset=0.04, elbow_width=0.07)
        for t in range(0, m.n_frames, 7):
            p = {n: tuple(mk[n][t]) for n in names}
            got = segment_frame(p, s, 0.04, 0.07, thorax_axes(p))
            for g, w in zip(got, (want.upper, want.fore, want.bar, want.hand)):
                np.testing.assert_allclose(g, w[t], rtol=0, atol=1e-12)

"""Pose similarity (paper 002 section 3): the shared GP-LVM's gradients, its determinism,
the K-of-R evaluation on a synthetic pair whose robot pose is a known function of the
human's (and on the same pair shuffled in time), and a real recording through the CLI."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from conftest import DATA

from mocaptk.similarity import Paired, SharedGPLVM, anchors, every, fit, k_of_r
from mocaptk.similarity.gplvm import gp_objective


def synthetic(T=6000, rate=120.0, segments=8, seed=0) -> Paired:
    """A person moving 8 segments smoothly (sums of slow sines in azimuth and elevation)
    and a robot whose angles are exactly those azimuths and elevations: the robot pose
    is a known, nonlinear function of the human's."""
    rng = np.random.default_rng(seed)
    t = np.arange(T) / rate
    f = rng.uniform(0.1, 0.6, size=(segments, 2, 3))
    ph = rng.uniform(0, 2 * np.pi, size=(segments, 2, 3))
    az = 0.6 * np.sin(2 * np.pi * f[:, 0, :, None] * t + ph[:, 0, :, None]).sum(1)
    el = 0.35 * np.sin(2 * np.pi * f[:, 1, :, None] * t + ph[:, 1, :, None]).sum(1)
    u = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], -1)
    H = np.transpose(u, (1, 0, 2)).reshape(T, -1)
    N = np.hstack([np.arctan2(u[..., 1], u[..., 0]).T, np.arcsin(u[..., 2]).T])
    return Paired(t, H, N, tuple(f"s{i}" for i in range(segments)),
                  tuple(f"j{i}" for i in range(2 * segments)))


def test_gp_objective_gradients_match_finite_differences():
    rng = np.random.default_rng(0)
    X, Y = rng.normal(size=(12, 4)), rng.normal(size=(12, 5))
    p = np.array([0.2, -0.5, np.log(0.2)])
    _, gX, gp = gp_objective(X, Y, p)
    e = 1e-6
    for i, j in ((0, 0), (5, 2), (11, 3)):
        Xp, Xm = X.copy(), X.copy()
        Xp[i, j] += e
        Xm[i, j] -= e
        num = (gp_objective(Xp, Y, p)[0] - gp_objective(Xm, Y, p)[0]) / (2 * e)
        assert num == pytest.approx(gX[i, j], abs=1e-6)
    for k in range(3):
        d = e * np.eye(3)[k]
        num = (gp_objective(X, Y, p + d)[0] - gp_objective(X, Y, p - d)[0]) / (2 * e)
        assert num == pytest.approx(gp[k], abs=1e-6)


DETERMINISM = """
import sys
sys.path.insert(0, {tests!r})
import numpy as np
from test_similarity import synthetic
from mocaptk.similarity import SharedGPLVM, anchors
p = synthetic(T=1200)
idx = anchors(p.human, 50)
m = SharedGPLVM.fit(p.human[idx], p.robot[idx], seed=3)
np.save(sys.argv[1], np.r_[m.X.ravel(), m.distance(p.human, p.robot)])
"""


def test_the_fit_raises_the_likelihood_and_is_deterministic(tmp_path):
    """Same seed, same fit to 1e-9: in this process and in a fresh one (another
    interpreter, its own imports and BLAS state)."""
    import subprocess
    import sys
    from pathlib import Path

    pairs = synthetic(T=1200)
    idx = anchors(pairs.human, 50)
    assert len(set(idx.tolist())) == 50
    H, N = pairs.human[idx], pairs.robot[idx]
    a = SharedGPLVM.fit(H, N, seed=3)
    b = SharedGPLVM.fit(H, N, seed=3)
    np.testing.assert_allclose(a.X, b.X, rtol=0, atol=1e-9)
    out = tmp_path / "fresh.npy"
    subprocess.run([sys.executable, "-c", DETERMINISM.format(tests=str(Path(__file__).parent)),
                    str(out)], check=True)
    fresh = np.load(out)
    np.testing.assert_allclose(fresh, np.r_[a.X.ravel(), a.distance(pairs.human, pairs.robot)],
                               rtol=0, atol=1e-9)
    other = SharedGPLVM.fit(H, N, seed=4)  # another seed: another start, another optimum
    assert np.abs(other.X - a.X).max() > 1e-6
    short = SharedGPLVM.fit(H, N, seed=3, max_iter=1)  # the starting point, barely moved
    assert a.objective < short.objective - 10.0
    assert a.X.shape == (50, 14)  # |X_S| = 10, two private dimensions per space


def test_k_of_r_finds_the_known_partner_and_drops_to_chance_when_shuffled():
    pairs = synthetic()
    gp, cca, _ = fit(pairs)
    sub = every(pairs.time, 0.2)
    H, N = pairs.human[sub], pairs.robot[sub]
    assert len(sub) == 250  # 50 s at one frame per 0.2 s
    table = k_of_r(gp, H, N)
    assert table[(1, 5)] >= 95.0
    assert k_of_r(cca, H, N)[(1, 5)] >= 80.0
    rng = np.random.default_rng(7)
    shuffled = [k_of_r(gp, H, N[rng.permutation(len(N))], ks=(1,), rs=(5,))[(1, 5)]
                for _ in range(20)]
    assert abs(np.mean(shuffled) - 100.0 / 11) <= 3.0


def test_cli_similarity_on_a_retargeted_recording(tmp_path):
    """pycgm_Movement_trial to NAO (upper body, quick), then `mocaptk similarity` on the
    exported file: the table, the report, and the same figures as in-process."""
    from mocaptk.cli import main
    from mocaptk.io import read, read_markers
    from mocaptk.rebuild import rebuild
    from mocaptk.robot import load_robot
    from mocaptk.similarity import similarity

    src = DATA / "c3d" / "pycgm_Movement_trial.c3d"
    out, rep = tmp_path / "nao.parquet", tmp_path / "sim.json"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["retarget", str(src), "--robot", "nao", "--upper-body", "-o", str(out),
                     "--report", str(tmp_path / "r.json")]) == 0
        assert main(["similarity", str(src), str(out), "--report", str(rep)]) == 0
        report = json.loads(rep.read_text())
        direct = similarity(rebuild(read_markers(src))[0], load_robot("nao"), read(out))
    assert report["anchors"] == 50 and report["robot"] == "nao"
    k15 = report["table"]["gplvm"]["K=1,R=5"]
    assert k15 == pytest.approx(direct["table"]["gplvm"]["K=1,R=5"])
    assert 2 * 100.0 / 11 < k15 <= 100.0  # twice chance at least, on a real recording
    d = np.array(report["distance"]["gplvm"])
    assert len(d) == report["frames"] and np.isfinite(d).all() and (d >= 0).all()
    assert report["segments"] == ["left_forearm", "left_upper_arm", "right_forearm",
                                  "right_upper_arm"]  # upper body: no legs
    summary = json.loads((tmp_path / "r.json").read_text())["similarity"]
    assert summary["k1_r5"] == pytest.approx(k15) and summary["paper_k1_r5"] == 61.86
    # the distance grows where the robot's pose departs from the person's (FK pose error)
    assert summary["spearman_with_pose_error"]["gplvm"] > 0.1
    # the report is never overwritten without --force
    assert main(["similarity", str(src), str(out), "--report", str(rep)]) == 2

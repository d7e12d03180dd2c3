#!/usr/bin/env python3
"""Freeze the IK's outputs on every real recording it can read (``python
tests/golden/make.py``): joint angles off-line and causal, per robot, into
``tests/golden/ik.npz``. ``tests/ik/test_golden.py`` checks the IK against them to 1e-12
rad. Regenerate only for a change meant to alter the angles, and say why in the commit."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.errors import MocaptkError  # noqa: E402
from mocaptk.ik.arm import arm_angles  # noqa: E402
from mocaptk.ik.nao import nao_angles  # noqa: E402
from mocaptk.ik.pepper import pepper_angles  # noqa: E402
from mocaptk.io import read_markers  # noqa: E402

DATA = ROOT.parent / "shared" / "data"
OUT = Path(__file__).with_name("ik.npz")
SAMPLE_SIZE = (1280, 720)  # image landmarks of the sample: normalised, any size works


ROWS = 240  # frames kept per case, evenly spaced (the whole recording is computed)


def _read(path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(path, **options)


def cases():
    """(key, function of no arguments giving a JointTrajectory) for every real file and
    robot whose IK input the file has."""
    files = sorted((DATA / "c3d").glob("*.c3d")) + sorted((DATA / "mediapipe").iterdir())
    files += sorted((ROOT / "sample_data").glob("*.c3d")) + sorted(
        (ROOT / "sample_data").glob("*.json"))
    for path in files:
        try:
            m = _read(path)
        except MocaptkError:
            continue
        stem = path.name
        if m.space == "world":  # the same file's image landmarks, where it has them
            try:
                img = _read(path, space="image")
            except MocaptkError:
                img = None
            if img is not None and img.space == "image":
                for causal in (False, True):
                    yield f"{stem}|image|pepper_model|causal={causal}", (
                        lambda m=img, c=causal: pepper_angles(
                            m, "pepper", causal=c, image_size=SAMPLE_SIZE))
        if m.space == "lab":
            for causal in (False, True):
                yield f"{stem}|icub|causal={causal}", (
                    lambda m=m, c=causal: arm_angles(m, "icub", causal=c))
                yield f"{stem}|icub_pig|causal={causal}", (
                    lambda m=m, c=causal: arm_angles(m, "icub", causal=c,
                                                     shoulder_offset=0.04, elbow_width=0.07))
            yield f"{stem}|pepper", lambda m=m: pepper_angles(m, "pepper")
        for causal in (False, True):
            yield f"{stem}|nao|causal={causal}", (
                lambda m=m, c=causal: nao_angles(m, "nao", causal=c))
            if m.space in ("world", "image", "pixels"):
                size = SAMPLE_SIZE if m.space == "image" else None
                for method in ("model", "paper"):
                    yield f"{stem}|pepper_{method}|causal={causal}", (
                        lambda m=m, c=causal, meth=method, s=size: pepper_angles(
                            m, "pepper", method=meth, causal=c, image_size=s))


def rows_of(n: int) -> np.ndarray:
    """The frames of a case that are kept."""
    return np.unique(np.linspace(0, n - 1, min(n, ROWS)).round().astype(int))


def compute() -> dict:
    out = {}
    for key, fn in cases():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                traj = fn()
        except MocaptkError:
            continue
        rows = rows_of(traj.n_frames)
        out[key] = traj.positions[rows]
        out[key + "|flags"] = np.stack([traj.flags[k] for k in sorted(traj.flags)], 1)
    return out


if __name__ == "__main__":
    res = compute()
    np.savez_compressed(OUT, **res)
    print(f"{len(res) // 2} cases into {OUT} ({OUT.stat().st_size / 1e6:.1f} MB)")
    for k in res:
        if not k.endswith("|flags"):
            print(f"  {k}: {res[k].shape}")

"""Human-robot pose similarity in a shared latent space (paper 002, section 3; SPEC
section 8): a shared GP-LVM fitted on N paired anchor poses, the distance
``|X_S,H - X_S,N| / |X_S|``, a linear (CCA) baseline in the same API, and the paper's
K-of-R evaluation (:mod:`.evaluate`).

    from mocaptk.similarity import similarity
    report = similarity(result.rebuilt, robot, result.final)
    report["table"]["gplvm"]["K=1,R=5"]      # percent
"""

from __future__ import annotations

import time as _time

import numpy as np

from .cca import LinearShared
from .evaluate import N_ANCHORS, PAPER, RS, STEP, anchors, every, k_of_r, table_text
from .features import Paired, paired
from .gplvm import SharedGPLVM

__all__ = ["LinearShared", "PAPER", "Paired", "SharedGPLVM", "anchors", "every", "fit",
           "k_of_r", "paired", "similarity", "table_text"]



def fit(pairs: Paired, *, n_anchors: int = N_ANCHORS, seed: int = 0, n_shared: int = 10,
        n_private: int = 2):
    """(shared GP-LVM, CCA baseline, anchor indices) fitted on ``n_anchors`` poses of
    ``pairs`` chosen by farthest-point sampling in the human pose space."""
    idx = anchors(pairs.human, n_anchors)
    H, N = pairs.human[idx], pairs.robot[idx]
    gp = SharedGPLVM.fit(H, N, n_shared=n_shared, n_human=n_private, n_robot=n_private,
                         seed=seed)
    return gp, LinearShared.fit(H, N, n_shared=n_shared), idx


def _key(k) -> str:
    return f"K={k[0]},R={k[1]}"


def similarity(markers, robot, traj, *, n_anchors: int = N_ANCHORS, step: float = STEP,
               seed: int = 0, **arm_options) -> dict:
    """The similarity of the person of ``markers`` and the robot playing ``traj``: the
    per-frame distance in the GP-LVM's shared space, and the K-of-R table (frames
    ``step`` seconds apart) of the GP-LVM and of the CCA baseline, beside the paper's."""
    t0 = _time.perf_counter()
    pairs = paired(markers, robot, traj, **arm_options)
    gp, cca, idx = fit(pairs, n_anchors=n_anchors, seed=seed)
    t_fit = _time.perf_counter() - t0
    sub = every(pairs.time, step)
    H, N = pairs.human[sub], pairs.robot[sub]
    table = {name: {_key(k): v for k, v in k_of_r(model, H, N).items()}
             for name, model in (("gplvm", gp), ("cca", cca))}
    return {
        "anchors": int(len(idx)), "step_s": step, "frames": int(len(pairs.time)),
        "evaluated_frames": int(len(sub)), "segments": list(pairs.segments),
        "windows": {f"R={R}": max(int(len(sub)) - 2 * R, 0) for R in RS},
        "joints": list(pairs.joints), "table": table,
        "paper": {_key(k): {"data_97": v[0], "data_450": v[1]} for k, v in PAPER.items()},
        "distance": {"time": pairs.time.tolist(),
                     "gplvm": gp.distance(pairs.human, pairs.robot).tolist(),
                     "cca": cca.distance(pairs.human, pairs.robot).tolist()},
        "seconds": {"fit": t_fit, "total": _time.perf_counter() - t0},
    }


def report_text(report: dict) -> str:
    """The report's K-of-R table beside the paper's Table 4, as text."""
    rows = {name: {tuple(int(x.split("=")[1]) for x in k.split(",")): v
                   for k, v in t.items()} for name, t in report["table"].items()}
    d = np.asarray(report["distance"]["gplvm"])
    return (table_text(rows, title=f"pose similarity: {report['anchors']} anchors, "
                       f"{report['evaluated_frames']} frames {report['step_s']:g} s apart "
                       f"(of {report['frames']})")
            + "\nwindows compared: " + ", ".join(f"{k} {v}" for k, v in report["windows"].items())
            + f"\nGP-LVM distance per frame: median {np.median(d):.4f}, p95 "
              f"{np.percentile(d, 95):.4f} (paper 002: 0.0576 on average)")

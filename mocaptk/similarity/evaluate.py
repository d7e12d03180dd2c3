"""Anchors and paper 002's K-of-R evaluation (section 4.3, Table 4).

For each frame i, is the framework's own robot pose among the K nearest, by the learned
distance to the human pose of frame i, of the 2R + 1 robot poses of frames i - R .. i + R?
Only frames with a whole window count. The paper's Data 450 has a frame every 0.2 s;
recordings at 100-120 Hz are evaluated on frames :data:`STEP` apart, so that neighbours
are poses a person could tell apart (at 120 Hz, frames 5 apart differ by 40 ms).
"""

from __future__ import annotations

import numpy as np

KS = (1, 2, 3)
RS = (3, 5, 10)
STEP = 0.2  # [s] between evaluated frames, as in the paper's Data 450
N_ANCHORS = 50  # paired anchor poses, as in the paper
#: Paper 002 Table 4, in percent: (K, R) -> (Data 97, Data 450).
PAPER = {(1, 5): (61.86, 69.11), (2, 5): (71.13, 74.67), (3, 5): (85.57, 81.33),
         (1, 10): (57.73, 62.00), (2, 10): (63.92, 65.78), (3, 10): (71.13, 71.33)}


def anchors(H: np.ndarray, n: int = N_ANCHORS) -> np.ndarray:
    """Indices of ``n`` rows of ``H`` chosen by farthest-point sampling (the first: the
    pose farthest from the mean), so that the anchors cover the recording's poses."""
    H = np.asarray(H, float)
    n = min(n, len(H))
    first = int(np.argmax(((H - H.mean(axis=0)) ** 2).sum(axis=1)))
    chosen = [first]
    d = ((H - H[first]) ** 2).sum(axis=1)
    for _ in range(n - 1):
        k = int(np.argmax(d))
        chosen.append(k)
        d = np.minimum(d, ((H - H[k]) ** 2).sum(axis=1))
    return np.array(chosen)


def neighbour_distances(model, H: np.ndarray, N: np.ndarray, R: int) -> np.ndarray:
    """(T - 2R, 2R + 1): the distance of each human pose i (R <= i < T - R) to the robot
    poses i - R .. i + R (column R is its own)."""
    xh, xn = model.shared_human(H), model.shared_robot(N)
    T = len(H)
    rows = np.arange(R, T - R)
    return np.stack([np.linalg.norm(xh[rows] - xn[rows + o], axis=1) / model.n_shared
                     for o in range(-R, R + 1)], axis=1)


def k_of_r(model, H: np.ndarray, N: np.ndarray, ks=KS, rs=RS) -> dict:
    """{(K, R): share [%] of frames whose own robot pose is among the K nearest of its
    2R + 1 neighbours} (ties count against it, and so does a distance that is not
    finite)."""
    out = {}
    for R in rs:
        if len(H) < 2 * R + 1:
            continue
        d = neighbour_distances(model, H, N, R)
        rank = (d < d[:, [R]]).sum(axis=1) + (d == d[:, [R]]).sum(axis=1) - 1
        rank[~np.isfinite(d).all(axis=1)] = 2 * R + 1  # a pose that cannot be placed: a miss
        for K in ks:
            out[(K, R)] = 100.0 * float((rank < K).mean())
    return out


def every(time: np.ndarray, step: float = STEP) -> np.ndarray:
    """Indices of frames about ``step`` seconds apart (all frames when step <= 0)."""
    time = np.asarray(time, float)
    if step <= 0 or len(time) < 2:
        return np.arange(len(time))
    ticks = np.arange(time[0], time[-1] + 1e-9, step)
    idx = np.unique(np.clip(np.searchsorted(time, ticks), 0, len(time) - 1))
    return idx


def table_text(rows: dict, *, title: str = "") -> str:
    """The K-of-R table of one or more models ({name: k_of_r result}) beside the paper's
    Table 4."""
    names = list(rows)
    keys = sorted({k for r in rows.values() for k in r}, key=lambda k: (k[1], k[0]))
    head = ["K", "R"] + names + ["paper Data 97", "paper Data 450"]
    lines = [title] if title else []
    lines.append("  ".join(f"{h:>14s}" if i > 1 else f"{h:>2s}" for i, h in enumerate(head)))
    for K, R in keys:
        paper = PAPER.get((K, R))
        cells = [f"{rows[n].get((K, R), float('nan')):13.1f}%" for n in names]
        cells += [f"{p:13.2f}%" for p in paper] if paper else [f"{'-':>14s}"] * 2
        lines.append(f"{K:2d}  {R:2d}  " + "  ".join(cells))
    return "\n".join(lines)

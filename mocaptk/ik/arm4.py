"""A pitch-roll-yaw-roll arm (Pepper's, NAO's) over a recording: the exact inverse of the
arm as its model defines it, each step a kernel of :mod:`.kernels.arm4`.

The upper arm fixes shoulder pitch and roll, the forearm in that frame elbow yaw and
roll, each a Paden-Kahan subproblem 2 on the model's own axes. Singular poses (the arm
along the shoulder-pitch axis; the forearm within :data:`ELBOW_YAW_DEG` of the elbow-yaw
axis) take the first angle from the neighbouring frames off-line (held from the last
frame causally), the second following from it, and are flagged.
"""

from __future__ import annotations

import numpy as np

from .arm7 import SINGULAR_DEG
from .fill import fill
from .kernels import arm4

# Elbow yaw comes from the neighbouring frames while the forearm lies within this angle of
# the elbow-yaw axis: there the yaw barely moves the hand and landmark noise swings it
# (Pepper's straight arm sits 9 degrees off that axis).
ELBOW_YAW_DEG = 20.0
# An arm out of reach whose nearest pose inside the ranges jumps to the far end of one
# (more than FAR) and back within FLICKER_S keeps following from the near side instead:
# an arm raised behind the body dips below the shoulder for a moment, and NAO's arm would
# sweep round the front and back (hdm05_HDM_bd_05-01_01_120 at 29.3 s: 239 deg a frame).
FAR = 0.5 * np.pi
FLICKER_S = 0.5


def solve_arm4(axes, p_u, p_f, lo, hi, u, f, *, singular_deg=SINGULAR_DEG, causal=False,
               prev=None, rate=None):
    """(q (T, 4), singular (T,), out of reach (T,)) of a pitch-roll-yaw-roll arm from
    body-frame unit directions of the upper arm ``u`` and forearm ``f`` (the steps of
    :mod:`.kernels.arm4`). Off-line an undefined angle is interpolated from the
    neighbouring frames; ``causal``: held from the last good frame (``prev``: the frame
    before), frame by frame as in real time. Where no exact solution lies inside the
    ranges (out of reach), the nearest pose inside them (:func:`.kernels.arm4.reach`);
    off-line, with the frames' ``rate`` [Hz], not one that flips to the far end of a
    range and back within :data:`FLICKER_S` (:func:`flickers`)."""
    w, L, lim = arm4.consts(axes, p_u, p_f, lo, hi)
    U, F = (np.ascontiguousarray(v, dtype=np.float64) for v in (u, f))
    s_sh = float(np.sin(np.radians(singular_deg)))
    s_el = float(np.sin(np.radians(max(singular_deg, ELBOW_YAW_DEG))))
    if causal:
        p = np.full(4, np.nan) if prev is None else np.asarray(prev, dtype=np.float64)
        return arm4.solve_causal(w, L, lim, U, F, p, prev is not None, s_sh, s_el)
    mid = 0.5 * (lim[0] + lim[1])
    q = np.full((U.shape[0], 4), np.nan)
    q[:, :2], c1 = arm4.shoulder_all(w, L, lim, U)
    sh_sing = c1 < s_sh
    if sh_sing.any():
        q[:, 0] = fill(q[:, 0], sh_sing | ~np.isfinite(q[:, 0]), mid[0])
        arm4.given_first_all(w, L, lim, U, q, sh_sing, False)
    c3, FB = arm4.elbow_all(w, L, lim, q, F)
    el_sing = c3 < s_el
    if el_sing.any():
        q[:, 2] = fill(q[:, 2], el_sing | ~np.isfinite(q[:, 2]), mid[2])
        arm4.given_first_all(w, L, lim, FB, q, el_sing, True)
    exact = q.copy()
    fitted = arm4.reach_all(w, L, lim, U, F, q, el_sing)
    if rate:
        for a, b in flickers(q, fitted, int(round(FLICKER_S * rate))):
            q[a:b] = exact[a:b]
            arm4.follow_span(w, L, lim, U, F, q, a, b)
    bad = ~(np.isfinite(U).all(1) & np.isfinite(F).all(1))
    q[bad] = np.nan
    return q, (sh_sing | el_sing) & ~bad, fitted & ~bad


def flickers(q: np.ndarray, fitted: np.ndarray, frames: int) -> list[tuple[int, int]]:
    """The spans [a, b) of frames, all fitted out of reach, that a joint of ``q`` (T, 4)
    enters by a step of more than :data:`FAR` and leaves by another within ``frames``,
    coming back within FAR of the frame before the span."""
    with np.errstate(invalid="ignore"):
        big = np.flatnonzero(np.abs(np.diff(q, axis=0)).max(axis=1) > FAR) + 1
    out, k = [], 0
    while k + 1 < len(big):
        a, b = big[k], big[k + 1]
        if b - a <= frames and fitted[a:b].all() and np.abs(q[b] - q[a - 1]).max() <= FAR:
            out.append((int(a), int(b)))
            k += 2
        else:
            k += 1
    return out

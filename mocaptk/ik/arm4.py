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


def solve_arm4(axes, p_u, p_f, lo, hi, u, f, *, singular_deg=SINGULAR_DEG, causal=False,
               prev=None):
    """(q (T, 4), singular (T,), out of reach (T,)) of a pitch-roll-yaw-roll arm from
    body-frame unit directions of the upper arm ``u`` and forearm ``f`` (the steps of
    :mod:`.kernels.arm4`). Off-line an undefined angle is interpolated from the
    neighbouring frames; ``causal``: held from the last good frame (``prev``: the frame
    before), frame by frame as in real time. Where no exact solution lies inside the
    ranges (out of reach), the nearest pose inside them (:func:`.kernels.arm4.reach`)."""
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
    fitted = arm4.reach_all(w, L, lim, U, F, q, el_sing)
    bad = ~(np.isfinite(U).all(1) & np.isfinite(F).all(1))
    q[bad] = np.nan
    return q, (sh_sing | el_sing) & ~bad, fitted & ~bad

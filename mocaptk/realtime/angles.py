"""Per-frame joint angles for the real-time retargeter, nothing looking ahead.

* :class:`ArmAngles`: iCub (or a URDF arm) from Plug-in Gait markers, the frame-chain IK
  with undefined angles held from the last frame.
* :class:`PepperAngles`: Pepper from MediaPipe world landmarks (paper 000 by the exact
  model inverse). The head pitch and the hips are read relative to the initial pose, so
  the first half second (TEMPLATE_SECONDS of frames with the landmarks) is a calibration:
  no angles until it is complete, then those frames and every later one, in order.

``push(frame)`` returns the list of angle vectors (possibly empty) that the frame makes
available; None inside it marks a frame with no answer (the target is held).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DataError
from ..ik.arm7 import SINGULAR_DEG, arm_chain, axes_matrix
from ..ik.arm7_frame import frame_chain, segment_frame, solve_arm_frame, thorax_axes
from ..ik.pepper import (
    _WORLD_TO_BODY,
    TEMPLATE_SECONDS,
    _template,
    arm4_geometry,
    solve_arm4,
    world_parts,
)
from ..ik.segments import ARM_MARKERS, THORAX_MARKERS, marker_columns
from ..ik.subproblems import unit


class ArmAngles:
    """Arms of iCub or a URDF arm from markers (``labels`` order), one frame at a time, by
    the per-frame (plain float) version of the frame-chain IK."""

    def __init__(self, robot, labels, limits, *, arm="both", shoulder_offset=0.0,
                 elbow_width=0.0, singular_deg=SINGULAR_DEG):
        self.sides = ("left", "right") if arm == "both" else (arm,)
        self.chains = [frame_chain(arm_chain(robot, s, limits=limits)) for s in self.sides]
        self.names = tuple(j for s in self.sides for j in arm_chain(robot, s,
                                                                    limits=limits).joints)
        need = list(THORAX_MARKERS) + [s[0].upper() + m for s in self.sides for m in ARM_MARKERS]
        self.col, missing = marker_columns(labels, need)
        if missing:
            raise DataError(f"real-time IK needs markers {', '.join(missing)}, not among "
                            f"{', '.join(labels)}")
        self.shoulder_offset, self.elbow_width = shoulder_offset, elbow_width
        self.singular_deg = singular_deg
        self.prev = [None] * len(self.sides)

    def push(self, x: np.ndarray) -> list:
        rows = x.tolist()
        p = {n: rows[i] for n, i in self.col.items()}
        axes = thorax_axes(p)
        out = []
        for k, (side, chain) in enumerate(zip(self.sides, self.chains)):
            vec = segment_frame(p, side[0].upper(), self.shoulder_offset, self.elbow_width,
                                axes)
            q = solve_arm_frame(chain, *vec, prev=self.prev[k], singular_deg=self.singular_deg)
            out += q
        if not all(map(math.isfinite, out)):
            return [None]
        for k in range(len(self.sides)):
            self.prev[k] = out[7 * k:7 * k + 7]
        return [np.array(out)]


class PepperAngles:
    """Pepper's 12 angles from MediaPipe world landmarks (33, 3), one frame at a time."""

    LANDMARKS = ("nose", "left_ear", "right_ear", "left_shoulder", "right_shoulder",
                 "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
                 "right_hip")

    def __init__(self, robot, labels, limits, rate, *, singular_deg=SINGULAR_DEG):
        column = {s.lower(): i for i, s in enumerate(labels)}
        missing = [n for n in self.LANDMARKS if n not in column]
        if missing:
            raise DataError(f"Pepper's angles need landmarks {', '.join(missing)}")
        self.col = {n: column[n] for n in self.LANDMARKS}
        self.R_bt = axes_matrix(robot.retarget.get("body", {}).get("axes", {}),
                                f"robot {robot.name!r} retarget.toml [body] axes")
        self.geo = [arm4_geometry(robot, s) for s in ("left", "right")]
        self.lim = [limits.select(g[0]) for g in self.geo]
        self.names = tuple(j for g in self.geo for j in g[0]) + tuple(
            robot.retarget["head"]["joints"]) + tuple(robot.retarget["hip"]["joints"])
        self.rate = rate
        self.n_template = max(1, round(TEMPLATE_SECONDS * rate))
        self.buffer: list = []
        self.template = None
        self.singular_deg = singular_deg
        self.prev = [None, None]

    def _raw(self, x):
        """The frame's body-frame segments and the raw head and hip angles (T = 1)."""
        return world_parts({k: x[i][None] @ _WORLD_TO_BODY.T for k, i in self.col.items()})

    def _angles(self, r):
        cols = []
        for k, ((_, axes, p_u, p_f), lim, (u, f)) in enumerate(zip(self.geo, self.lim,
                                                                     r["seg"].values())):
            q, _ = solve_arm4(axes, p_u, p_f, lim.lower, lim.upper, unit(u) @ self.R_bt.T,
                              unit(f) @ self.R_bt.T, singular_deg=self.singular_deg,
                              causal=True, prev=self.prev[k])
            if np.isfinite(q).all():
                self.prev[k] = q[0]
            cols.append(q[0])
        t = self.template
        cols.append(np.array([r["yaw"][0], t["elev"] - r["elev"][0]]))
        cols.append(np.array([r["roll"][0] - t["roll"], r["pitch"][0] - t["pitch"]]))
        q = np.concatenate(cols)
        return q if np.isfinite(q).all() else None

    def push(self, x: np.ndarray) -> list:
        r = self._raw(x)
        if self.template is None:
            self.buffer.append(r)
            good = [b for b in self.buffer if np.isfinite(b["elev"]).all()
                    and np.isfinite(b["roll"]).all()]
            if len(good) < self.n_template:
                return []
            # the initial pose: the same frames and medians as the off-line template
            def stack(key):
                return np.concatenate([b[key] for b in self.buffer])[:, None]

            self.template = {k: float(_template(stack(k), self.rate)[0])
                             for k in ("elev", "roll", "pitch")}
            out = [self._angles(b) for b in self.buffer]
            self.buffer = []
            return out
        return [self._angles(r)]

"""Per-frame joint angles for the real-time retargeter, nothing looking ahead: the
off-line IK's own kernels and functions, one frame at a time.

* :class:`ArmAngles`: iCub (or a URDF arm) from Plug-in Gait markers: one compiled call a
  frame (:func:`mocaptk.ik.kernels.arm7.markers_frame`), undefined angles held from the
  last frame.
* :class:`PepperAngles`: Pepper from MediaPipe world or image landmarks (paper 000 by the
  exact model inverse). The head pitch and the hips are read relative to the initial
  pose, so the first half second (:data:`~mocaptk.ik.frames.TEMPLATE_SECONDS` of frames
  with the landmarks) is a calibration: no angles until it is complete, then those frames
  and every later one, in order.
* :class:`NaoAngles`: NAO's body from world landmarks or full-body Plug-in Gait markers.

``push(frame)`` returns the list of angle vectors (possibly empty) that the frame makes
available; None inside it marks a frame with no answer (the target is held). ``col``
maps each marker or landmark used to its column in the frames ``push`` is given.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DataError
from ..ik import nao, pepper
from ..ik.arm4 import ELBOW_YAW_DEG
from ..ik.arm7 import SINGULAR_DEG
from ..ik.frames import template_frames, to_frame, unit
from ..ik.kernels import arm4 as K4
from ..ik.kernels import arm7 as K7
from ..ik.kernels.vec import tuple3
from ..ik.segments import ARM_MARKERS, THORAX_MARKERS, marker_columns
from ..robot.arm_chain import arm4_geometry, arm_chain, body_axes


class ArmAngles:
    """Arms of iCub or a URDF arm from markers (``labels`` order), one frame at a time."""

    def __init__(self, robot, labels, limits, *, arm="both", shoulder_offset=0.0,
                 elbow_width=0.0, singular_deg=SINGULAR_DEG):
        self.sides = ("left", "right") if arm == "both" else (arm,)
        chains = [arm_chain(robot, s, limits=limits) for s in self.sides]
        self.names = tuple(j for c in chains for j in c.joints)
        consts = [K7.consts(c) for c in chains]
        self.W, self.Ls, self.lims, self.Rs = (np.ascontiguousarray(np.stack(x))
                                               for x in zip(*consts))
        self.need = [list(THORAX_MARKERS) + [s[0].upper() + m for m in ARM_MARKERS]
                     for s in self.sides]
        col, missing = marker_columns(labels, [n for need in self.need for n in need])
        if missing:
            raise DataError(f"real-time IK needs markers {', '.join(missing)}, not among "
                            f"{', '.join(labels)}")
        self.col = col
        self.lateral = np.array([1.0 if s == "left" else -1.0 for s in self.sides])
        self.shoulder_offset, self.elbow_width = float(shoulder_offset), float(elbow_width)
        self.s_thr = math.sin(math.radians(singular_deg))
        self.prev = np.full((len(self.sides), 7), np.nan)
        self.has_prev = np.zeros(len(self.sides), dtype=np.bool_)

    @property
    def col(self) -> dict:
        return self._col

    @col.setter
    def col(self, col: dict) -> None:
        self._col = dict(col)
        self.cols = np.array([[col[n] for n in need] for need in self.need], dtype=np.int64)

    def warm(self) -> None:
        """Compile (or load) the kernel on a frame of missing markers; no state changes."""
        x = np.full((int(self.cols.max()) + 1, 3), np.nan)
        K7.markers_frame(x, self.cols, self.lateral, 0.0, 0.0, self.W, self.Ls, self.lims,
                         self.Rs, self.prev.copy(), self.has_prev.copy(), self.s_thr,
                         np.empty(7 * len(self.sides)))

    def push(self, x: np.ndarray) -> list:
        out = np.empty(7 * len(self.sides))
        ok = K7.markers_frame(np.ascontiguousarray(x, dtype=np.float64), self.cols,
                              self.lateral, self.shoulder_offset, self.elbow_width, self.W,
                              self.Ls, self.lims, self.Rs, self.prev, self.has_prev,
                              self.s_thr, out)
        return [out] if ok else [None]


class InitialPose:
    """The initial pose, as off-line (:func:`~mocaptk.ik.frames.initial_pose`): the
    median of the first ``n`` finite values of each measure. Frames are kept until every
    measure has its ``n`` values; then they are handed back, to be turned into angles in
    order."""

    def __init__(self, n: int, keys):
        self.n = n
        self.firsts = {k: [] for k in keys}
        self.frames: list = []
        self.template: dict | None = None if self.firsts else {}  # no measures: known

    def add(self, frame, values: dict) -> list:
        """Keep ``frame`` (with its measures ``values``); return the kept frames once the
        template is complete (then :attr:`template` is set), else []."""
        self.frames.append(frame)
        for k, v in values.items():
            if math.isfinite(v) and len(self.firsts[k]) < self.n:
                self.firsts[k].append(v)
        if any(len(v) < self.n for v in self.firsts.values()):
            return []
        self.template = {k: float(np.median(v)) for k, v in self.firsts.items()}
        out, self.frames = self.frames, []
        return out


class _Arms4:
    """Both pitch-roll-yaw-roll arms of a robot (Pepper, NAO), one frame at a time
    (:func:`mocaptk.ik.kernels.arm4.solve_frame`)."""

    def __init__(self, robot, limits, singular_deg):
        self.R_bt = body_axes(robot)
        self.joints, self.consts = [], []
        for side in ("left", "right"):
            joints, axes, p_u, p_f = arm4_geometry(robot, side)
            lim = limits.select(joints)
            self.joints.append(joints)
            self.consts.append(K4.consts(axes, p_u, p_f, lim.lower, lim.upper))
        self.s_sh = math.sin(math.radians(singular_deg))
        self.s_el = math.sin(math.radians(max(singular_deg, ELBOW_YAW_DEG)))
        self.prev = np.full((2, 4), np.nan)
        self.has_prev = [False, False]

    def warm(self) -> None:
        """Compile (or load) the kernel on a missing frame; no state changes."""
        w, L, lim = self.consts[0]
        nan = (np.nan, np.nan, np.nan)
        K4.solve_frame(w, L, lim, nan, nan, self.prev[0].copy(), False, self.s_sh, self.s_el,
                       np.empty(4))

    def angles(self, segments) -> list:
        """Both arms' angles from their (upper arm, forearm) body-frame vectors (1, 3)."""
        out = []
        for k, (u, f) in enumerate(segments):
            q = np.empty(4)
            w, L, lim = self.consts[k]
            K4.solve_frame(w, L, lim, tuple3(unit(u[0]) @ self.R_bt.T),
                           tuple3(unit(f[0]) @ self.R_bt.T), self.prev[k], self.has_prev[k],
                           self.s_sh, self.s_el, q)
            if np.isfinite(q).all():
                self.prev[k], self.has_prev[k] = q, True
            out += q.tolist()
        return out


class PepperAngles:
    """Pepper's 12 angles from MediaPipe landmarks (33, 3), one frame at a time, by the
    off-line steps (:mod:`mocaptk.ik.pepper`) on that frame. ``space`` ``"world"``
    (metres), ``"image"`` (normalised: ``image_size`` (W, H) makes them pixels) or
    ``"pixels"``; image landmarks take their depth and head and hip references from the
    initial pose, as off-line."""

    LANDMARKS = pepper.LANDMARKS

    def __init__(self, robot, labels, limits, rate, *, singular_deg=SINGULAR_DEG,
                 space: str = "world", image_size=None):
        if space not in ("world", "image", "pixels"):
            raise DataError(f"real time drives Pepper from MediaPipe landmarks (world, image "
                            f"or pixels), not {space!r} input")
        column = {s.lower(): i for i, s in enumerate(labels)}
        missing = [n for n in self.LANDMARKS if n not in column]
        if missing:
            raise DataError(f"Pepper's angles need landmarks {', '.join(missing)}")
        if space == "image" and image_size is None:
            raise DataError("image landmarks are normalised by the image's width and height; "
                            "give image_size (--image-size W H) to make them pixels")
        self.space, self.image_size = space, image_size
        self.kind = pepper.plane_space(space)
        self.col = {n: column[n] for n in self.LANDMARKS}
        self.arms = _Arms4(robot, limits, singular_deg)
        self.names = tuple(j for joints in self.arms.joints for j in joints) + tuple(
            robot.retarget["head"]["joints"]) + tuple(robot.retarget["hip"]["joints"])
        self.pose = InitialPose(template_frames(rate), pepper.TEMPLATE[self.kind])

    def warm(self) -> None:
        self.arms.warm()

    def _measures(self, x):
        body = pepper.body_points({n: x[i][None] for n, i in self.col.items()}, self.space,
                                  self.image_size)
        return pepper.measures(body, self.kind)

    def _angles(self, m):
        seg, head, hip = pepper.parts(m, self.pose.template, self.kind)
        out = self.arms.angles(seg.values())
        out += [*head[0], *hip[0]]
        return np.array(out) if all(map(math.isfinite, out)) else None

    def push(self, x: np.ndarray) -> list:
        m = self._measures(x)
        if self.pose.template is None:  # no angles until the initial pose is known
            values = {k: float(m[k][0]) for k in pepper.TEMPLATE[self.kind]}
            return [self._angles(b) for b in self.pose.add(m, values)]
        return [self._angles(m)]


class NaoAngles:
    """NAO's body angles from MediaPipe world landmarks or full-body Plug-in Gait markers,
    one frame at a time, by the off-line steps (:mod:`mocaptk.ik.nao`) on that frame.
    From landmarks the head pitch is read against the first half second, as off-line:
    no angles until that calibration is complete."""

    def __init__(self, robot, labels, limits, rate, *, singular_deg=SINGULAR_DEG,
                 space: str = "world"):
        if space not in ("world", "lab"):
            raise DataError(f"NAO's angles need a 3D skeleton (MediaPipe world landmarks or "
                            f"Plug-in Gait markers), not {space!r} input")
        column = {s.upper(): i for i, s in enumerate(labels)}
        self.space = space
        need = nao.inputs(space, labels)
        missing = [n for n in need if n.upper() not in column]
        if missing:
            raise DataError(f"NAO's angles need {', '.join(missing)}, not among "
                            f"{', '.join(labels)}")
        self.col = {n: column[n.upper()] for n in need}
        self.arms = _Arms4(robot, limits, singular_deg)
        self.legs = {side: tuple(robot.retarget["legs"][side]["joints"])
                     for side in ("left", "right")}
        self.zero = tuple(robot.retarget["zero"]["joints"])
        self.tied = dict(robot.retarget.get("tied", {}))
        have = {"HeadYaw", "HeadPitch", *self.zero, *self.tied}
        for joints in self.arms.joints:
            have.update(joints)
        for joints in self.legs.values():
            have.update(joints)
        self.names = tuple(j for j in robot.joint_names if j in have)
        # from landmarks HeadPitch is read against the initial pose's nose elevation
        self.pose = InitialPose(template_frames(rate),
                                ("elev",) if self.space == "world" else ())

    def warm(self) -> None:
        self.arms.warm()
        nao.leg_angles(np.zeros((1, 3, 3)), {k + n: np.zeros((1, 3)) for k in "lr"
                                       for n in ("hip", "kne", "ank", "hee", "toe")}, "l")

    def _raw(self, x):
        p = nao.skeleton({n: x[i][None] for n, i in self.col.items()}, self.space)
        F = nao.torso(p)
        return p, F, nao.head(F, p)

    def _angles(self, raw):
        p, F, (yaw, elev) = raw
        q = {"HeadYaw": float(yaw[0]),
             "HeadPitch": self.pose.template.get("elev", 0.0) - float(elev[0])}
        seg = [(to_frame(F, p[s + "elb"] - p[s + "sho"]), to_frame(F, p[s + "wri"] - p[s + "elb"]))
               for s in ("l", "r")]
        angles = self.arms.angles(seg)
        for k, joints in enumerate(self.arms.joints):
            q.update(zip(joints, angles[4 * k:4 * k + 4]))
        for side, s in (("left", "l"), ("right", "r")):
            q.update(zip(self.legs[side], nao.leg_angles(F, p, s)[0].tolist()))
        for j in self.zero:
            q[j] = 0.0
        for j, src in self.tied.items():
            q[j] = q[src]
        out = [q[j] for j in self.names]
        return np.array(out) if all(map(math.isfinite, out)) else None

    def push(self, x: np.ndarray) -> list:
        raw = self._raw(x)
        if self.pose.template is None:
            return [self._angles(b) for b in self.pose.add(raw, {"elev": float(raw[2][1][0])})]
        return [self._angles(raw)]

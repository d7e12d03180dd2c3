"""Per-frame joint angles for the real-time retargeter, nothing looking ahead.

* :class:`ArmAngles`: iCub (or a URDF arm) from Plug-in Gait markers, the frame-chain IK
  with undefined angles held from the last frame.
* :class:`PepperAngles`: Pepper from MediaPipe world or image landmarks (paper 000 by the
  exact model inverse). The head pitch and the hips are read relative to the initial
  pose, so the first half second (TEMPLATE_SECONDS of frames with the landmarks) is a
  calibration: no angles until it is complete, then those frames and every later one, in
  order.
* :class:`NaoAngles`: NAO's body from world landmarks or full-body Plug-in Gait markers.

``push(frame)`` returns the list of angle vectors (possibly empty) that the frame makes
available; None inside it marks a frame with no answer (the target is held). ``col``
maps each marker or landmark used to its column in the frames ``push`` is given.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DataError
from ..ik.arm7 import SINGULAR_DEG, arm_chain
from ..ik.arm7_frame import frame_chain, segment_frame, solve_arm_frame, thorax_axes
from ..ik.frame_math import diff, in_frame, mat_vec, unit
from ..ik.nao import _MP, PIG
from ..ik.nao_frame import head_frame, leg_frame, skeleton_frame, torso_frame
from ..ik.pepper import LANDMARKS, TEMPLATE_SECONDS, arm4_geometry, body_axes
from ..ik.pepper_frame import (
    IMAGE_TEMPLATE,
    arm4,
    body_points,
    image_parts_frame,
    image_raw,
    image_template_values,
    solve_arm4_frame,
    world_parts_frame,
)
from ..ik.segments import ARM_MARKERS, THORAX_MARKERS, marker_columns


class ArmAngles:
    """Arms of iCub or a URDF arm from markers (``labels`` order), one frame at a time, by
    the per-frame (plain float) version of the frame-chain IK."""

    def __init__(self, robot, labels, limits, *, arm="both", shoulder_offset=0.0,
                 elbow_width=0.0, singular_deg=SINGULAR_DEG):
        self.sides = ("left", "right") if arm == "both" else (arm,)
        chains = [arm_chain(robot, s, limits=limits) for s in self.sides]
        self.chains = [frame_chain(c) for c in chains]
        self.names = tuple(j for c in chains for j in c.joints)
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


class InitialPose:
    """The initial pose, as the off-line template (``pepper._template``): the median of
    the first ``n`` finite values of each measure. Frames are kept until every measure
    has its ``n`` values; then they are handed back, to be turned into angles in order."""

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


def _arms4(robot, limits):
    """The body-axes matrix (rows) and each side's (joints, :class:`Arm4`) of a
    pitch-roll-yaw-roll-armed robot (Pepper, NAO)."""
    R_bt = body_axes(robot)
    arms = []
    for side in ("left", "right"):
        joints, axes, p_u, p_f = arm4_geometry(robot, side)
        lim = limits.select(joints)
        arms.append((joints, arm4(axes, p_u, p_f, lim.lower, lim.upper)))
    return tuple(tuple(float(x) for x in r) for r in R_bt), arms


def _arm4_angles(arms, R_bt, segments, prev, singular_deg) -> list:
    """Both arms' angles from their (upper arm, forearm) body-frame vectors; ``prev``
    (a list per arm) is updated with each arm's last finite angles."""
    out = []
    for k, ((_, arm), (u, f)) in enumerate(zip(arms, segments)):
        q = solve_arm4_frame(arm, mat_vec(R_bt, unit(u)), mat_vec(R_bt, unit(f)), prev[k],
                             singular_deg)
        if all(map(math.isfinite, q)):
            prev[k] = q
        out += q
    return out


class PepperAngles:
    """Pepper's 12 angles from MediaPipe landmarks (33, 3), one frame at a time, by the
    per-frame (plain float) versions of the off-line steps. ``space`` ``"world"``
    (metres), ``"image"`` (normalised: ``image_size`` (W, H) makes them pixels) or
    ``"pixels"``; image landmarks take their depth and head and hip references from the
    initial pose, as off-line."""

    LANDMARKS = LANDMARKS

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
        self.space = space
        self.scale = tuple(map(float, image_size[:2])) if space == "image" else (1.0, 1.0)
        self.col = {n: column[n] for n in self.LANDMARKS}
        self.R_bt, self.arms = _arms4(robot, limits)
        self.names = tuple(j for joints, _ in self.arms for j in joints) + tuple(
            robot.retarget["head"]["joints"]) + tuple(robot.retarget["hip"]["joints"])
        self.pose = InitialPose(max(1, round(TEMPLATE_SECONDS * rate)),
                                IMAGE_TEMPLATE if space != "world" else ("elev", "roll", "pitch"))
        self.singular_deg = singular_deg
        self.prev = [None, None]

    def _raw(self, x):
        rows = x.tolist()
        if self.space == "world":
            return world_parts_frame(body_points(rows, self.col))
        return image_raw(rows, self.col, self.scale)

    def _angles(self, r):
        t = self.pose.template
        if self.space == "world":
            seg = r["seg"]
            rest = [r["yaw"], t["elev"] - r["elev"], r["roll"] - t["roll"],
                    r["pitch"] - t["pitch"]]
        else:
            parts = image_parts_frame(r, t)
            seg, rest = parts["seg"], [*parts["head"], *parts["hip"]]
        out = _arm4_angles(self.arms, self.R_bt, seg.values(), self.prev, self.singular_deg)
        out += rest
        return np.array(out) if all(map(math.isfinite, out)) else None

    def push(self, x: np.ndarray) -> list:
        r = self._raw(x)
        if self.pose.template is None:  # no angles until the initial pose is known
            values = (image_template_values(r) if self.space != "world" else
                      {k: r[k] for k in ("elev", "roll", "pitch")})
            return [self._angles(b) for b in self.pose.add(r, values)]
        return [self._angles(r)]


class NaoAngles:
    """NAO's body angles from MediaPipe world landmarks or full-body Plug-in Gait markers,
    one frame at a time, by the per-frame (plain float) versions of ``nao_angles``' steps.
    From landmarks the head pitch is read against the first half second, as off-line:
    no angles until that calibration is complete."""

    def __init__(self, robot, labels, limits, rate, *, singular_deg=SINGULAR_DEG,
                 space: str = "world"):
        if space not in ("world", "lab"):
            raise DataError(f"NAO's angles need a 3D skeleton (MediaPipe world landmarks or "
                            f"Plug-in Gait markers), not {space!r} input")
        column = {s.upper(): i for i, s in enumerate(labels)}
        self.space = space
        need = list(_MP.values()) if self.space == "world" else list(PIG)
        missing = [n for n in need if n.upper() not in column]
        if missing:
            raise DataError(f"NAO's angles need {', '.join(missing)}, not among "
                            f"{', '.join(labels)}")
        self.col = {n: column[n.upper()] for n in need}
        self.R_bt, self.arms = _arms4(robot, limits)
        self.legs = {side: tuple(robot.retarget["legs"][side]["joints"])
                     for side in ("left", "right")}
        self.zero = tuple(robot.retarget["zero"]["joints"])
        self.tied = dict(robot.retarget.get("tied", {}))
        have = {"HeadYaw", "HeadPitch", *self.zero, *self.tied}
        for joints, _ in self.arms:
            have.update(joints)
        for joints in self.legs.values():
            have.update(joints)
        self.names = tuple(j for j in robot.joint_names if j in have)
        # from landmarks HeadPitch is read against the initial pose's nose elevation
        self.pose = InitialPose(max(1, round(TEMPLATE_SECONDS * rate)),
                                ("elev",) if self.space == "world" else ())
        self.singular_deg = singular_deg
        self.prev = [None, None]

    def _raw(self, x):
        p = skeleton_frame(x.tolist(), self.col, self.space)
        F = torso_frame(p)
        return p, F, head_frame(F, p)

    def _angles(self, raw):
        p, F, (yaw, elev) = raw
        q = {"HeadYaw": yaw, "HeadPitch": self.pose.template.get("elev", 0.0) - elev}
        seg = [(in_frame(F, diff(p[s + "elb"], p[s + "sho"])),
                in_frame(F, diff(p[s + "wri"], p[s + "elb"]))) for s in ("l", "r")]
        angles = _arm4_angles(self.arms, self.R_bt, seg, self.prev, self.singular_deg)
        for k, (joints, _) in enumerate(self.arms):
            q.update(zip(joints, angles[4 * k:4 * k + 4]))
        for side, s in (("left", "l"), ("right", "r")):
            q.update(zip(self.legs[side], leg_frame(F, *(p[s + n] for n in (
                "hip", "kne", "ank", "hee", "toe")))))
        for j in self.zero:
            q[j] = 0.0
        for j, src in self.tied.items():
            q[j] = q[src]
        out = [q[j] for j in self.names]
        return np.array(out) if all(map(math.isfinite, out)) else None

    def push(self, x: np.ndarray) -> list:
        raw = self._raw(x)
        if self.pose.template is None:
            return [self._angles(b) for b in self.pose.add(raw, {"elev": raw[2][1]})]
        return [self._angles(raw)]

"""NAO's centre of mass over its feet, with Pinocchio: where the centre of mass lies in a
supporting sole's frame (the sole flat on the floor: the floor is that frame's x-y
plane), its Jacobian in the joint angles, the other sole's pose relative to it, and the
support polygon (one sole's rectangle, or the convex hull of both).

The model has a free-flyer root, so that the torso (NAO's root link, 1.05 kg) counts in
the centre of mass: with a fixed base Pinocchio leaves the root link out.

Where the centre of mass may stand is less than the sole: NAO's ankle pitch holds 3.0
N m (the URDF's effort), which carries its 5.3 kg only 58 mm ahead of the ankle, while
the sole reaches 110 mm ahead (MuJoCo: the ankle gave way and NAO fell forward with the
centre of mass 70-78 mm ahead, well inside the sole). With ``torque_share`` in the
robot's ``[balance]`` (NAO: 0.8), each sole's rectangle (:attr:`Body.rects`) is cut to
where the ankle's pitch and roll need at most that share of their efforts; the soles
themselves (:attr:`Body.soles_rects`) are what a lifted foot keeps clear of the floor.
"""

from __future__ import annotations

import numpy as np

from ..errors import MocaptkError

SIDES = ("left", "right")


def planar(rel) -> np.ndarray:
    """(x, y, heading) of a placement (Pinocchio SE3) on its parent's floor."""
    R = rel.rotation
    return np.array([rel.translation[0], rel.translation[1], np.arctan2(R[1, 0], R[0, 0])])


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


class Body:
    """NAO (or a robot with a ``[balance]`` table in its ``retarget.toml``) for balance.

    Attributes:
        names: The joints the configuration vectors hold, in order.
    """

    def __init__(self, robot):
        import pinocchio as pin

        bal = robot.retarget.get("balance")
        if not bal:
            raise MocaptkError(f"robot {robot.name!r} has no [balance] table in its "
                               "retarget.toml (soles and their support rectangles)")
        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(robot.urdf), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self._neutral = pin.neutral(self.model)
        self.names = tuple(n for n in self.model.names[2:])
        self.iq = np.array([self.model.joints[self.model.getJointId(n)].idx_q
                            for n in self.names])
        self.iv = np.array([self.model.joints[self.model.getJointId(n)].idx_v
                            for n in self.names])
        self.soles = {s: self.model.getFrameId(bal["soles"][s]) for s in SIDES}
        self.mass = float(pin.computeTotalMass(self.model))
        self.rects = {s: _corners(bal[f"{s}_polygon"]) for s in SIDES}
        #: the soles themselves (the rectangles are where the centre of mass may stand)
        self.soles_rects = dict(self.rects)
        share = bal.get("torque_share")
        self.knees, self.knee_reach = {}, {s: np.inf for s in SIDES}
        self._knees_at = np.zeros((2, 3))
        if share:  # where the ankle can hold the body up: a part of the sole
            self.rects = {s: self._holdable(robot, s, self.rects[s], float(share))
                          for s in SIDES}
            knees = {s: [j for j in robot.retarget["legs"][s]["joints"] if "Knee" in j]
                     for s in SIDES}
            if all(knees.values()):  # and the knee, bent, holds it up only so far ahead
                m = self.model
                self.knees = {s: m.getJointId(k[0]) for s, k in knees.items()}
                self.knee_reach = {s: float(share) * m.effortLimit[m.joints[j].idx_v]
                                   / (self.mass * 9.81) for s, j in self.knees.items()}

    def _holdable(self, robot, side: str, rect: np.ndarray, share: float) -> np.ndarray:
        """``rect`` (4, 2) cut to where the centre of mass may stand over it with the
        ankle's pitch and roll torques at most ``share`` of their limits (the URDF's
        effort) holding the whole robot up: the body's weight times the distance from
        the ankle. Further out the ankle gives way before the sole tips."""
        pin, m, d = self.pin, self.model, self.data
        pin.forwardKinematics(m, d, self._neutral)
        pin.updateFramePlacements(m, d)
        pitch, roll = robot.retarget["legs"][side]["joints"][-2:]
        sole = d.oMf[self.soles[side]]
        ankle = (sole.inverse() * d.oMi[m.getJointId(pitch)]).translation
        weight = self.mass * 9.81
        reach_x = share * m.effortLimit[m.joints[m.getJointId(pitch)].idx_v] / weight
        reach_y = share * m.effortLimit[m.joints[m.getJointId(roll)].idx_v] / weight
        lo = np.maximum(rect.min(axis=0), ankle[:2] - [reach_x, reach_y])
        hi = np.minimum(rect.max(axis=0), ankle[:2] + [reach_x, reach_y])
        return _corners({"x": [lo[0], hi[0]], "y": [lo[1], hi[1]]})

    def knee_band(self, side: str) -> tuple[float, float]:
        """The x range [m] in ``side``'s sole frame over which the centre of mass lies
        near enough (along the sole) to that leg's knee for the knee to hold the whole
        body up (:attr:`knee_reach` [side] either side of it: ``torque_share`` of its
        effort over the robot's weight), after :meth:`update`; unbounded without
        ``torque_share``. The correction's compiled step cuts the rectangles to this
        band itself (:func:`.kernels.knee_band`)."""
        from .kernels import knee_band

        if not self.knees:
            return -np.inf, np.inf
        M = self.data.oMf[self.soles[side]]
        lo, hi = knee_band(M.rotation, M.translation,
                           self.data.oMi[self.knees[side]].translation, self.knee_reach[side])
        return float(lo), float(hi)

    def angles_of(self, traj) -> np.ndarray:
        """A trajectory's joint angles (T, n) in :attr:`names`' order (0 for a joint it
        does not hold)."""
        out = np.zeros((traj.n_frames, len(self.names)))
        col = {n: i for i, n in enumerate(traj.joint_names)}
        for i, j in enumerate(self.names):
            if j in col:
                out[:, i] = traj.positions[:, col[j]]
        return out

    def configurations(self, angles: np.ndarray) -> np.ndarray:
        """:meth:`configuration` of many joint angles (T, n): (T, nq)."""
        q = np.tile(self._neutral, (len(angles), 1))
        q[:, self.iq] = angles
        return q

    def configuration(self, angles: np.ndarray) -> np.ndarray:
        """Pinocchio's configuration (nq,) for joint ``angles`` (in :attr:`names`' order),
        the root at the origin."""
        q = self._neutral.copy()
        q[self.iq] = angles
        return q

    def placements(self, angles: np.ndarray) -> tuple:
        """For many configurations (T, n): (the centre of mass (T, 3), each sole's
        origin (T, 3) and rotation (T, 3, 3), as dicts by side), in the root's frame.
        Kinematics only: no Jacobians."""
        pin, m, d = self.pin, self.model, self.data
        n = len(angles)
        com = np.empty((n, 3))
        pos = {s: np.empty((n, 3)) for s in SIDES}
        rot = {s: np.empty((n, 3, 3)) for s in SIDES}
        soles = [(self.soles[s], pos[s], rot[s]) for s in SIDES]
        centre, place = pin.centerOfMass, pin.updateFramePlacement
        for t, q in enumerate(self.configurations(angles)):
            com[t] = centre(m, d, q, False)
            for f, p, r in soles:  # the two soles' frames only
                M = place(m, d, f)
                p[t], r[t] = M.translation, M.rotation
        return com, pos, rot

    def update(self, angles: np.ndarray) -> None:
        """Kinematics, frames, Jacobians and the centre of mass at ``angles``."""
        pin, m, d = self.pin, self.model, self.data
        q = self.configuration(angles)
        pin.computeJointJacobians(m, d, q)
        for f in self.soles.values():  # the soles' frames are the ones read
            pin.updateFramePlacement(m, d, f)
        # the centre of mass too, from the placements just computed
        self.Jcom = pin.jacobianCenterOfMass(m, d, False)

    def kinematics(self, anchor: str) -> tuple:
        """(the centre of mass (3,), its Jacobian (3, nv), ``anchor``'s sole rotation,
        origin and Jacobian (6, nv), the other sole's three, the two knees' positions
        (2, 3), ``anchor``'s first; zeros without :attr:`knees`) in the world, after
        :meth:`update`: what :func:`.kernels.frame_step` reads."""
        other = SIDES[1 - SIDES.index(anchor)]
        Ma, Ja = self._frame(anchor)
        Mo, Jo = self._frame(other)
        knees = self._knees_at
        if self.knees:
            oMi = self.data.oMi
            knees[0] = oMi[self.knees[anchor]].translation
            knees[1] = oMi[self.knees[other]].translation
        return (self.data.com[0], self.Jcom, Ma.rotation, Ma.translation, Ja, Mo.rotation,
                Mo.translation, Jo, knees)

    def _frame(self, side):
        pin = self.pin
        fid = self.soles[side]
        J = pin.getFrameJacobian(self.model, self.data, fid,
                                 pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return self.data.oMf[fid], J

    def com_in_sole(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """(the centre of mass (3,) in ``side``'s sole frame, its Jacobian (3, n) in the
        joint angles), after :meth:`update`."""
        M, Js = self._frame(side)
        r = self.data.com[0] - M.translation
        J = M.rotation.T @ (self.Jcom - Js[:3] + _skew(r) @ Js[3:])
        return M.rotation.T @ r, J[:, self.iv]

    def _relative(self, anchor: str):
        """(the other side, its sole's placement in ``anchor``'s sole frame)."""
        other = SIDES[1 - SIDES.index(anchor)]
        return other, self.data.oMf[self.soles[anchor]].inverse() * \
            self.data.oMf[self.soles[other]]

    def _relative_motion(self, anchor: str):
        """(the other side, its placement in ``anchor``'s sole frame, the Jacobians
        (3, nv) of its origin's velocity and of its angular velocity relative to that
        frame, in that frame's axes)."""
        other, rel = self._relative(anchor)
        Ma, Ja = self._frame(anchor)
        Mo, Jo = self._frame(other)
        Ra = Ma.rotation
        p = Mo.translation - Ma.translation
        Jv = Ra.T @ (Jo[:3] - Ja[:3] + _skew(p) @ Ja[3:])
        Jw = Ra.T @ (Jo[3:] - Ja[3:])
        return other, rel, Jv, Jw

    def other_sole(self, anchor: str) -> tuple[np.ndarray, np.ndarray]:
        """The other sole relative to ``anchor``'s: (the error of it lying flat on the
        floor (3,): height, and the x and y of its normal; that error's Jacobian (3, n)),
        after :meth:`update`."""
        _, rel, Jv, Jw = self._relative_motion(anchor)
        n = rel.rotation[:, 2]
        err = np.array([rel.translation[2], n[0], n[1]])
        J = np.vstack([Jv[2:3], (-_skew(n) @ Jw)[:2]])
        return err, J[:, self.iv]

    def other_place(self, anchor: str) -> tuple[np.ndarray, np.ndarray]:
        """The other sole's place on ``anchor``'s floor: ((x, y, heading) (3,), their
        Jacobian (3, n)), after :meth:`update`."""
        _, rel, Jv, Jw = self._relative_motion(anchor)
        return planar(rel), np.vstack([Jv[:2], Jw[2:3]])[:, self.iv]

    def other_corners(self, anchor: str) -> tuple[np.ndarray, np.ndarray]:
        """The other sole's four corners' heights (4,) above ``anchor``'s sole plane (the
        floor), and their Jacobian (4, n), after :meth:`update`: a lifted foot must
        clear the floor with all of them, not only with its sole's origin."""
        other, rel, Jv, Jw = self._relative_motion(anchor)
        rc = np.hstack([self.soles_rects[other], np.zeros((4, 1))]) @ rel.rotation.T
        heights = rel.translation[2] + rc[:, 2]
        J = Jv[2][None, :] + rc[:, 1:2] * Jw[0][None, :] - rc[:, 0:1] * Jw[1][None, :]
        return heights, J[:, self.iv]

    def polygon(self, support: str, anchor: str) -> np.ndarray:
        """The support polygon (K, 2), counter-clockwise, in ``anchor``'s sole frame: its
        rectangle, or in double support the hull of both soles' (the other's corners
        projected on the floor), after :meth:`update`."""
        if support != "both":
            return self.rects[anchor]
        other, rel = self._relative(anchor)
        corners = np.hstack([self.rects[other], np.zeros((4, 1))]) @ rel.rotation.T \
            + rel.translation
        return hull(np.vstack([self.rects[anchor], corners[:, :2]]))

    def com_margin(self, support: str) -> float:
        """The centre of mass's margin [m] inside the polygon of ``support`` (``"left"``,
        ``"right"``, ``"both"``), after :meth:`update`."""
        anchor = anchor_of(support)
        return margin(self.polygon(support, anchor), self.com_in_sole(anchor)[0][:2])


def anchor_of(support: str) -> str:
    """The sole a support's frame is taken on: its leg's, the left one for ``"both"``."""
    return "left" if support in ("left", "both") else "right"


def _corners(box: dict) -> np.ndarray:
    (x0, x1), (y0, y1) = box["x"], box["y"]
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def hull(points: np.ndarray) -> np.ndarray:
    """The convex hull (K, 2) of a few ``points``, counter-clockwise (Andrew's monotone
    chain, compiled: :func:`.kernels.hull_ccw`; for the 8 corners of two soles it is
    faster than scipy's Qhull, which the test checks it against)."""
    from .kernels import hull_ccw

    return hull_ccw(np.ascontiguousarray(points, dtype=np.float64))


def hull_margins(points: np.ndarray, p: np.ndarray) -> np.ndarray:
    """:func:`margin` of each point ``p`` (T, 2) in the convex hull of its own ``points``
    (T, K, 2), for many at once (:func:`.kernels.hull_margins_loop`)."""
    from .kernels import hull_margins_loop

    return hull_margins_loop(np.ascontiguousarray(points, dtype=np.float64),
                             np.ascontiguousarray(p, dtype=np.float64))


def rect_margins(box: np.ndarray, p: np.ndarray) -> np.ndarray:
    """:func:`margin` of each point ``p`` (T, 2) in the rectangle ``box`` (4, 2) of
    :func:`_corners` (axis-aligned), for many at once."""
    (x0, y0), (x1, y1) = box[0], box[2]
    return np.min(np.stack([p[:, 0] - x0, x1 - p[:, 0], p[:, 1] - y0, y1 - p[:, 1]]), axis=0)


def margin(polygon: np.ndarray, point: np.ndarray) -> float:
    """Signed distance [m] of ``point`` (2,) inside the convex ``polygon`` (K, 2),
    counter-clockwise: positive inside (to the nearest edge), negative outside."""
    from .kernels import polygon_margin

    return float(polygon_margin(np.ascontiguousarray(polygon, dtype=np.float64),
                                float(point[0]), float(point[1])))


def inside_point(polygon: np.ndarray, point: np.ndarray, margin_m: float) -> np.ndarray:
    """The point on the segment from ``point`` to the polygon's centroid nearest to
    ``point`` that lies ``margin_m`` inside (the centroid itself if none does). Each
    edge's distance is linear along the segment, so the point is exact."""
    from .kernels import inside_target

    x, y = inside_target(np.ascontiguousarray(polygon, dtype=np.float64), float(point[0]),
                         float(point[1]), float(margin_m))
    return np.array([x, y])

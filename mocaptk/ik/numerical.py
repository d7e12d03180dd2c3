"""Numerical arm IK: task-priority damped least squares with Pinocchio (SPEC section 9).

The same targets as the analytic solver (:mod:`.arm7`): four link-fixed directions
(upper arm, forearm, wrist bar, hand), each weighted by its length on the robot so that
an error reads as a displacement in metres. The elbow task (upper-arm direction) comes
first and the wrist task (forearm direction) acts in its null space,

    dq_E = J_E^+ e_E,   P_E = I - J_E^+ J_E,   dq = dq_E + (J_W P_E)^+ (e_W - J_W dq_E)

with ``J^+`` the pseudo-inverse (singular values below 1e-8 dropped; steps capped
at 0.5 rad); the same recursion carries on with the wrist
bar, then the hand, each in the null space of the tasks before it. With this order a
measured direction that no pose can match exactly (noise, a bar not square to the
forearm) is resolved the way the analytic chain resolves it, so the two solvers can be
compared on real recordings. Each frame starts from the previous frame's
answer; the first frame tries a few starts and keeps the one inside (or least outside)
the joint ranges. Works for any 7-joint chain of a URDF (a per-frame loop: this is the
checking and fallback solver; the analytic one is the fast path).
"""

from __future__ import annotations

import numpy as np

from ..robot.arm_chain import ArmChain
from .fill import wrap_near
from .kernels.vec import violation

RCOND = 1e-8       # singular values below this (relative) count as zero
MAX_STEP = 0.5     # [rad] longest step of one iteration
MAX_ITER = 60
TOL = 1e-7    # [rad] step size that ends the iterations (quadratic convergence: the
              # error after it is far smaller; a finer one only chases rounding noise)
BRANCH_JUMP = 0.1  # [rad] further outside the ranges than the last frame: try others


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _pinv(J):
    """Pseudo-inverse that drops directions the task cannot move (a direction task has
    rank 2, and the later tasks lose rank in the earlier ones' null space)."""
    return np.linalg.pinv(J, rcond=RCOND)


class ArmSolver:
    """Pinocchio model of one arm (other joints locked at zero) and its direction tasks."""

    def __init__(self, robot, chain: ArmChain):
        import pinocchio as pin

        self.pin = pin
        self.chain = chain
        self.model = robot.reduced_model(list(chain.joints))
        self.data = self.model.createData()
        self.ids = [self.model.getJointId(j) for j in chain.joints]
        L_u, L_f, L_h = chain.lengths
        # tasks in priority order: (link index in the chain, direction at zero, weight)
        self.tasks = [(2, chain.upper, L_u), (3, chain.fore, L_f), (4, chain.bar, L_h),
                      (6, chain.hand, L_h)]
        q0 = pin.neutral(self.model)
        pin.forwardKinematics(self.model, self.data, q0)
        # each direction in its link's local axes
        self.local = {k: self.data.oMi[self.ids[k]].rotation.T.copy() for k in range(7)}

    def _task(self, task, target):
        """(error (3,), Jacobian (3, 7)) of one direction task at the current pose."""
        pin, m, d = self.pin, self.model, self.data
        k, v, wgt = task
        cur = d.oMi[self.ids[k]].rotation @ (self.local[k] @ v)
        Jw = pin.getJointJacobian(m, d, self.ids[k], pin.ReferenceFrame.WORLD)[3:]
        return wgt * (target - cur), -wgt * _skew(cur) @ Jw

    def solve_frame(self, q: np.ndarray, u, f, b, h) -> np.ndarray:
        """Angles for one frame's root-axes directions, starting from ``q``."""
        pin, m, d = self.pin, self.model, self.data
        q = q.copy()
        eye = np.eye(m.nv)
        for _ in range(MAX_ITER):
            pin.computeJointJacobians(m, d, q)
            dq, P = np.zeros(m.nv), eye
            for task, target in zip(self.tasks, (u, f, b, h)):
                e, J = self._task(task, target)
                JP = J @ P
                JPp = _pinv(JP)
                dq = dq + JPp @ (e - J @ dq)
                P = P - JPp @ JP
            n = np.sqrt(dq @ dq)
            if n > MAX_STEP:
                dq *= MAX_STEP / n
            q = q + dq
            if np.sqrt(dq @ dq) < TOL:
                break
        return q

    def _wrapped(self, q):
        mid = 0.5 * (self.chain.lower + self.chain.upper_limit)
        return wrap_near(q, mid)

    def _violation(self, q) -> float:
        return float(violation(np.asarray(q, dtype=np.float64), self.chain.lower,
                               self.chain.upper_limit, 0, 7))

    def solve(self, upper, fore, bar, hand, *, starts: int = 8, seed: int = 0) -> np.ndarray:
        """Angles (T, 7) from thorax-frame directions (T, 3); NaN rows stay NaN."""
        c = self.chain
        R = c.thorax_to_root
        targets = [np.asarray(v, dtype=float) @ R.T for v in (upper, fore, bar, hand)]
        for t in targets:
            t /= np.linalg.norm(t, axis=1, keepdims=True)
        T = targets[0].shape[0]
        out = np.full((T, 7), np.nan)
        q, last = None, 0.0
        rng = np.random.default_rng(seed)
        for i in range(T):
            tg = [t[i] for t in targets]
            if not all(np.isfinite(x).all() for x in tg):
                continue
            sols = [] if q is None else [self._wrapped(self.solve_frame(q, *tg))]
            if not sols or self._violation(sols[0]) > last + BRANCH_JUMP:
                # a fresh start (first frame, or the warm start slid onto a branch further
                # outside the ranges): the middle of the ranges and random poses within
                tries = [0.5 * (c.lower + c.upper_limit)]
                tries += [rng.uniform(c.lower, c.upper_limit) for _ in range(starts - 1)]
                sols += [self._wrapped(self.solve_frame(s, *tg)) for s in tries]
            q = min(sols, key=self._violation)
            last = self._violation(q)
            out[i] = q
        return out

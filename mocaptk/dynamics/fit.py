"""Inverse dynamics as one sparse nonlinear least-squares problem over all frames (SPEC
section 9, with the paper's own conclusions applied).

Unknowns: the configuration ``q_k`` and the torque ``tau_k`` at every knot ``k``. The
knots are the frames, each interval split in ``substeps`` (the dynamics is held at the
knots, the data at the frames), so velocities and accelerations are central differences
on the knots' finer grid, not of the frames: at 30 fps central differences of the frames
alone are about 8 % off on a falling arm. ``q_k = q_ik,k (+) delta_k`` on the
configuration manifold (``pinocchio.integrate``) around the IK's solution, so the
unknowns are plain vectors.

Residuals, each divided by the size of an error that counts as one (:class:`Noise`):

* 3D: the upper arm's and forearm's vectors against the rescaled landmarks', by
  sqrt(2) times the landmarks' noise in metres;
* 2D: the shoulder's, elbow's and wrist's reprojection against the image landmarks, by
  the pixel noise, with a Huber loss (a landmark detector's outliers);
* dynamics: ``RNEA(q_k, qd_k, qdd_k) - tau_k``, by each joint's static holding torque
  times a small share (a penalty);
* torque smoothness ``d tau / dt``, by the static torque per second (not ``|tau|``,
  which biases holding torques toward zero);
* the upper arm's roll rate, velocity and acceleration smoothness (``qdd`` and
  ``d qdd / dt``), a weak pull to the IK, and the shoulder's track held nearly still.

Dividing by noise levels in each quantity's own unit is the normalisation the paper's
conclusion asks for (3D by the arm's length, 2D by the image diagonal, torques by the
static torque), with the weights made physical. The sums over knots approximate
integrals over time (each residual times the square root of its interval), so the
weights do not depend on ``substeps``. The Jacobian is analytic: Pinocchio's RNEA
derivatives (``computeRNEADerivatives``), the derivatives of ``difference`` and
``integrate`` on the manifold, the frames' Jacobians and the projection's. The steps are
Levenberg-Marquardt, each solved exactly by a sparse LU factorisation (:func:`solve`),
the elbow bounded to [0, pi].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

from .model import NV, shoulder_rotations, shoulder_to_world, static_torques

STRAIGHT_DEG = 10.0  # an arm this close to straight does not show its elbow's axis
SETTLE = 1e-3  # converged when no torque the landmarks show changes by more (x static)
TOL = 1e-4     # converged when a step lowers the cost by less than this share of it
HUBER = 3.0  # the 2D residual is quadratic up to this many noise levels, linear beyond


@dataclass(frozen=True)
class Noise:
    """What each residual is divided by: the size of an error that counts as one.

    Attributes:
        landmarks_m: 3D landmark error, in [m] (a segment's vector, between two
            landmarks, has sqrt(2) times it).
        image_px: 2D landmark error, in [px].
        dynamics: ``RNEA - tau`` as a share of the static torque (a penalty: small).
        torque_rate: ``d tau / dt`` as static torques per second.
        shoulder_speed: The shoulder's speed in the camera frame, in [m/s] (the model's
            shoulder is fixed: a person who stays in place).
        acceleration: ``qdd``, in [rad/s^2] (velocity smoothness).
        jerk: ``d qdd / dt``, in [rad/s^3] (acceleration smoothness).
        roll_rate: The upper arm's spin about its own axis, in [rad/s]. With the arm
            straight, nothing else sees it, yet it carries the elbow's axis: held by
            this, the axis follows the frames where the arm is bent.
        ik_rad: The configuration's offset from the IK's, in [rad]: a weak pull that
            settles what nothing else does.
    """

    landmarks_m: float = 0.01
    image_px: float = 2.0
    dynamics: float = 1e-2
    torque_rate: float = 0.7
    shoulder_speed: float = 0.06
    acceleration: float = 1e3
    jerk: float = 1e4
    roll_rate: float = 3.0
    ik_rad: float = 0.5


@dataclass
class Problem:
    """The data of one fit. Shapes: T frames, N = (T - 1) * substeps + 1 knots.

    Attributes:
        model, data: The arm (:func:`~mocaptk.dynamics.model.arm_model`).
        body: Its :class:`~mocaptk.dynamics.body.ArmBody`.
        rate: Frames per second.
        base: Configurations at the knots the unknowns are offsets from, (N, 5).
        targets: Elbow and wrist relative to the shoulder per frame, (T, 2, 3) [m]; NaN
            where unseen.
        camera: A :class:`~mocaptk.dynamics.camera.Camera`, or None (no 2D term).
        shoulder: The shoulder in the camera frame per frame, (T, 3) [m]: the start of
            its unknowns when there is a camera.
        pixels: Shoulder, elbow and wrist in the image per frame, (T, 3, 2) [px]; NaN
            where unseen.
    """

    model: object
    data: object
    body: object
    rate: float
    substeps: int
    base: np.ndarray
    targets: np.ndarray
    camera: object = None
    shoulder: np.ndarray | None = None
    pixels: np.ndarray | None = None
    noise: Noise = Noise()


class _Assembler:
    """Residuals and a sparse Jacobian assembled from groups of equal dense blocks. The
    groups come in the same order at every evaluation, so the pattern (and its order in
    CSR) is worked out once, and after that only the values are placed."""

    def __init__(self, pattern=None):
        self.pattern = pattern
        self.res, self.vals, self.rows, self.cols = [], [], [], []
        self.row = 0

    def add(self, values: np.ndarray, blocks=None):
        """``values`` (n, r): n residual blocks of r rows; ``blocks``: [(first column of
        each (n,), block (n, r, c))], the Jacobian's (None: residuals only)."""
        n, r = values.shape
        self.res.append(values.ravel())
        for cols0, B in blocks or ():
            c = B.shape[2]
            if self.pattern is None:
                rr = self.row + np.arange(n)[:, None, None] * r + np.arange(r)[None, :, None]
                cc = np.asarray(cols0)[:, None, None] + np.arange(c)[None, None, :]
                self.rows.append(np.broadcast_to(rr, (n, r, c)).ravel())
                self.cols.append(np.broadcast_to(cc, (n, r, c)).ravel())
            self.vals.append(B.ravel())
        self.row += n * r

    def residuals(self) -> np.ndarray:
        return np.concatenate(self.res)

    def matrix(self, n_cols: int) -> sparse.csr_matrix:
        vals = np.concatenate(self.vals)
        if self.pattern is None:
            rows, cols = np.concatenate(self.rows), np.concatenate(self.cols)
            order = sparse.csr_matrix((np.arange(1, len(vals) + 1, dtype=float),
                                       (rows, cols)), shape=(self.row, n_cols))
            if order.nnz != len(vals):  # pragma: no cover - a block placed twice
                raise AssertionError("overlapping Jacobian blocks")
            self.pattern = (order.data.astype(np.int64) - 1, order.indices, order.indptr)
        perm, indices, indptr = self.pattern
        return sparse.csr_matrix((vals[perm], indices, indptr), shape=(self.row, n_cols))


class Fit:
    """The residuals and their Jacobian for :class:`Problem` ``p``; ``x`` holds the
    offsets (N, 4) then the torques over their static scales (N, 4)."""

    def __init__(self, p: Problem):
        import pinocchio as pin

        self.p, self.pin = p, pin
        self.N = len(p.base)
        self.hk = 1.0 / (p.rate * p.substeps)
        self.scale = np.repeat(static_torques(p.body), [3, 1])   # (4,) [N m]
        self.frames = np.arange(0, self.N, p.substeps)            # knot of each frame
        self.ids = (p.model.getFrameId("elbow"), p.model.getFrameId("wrist"))
        self.seen3 = np.isfinite(p.targets).all(-1)
        self.T = len(p.targets)
        if p.camera is not None:
            self.seen2 = np.isfinite(p.pixels).all(-1)  # (T, 3): shoulder, elbow, wrist
            self.n_track = 3 * self.T
        else:
            self.seen2 = np.zeros((self.T, 3), bool)
            self.n_track = 0
        self._pattern = None

    @property
    def n(self) -> int:
        """Number of unknowns."""
        return 2 * NV * self.N + self.n_track

    def bounds(self) -> tuple:
        """The elbow in [0, pi] as bounds on its offsets; the rest free."""
        lo, hi = np.full(self.n, -np.inf), np.full(self.n, np.inf)
        e = np.arange(self.N) * NV + 3
        lo[e], hi[e] = -self.p.base[:, 4], math.pi - self.p.base[:, 4]
        return lo, hi

    def configurations(self, x: np.ndarray) -> np.ndarray:
        """(N, 5) configurations of ``x``."""
        pin, m = self.pin, self.p.model
        d = x[: NV * self.N].reshape(self.N, NV)
        return np.array([pin.integrate(m, qb, dk) for qb, dk in zip(self.p.base, d)])

    def torques(self, x: np.ndarray) -> np.ndarray:
        """(N, 4) torques [N m] of ``x`` (the shoulder's in the world frame)."""
        return x[NV * self.N: 2 * NV * self.N].reshape(self.N, NV) * self.scale

    def track(self, x: np.ndarray) -> np.ndarray | None:
        """(T, 3) the shoulder in the camera frame [m], or None without a camera."""
        if not self.n_track:
            return None
        return self.p.shoulder + x[2 * NV * self.N:].reshape(self.T, 3)

    def fun(self, x):
        """The residuals at ``x``."""
        return self._evaluate(x, jac=False)[0]

    def _evaluate(self, x, jac: bool = True):
        """(residuals, Jacobian or None) at ``x``. Pinocchio runs knot by knot; the
        residuals and blocks are then formed for all knots at once."""
        pin, p, m, data = self.pin, self.p, self.p.model, self.p.data
        N, hk, nz = self.N, self.hk, p.noise
        d = x[: NV * N].reshape(N, NV)
        tau = x[NV * N: 2 * NV * N].reshape(N, NV)
        track = self.track(x)
        kn = np.arange(N)
        col_t, col_s = NV * N, 2 * NV * N  # the torques' first column, the track's
        A0, A1 = pin.ArgumentPosition.ARG0, pin.ArgumentPosition.ARG1
        q = self.configurations(x)
        diff = knot_differences(m, q)
        if jac:
            Jint = np.array([pin.dIntegrate(m, qb, dk, A1) for qb, dk in zip(p.base, d)])
            D0 = np.array([pin.dDifference(m, q[k], q[k + 1], A0) for k in range(N - 1)])
            D1 = np.array([pin.dDifference(m, q[k], q[k + 1], A1) for k in range(N - 1)])
        out = _Assembler(self._pattern if jac else None)
        self._data_terms(out, q, track, Jint if jac else None, jac)
        # dynamics at the interior knots
        sq = math.sqrt(hk * p.rate)  # each knot stands for hk of time; a frame for 1/rate
        ki = kn[1:-1]
        v, a = central_rates(diff, hk)
        t = np.array([pin.rnea(m, data, q[k], v[i], a[i]) for i, k in enumerate(ki)])
        R = shoulder_rotations(q[ki])
        # the shoulder's torque in the world frame: R(q) times RNEA's (upper arm frame),
        # so that a straight arm's roll, which the data hardly see, does not turn the
        # torque unknowns with it
        world = np.concatenate([np.einsum("kij,kj->ki", R, t[:, :3]), t[:, 3:]], axis=1)
        wd = sq / nz.dynamics
        blocks = None
        if jac:
            # (Pinocchio returns views of its data's matrices: copied before the next call)
            der = [tuple(np.array(x_) for x_ in pin.computeRNEADerivatives(m, data, q[k], v[i],
                                                                          a[i]))
                   for i, k in enumerate(ki)]
            dtq, dtv, dta = (np.array([x_[j] for x_ in der]) for j in range(3))
            D0b, D1b, D0f, D1f = D0[:-1], D1[:-1], D0[1:], D1[1:]
            mm = np.matmul
            prev = mm(dtv, D0b) / (2 * hk) - mm(dta, D0b) / hk ** 2
            here = dtq + mm(dtv, D0f + D1b) / (2 * hk) + mm(dta, D0f - D1b) / hk ** 2
            nxt = mm(dtv, D1f) / (2 * hk) + mm(dta, D1f) / hk ** 2
            for X in (prev, here, nxt):
                X[:, :3, :] = mm(R, X[:, :3, :])
            here[:, :3, :3] -= mm(R, _skews(t[:, :3]))
            rs = (wd / self.scale)[None, :, None]
            blocks = [(NV * (ki - 1), rs * mm(prev, Jint[:-2])),
                      (NV * ki, rs * mm(here, Jint[1:-1])),
                      (NV * (ki + 1), rs * mm(nxt, Jint[2:])),
                      (col_t + NV * ki, np.broadcast_to(-wd * np.eye(NV), (len(ki), NV, NV)))]
            # d acceleration / d offsets, at the knots before, at and after
            Bp = mm(-D0b / hk ** 2, Jint[:-2])
            Bh = mm((D0f - D1b) / hk ** 2, Jint[1:-1])
            Bn = mm(D1f / hk ** 2, Jint[2:])
        out.add((world / self.scale - tau[ki]) * wd, blocks)
        if nz.roll_rate:  # the upper arm's spin about its own axis (its frame's x)
            wr = sq / nz.roll_rate
            out.add(v[:, :1] * wr, [
                (NV * (ki - 1), wr * mm(D0b[:, :1] / (2 * hk), Jint[:-2])),
                (NV * ki, wr * mm((D0f + D1b)[:, :1] / (2 * hk), Jint[1:-1])),
                (NV * (ki + 1), wr * mm(D1f[:, :1] / (2 * hk), Jint[2:]))] if jac else None)
        if nz.acceleration:
            wa = sq / nz.acceleration
            out.add(a * wa, [(NV * (ki - 1), wa * Bp), (NV * ki, wa * Bh),
                             (NV * (ki + 1), wa * Bn)] if jac else None)
        if nz.jerk and len(ki) > 1:
            wj = sq / (hk * nz.jerk)
            kj = ki[:-1]
            out.add((a[1:] - a[:-1]) * wj, [
                (NV * (kj - 1), -wj * Bp[:-1]), (NV * kj, wj * (Bp[1:] - Bh[:-1])),
                (NV * (kj + 1), wj * (Bh[1:] - Bn[:-1])), (NV * (kj + 2), wj * Bn[1:])]
                if jac else None)
        if nz.ik_rad:
            wi = sq / nz.ik_rad
            out.add(d * wi, [(NV * kn, np.broadcast_to(wi * np.eye(NV), (N, NV, NV)))]
                    if jac else None)
        wt = sq / (hk * nz.torque_rate)  # torque smoothness
        eye = np.broadcast_to(wt * np.eye(NV), (N - 1, NV, NV))
        out.add((tau[1:] - tau[:-1]) * wt, [(col_t + NV * kn[:-1], -eye),
                                           (col_t + NV * kn[1:], eye)] if jac else None)
        if self.n_track:  # the shoulder held still (the model's fixed base), loosely
            ws = p.rate / nz.shoulder_speed
            ti = np.arange(self.T - 1)
            eye3 = np.broadcast_to(ws * np.eye(3), (self.T - 1, 3, 3))
            out.add((track[1:] - track[:-1]) * ws, [(col_s + 3 * ti, -eye3),
                                                   (col_s + 3 * (ti + 1), eye3)]
                    if jac else None)
        r = out.residuals()
        if not jac:
            return r, None
        J = out.matrix(self.n)
        self._pattern = out.pattern
        return r, J

    def _data_terms(self, out: _Assembler, q, track, Jint, jac: bool):
        """The 3D and 2D residuals of the frames, into ``out``."""
        pin, p, m, data = self.pin, self.p, self.p.model, self.p.data
        nz = p.noise
        ie, iw = self.ids
        lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        T = self.T
        kf = self.frames
        use = self.seen3.any(1) | self.seen2[:, 1:].any(1)
        P = np.zeros((T, 2, 3))
        JF = np.zeros((T, 2, 3, NV))
        for i in np.flatnonzero(use):
            if jac:
                pin.computeJointJacobians(m, data, q[kf[i]])
                pin.updateFramePlacements(m, data)
                JF[i, 0] = pin.getFrameJacobian(m, data, ie, lwa)[:3] @ Jint[kf[i]]
                JF[i, 1] = pin.getFrameJacobian(m, data, iw, lwa)[:3] @ Jint[kf[i]]
            else:
                pin.framesForwardKinematics(m, data, q[kf[i]])
            P[i, 0], P[i, 1] = data.oMf[ie].translation, data.oMf[iw].translation
        # 3D: the segments' vectors (shoulder to elbow, elbow to wrist), each landmark's
        # noise in one segment's only; a vector between two landmarks has sqrt(2) x theirs
        w3 = 1.0 / (math.sqrt(2.0) * nz.landmarks_m)
        tg = p.targets
        e = np.flatnonzero(self.seen3[:, 0])
        out.add((P[e, 0] - tg[e, 0]) * w3, [(NV * kf[e], w3 * JF[e, 0])] if jac else None)
        f = np.flatnonzero(self.seen3.all(1))
        out.add((P[f, 1] - P[f, 0] - tg[f, 1] + tg[f, 0]) * w3,
                [(NV * kf[f], w3 * (JF[f, 1] - JF[f, 0]))] if jac else None)
        if not self.n_track:
            return
        w2, cam = 1.0 / nz.image_px, p.camera
        col_s = 2 * NV * self.N
        s = np.flatnonzero(self.seen2[:, 0])  # the shoulder's pixel: its track only
        rr, g = _huber((cam.project(track[s]) - p.pixels[s, 0]) * w2)
        out.add(rr, [(col_s + 3 * s, w2 * g[:, :, None] * cam.project_jacobian(track[s]))]
                if jac else None)
        for j in (0, 1):  # elbow, wrist
            i = np.flatnonzero(self.seen2[:, j + 1])
            X = track[i] + P[i, j]
            rr, g = _huber((cam.project(X) - p.pixels[i, j + 1]) * w2)
            blocks = None
            if jac:
                Jc = w2 * g[:, :, None] * cam.project_jacobian(X)
                blocks = [(NV * kf[i], np.matmul(Jc, JF[i, j])), (col_s + 3 * i, Jc)]
            out.add(rr, blocks)


def knot_differences(model, q: np.ndarray) -> np.ndarray:
    """``difference(q_k, q_k+1)`` (N - 1, 4) of consecutive configurations (N, 5): the
    tangent from each knot to the next (the shoulder's in its frame; by the rotation
    vector's symmetry, also the tangent at the next knot)."""
    import pinocchio as pin

    return np.array([pin.difference(model, q[k], q[k + 1]) for k in range(len(q) - 1)])


def central_rates(diff: np.ndarray, hk: float) -> tuple[np.ndarray, np.ndarray]:
    """(velocities, accelerations) (N - 2, 4) at the interior knots: central differences
    of :func:`knot_differences` ``diff`` on knots ``hk`` [s] apart."""
    df, db = diff[1:], diff[:-1]
    return (df + db) / (2 * hk), (df - db) / hk ** 2


def _skews(v: np.ndarray) -> np.ndarray:
    """The cross-product matrices (K, 3, 3) of vectors ``v`` (K, 3)."""
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return out


def _huber(r: np.ndarray) -> tuple:
    """(residuals whose squares are the Huber loss of ``r``, d those / d ``r``)."""
    a = np.abs(r)
    big = a > HUBER
    out, g = r.copy(), np.ones_like(r)
    s = np.sqrt(2.0 * HUBER * a[big] - HUBER ** 2)
    out[big] = np.sign(r[big]) * s
    g[big] = HUBER / s
    return out, g


def solve(p: Problem, *, max_iterations: int = 50, tol: float = TOL, progress=None,
          settle: float = SETTLE):
    """(configurations (N, 5), torques (N, 4) [N m], the shoulder's track (T, 3) [m] or
    None, a :class:`Solution`) of the fit.

    Levenberg-Marquardt with each step solved exactly by a sparse LU factorisation
    (SuperLU, in scipy) of the damped normal equations: the problem is banded (a knot
    couples with its two neighbours), so that is a few milliseconds, where the iterative
    solver of scipy's ``least_squares`` for sparse problems (LSMR) needs hundreds of
    products a step on a problem this stiff (the dynamics residual is a penalty). The
    damping follows Nielsen's rule (from the ratio of the actual to the predicted
    decrease). The elbow stays in [0, pi]: an unknown on its bound that the step would
    push out is held for that step, and the rest is clipped. Converged when an accepted
    step lowers the cost by less than ``tol`` of it, or when it changes no torque the
    landmarks can show by more than ``settle`` of the static torque: the shoulder's
    anywhere, the elbow's where the arm is bent (a straight arm's elbow axis, which no
    landmark shows, may go on turning slowly)."""
    f = Fit(p)
    x = np.zeros(f.n)
    x[NV * f.N: 2 * NV * f.N] = (_initial_torques(p, p.base) / f.scale).ravel()
    lo, hi = f.bounds()
    bent = p.base[:, 4] >= math.radians(STRAIGHT_DEG)
    r, J = f._evaluate(x)
    cost = 0.5 * float(r @ r)
    lam, nu, iters, steps, message = 1e-4, 2.0, 0, 0, "iteration limit reached"
    last = float("nan")  # the last accepted step's decrease, as a share of the cost
    while iters < max_iterations:
        iters += 1
        g = J.T @ r
        free = ~(((x <= lo) & (g > 0)) | ((x >= hi) & (g < 0)))
        Jf = J[:, free]
        A = (Jf.T @ Jf).tocsc()
        D = np.maximum(A.diagonal(), 1e-9 * max(float(A.diagonal().max()), 1e-300))
        try:
            step = -splu(A + sparse.diags(lam * D, format="csc")).solve(g[free])
        except RuntimeError:  # singular: damp more
            lam *= 10.0
            continue
        dx = np.zeros_like(x)
        dx[free] = step
        x_new = np.clip(x + dx, lo, hi)
        r_new = f.fun(x_new)
        cost_new = 0.5 * float(r_new @ r_new)
        predicted = 0.5 * float(step @ (lam * D * step - g[free]))
        rho = (cost - cost_new) / predicted if predicted > 0 else -1.0
        if cost_new < cost:
            steps += 1
            last = (cost - cost_new) / cost
            change = np.abs(f.torques(x_new) - f.torques(x)) / f.scale
            seen = np.r_[change[:, :3].ravel(), change[bent, 3]]
            done = last <= tol or (seen.size > 0 and float(seen.max()) <= settle)
            x, cost = x_new, cost_new
            r, J = f._evaluate(x)
            lam *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3) if rho > 0 else 1.0
            nu = 2.0
            if progress is not None:
                progress(iters, cost)
            if done:
                message = "converged"
                break
        else:
            lam *= nu
            nu *= 2.0
            if lam > 1e12:
                message = "no step lowers the cost"
                break
    sol = Solution(x, r, cost, iters, steps, message, message == "converged", last)
    return f.configurations(x), f.torques(x), f.track(x), sol


@dataclass
class Solution:
    """What the solver did: the unknowns ``x``, residuals ``fun``, final ``cost`` (half
    the sum of squares), ``iterations`` (steps tried), ``accepted`` steps, ``message``,
    ``last_decrease`` (the last accepted step's, as a share of the cost)."""

    x: np.ndarray
    fun: np.ndarray
    cost: float
    iterations: int
    accepted: int
    message: str
    success: bool
    last_decrease: float


def _initial_torques(p: Problem, q: np.ndarray) -> np.ndarray:
    """The torques (N, 4) [N m] the knots' motion ``q`` needs (the shoulder's in the world
    frame); the end knots copy their neighbours'."""
    import pinocchio as pin

    N = len(q)
    out = np.zeros((N, NV))
    if N > 2:
        v, a = central_rates(knot_differences(p.model, q), 1.0 / (p.rate * p.substeps))
        out[1:-1] = [pin.rnea(p.model, p.data, q[k], v[i], a[i])
                     for i, k in enumerate(range(1, N - 1))]
        out[1:-1, :3] = shoulder_to_world(q[1:-1], out[1:-1, :3])
        out[0], out[-1] = out[1], out[-2]
    return out

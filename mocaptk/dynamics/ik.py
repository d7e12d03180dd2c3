"""The arm's inverse kinematics by task priority (SPEC section 9): the elbow task first,
the wrist's in its null space, warm-started from the previous frame.

    dq_E = J_E^+ D_E,   P_E = I - J_E^+ J_E,   dq = dq_E + (J_W P_E)^+ (D_W - J_W dq_E)

``J_E``, ``J_W`` are the elbow's and wrist's translation Jacobians (world axes), ``D_E``,
``D_W`` their position errors; the step is taken on the configuration manifold
(``pinocchio.integrate``). The targets are the landmarks rescaled to the model's segment
lengths (:func:`rescaled`), so both tasks can be met exactly.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError

TOL = 1e-10     # [m] both tasks met to this
MAX_STEPS = 50  # per frame
DAMPING = 0.01  # [m] of the wrist task's step
RESTART = 0.05  # [m] a frame left this far off its targets is solved again from a guess
                # (not less: near a straight arm noise bends it either way, and the
                # warm start, which keeps the roll, is the better answer)


def rescaled(shoulder, elbow, wrist, lengths) -> np.ndarray:
    """Elbow and wrist relative to the shoulder, (T, 2, 3), with the segment directions of
    the landmarks (T, 3 each) and the model's ``lengths`` (upper arm, forearm)."""
    u = elbow - shoulder
    f = wrist - elbow
    nu = np.linalg.norm(u, axis=1, keepdims=True)
    nf = np.linalg.norm(f, axis=1, keepdims=True)
    if np.any(nu < 1e-9) or np.any(nf < 1e-9):
        raise DataError("a frame has the elbow on the shoulder or the wrist on the elbow")
    e = u / nu * lengths[0]
    return np.stack([e, e + f / nf * lengths[1]], axis=1)


def _initial(model, target) -> np.ndarray:
    """A first configuration: the upper arm along the elbow's direction, the elbow bent
    toward the wrist (a start away from the straight arm, where the wrist task is
    singular)."""
    import pinocchio as pin

    x = target[0] / np.linalg.norm(target[0])
    f = target[1] - target[0]
    z = np.cross(x, f)
    if np.linalg.norm(z) < 1e-6:  # straight: any plane
        z = np.cross(x, [0.0, 0.0, 1.0] if abs(x[2]) < 0.9 else [1.0, 0.0, 0.0])
    z /= np.linalg.norm(z)
    R = np.column_stack([x, np.cross(z, x), z])
    q = pin.neutral(model)
    q[:4] = pin.Quaternion(R).coeffs()
    q[4] = 0.3
    return q


def _converge(model, data, q, te, tw, ie, iw):
    """(configuration, remaining error [m]) after task-priority steps from ``q``. The
    wrist's step is damped (``DAMPING``): near a straight arm only the upper arm's roll
    moves the wrist, by little, and an undamped step would spin it to chase noise. The
    elbow is held at its bounds, 0 and pi, when a step would take it out (past pi the
    forearm would fold through the upper arm: the same positions, another arm)."""
    import pinocchio as pin

    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    eye = np.eye(model.nv)
    err = np.inf
    for _ in range(MAX_STEPS):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        de, dw = te - data.oMf[ie].translation, tw - data.oMf[iw].translation
        err_new = max(np.abs(de).max(), np.abs(dw).max())
        if err_new < TOL or abs(err - err_new) < 0.01 * TOL:
            return q, err_new
        err = err_new
        Je = pin.getFrameJacobian(model, data, ie, lwa)[:3]
        Jw = pin.getFrameJacobian(model, data, iw, lwa)[:3]
        Je_pinv = np.linalg.pinv(Je)
        dq_e = Je_pinv @ de
        Jd = Jw @ (eye - Je_pinv @ Je)
        dq = dq_e + Jd.T @ np.linalg.solve(Jd @ Jd.T + DAMPING ** 2 * np.eye(3),
                                          dw - Jw @ dq_e)
        q = pin.integrate(model, q, dq)
        q[4] = min(max(q[4], 0.0), np.pi)  # the elbow stays in its range: [0, pi]
    return q, err


def solve(model, data, targets: np.ndarray, *, q0: np.ndarray | None = None) -> np.ndarray:
    """Configurations (T, 5) that put the elbow and wrist on ``targets`` (T, 2, 3), each
    frame warm-started from the previous one (the first from ``q0`` or a guess); a frame
    the warm start leaves more than ``RESTART`` off is solved again from a guess."""
    ie, iw = model.getFrameId("elbow"), model.getFrameId("wrist")
    out = np.empty((len(targets), model.nq))
    q = _initial(model, targets[0]) if q0 is None else np.array(q0, dtype=float)
    for t, (te, tw) in enumerate(targets):
        q, err = _converge(model, data, q, te, tw, ie, iw)
        if err > RESTART:  # a jump the warm start does not reach: start afresh
            q2, err2 = _converge(model, data, _initial(model, targets[t]), te, tw, ie, iw)
            if err2 < err:
                q = q2
        q[4] = min(q[4], np.pi)
        out[t] = q
    return out

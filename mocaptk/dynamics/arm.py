"""Shoulder and elbow torques from monocular MediaPipe landmarks and a camera (paper 003;
SPEC section 9): the steps in order.

1. The arm's landmarks (shoulder, elbow, wrist): world landmarks [m] and, when the file
   has them and a camera is given, image landmarks [px].
2. Segment lengths: the medians of the world landmarks' (or given, or ``body``'s).
3. IK (:mod:`.ik`) on the world landmarks rescaled to those lengths, frames without a
   detection interpolated for the start only.
4. The shoulder's position in the camera frame (:mod:`.camera`).
5. The inverse-dynamics fit over all frames (:mod:`.fit`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, DataError
from ..markers import Markers
from . import ik
from .body import ArmBody, arm_body
from .camera import Camera, fit_shoulder
from .fit import STRAIGHT_DEG, Noise, Problem, central_rates, knot_differences, solve
from .model import arm_model, positions, shoulder_to_world, static_torques

SIDES = ("left", "right")
SUBSTEPS = 4  # knots per frame interval: the dynamics on a grid 4x finer than the video
MAX_GAP_S = 0.5  # a run of frames without a detection longer than this is an error
MISFIT = 3.0     # a fit whose median 3D error exceeds this many landmark noise levels...
LOOSEN = 4.0     # ...is fitted again with the torque's rate allowed this many times more
LOOSEN_TRIES = 3


@dataclass
class ArmDynamics:
    """The fit, per frame (T frames).

    Attributes:
        time: [s], (T,).
        q: Shoulder quaternion (qx, qy, qz, qw: the upper arm's orientation in the camera
            frame) and elbow angle [rad], (T, 5).
        velocity, acceleration: Shoulder angular velocity [rad/s] and acceleration
            [rad/s^2] in the camera frame, and the elbow's, (T, 4).
        torque: Shoulder torque [N m] in the camera frame and elbow torque [N m]
            (positive toward flexion), (T, 4).
        shoulder: The shoulder's position in the camera frame [m], (T, 3), or None.
        error_3d: Mean distance of the model's elbow and wrist to the rescaled world
            landmarks [m], (T,) (NaN where unseen).
        error_px: Mean reprojection error of the shoulder, elbow and wrist [px], (T,) or
            None.
        elbow_axis_seen: (T,) False where the arm is within ``STRAIGHT_DEG`` of straight:
            the landmarks do not show the elbow's axis there (the upper arm's roll), so
            the elbow torque, a torque about that axis, rests on the fit's continuity
            from the frames around.
        body: The :class:`~mocaptk.dynamics.body.ArmBody` used.
        report: Solver and data figures, JSON-ready.
    """

    time: np.ndarray
    q: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    torque: np.ndarray
    shoulder: np.ndarray | None
    error_3d: np.ndarray
    error_px: np.ndarray | None
    elbow_axis_seen: np.ndarray
    body: ArmBody
    side: str
    report: dict = field(default_factory=dict)

    def columns(self) -> dict:
        """The wide table: name -> (T,) array (see the CLI's ``dynamics`` command)."""
        out = {"time": self.time}
        for i, c in enumerate(("qx", "qy", "qz", "qw")):
            out[f"shoulder_{c}"] = self.q[:, i]
        out["elbow_q"] = self.q[:, 4]
        for name, arr in (("velocity", self.velocity), ("acceleration", self.acceleration),
                          ("tau", self.torque)):
            for i, c in enumerate("xyz"):
                out[f"shoulder_{name}_{c}"] = arr[:, i]
            out[f"elbow_{name}"] = arr[:, 3]
        out["error_3d_m"] = self.error_3d
        if self.error_px is not None:
            out["reprojection_px"] = self.error_px
        out["elbow_axis_seen"] = self.elbow_axis_seen
        return out


def arm_landmarks(markers: Markers, side: str) -> np.ndarray:
    """Shoulder, elbow, wrist world landmarks (T, 3, 3) [m] of ``side``."""
    if side not in SIDES:
        raise DataError(f"arm must be one of {', '.join(SIDES)}, not {side!r}")
    names = [f"{side}_{n}" for n in ("shoulder", "elbow", "wrist")]
    missing = [n for n in names if n not in markers.labels]
    if missing:
        raise DataError(f"no {', '.join(missing)} landmarks: the inverse dynamics needs "
                        "MediaPipe's shoulder, elbow and wrist", path=markers.source or None)
    if markers.space != "world":
        raise DataError(f"the inverse dynamics needs world landmarks [m], not {markers.space} "
                        "ones (read the file with space='world')", path=markers.source or None)
    return markers.positions[:, [markers.index(n) for n in names]]


def image_landmarks(markers: Markers, side: str, camera: Camera) -> np.ndarray | None:
    """Shoulder, elbow, wrist pixels (T, 3, 2): MediaPipe's normalised image landmarks
    times the camera's image size (or an OpenPose file's pixels), None when the file has
    neither."""
    cols = [markers.index(f"{side}_{n}") for n in ("shoulder", "elbow", "wrist")]
    if "image" in markers.other_spaces:
        img = markers.other_spaces["image"][:, cols, :2]
        return img * np.array([camera.width, camera.height])
    if "pixels" in markers.other_spaces:
        return markers.other_spaces["pixels"][:, cols, :2].copy()
    return None


def _interpolated(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    t = np.arange(len(x))
    flat = x.reshape(len(x), -1)
    return np.column_stack([np.interp(t, t[ok], c[ok]) for c in flat.T]).reshape(x.shape)


def _check_gaps(ok: np.ndarray, rate: float, path, offset: int = 0):
    edges = np.flatnonzero(np.diff(np.r_[1, ok.astype(np.int8), 1]))
    for a, b in zip(edges[::2], edges[1::2]):
        if (b - a) / rate > MAX_GAP_S:
            raise DataError(f"the arm is not detected for {(b - a) / rate:.2f} s from frame "
                            f"{offset + a} (more than {MAX_GAP_S} s): trim the recording or "
                            "split it", path=path)


def arm_dynamics(markers: Markers, *, side: str = "left", body: ArmBody | None = None,
                 mass: float = 70.0, sex: str = "male", body_overrides: dict | None = None,
                 camera: Camera | None = None, gravity=(0.0, 1.0, 0.0),
                 substeps: int = SUBSTEPS, noise: Noise = Noise(),
                 max_iterations: int = 50, body_source=None, progress=None) -> ArmDynamics:
    """Fit the arm's motion and torques to ``markers`` (MediaPipe world landmarks, with
    the image landmarks in ``other_spaces`` for the 2D term).

    Args:
        side: ``"left"`` or ``"right"``: the person's arm.
        body: The arm; default de Leva's for ``mass`` [kg] and ``sex``, with the segment
            lengths measured from the landmarks and ``body_overrides`` applied.
        camera: Intrinsics; None: no 2D term (the shoulder's position is then unknown).
        gravity: Its direction in the camera frame (default: the image's down, +y).
        substeps: Knots per frame interval for the dynamics.
        noise: The residuals' scales (:class:`~mocaptk.dynamics.fit.Noise`).
        body_source: The file ``body_overrides`` came from, for its errors.
        progress: Called as ``progress(iteration, cost)`` after each solver step.
    """
    path = markers.source or None
    if not (isinstance(substeps, int) and substeps >= 1):
        raise ConfigError(f"substeps must be a whole number of at least 1, not {substeps!r}")
    if not (isinstance(max_iterations, int) and max_iterations >= 1):
        raise ConfigError(f"the iteration limit must be at least 1, not {max_iterations!r}")
    lm = arm_landmarks(markers, side)
    ok = np.isfinite(lm).all((1, 2))
    first, last = (np.flatnonzero(ok)[[0, -1]] if ok.any() else (0, -1))
    if ok.sum() < 3:
        raise DataError(f"the {side} arm is seen in {int(ok.sum())} frames; the inverse "
                        "dynamics needs at least 3", path=path)
    sl = slice(first, last + 1)
    lm, ok = lm[sl], ok[sl]
    _check_gaps(ok, markers.rate, path, offset=markers.first_frame + int(first))
    rate = float(markers.rate)
    time = markers.time[sl]
    step = np.diff(time)
    if step.size and np.abs(step * rate - 1.0).max() > 0.1:
        i = int(np.argmax(np.abs(step * rate - 1.0)))
        raise DataError(f"the frames are not evenly spaced (the step after frame "
                        f"{markers.first_frame + int(first) + i} is {1e3 * step[i]:.1f} ms, "
                        f"against {1e3 / rate:.1f} ms at {rate:g} fps): the dynamics needs "
                        "a constant frame rate; resample the landmarks first", path=path)
    if body is None:
        lengths = [float(np.median(np.linalg.norm(lm[ok, b] - lm[ok, a], axis=1)))
                   for a, b in ((0, 1), (1, 2))]
        body = arm_body(mass=mass, sex=sex, upper_arm=lengths[0], forearm=lengths[1],
                        overrides=body_overrides, source=body_source)
    model, data = arm_model(body, gravity=gravity)
    L = (body.upper_arm.length, body.forearm.length)
    targets = np.full((len(lm), 2, 3), np.nan)
    targets[ok] = ik.rescaled(lm[ok, 0], lm[ok, 1], lm[ok, 2], L)
    q_ik = ik.solve(model, data, _interpolated(targets, ok))
    base = _knots(model, q_ik, substeps)
    uv = shoulder = None
    if camera is not None:
        img = image_landmarks(markers, side, camera)
        if img is not None:
            uv = img[sl]
            rel = np.concatenate([np.zeros((len(lm), 1, 3)), positions(model, data, q_ik)], 1)
            uv_ok = uv.copy()
            uv_ok[~ok] = np.nan
            shoulder = fit_shoulder(camera, rel, uv_ok, sigma_px=noise.image_px, path=path,
                                    first_frame=markers.first_frame + int(first))
    prob = Problem(model, data, body, rate, substeps, base, targets,
                   camera=camera if uv is not None else None, shoulder=shoulder,
                   pixels=uv, noise=noise)
    start = prob.shoulder
    loosened = 0
    while True:
        q_all, tau_all, track, sol = solve(prob, max_iterations=max_iterations,
                                           progress=progress)
        # the discrepancy principle: a fit that stays further from the landmarks than
        # their noise allows is held back by the torque's smoothness (a fast movement):
        # loosen that, and fit again
        idx = np.arange(0, len(q_all), substeps)
        err = np.linalg.norm(positions(model, data, q_all[idx]) - targets, axis=2)
        misfit = float(np.nanmedian(err))
        if misfit <= MISFIT * noise.landmarks_m or loosened == LOOSEN_TRIES:
            break
        loosened += 1
        noise = dataclasses.replace(noise, torque_rate=noise.torque_rate * LOOSEN)
        prob.noise, prob.shoulder = noise, start
    if track is not None:
        prob.shoulder = track
    out = _result(prob, q_all, tau_all, sol, time, side, ok)
    out.report["torque_rate_used"] = noise.torque_rate
    out.report["torque_rate_loosened"] = loosened
    return out


def _knots(model, q: np.ndarray, substeps: int) -> np.ndarray:
    """Configurations at the knots: the frames' and ``substeps - 1`` between each pair
    on the manifold's geodesic."""
    import pinocchio as pin

    out = [q[0]]
    for a, b in zip(q[:-1], q[1:]):
        for s in range(1, substeps + 1):
            out.append(pin.interpolate(model, a, b, s / substeps))
    return np.array(out)


def _result(p: Problem, q_all, tau_all, sol, time, side, ok) -> ArmDynamics:
    S, m = p.substeps, p.model
    hk = 1.0 / (p.rate * S)
    N = len(q_all)
    diff = knot_differences(m, q_all)
    v, a = np.zeros((N, 4)), np.zeros((N, 4))
    v[1:-1], a[1:-1] = central_rates(diff, hk)
    v[0], v[-1] = diff[0] / hk, diff[-1] / hk  # one-sided at the ends
    a[0], a[-1] = a[1], a[-2]
    idx = np.arange(0, N, S)
    q, v, a, tau = q_all[idx], v[idx], a[idx], tau_all[idx].copy()
    for arr in (v, a):  # the fit's torques are in the world frame already
        arr[:, :3] = shoulder_to_world(q, arr[:, :3])
    pos = positions(m, p.data, q)
    err3 = np.linalg.norm(pos - p.targets, axis=2).mean(1)
    errpx = None
    if p.camera is not None:
        pts = np.concatenate([p.shoulder[:, None], p.shoulder[:, None] + pos], axis=1)
        dist = np.linalg.norm(p.camera.project(pts) - p.pixels, axis=2)
        seen_px = np.isfinite(dist)
        errpx = np.where(seen_px.any(1), np.nansum(dist, 1) / np.maximum(seen_px.sum(1), 1),
                         np.nan)
    static = static_torques(p.body)
    report = {
        "side": side, "frames": int(len(q)), "frames_without_detection": int((~ok).sum()),
        "rate_hz": p.rate, "substeps": S, "unknowns": int(sol.x.size),
        "residuals": int(sol.fun.size), "iterations": int(sol.iterations),
        "solver": sol.message, "converged": bool(sol.success), "cost": float(sol.cost),
        "last_decrease": float(sol.last_decrease),
        "segments": {
            "upper_arm": vars(p.body.upper_arm) | {"gyration": list(p.body.upper_arm.gyration)},
            "forearm_with_hand": vars(p.body.forearm) | {"gyration": list(p.body.forearm.gyration)}},
        "static_torque_nm": {"shoulder": float(static[0]), "elbow": float(static[1])},
        "error_3d_m": {"median": _nanmedian(err3), "max": _nanmax(err3)},
        "reprojection_px": ({"median": _nanmedian(errpx), "max": _nanmax(errpx)}
                            if errpx is not None else None),
        "torque_nm": {"shoulder_rms": float(np.sqrt(np.mean(np.sum(tau[:, :3] ** 2, 1)))),
                      "elbow_rms": float(np.sqrt(np.mean(tau[:, 3] ** 2))),
                      "shoulder_peak": float(np.max(np.linalg.norm(tau[:, :3], axis=1))),
                      "elbow_peak": float(np.max(np.abs(tau[:, 3])))},
    }
    seen = q[:, 4] >= math.radians(STRAIGHT_DEG)
    report["frames_elbow_axis_unseen"] = int((~seen).sum())
    return ArmDynamics(time, q, v, a, tau, p.shoulder, err3, errpx, seen, p.body, side,
                       report)


def _nanmedian(x) -> float:
    x = x[np.isfinite(x)]
    return float(np.median(x)) if x.size else math.nan


def _nanmax(x) -> float:
    x = x[np.isfinite(x)]
    return float(np.max(x)) if x.size else math.nan

"""A simulated arm filmed by a known camera: the ground truth of the inverse-dynamics
tests and benchmark.

Pinocchio's forward dynamics (ABA) integrated by RK4 on the configuration manifold at
1 ms, sampled at the video's rate; world landmarks with MediaPipe's kind of noise (1 cm,
limb lengths varying +-5 %), image landmarks projected through the camera with 2 px of
noise, written as a MediaPipe Tasks file (layout T1) that ``read_markers`` reads back.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from mocaptk.dynamics.body import arm_body
from mocaptk.dynamics.camera import Camera
from mocaptk.dynamics.model import arm_model, positions, shoulder_to_world

CAMERA = Camera(900.0, 900.0, 640.0, 360.0, 1280.0, 720.0)
# the hip centre in the camera frame (MediaPipe's world landmarks are hip-centred, in
# the camera's axes), and the left shoulder relative to it
HIPS = np.array([0.0, 0.1, 2.6])
SHOULDER = np.array([0.19, -0.5, 0.0])
DT = 1e-3


@dataclass
class Motion:
    time: np.ndarray      # (T,) [s] at the video's rate
    q: np.ndarray         # (T, 5)
    v: np.ndarray         # (T, 4) (shoulder: upper arm frame)
    tau: np.ndarray       # (T, 4) applied torques, the shoulder's in the world frame
    model: object
    data: object
    body: object


def simulate(q0, v0, torque, *, duration=2.0, fps=30.0, body=None) -> Motion:
    """Integrate ``M qdd + h = tau`` from ``q0``, ``v0`` with ``torque(t, q, v)`` -> (4,)
    (the shoulder's in the upper arm's frame); sampled at ``fps``."""
    body = body or arm_body()
    model, data = arm_model(body)

    def acc(t, q, v):
        return pin.aba(model, data, q, v, torque(t, q, v))

    n = int(round(duration / DT))
    every = int(round(1.0 / (fps * DT)))
    q, v = np.array(q0, float), np.array(v0, float)
    rec_q, rec_v, rec_tau, rec_t = [], [], [], []
    for i in range(n + 1):
        t = i * DT
        if i % every == 0:
            rec_t.append(t)
            rec_q.append(q.copy())
            rec_v.append(v.copy())
            rec_tau.append(np.array(torque(t, q, v), float))
        k1v, k1a = v, acc(t, q, v)
        q2, v2 = pin.integrate(model, q, k1v * DT / 2), v + k1a * DT / 2
        k2v, k2a = v2, acc(t + DT / 2, q2, v2)
        q3, v3 = pin.integrate(model, q, k2v * DT / 2), v + k2a * DT / 2
        k3v, k3a = v3, acc(t + DT / 2, q3, v3)
        q4, v4 = pin.integrate(model, q, k3v * DT), v + k3a * DT
        k4v, k4a = v4, acc(t + DT, q4, v4)
        q = pin.integrate(model, q, (k1v + 2 * k2v + 2 * k3v + k4v) * DT / 6)
        v = v + (k1a + 2 * k2a + 2 * k3a + k4a) * DT / 6
    q, tau = np.array(rec_q), np.array(rec_tau)
    tau[:, :3] = shoulder_to_world(q, tau[:, :3])
    return Motion(np.array(rec_t), q, np.array(rec_v), tau, model, data, body)


def horizontal(elbow: float, roll: float = 0.0) -> np.ndarray:
    """The upper arm horizontal, pointing sideways (+x, the image's right), the elbow at
    ``elbow`` with the flexion plane rolled by ``roll`` about the upper arm (0: the
    forearm bends toward -y, up)."""
    R = pin.utils.rotate("x", roll)
    return np.r_[pin.Quaternion(R).coeffs(), elbow]


def landmarks(motion: Motion, *, rng, world_noise=0.01, length_jitter=0.05, px_noise=2.0,
              camera=CAMERA):
    """(world landmarks (T, 33, 3), normalised image landmarks (T, 33, 3)); the arm is
    the left one, the rest of the body fixed."""
    T = len(motion.q)
    rel = positions(motion.model, motion.data, motion.q)  # (T, 2, 3)
    world = np.zeros((T, 33, 3))
    world[:] = _body_points()
    sh = SHOULDER
    world[:, 11] = sh
    world[:, 13] = sh + rel[:, 0]
    world[:, 15] = sh + rel[:, 1]
    cam = world + HIPS
    img = np.empty_like(world)
    img[..., :2] = camera.project(cam) + rng.normal(0, px_noise, (T, 33, 2))
    img[..., 0] /= camera.width
    img[..., 1] /= camera.height
    img[..., 2] = world[..., 2] * camera.fx / camera.width
    noisy = world.copy()
    up = rel[:, 0] * rng.uniform(1 - length_jitter, 1 + length_jitter, (T, 1))
    fore = (rel[:, 1] - rel[:, 0]) * rng.uniform(1 - length_jitter, 1 + length_jitter, (T, 1))
    noisy[:, 13] = sh + up
    noisy[:, 15] = sh + up + fore
    noisy += rng.normal(0, world_noise, noisy.shape)
    return noisy, img


def _body_points() -> np.ndarray:
    pts = np.zeros((33, 3))
    pts[12] = [-0.19, -0.5, 0.0]
    pts[14] = [-0.2, -0.22, 0.0]
    pts[16] = [-0.2, 0.03, 0.0]
    pts[23], pts[24] = [0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]
    pts[25], pts[26] = [0.1, 0.45, 0.0], [-0.1, 0.45, 0.0]
    pts[27], pts[28] = [0.1, 0.88, 0.0], [-0.1, 0.88, 0.0]
    pts[:11] = [0.0, -0.65, -0.05]
    pts[17:23] = pts[16]
    pts[[17, 19, 21]] = [0.2, 0.05, 0.0]
    pts[29:33] = [[0.1, 0.93, 0.05], [-0.1, 0.93, 0.05], [0.1, 0.93, -0.1], [-0.1, 0.93, -0.1]]
    return pts


def write_mediapipe(path: Path, time, world, img) -> Path:
    """A MediaPipe Tasks results file (layout T1) of the landmarks."""
    def lms(a):
        return [{"x": float(p[0]), "y": float(p[1]), "z": float(p[2]), "visibility": 0.99}
                for p in a]

    frames = [{"timestamp_ms": 1000.0 * t, "pose_landmarks": [lms(i)],
               "pose_world_landmarks": [lms(w)]} for t, w, i in zip(time, world, img)]
    path.write_text(json.dumps(frames))
    return path


def reach(model, data, q_from, q_to, *, start=0.2, move=1.0, kp=30.0, kd=6.0):
    """A torque profile ``(t, q, v) -> tau``: the inverse dynamics of a minimum-jerk
    move from ``q_from`` to ``q_to`` (geodesic, from ``start`` for ``move`` s) plus a PD
    term that keeps the arm on it; smooth, since the reference is."""
    phi = pin.difference(model, q_from, q_to)

    def ref(t):
        u = np.clip((t - start) / move, 0.0, 1.0)
        inside = 0.0 < (t - start) < move
        s = u ** 3 * (10 - 15 * u + 6 * u ** 2)
        ds = 30 * u ** 2 * (1 - u) ** 2 / move if inside else 0.0
        dds = 60 * u * (1 - u) * (1 - 2 * u) / move ** 2 if inside else 0.0
        return pin.interpolate(model, q_from, q_to, s), phi * ds, phi * dds

    def torque(t, q, v):
        qr, vr, ar = ref(t)
        ff = pin.rnea(model, data, qr, vr, ar)
        return ff + kp * pin.difference(model, q, qr) + kd * (vr - v)

    return torque


# ------------------------------------------------------------------ the paper's cases
FREE_FALL_ROLL = np.radians(68.0)  # flexion plane rolled: the elbow stays in (0, pi) 1.1 s


def free_fall(duration=1.0, **kw) -> Motion:
    """Released from horizontal with the elbow at pi/4, zero torque."""
    return simulate(horizontal(np.pi / 4, FREE_FALL_ROLL), np.zeros(4),
                    lambda t, q, v: np.zeros(4), duration=duration, **kw)


def friction(duration=0.6, **kw) -> Motion:
    """Released from horizontal, elbow at 3 pi / 4 bent down, with tau = -0.1 qd (the
    elbow leaves (0, pi) after 0.65 s)."""
    return simulate(horizontal(3 * np.pi / 4, np.pi), np.zeros(4),
                    lambda t, q, v: -0.1 * v, duration=duration, **kw)


def static_arm(duration=2.0, **kw) -> Motion:
    """Held level, the forearm bent pi/4 in the horizontal plane, by the torque that
    exactly balances gravity."""
    q0 = horizontal(np.pi / 4, np.pi / 2)
    model, data = arm_model(kw.get("body") or arm_body())
    hold = pin.rnea(model, data, q0, np.zeros(4), np.zeros(4)).copy()
    return simulate(q0, np.zeros(4), lambda t, q, v: hold, duration=duration, **kw)


def reaching(duration=1.5, **kw) -> Motion:
    """From hanging (elbow 0.6) to pointing at the camera (elbow 0.3) in 1 s, minimum
    jerk, driven by its inverse dynamics and a PD term."""
    model, data = arm_model(kw.get("body") or arm_body())
    q_from = np.r_[pin.Quaternion(pin.utils.rotate("z", np.pi / 2)).coeffs(), 0.6]
    q_to = np.r_[pin.Quaternion(pin.utils.rotate("y", np.pi / 2)).coeffs(), 0.3]
    return simulate(q_from, np.zeros(4), reach(model, data, q_from, q_to),
                    duration=duration, **kw)


def recover(motion: Motion, folder: Path, *, seed=1, body=None, camera=CAMERA, **noise):
    """The motion filmed (:func:`landmarks`), written as MediaPipe, read back and fitted:
    :class:`~mocaptk.dynamics.ArmDynamics`."""
    from mocaptk.dynamics import arm_dynamics
    from mocaptk.io import read_markers

    world, img = landmarks(motion, rng=np.random.default_rng(seed), **noise)
    path = write_mediapipe(Path(folder) / f"arm_{seed}.json", motion.time, world, img)
    return arm_dynamics(read_markers(path), side="left", camera=camera, body=body)


def rms_share(est: np.ndarray, truth: np.ndarray, scale) -> tuple:
    """RMS of the torque error of the shoulder (vector norm) and the elbow, as shares of
    ``scale`` (shoulder, elbow)."""
    e = est - truth
    return (float(np.sqrt(np.mean(np.sum(e[:, :3] ** 2, 1)))) / scale[0],
            float(np.sqrt(np.mean(e[:, 3] ** 2))) / scale[1])


def peaks(tau: np.ndarray) -> tuple:
    """The peak |torque| of the shoulder (vector norm) and the elbow."""
    return float(np.linalg.norm(tau[:, :3], axis=1).max()), float(np.abs(tau[:, 3]).max())


def exercise(duration: float, *, seed: int = 0, **kw) -> Motion:
    """``duration`` s of arm exercise: minimum-jerk moves between random bent poses
    (upper arm anywhere in the front half, elbow 0.4-2.2 rad), one every 1.5 s, driven
    by their inverse dynamics and a PD term: a long recording with known torques."""
    rng = np.random.default_rng(seed)
    model, data = arm_model(kw.get("body") or arm_body())
    n = int(np.ceil(duration / 1.5)) + 1
    poses = []
    for _ in range(n):
        R = pin.utils.rotate("y", rng.uniform(-1.2, 1.2)) @ pin.utils.rotate(
            "z", rng.uniform(0.3, 2.8)) @ pin.utils.rotate("x", rng.uniform(-1.0, 1.0))
        poses.append(np.r_[pin.Quaternion(R).coeffs(), rng.uniform(0.4, 2.2)])
    moves = [reach(model, data, poses[i], poses[i + 1], start=1.5 * i + 0.2, move=1.2)
             for i in range(n - 1)]

    def torque(t, q, v):
        return moves[min(int(t // 1.5), n - 2)](t, q, v)

    return simulate(poses[0], np.zeros(4), torque, duration=duration, **kw)


def differentiated_torques(motion: Motion) -> np.ndarray:
    """RNEA of the recorded frames with central differences at the frame rate (T - 2, 4),
    the shoulder's in the world frame: what differentiating the positions gives."""
    from mocaptk.dynamics.fit import central_rates, knot_differences

    m, d = motion.model, motion.data
    h = float(np.median(np.diff(motion.time)))
    v, a = central_rates(knot_differences(m, motion.q), h)
    tau = np.array([pin.rnea(m, d, q, vk, ak) for q, vk, ak in zip(motion.q[1:-1], v, a)])
    tau[:, :3] = shoulder_to_world(motion.q[1:-1], tau[:, :3])
    return tau

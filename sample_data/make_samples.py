#!/usr/bin/env python3
"""Generate sample_data/ from a forward model (deterministic: fixed seeds).

1. ``wave_figure8.c3d``: upper-body Plug-in Gait markers at 100 Hz for 20 s, a person
   who stands still, waves with the left hand, then writes a figure eight in the air
   with it (paper 001's test motions). 1 mm noise; occlusions: short gaps, 50-200-frame
   gaps, and some samples written as exact (0, 0, 0) the way Vicon's real-time engine
   does. Ground truth beside it: ``wave_figure8.truth.parquet`` (joint angles, rad); the
   noise-free markers come from ``clean_mocap()`` here (kept out of the repository to
   keep sample_data/ under 2 MB).
2. ``arm_head_exercise.mediapipe.json``: MediaPipe Tasks-style results (layout T1:
   ``pose_landmarks`` normalised image + ``pose_world_landmarks`` metres) at 30 fps for
   10 s, an arm and head exercise that starts in paper 000's initial pose (arms
   stretched sideways, torso straight, facing the camera). Ground truth:
   ``arm_head_exercise.truth.parquet``, Pepper joint angles (rad) of the pose shown.

Angle conventions are documented in sample_data/README.md.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent


# ------------------------------------------------------------------ rotations
def rx(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def ry(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def rz(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def apply(R, v):
    return np.einsum("tij,tj->ti", R, np.broadcast_to(v, R.shape[:-1]))


def smoothstep(t, t0, t1):
    x = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return x * x * x * (10 - 15 * x + 6 * x * x)


# ------------------------------------------------------------------ 1. C3D sample
UPPER, FORE, HAND = 0.30, 0.26, 0.09


def mocap_angles(t):
    """Joint angles (rad) of the wave + figure-eight motion, per frame."""
    n = t.size
    a = {k: np.zeros(n) for k in (
        "L_sh_flex", "L_sh_abd", "L_sh_rot", "L_el_flex", "L_pronation", "L_wr_flex",
        "L_wr_dev", "R_sh_flex", "R_sh_abd", "R_sh_rot", "R_el_flex", "R_pronation",
        "R_wr_flex", "R_wr_dev", "head_yaw", "head_pitch", "trunk_yaw")}
    rest = {"L_sh_abd": 0.15, "R_sh_abd": 0.15, "L_el_flex": 0.25, "R_el_flex": 0.25}
    for k, v in rest.items():
        a[k] += v
    # wave: 2-9 s, arm raised to the side, forearm up, swinging about the elbow
    w = smoothstep(t, 2.0, 3.0) * (1 - smoothstep(t, 8.0, 9.0))
    a["L_sh_abd"] += w * 1.45
    a["L_sh_rot"] += w * (1.5 + 0.35 * np.sin(2 * np.pi * 1.2 * t))  # forearm up
    a["L_el_flex"] += w * (1.1 + 0.25 * np.sin(2 * np.pi * 1.2 * t + 0.6))
    a["L_wr_dev"] += w * 0.2 * np.sin(2 * np.pi * 1.2 * t)
    # figure eight: 10-19 s, 1:2 Lissajous of shoulder flexion and abduction
    f = smoothstep(t, 10.0, 11.0) * (1 - smoothstep(t, 18.0, 19.0))
    ph = 2 * np.pi * 0.4 * (t - 10.0)
    a["L_sh_flex"] += f * (1.2 + 0.45 * np.sin(ph))
    a["L_sh_abd"] += f * (0.35 + 0.35 * np.sin(2 * ph))
    a["L_el_flex"] += f * (0.5 + 0.15 * np.sin(ph))
    a["L_pronation"] += f * 0.6
    a["L_wr_flex"] += f * 0.25 * np.sin(2 * ph)
    # the rest of the body keeps moving a little
    a["head_yaw"] += 0.25 * np.sin(2 * np.pi * 0.11 * t) + w * 0.2
    a["head_pitch"] += 0.1 * np.sin(2 * np.pi * 0.07 * t + 1.0) - f * 0.15
    a["trunk_yaw"] += 0.06 * np.sin(2 * np.pi * 0.05 * t)
    a["R_sh_flex"] += 0.1 * np.sin(2 * np.pi * 0.2 * t)
    a["R_pronation"] += 0.2 * np.sin(2 * np.pi * 0.13 * t)
    return a


def arm_markers(side, a, shoulder, R_thorax):
    """Plug-in Gait arm markers from the arm's joint angles, in the lab frame.

    Thorax frame: x to the subject's left, y backward, z up (SPEC eq. 4-7). The right
    arm is the mirror image (x flipped), so its angles read like the left's.
    """
    s = 1.0 if side == "L" else -1.0
    M = np.diag([s, 1.0, 1.0])
    R_sh = rx(-a[f"{side}_sh_flex"]) @ ry(-a[f"{side}_sh_abd"]) @ rz(a[f"{side}_sh_rot"])
    R_el = R_sh @ rx(-a[f"{side}_el_flex"])
    R_fa = R_el @ rz(a[f"{side}_pronation"])
    R_hd = R_fa @ rx(-a[f"{side}_wr_flex"]) @ ry(-a[f"{side}_wr_dev"])
    down = np.array([0.0, 0.0, -1.0])
    elbow = apply(R_sh, UPPER * down)
    wrist = elbow + apply(R_fa, FORE * down)
    local = {
        "SHO": np.zeros_like(elbow) + np.array([0.0, 0.0, 0.04]),
        "UPA": apply(R_sh, 0.5 * UPPER * down + np.array([0.045, 0.0, 0.0])),
        "ELB": elbow + apply(R_el, np.array([0.035, 0.0, 0.0])),
        "FRM": elbow + apply(R_fa, 0.5 * FORE * down + np.array([0.04, 0.0, 0.0])),
        "WRA": wrist + apply(R_fa, np.array([0.0, -0.03, 0.0])),
        "WRB": wrist + apply(R_fa, np.array([0.0, 0.03, 0.0])),
        "FIN": wrist + apply(R_hd, HAND * down),
    }
    return {side + k: shoulder + apply(R_thorax, v @ M.T) for k, v in local.items()}


def mocap_markers(t, a):
    n = t.size
    # thorax frame columns (left, back, up) in the lab; the subject faces lab +Y
    base = np.array([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]).T
    R_thorax = rz(a["trunk_yaw"]) @ base
    pelvis = np.array([0.2, 0.5, 1.0])
    sh_c = pelvis + apply(R_thorax, np.array([0.0, 0.0, 0.45]))
    mk = {}
    mk.update(arm_markers("L", a, sh_c + apply(R_thorax, np.array([0.18, 0.0, 0.0])), R_thorax))
    mk.update(arm_markers("R", a, sh_c + apply(R_thorax, np.array([-0.18, 0.0, 0.0])), R_thorax))
    trunk = {"C7": [0.0, 0.07, 0.05], "T10": [0.0, 0.11, -0.22], "CLAV": [0.0, -0.07, 0.0],
             "STRN": [0.0, -0.11, -0.18], "RBAK": [-0.1, 0.1, -0.1]}
    for k, v in trunk.items():
        mk[k] = sh_c + apply(R_thorax, np.array(v))
    neck = sh_c + apply(R_thorax, np.array([0.0, 0.0, 0.12]))
    R_head = R_thorax @ rz(a["head_yaw"]) @ rx(-a["head_pitch"])
    head = {"LFHD": [0.07, -0.09, 0.16], "RFHD": [-0.07, -0.09, 0.16],
            "LBHD": [0.065, 0.08, 0.13], "RBHD": [-0.065, 0.08, 0.13]}
    for k, v in head.items():
        mk[k] = neck + apply(R_head, np.array(v))
    order = ["LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "RBAK",
             "LSHO", "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN",
             "RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB", "RFIN"]
    return order, np.stack([mk[k] for k in order], axis=1).reshape(n, len(order), 3)


def occlude(rng, n, labels):
    """Missing mask and exact-zero mask: short gaps, long gaps, real-time zeros."""
    miss = np.zeros((n, len(labels)), dtype=bool)
    zero = np.zeros_like(miss)
    idx = {s: i for i, s in enumerate(labels)}
    long_gaps = [("LFIN", 1200, 60), ("LWRB", 450, 120), ("RBHD", 1500, 200),
                 ("LELB", 1450, 50), ("LUPA", 700, 90), ("T10", 300, 150)]
    for lab, start, length in long_gaps:
        miss[start:start + length, idx[lab]] = True
    for _ in range(40):  # short occlusions, 2-12 frames
        j = rng.integers(len(labels))
        s = rng.integers(50, n - 20)
        miss[s:s + rng.integers(2, 13), j] = True
    for _ in range(12):  # Vicon real-time engine: missing written as (0, 0, 0)
        j = rng.integers(len(labels))
        s = rng.integers(50, n - 20)
        zero[s:s + rng.integers(1, 6), j] = True
    return miss, zero & ~miss


MOCAP_RATE, MOCAP_SECONDS = 100.0, 20.0


def clean_mocap():
    """(time, angles, labels, noise-free markers in metres) of the C3D sample."""
    t = np.arange(int(MOCAP_RATE * MOCAP_SECONDS)) / MOCAP_RATE
    a = mocap_angles(t)
    labels, clean = mocap_markers(t, a)
    return t, a, labels, clean


def write_mocap_sample(out: Path):
    import ezc3d

    rate = MOCAP_RATE
    t, a, labels, clean = clean_mocap()
    rng = np.random.default_rng(20261212)
    noisy = clean + rng.normal(0.0, 0.001, clean.shape)
    miss, zero = occlude(rng, t.size, labels)
    mm = np.round(noisy * 1000.0, 3)
    res = np.round(rng.uniform(0.4, 1.6, miss.shape), 2)
    mm[miss] = 0.0
    mm[zero] = 0.0
    res[miss] = -1.0
    res[zero] = 0.0  # the real-time engine's zero samples carry a valid residual

    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = [f"Demo:{s}" for s in labels]
    c["parameters"]["POINT"]["DESCRIPTIONS"]["value"] = [""] * len(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c.add_parameter("SUBJECTS", "NAMES", ["Demo"])
    c.add_parameter("MANUFACTURER", "SOFTWARE", ["mocaptk sample_data/make_samples.py"])
    pts = np.ones((4, len(labels), t.size))
    pts[:3] = mm.transpose(2, 1, 0)
    c["data"]["points"] = pts
    c["data"]["meta_points"]["residuals"] = res.T[None]
    c["data"]["meta_points"]["camera_masks"] = np.zeros((7, len(labels), t.size), dtype=bool)
    for label, when in (("Wave start", 2.5), ("Wave end", 8.5), ("Figure eight start", 10.5),
                        ("Figure eight end", 18.5)):
        c.add_event(time=[0.0, when], context="Left", label=label, subject="Demo")
    c.write(str(out))

    truth = pd.DataFrame({"time": t, **a})
    truth.astype(np.float32).to_parquet(out.with_suffix(".truth.parquet"), index=False)
    return {"frames": t.size, "markers": len(labels), "missing": int(miss.sum()),
            "zeros": int(zero.sum())}


# ------------------------------------------------------------------ 2. MediaPipe sample
PEPPER_JOINTS = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                 "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
                 "HeadYaw", "HeadPitch")


def pepper_angles(t):
    """Pepper joint angles (rad) of the exercise; starts in the stretched-arms pose."""
    q = {k: np.zeros_like(t) for k in PEPPER_JOINTS}
    # initial pose: arms stretched sideways (pitch 0 would be forward; roll +-pi/2 side)
    q["LShoulderRoll"][:] = 1.5
    q["RShoulderRoll"][:] = -1.5
    q["LElbowRoll"][:] = -0.01
    q["RElbowRoll"][:] = 0.01
    # 2-5 s: arms come forward and bend, elbow yaw turned (forearms up)
    s1 = smoothstep(t, 2.0, 3.0) * (1 - smoothstep(t, 4.5, 5.5))
    q["LShoulderRoll"] -= s1 * 1.2
    q["RShoulderRoll"] += s1 * 1.2
    q["LElbowYaw"] -= s1 * (np.pi / 2)
    q["RElbowYaw"] += s1 * (np.pi / 2)
    q["LElbowRoll"] -= s1 * (0.9 + 0.3 * np.sin(2 * np.pi * 0.8 * t))
    q["RElbowRoll"] += s1 * (0.9 + 0.3 * np.sin(2 * np.pi * 0.8 * t))
    # 5.5-9 s: left arm goes down (pitch), right arm waves its roll; head turns and nods
    s2 = smoothstep(t, 5.5, 6.5) * (1 - smoothstep(t, 8.5, 9.5))
    q["LShoulderPitch"] += s2 * 0.9
    q["LShoulderRoll"] -= s2 * 0.7
    q["RShoulderRoll"] += s2 * (0.5 + 0.3 * np.sin(2 * np.pi * 0.7 * t))
    q["HeadYaw"] += smoothstep(t, 1.5, 2.5) * 0.5 * np.sin(2 * np.pi * 0.25 * (t - 1.5))
    q["HeadPitch"] += smoothstep(t, 5.0, 6.0) * 0.3 * np.sin(2 * np.pi * 0.3 * (t - 5.0))
    return q


def pepper_landmarks(t, q):
    """World landmarks (MediaPipe convention: metres, hip-centred, x to the image right
    = subject's left when facing the camera... here: x subject's right->image right is
    the subject's left, y down, z toward the camera negative)."""
    n = t.size
    # body frame: x forward (toward the camera), y subject's left, z up (Pepper's)
    sh = {"L": np.array([0.0, 0.19, 0.50]), "R": np.array([0.0, -0.19, 0.50])}
    hips = {"L": np.array([0.0, 0.11, 0.0]), "R": np.array([0.0, -0.11, 0.0])}
    pts = np.zeros((n, 33, 3))
    for side, (io, ie, iw) in (("L", (11, 13, 15)), ("R", (12, 14, 16))):
        R_s = ry(q[f"{side}ShoulderPitch"]) @ rz(q[f"{side}ShoulderRoll"])
        R_e = R_s @ rx(q[f"{side}ElbowYaw"]) @ rz(q[f"{side}ElbowRoll"])
        elbow = sh[side] + apply(R_s, np.array([0.28, 0.0, 0.0]))
        wrist = elbow + apply(R_e, np.array([0.25, 0.0, 0.0]))
        pts[:, io], pts[:, ie], pts[:, iw] = sh[side], elbow, wrist
        hand = wrist + apply(R_e, np.array([0.07, 0.0, 0.0]))
        for k, off in zip((17, 19, 21) if side == "L" else (18, 20, 22),
                          ([0.0, -0.02, 0.0], [0.0, 0.0, 0.0], [0.0, 0.02, 0.02])):
            pts[:, k] = hand + apply(R_e, np.array(off))
        pts[:, 23 if side == "L" else 24] = hips[side]
        pts[:, 25 if side == "L" else 26] = hips[side] + np.array([0.0, 0.0, -0.45])
        pts[:, 27 if side == "L" else 28] = hips[side] + np.array([0.0, 0.0, -0.88])
        pts[:, 29 if side == "L" else 30] = hips[side] + np.array([-0.05, 0.0, -0.93])
        pts[:, 31 if side == "L" else 32] = hips[side] + np.array([0.15, 0.0, -0.93])
    neck = np.array([0.0, 0.0, 0.58])
    R_h = rz(q["HeadYaw"]) @ ry(q["HeadPitch"])
    face = {0: [0.10, 0.0, 0.12], 1: [0.09, 0.02, 0.15], 2: [0.085, 0.035, 0.15],
            3: [0.08, 0.05, 0.15], 4: [0.09, -0.02, 0.15], 5: [0.085, -0.035, 0.15],
            6: [0.08, -0.05, 0.15], 7: [0.0, 0.075, 0.13], 8: [0.0, -0.075, 0.13],
            9: [0.09, 0.025, 0.08], 10: [0.09, -0.025, 0.08]}
    for k, v in face.items():
        pts[:, k] = neck + apply(R_h, np.array(v))
    # to MediaPipe world axes: x = image right = subject's left (-> +y body),
    # y down (-z body), z = away from the camera (-x body); origin at the hip centre
    world = np.stack([pts[..., 1], -pts[..., 2], -pts[..., 0]], axis=-1)
    return world


def project(world, rng):
    """Pinhole camera 2.6 m in front of the hips, 1280x720, to normalised landmarks."""
    W, H, f = 1280.0, 720.0, 900.0
    depth = 2.6 + world[..., 2]
    x = (f * world[..., 0] / depth + W / 2) / W
    y = (f * (world[..., 1] + 0.1) / depth + H / 2) / H
    z = world[..., 2] * f / W / 1.0  # roughly on the x scale, relative to the hips
    img = np.stack([x, y, z], -1)
    return img + rng.normal(0.0, 0.0015, img.shape)


def write_mediapipe_sample(out: Path):
    fps, dur = 30.0, 10.0
    t = np.arange(int(fps * dur)) / fps
    q = pepper_angles(t)
    world = pepper_landmarks(t, q)
    rng = np.random.default_rng(7)
    img = project(world, rng)
    world_n = world + rng.normal(0.0, 0.004, world.shape)
    vis = np.clip(0.995 - rng.exponential(0.01, world.shape[:2]), 0, 1)
    lost = set(range(140, 146)) | {212, 250}  # frames with no detection
    frames = []
    for i in range(t.size):
        def lms(a):
            return [{"x": round(float(p[0]), 4), "y": round(float(p[1]), 4),
                     "z": round(float(p[2]), 4), "visibility": round(float(v), 3)}
                    for p, v in zip(a, vis[i])]
        if i in lost:
            frames.append({"timestamp_ms": round(1000 * t[i], 1), "pose_landmarks": [],
                           "pose_world_landmarks": []})
        else:
            frames.append({"timestamp_ms": round(1000 * t[i], 1),
                           "pose_landmarks": [lms(img[i])],
                           "pose_world_landmarks": [lms(world_n[i])]})
    out.write_text(json.dumps(frames, separators=(",", ":")))
    pd.DataFrame({"time": t, **q}).astype(np.float32).to_parquet(
        out.with_name("arm_head_exercise.truth.parquet"), index=False)
    return {"frames": t.size, "no_detection": len(lost)}


def main(out_dir: Path = HERE):
    out_dir = Path(out_dir)
    print("wave_figure8.c3d:", write_mocap_sample(out_dir / "wave_figure8.c3d"))
    print("arm_head_exercise.mediapipe.json:",
          write_mediapipe_sample(out_dir / "arm_head_exercise.mediapipe.json"))


if __name__ == "__main__":
    import sys

    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)

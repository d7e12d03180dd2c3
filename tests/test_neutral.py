"""Neutral stays neutral: a person standing upright with the arms hanging maps to each
robot's own neutral pose (its ``[home]``: iCub's zero pose, Pepper and NAO upright with
the arms down), in both off-line modes and in real time.

The person is built here from body measurements (not from any robot's kinematics):
Plug-in Gait upper-body markers for iCub, MediaPipe world landmarks for Pepper and NAO,
with 1 mm of noise.
"""

from __future__ import annotations

import numpy as np
import pytest

from mocaptk.io.mediapipe import landmark_labels
from mocaptk.markers import Markers
from mocaptk.pipeline import load_config, retarget
from mocaptk.realtime import RealtimeRetargeter
from mocaptk.robot import load_robot
from mocaptk.timing.moves import home_pose

TOL_DEG = 2.0
# MediaPipe world axes (x subject's left, y down, z away from the camera) from body axes
# (x forward, y left, z up): the subject faces the camera
BODY_TO_WORLD = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


def standing_points() -> dict:
    """Body-axes points [m] (x forward, y left, z up) of a person standing upright, arms
    hanging straight at the sides, palms to the thighs, thumbs forward, feet flat."""
    p = {}
    for s, y in (("L", 1.0), ("R", -1.0)):
        p[s + "SHO"] = (0.0, 0.18 * y, 1.42)
        p[s + "ELB"] = (0.0, 0.18 * y, 1.12)
        p[s + "WRA"] = (0.025, 0.18 * y, 0.86)   # thumb side: forward
        p[s + "WRB"] = (-0.025, 0.18 * y, 0.86)
        p[s + "FIN"] = (0.0, 0.18 * y, 0.77)
        p[s + "FHD"] = (0.08, 0.05 * y, 1.62)
        p[s + "BHD"] = (-0.08, 0.05 * y, 1.62)
        p[s + "HIP"] = (0.0, 0.09 * y, 0.95)
        p[s + "KNE"] = (0.0, 0.09 * y, 0.52)
        p[s + "ANK"] = (0.0, 0.09 * y, 0.09)
        p[s + "HEE"] = (-0.05, 0.09 * y, 0.03)
        p[s + "TOE"] = (0.15, 0.09 * y, 0.03)
    p.update({"C7": (-0.08, 0.0, 1.47), "T10": (-0.10, 0.0, 1.22), "CLAV": (0.06, 0.0, 1.40),
              "STRN": (0.10, 0.0, 1.22), "NOSE": (0.10, 0.0, 1.62),
              "LEAR": (0.0, 0.07, 1.62), "REAR": (0.0, -0.07, 1.62)})
    return {k: np.array(v) for k, v in p.items()}


def noisy(points: np.ndarray, T: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return points[None] + rng.normal(0.0, 0.001, (T,) + points.shape)


def plug_in_gait(T: int = 300, rate: float = 100.0) -> Markers:
    p = standing_points()
    labels = ["C7", "T10", "CLAV", "STRN"] + [s + n for s in "LR" for n in (
        "SHO", "ELB", "WRA", "WRB", "FIN", "FHD", "BHD")]
    return Markers(noisy(np.array([p[k] for k in labels]), T, 1), tuple(labels), rate)


def world_landmarks(T: int = 150, rate: float = 30.0) -> Markers:
    p = standing_points()
    side = {"left": "L", "right": "R"}
    where = {"nose": "NOSE", "left_ear": "LEAR", "right_ear": "REAR", "mouth_left": "NOSE",
             "mouth_right": "NOSE"}
    for name, s in side.items():
        where.update({f"{name}_shoulder": s + "SHO", f"{name}_elbow": s + "ELB",
                      f"{name}_wrist": s + "FIN", f"{name}_hip": s + "HIP",
                      f"{name}_knee": s + "KNE", f"{name}_ankle": s + "ANK",
                      f"{name}_heel": s + "HEE", f"{name}_foot_index": s + "TOE"})
        for part in ("pinky", "index", "thumb"):
            where[f"{name}_{part}"] = s + "FIN"
        for part in ("eye_inner", "eye", "eye_outer"):
            where[f"{name}_{part}"] = "NOSE"
    # MediaPipe's wrist is the wrist joint: the middle of the two wrist markers
    p["LFIN"] = 0.5 * (p["LWRA"] + p["LWRB"])
    p["RFIN"] = 0.5 * (p["RWRA"] + p["RWRB"])
    labels = landmark_labels()
    hip = 0.5 * (p["LHIP"] + p["RHIP"])
    pts = np.array([BODY_TO_WORLD @ (p[where[k]] - hip) for k in labels])
    return Markers(noisy(pts, T, 2), tuple(labels), rate, space="world")


INPUTS = {"icub": plug_in_gait, "pepper": world_landmarks, "nao": world_landmarks}


def body(result):
    """The final trajectory without its home moves."""
    f = result.final
    keep = np.isfinite(f.source_time)
    return f.positions[keep], f.joint_names


@pytest.mark.parametrize("robot", ["icub", "pepper", "nao"])
@pytest.mark.parametrize("preserve", ["pose", "timing"])
def test_a_standing_person_gives_the_robots_neutral(robot, preserve):
    rob = load_robot(robot)
    result = retarget(INPUTS[robot](), rob, config=load_config(preserve=preserve))
    q, names = body(result)
    home = home_pose(rob, result.limits, names)
    off = np.degrees(np.abs(np.median(q, axis=0) - home))
    assert off.max() < TOL_DEG, dict(zip(names, off.round(2)))
    # and it stays there: nothing drifts or oscillates while the person stands still
    assert np.degrees(np.abs(q - home).max(0)).max() < 2 * TOL_DEG


@pytest.mark.parametrize("robot", ["icub", "pepper", "nao"])
def test_a_standing_person_streams_to_the_robots_neutral(robot):
    rob = load_robot(robot)
    m = INPUTS[robot]()
    rt = RealtimeRetargeter(rob, m.labels, m.rate, space=m.space, record=True)
    for i in range(m.n_frames):
        rt.step(float(m.time[i]), m.positions[i])
    home = home_pose(rob, rt.limits, rt.names)
    late = np.array(rt.targets)[len(rt.targets) // 2:]
    off = np.degrees(np.abs(np.median(late, axis=0) - home))
    assert off.max() < TOL_DEG, str(dict(zip(rt.names, off.round(2).tolist())))
    # real time has no look-ahead to denoise with: the noise (1 mm on a 5 cm wrist bar)
    # shows, but stays small
    assert np.degrees(np.abs(late - home)).max() < 3 * TOL_DEG


def test_paper001_scaling_moves_the_neutral():
    """The preset keeps paper 001's cosine scaling, which maps the human range's middle,
    not the neutral, onto the robot's: what the default no longer does."""
    rob = load_robot("icub")
    result = retarget(plug_in_gait(), rob, config=load_config(preset="paper001"))
    q, names = body(result)
    home = home_pose(rob, result.limits, names)
    assert np.degrees(np.abs(np.median(q, axis=0) - home)).max() > 5.0

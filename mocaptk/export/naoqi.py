"""NAOqi ``ALMotion.angleInterpolation`` JSON for Pepper and NAO:
``{"names": [...], "angleLists": [[...], ...], "timeLists": [[...], ...],
"isAbsolute": true}``, one list per joint, times in seconds from the start of the call
(strictly increasing and positive: the first sample, where the robot already stands, is
dropped when it sits at time 0)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..trajectory import JointTrajectory


def naoqi_dict(traj: JointTrajectory) -> dict:
    """The call's arguments as a JSON-ready dict."""
    t = np.round(traj.time - traj.time[0], 6)
    keep = t > 0
    keep[1:] &= np.diff(t) > 0  # rounding must not leave two samples at one instant
    times = [float(x) for x in t[keep]]
    return {"names": list(traj.joint_names),
            "angleLists": [[round(float(a), 6) for a in traj.positions[keep, j]]
                           for j in range(traj.n_joints)],
            "timeLists": [times for _ in range(traj.n_joints)],
            "isAbsolute": True,
            "robot": traj.robot}


def write_naoqi(traj: JointTrajectory, path: str | Path) -> None:
    """Write the JSON (to ``path``, already a temporary file of the atomic writer)."""
    Path(path).write_text(json.dumps(naoqi_dict(traj), separators=(",", ":")))


def is_naoqi_name(path: str | Path) -> bool:
    """Does the output name ask for NAOqi JSON (``*.naoqi.json``)?"""
    return str(path).lower().endswith(".naoqi.json")


__all__ = ["is_naoqi_name", "naoqi_dict", "write_naoqi"]

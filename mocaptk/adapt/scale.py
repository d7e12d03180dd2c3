"""Cosine range scaling (SPEC section 6, paper 001 eq. 35).

Maps each joint's human range [beta_min, beta_max] onto the robot's [theta_min,
theta_max], flattening near the ends instead of clipping:

    theta' = theta_max - (theta_max - theta_min) (1 - cos(pi (beta_max - theta)
             / (beta_max - beta_min))) / 2

after clamping theta into [beta_min, beta_max]. Monotone, equal to the robot's ends at
the human ends, with zero slope there.

Human ranges: from ``formats/human_rom.toml`` through the robot's ``[human_range]`` map
(``"table"``, the default; joints the map does not list are left as they are, for the
guard to clamp), or from the recording itself (``"recording"``, every joint: the 1st and
99th percentiles, widened to at least 10 degrees; this stretches a small motion over the
robot's whole range, so it is an option, not the default).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import MocaptkError
from ..resources import load_toml
from ..trajectory import JointTrajectory

HUMAN_SOURCES = ("table", "recording")
MIN_SPAN = math.radians(10.0)


def cosine_map(theta, beta_min, beta_max, theta_min, theta_max):
    """Eq. 35, elementwise (arrays broadcast over joints)."""
    b0, b1 = np.asarray(beta_min, float), np.asarray(beta_max, float)
    x = np.clip(theta, b0, b1)
    frac = (b1 - x) / np.where(b1 > b0, b1 - b0, 1.0)
    return theta_max - (theta_max - theta_min) * (1.0 - np.cos(np.pi * frac)) / 2.0


def table_ranges(robot, names) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) human ranges [rad] of ``names`` from the robot's ``[human_range]``
    map; NaN where it lists none (those joints are not scaled)."""
    table = load_toml("human_rom.toml")["ranges"]
    mapping = robot.retarget.get("human_range", {})
    lo, hi = np.full(len(names), np.nan), np.full(len(names), np.nan)
    for j, name in enumerate(names):
        spec = mapping.get(name)
        if spec is None:
            continue
        if spec["human"] not in table:
            raise MocaptkError(f"robot {robot.name!r}: [human_range] {name} names "
                               f"{spec['human']!r}, not in formats/human_rom.toml")
        a, b = (math.radians(v) * spec.get("sign", 1) + math.radians(spec.get("offset", 0))
                for v in table[spec["human"]])
        lo[j], hi[j] = min(a, b), max(a, b)
    return lo, hi


def human_ranges(traj: JointTrajectory, robot, *, human: str = "table",
                 percentiles=(1.0, 99.0)) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(lower, upper, source per joint) of the human range of each joint, radians; NaN
    bounds for a joint that ``"table"`` leaves unscaled."""
    if human not in HUMAN_SOURCES:
        raise MocaptkError(f"human must be one of {', '.join(HUMAN_SOURCES)}, not {human!r}")
    if human == "table":
        lo, hi = table_ranges(robot, traj.joint_names)
        mapping = robot.retarget.get("human_range", {})
        src = [f"human_rom.toml {mapping[n]['human']}" if np.isfinite(a) else
               "unscaled (no human range in the robot's map)"
               for n, a in zip(traj.joint_names, lo)]
        return lo, hi, src
    q = traj.positions
    lo, hi = np.percentile(q, percentiles[0], axis=0), np.percentile(q, percentiles[1], axis=0)
    mid, span = 0.5 * (lo + hi), np.maximum(hi - lo, MIN_SPAN)
    src = [f"recording p{percentiles[0]:g}-p{percentiles[1]:g}"] * traj.n_joints
    return mid - span / 2, mid + span / 2, src


def cosine_scale(traj: JointTrajectory, robot, limits, *, human: str = "table",
                 percentiles=(1.0, 99.0)) -> JointTrajectory:
    """Every joint mapped from its human range onto the robot's range ``limits``."""
    traj.require_finite("range scaling")
    lim = limits.select(traj.joint_names)
    b0, b1, src = human_ranges(traj, robot, human=human, percentiles=percentiles)
    scaled = np.isfinite(b0)
    out = traj.positions.copy()
    out[:, scaled] = cosine_map(traj.positions[:, scaled], b0[scaled], b1[scaled],
                                lim.lower[scaled], lim.upper[scaled])
    return traj.with_stage("scale", {
        "method": "cosine", "human": human,
        "human_range_deg": {n: ([round(math.degrees(a), 2), round(math.degrees(b), 2), s]
                                if np.isfinite(a) else [None, None, s])
                            for n, a, b, s in zip(traj.joint_names, b0, b1, src)}},
        positions=out)

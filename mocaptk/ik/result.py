"""Package joint angles as a JointTrajectory with the flags and provenance every IK
method gives."""

from __future__ import annotations

import numpy as np

from ..markers import Markers
from ..trajectory import JointTrajectory


def trajectory(markers: Markers, robot, names, q: np.ndarray, limits, *,
               singular: np.ndarray, stage: dict, flags: dict | None = None) -> JointTrajectory:
    """``q`` (T, J) radians -> JointTrajectory with flags ``singular``, ``out_of_range``
    (some joint outside ``limits``) and ``missing`` (a needed input was missing), plus
    ``flags``, and ``out_of_reach`` where they hold both arms' (``left_out_of_reach``,
    ``right_out_of_reach``); ``stage`` is appended to the provenance as ``{"ik": stage}``."""
    finite = np.isfinite(q).all(1)
    sel = limits.select(names)
    out = dict(flags or {})
    if "left_out_of_reach" in out and "right_out_of_reach" in out:
        out["out_of_reach"] = out["left_out_of_reach"] | out["right_out_of_reach"]
    out["singular"] = singular & finite
    out["out_of_range"] = np.where(finite, sel.outside(np.nan_to_num(q)).any(1), False)
    out["missing"] = ~finite
    prov = dict(markers.provenance)
    prov["rate_hz"] = float(markers.rate)
    prov["stages"] = list(prov.get("stages", [])) + [{"ik": {"robot": robot.name, **stage}}]
    return JointTrajectory(q, tuple(names), markers.time, robot.name, flags=out,
                           provenance=prov)

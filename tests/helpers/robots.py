"""Reference robot files."""

from __future__ import annotations

import importlib.metadata
from pathlib import Path


def erd(path: str) -> Path:
    """A file of the example-robot-data package (it has no Python module)."""
    dist = importlib.metadata.distribution("example-robot-data")
    for f in dist.files:
        if str(f).endswith(path):
            return Path(dist.locate_file(f))
    raise FileNotFoundError(path)


def frames_at(model, data, q_by_joint: dict, t: int) -> None:
    """Pinocchio's frame placements in ``data`` with the joints of ``q_by_joint`` (name ->
    (T,) angles) at frame ``t`` and every other joint at its neutral."""
    import pinocchio as pin

    q = pin.neutral(model)
    for n, v in q_by_joint.items():
        q[model.joints[model.getJointId(n)].idx_q] = v[t]
    pin.framesForwardKinematics(model, data, q)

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


def random_pair(ours, ref, rng):
    """The same random angles (within our ranges) as configurations of both models."""
    import pinocchio as pin

    m = ours.pin_model
    q, qr = pin.neutral(m), pin.neutral(ref)
    for n in ours.joint_names:
        jm = m.joints[m.getJointId(n)]
        v = rng.uniform(m.lowerPositionLimit[jm.idx_q], m.upperPositionLimit[jm.idx_q])
        q[jm.idx_q] = v
        qr[ref.joints[ref.getJointId(n)].idx_q] = v
    return q, qr

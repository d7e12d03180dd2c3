"""Small joint trajectories and limits with known values."""

from __future__ import annotations

import numpy as np

from mocaptk.robot import Limits
from mocaptk.trajectory import JointTrajectory


def make(q, rate=100.0, names=None) -> JointTrajectory:
    """A trajectory of the angles ``q`` (T,) or (T, J) at ``rate``."""
    q = np.asarray(q, float)
    if q.ndim == 1:
        q = q[:, None]
    names = names or tuple(f"j{i}" for i in range(q.shape[1]))
    return JointTrajectory(q, names, np.arange(len(q)) / rate, "test",
                           provenance={"source": "test"})


def limits(names, lo=-2.0, hi=2.0, v=1.0, a=10.0, j=100.0) -> Limits:
    """The same limits on every joint of ``names``."""
    n = len(names)
    full = np.ones(n)
    return Limits(tuple(names), full * lo, full * hi, full * v, full * a, full * j,
                  {q: ("test", "test") for q in ("position", "velocity", "acceleration",
                                                  "jerk")})

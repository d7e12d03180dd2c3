"""The joint-trajectory data type: robot joint angles over time."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .errors import DataError


@dataclass(frozen=True)
class JointTrajectory:
    """Joint positions of one robot over time.

    Attributes:
        positions: Shape (T, J), radians.
        joint_names: J names, as in the robot model.
        time: Shape (T,), seconds, strictly increasing.
        robot: The robot's name (``"icub"``, ``"pepper"``, a URDF path, ...).
        velocities: Optional (T, J), [rad]/[s].
        accelerations: Optional (T, J), [rad]/[s^2].
        source_time: Optional (T,), the capture time each sample plays back, NaN where
            it plays none (approach and return moves).
        flags: Optional name -> (T,) bool, e.g. ``"singular"``, ``"out_of_range"``.
        provenance: Source file and every stage's parameters, in order.
    """

    positions: np.ndarray
    joint_names: tuple[str, ...]
    time: np.ndarray
    robot: str = ""
    velocities: np.ndarray | None = None
    accelerations: np.ndarray | None = None
    source_time: np.ndarray | None = None
    flags: dict[str, np.ndarray] = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        q = np.asarray(self.positions, dtype=np.float64)
        if q.ndim != 2:
            raise DataError(f"positions must have shape (T, J), got {q.shape}")
        names = tuple(str(s) for s in self.joint_names)
        if len(names) != q.shape[1]:
            raise DataError(f"{len(names)} joint names for {q.shape[1]} joints")
        if len(set(names)) != len(names):
            raise DataError("joint names must be unique")
        t = np.asarray(self.time, dtype=np.float64)
        if t.shape != (q.shape[0],):
            raise DataError(f"time must have shape ({q.shape[0]},), got {t.shape}")
        if t.size > 1 and not np.all(np.diff(t) > 0):
            raise DataError("time must be strictly increasing")
        object.__setattr__(self, "positions", q)
        object.__setattr__(self, "joint_names", names)
        object.__setattr__(self, "time", t)
        for name in ("velocities", "accelerations"):
            arr = getattr(self, name)
            if arr is not None:
                arr = np.asarray(arr, dtype=np.float64)
                if arr.shape != q.shape:
                    raise DataError(f"{name} must have shape {q.shape}, got {arr.shape}")
                object.__setattr__(self, name, arr)
        if self.source_time is not None:
            st = np.asarray(self.source_time, dtype=np.float64)
            if st.shape != t.shape:
                raise DataError(f"source_time must have shape {t.shape}, got {st.shape}")
            object.__setattr__(self, "source_time", st)
        for key, arr in self.flags.items():
            if np.shape(arr) != t.shape:
                raise DataError(f"flag {key!r} must have shape {t.shape}")

    @property
    def n_frames(self) -> int:
        """Number of samples T."""
        return self.positions.shape[0]

    @property
    def n_joints(self) -> int:
        """Number of joints J."""
        return self.positions.shape[1]

    def joint(self, name: str) -> np.ndarray:
        """Positions of one joint, shape (T,), radians; the error lists valid names."""
        try:
            return self.positions[:, self.joint_names.index(name)]
        except ValueError:
            raise DataError(
                f"no joint {name!r}; joints are: {', '.join(self.joint_names)}"
            ) from None

    @property
    def source(self) -> str:
        """The file this came from (``provenance["source"]``), or "" when unknown."""
        return str(self.provenance.get("source", "") or "")

    @property
    def rate(self) -> float:
        """Sampling rate [Hz] of a uniformly sampled trajectory: the recording's own rate
        (``provenance["rate_hz"]``, as the real-time path takes it) where the median step
        agrees with it, else the median step's."""
        if self.n_frames < 2:
            raise DataError(f"{self.source or 'a trajectory'}: {self.n_frames} frame(s); a "
                            "rate needs at least 2")
        step = float(np.median(np.diff(self.time)))
        nominal = self.provenance.get("rate_hz")
        if nominal and abs(float(nominal) * step - 1.0) < 1e-9:
            return float(nominal)
        return 1.0 / step

    def slice(self, sl: slice) -> "JointTrajectory":
        """The frames ``sl`` of every per-frame field (positions, time, rates,
        ``source_time``, flags)."""
        def cut(x):
            return None if x is None else x[sl]

        return self.replace(positions=self.positions[sl], time=self.time[sl],
                            velocities=cut(self.velocities),
                            accelerations=cut(self.accelerations),
                            source_time=cut(self.source_time),
                            flags={k: v[sl] for k, v in self.flags.items()})

    def require_finite(self, stage: str) -> None:
        """Refuse NaN: name the first frame and joint, and say what to do."""
        bad = ~np.isfinite(self.positions)
        if bad.any():
            t, j = np.argwhere(bad)[0]
            raise DataError(
                f"{self.source or 'the trajectory'}: {stage} needs every joint angle, but "
                f"{int(bad.any(1).sum())} frames have none (first: frame {t}, t = "
                f"{self.time[t]:.3f} s, joint {self.joint_names[j]}); fill the marker gaps "
                "first (mocaptk clean, or max_gap=None), or cut the trajectory at the holes "
                "(split_finite)")

    def with_stage(self, name: str, params: dict, **changes) -> "JointTrajectory":
        """A copy with ``changes`` and the stage ``{name: params}`` appended to
        ``provenance["stages"]``."""
        prov = dict(self.provenance)
        prov["stages"] = list(prov.get("stages", [])) + [{name: params}]
        return self.replace(provenance=prov, **changes)

    def replace(self, **changes) -> "JointTrajectory":
        """A copy with some fields changed (the original is never modified)."""
        return dataclasses.replace(self, **changes)

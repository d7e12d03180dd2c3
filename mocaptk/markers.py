"""The marker data type: positions over time, with everything a file carried beside them."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .errors import DataError


@dataclass(frozen=True)
class Event:
    """A labelled instant of the trial (foot strike, start of a gesture, ...).

    Attributes:
        label: The event's name, e.g. ``"Foot Strike"``.
        context: Side or context, e.g. ``"Left"``; empty when the file has none.
        time: Time in seconds, on the same clock as :attr:`Markers.time`.
    """

    label: str
    context: str
    time: float


@dataclass(frozen=True)
class PointChannels:
    """Non-marker point channels (model outputs such as Vicon angles, forces, powers).

    Attributes:
        values: Shape (T, K, 3), in the source file's units (see ``units``), NaN missing.
        labels: K channel labels.
        kinds: K kinds, e.g. ``"ANGLES"``, ``"FORCES"``, ``"MODELED_MARKERS"``.
        units: Units per kind as the file states them, e.g. ``{"ANGLES": "deg"}``.
    """

    values: np.ndarray
    labels: tuple[str, ...]
    kinds: tuple[str, ...]
    units: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Analog:
    """Analog channels, kept so that nothing is lost on a round trip.

    Attributes:
        values: Shape (N, C), scaled to the file's units (volts, newtons, ...).
        labels: C channel labels.
        rate: Sampling rate in [Hz].
        units: C unit strings as the file states them.
    """

    values: np.ndarray
    labels: tuple[str, ...]
    rate: float
    units: tuple[str, ...] = ()


@dataclass(frozen=True)
class Markers:
    """Marker (or landmark) trajectories.

    Attributes:
        positions: Shape (T, M, 3), float64, in metres (``units`` says what the source
            used), NaN where a marker is missing. Image-space landmarks are the one
            exception: their unit is given by ``space`` ("image": normalised, "pixels").
        labels: M unique labels, subject prefix removed.
        rate: Frame rate in [Hz].
        time: Shape (T,), seconds. For C3D, ``(first_frame - 1 + i) / rate``, the clock
            that C3D event times use.
        first_frame: The source's number of the first frame (C3D counts from 1).
        units: Length unit of the source file (``"mm"``, ``"cm"``, ``"m"``, ...); ""
            for image-space landmarks, which have none (``space`` says what they are).
        subject: Subject name (from the label prefix or the file), or ``""``.
        residuals: Optional (T, M) residuals in metres (NaN where missing).
        visibility: Optional (T, M) detector confidence in [0, 1] (MediaPipe).
        events: Events, sorted by time.
        outputs: Model-output point channels, kept apart from the markers.
        analog: Analog channels, or None.
        space: ``"lab"`` for mocap, ``"world"``/``"image"``/``"pixels"`` for landmarks.
        other_spaces: The same points in other coordinate spaces, e.g. MediaPipe's image
            landmarks when the world ones are in ``positions``: name -> (T, M, 3).
        filled_by: Optional (T, M) int8 codes of the method that filled each sample
            (0 = measured); names in ``fill_methods``.
        fill_methods: Code -> method name for ``filled_by``.
        provenance: Source file, reader, layout detected, and any assumptions made.
    """

    positions: np.ndarray
    labels: tuple[str, ...]
    rate: float
    time: np.ndarray | None = None
    first_frame: int = 1
    units: str = "m"
    subject: str = ""
    residuals: np.ndarray | None = None
    visibility: np.ndarray | None = None
    events: tuple[Event, ...] = ()
    outputs: PointChannels | None = None
    analog: Analog | None = None
    space: str = "lab"
    other_spaces: dict[str, np.ndarray] = field(default_factory=dict)
    filled_by: np.ndarray | None = None
    fill_methods: dict[int, str] = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        pos = np.asarray(self.positions, dtype=np.float64)
        if pos.ndim != 3 or pos.shape[2] != 3:
            raise DataError(f"positions must have shape (T, M, 3), got {pos.shape}")
        labels = tuple(str(s) for s in self.labels)
        if len(labels) != pos.shape[1]:
            raise DataError(f"{len(labels)} labels for {pos.shape[1]} markers")
        if len(set(labels)) != len(labels):
            dup = sorted({s for s in labels if labels.count(s) > 1})
            raise DataError(f"labels must be unique; repeated: {', '.join(dup)}")
        if not (np.isfinite(self.rate) and self.rate > 0):
            raise DataError(f"rate must be a positive number of Hz, got {self.rate}")
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "labels", labels)
        object.__setattr__(self, "rate", float(self.rate))
        if self.time is None:
            t = (self.first_frame - 1 + np.arange(pos.shape[0])) / self.rate
        else:
            t = np.asarray(self.time, dtype=np.float64)
            if t.shape != (pos.shape[0],):
                raise DataError(f"time must have shape ({pos.shape[0]},), got {t.shape}")
        object.__setattr__(self, "time", t)
        for name in ("residuals", "visibility", "filled_by"):
            arr = getattr(self, name)
            if arr is not None and np.shape(arr) != pos.shape[:2]:
                raise DataError(f"{name} must have shape {pos.shape[:2]}, got {np.shape(arr)}")
        object.__setattr__(self, "events", tuple(sorted(self.events, key=lambda e: e.time)))

    @property
    def n_frames(self) -> int:
        """Number of frames T."""
        return self.positions.shape[0]

    @property
    def n_markers(self) -> int:
        """Number of markers M."""
        return self.positions.shape[1]

    @property
    def missing(self) -> np.ndarray:
        """Boolean (T, M) mask, True where a marker is missing."""
        return np.isnan(self.positions).any(axis=2)

    @property
    def has_gaps(self) -> bool:
        """Whether any marker is missing in any frame (without building the mask)."""
        return bool(np.isnan(self.positions).any())

    @property
    def duration(self) -> float:
        """Time from the first to the last frame, in [s]."""
        return float(self.time[-1] - self.time[0]) if self.n_frames else 0.0

    def index(self, label: str) -> int:
        """Column of ``label``; the error lists the valid labels."""
        try:
            return self.labels.index(label)
        except ValueError:
            raise DataError(
                f"no marker {label!r}; markers are: {', '.join(self.labels)}"
            ) from None

    def marker(self, label: str) -> np.ndarray:
        """Trajectory of one marker, shape (T, 3), metres."""
        return self.positions[:, self.index(label)]

    @property
    def source(self) -> str:
        """The file this came from (``provenance["source"]``), or "" when unknown."""
        return str(self.provenance.get("source", "") or "")

    def replace(self, **changes) -> "Markers":
        """A copy with some fields changed (the original is never modified)."""
        return dataclasses.replace(self, **changes)

    def first(self, n: int) -> "Markers":
        """The first ``n`` frames: every per-frame array cut, analog channels and
        events left out."""
        cut = slice(0, n)

        def part(a):
            return None if a is None else a[cut]

        outputs = (None if self.outputs is None
                   else dataclasses.replace(self.outputs, values=self.outputs.values[cut]))
        return self.replace(
            positions=self.positions[cut], time=self.time[cut], residuals=part(self.residuals),
            visibility=part(self.visibility), filled_by=part(self.filled_by),
            other_spaces={k: v[cut] for k, v in self.other_spaces.items()},
            outputs=outputs, analog=None, events=())

    def with_provenance(self, **entries) -> "Markers":
        """A copy whose provenance has ``entries`` added."""
        return self.replace(provenance={**self.provenance, **entries})

    def with_stage(self, name: str, params: dict, **changes) -> "Markers":
        """A copy with ``changes`` and the stage ``{name: params}`` appended to
        ``provenance["stages"]`` (the list every stage, markers or joints, writes to)."""
        prov = dict(self.provenance)
        prov["stages"] = list(prov.get("stages", [])) + [{name: params}]
        return self.replace(provenance=prov, **changes)

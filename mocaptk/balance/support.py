"""Which leg supports the body, frame by frame (paper 002, section 2; SPEC section 8).

Both legs where the feet's heights differ by at most ``threshold`` (35 mm), else the
lower foot; a short majority window over the decisions removes isolated flips (off-line
centred, so that it adds no lag; :class:`SupportQueue` is the causal queue of real time).

The heights alone call a step that stays low (a shuffle, a foot sliding to a new place,
a swing passing the other foot) double support: on the martial-arts trial cmu_135_02, 18 %
of those frames have a foot moving faster than 0.5 m/s, and NAO, told to keep that foot
flat on the floor, drags it and falls. So a frame the heights call both, whose one foot
moves faster than ``max_speed`` (0.4 m/s: its slowest marker, so that a foot rolling
over its heel or toes counts as still), stands on the other foot; unless that leaves the
weight less than :data:`CROSS_S` of double support to cross from one leg to the other,
where the heights' own double support is kept. A crossing still shorter than that (a hop
from one foot onto the other: two frames on cmu_135_02 at 9.88 s, where NAO's knee gave
way under the weight) is widened to :data:`CROSS_S`, half before it and half after
(:func:`widen_crossings`; off-line only, the real-time queue cannot look ahead).

A foot's height is that of its lowest marker (heel, toe, fifth metatarsal) in the lab's
z, or of its lowest landmark (heel, foot index) from MediaPipe's world landmarks (y down).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from ..errors import DataError
from ..gaps import runs

THRESHOLD = 0.035  # [m] lambda
MAX_SPEED = 0.4    # [m/s] a foot whose every marker moves faster than this over the
                   # floor is stepping, not supporting
SPEED_S = 0.05     # [s] the feet's speeds are differences over this much
CROSS_S = 0.1      # [s] the least double support between standing on one leg and the other
TAP_S = 0.1        # [s] a foot down shorter than this, between stances on the other leg, taps
WINDOW = 5         # decisions in the majority window
BOTH, LEFT, RIGHT = 0, 1, 2
NAMES = ("both", "left", "right")

FOOT_MARKERS = {"L": ("LHEE", "LTOE", "LMT5"), "R": ("RHEE", "RTOE", "RMT5")}
FOOT_LANDMARKS = {"L": ("left_heel", "left_foot_index"),
                  "R": ("right_heel", "right_foot_index")}


def foot_heights(markers) -> np.ndarray:
    """Heights (T, 2) [m] of the left and right foot (lowest point of each)."""
    world = markers.space == "world"
    names = FOOT_LANDMARKS if world else FOOT_MARKERS
    column = {s.upper(): i for i, s in enumerate(markers.labels)}
    out = np.empty((markers.n_frames, 2))
    for k, side in enumerate("LR"):
        cols = [column[n.upper()] for n in names[side] if n.upper() in column]
        if not cols:
            raise DataError(f"no {'left' if side == 'L' else 'right'} foot markers "
                            f"({', '.join(names[side])}) to tell the support leg",
                            path=markers.source or None)
        up = -markers.positions[:, cols, 1] if world else markers.positions[:, cols, 2]
        if not world:
            _check_up(markers, column, up)
        with np.errstate(invalid="ignore"):
            out[:, k] = np.nanmin(np.where(np.isfinite(up), up, np.nan), axis=1) \
                if np.isfinite(up).any() else np.nan
    return out


def foot_speeds(markers, span_s: float = SPEED_S) -> np.ndarray:
    """Horizontal speeds (T, 2) [m/s] of the left and right foot: of its slowest marker
    (a foot rolling over its heel or toes keeps that point still), from the positions
    ``span_s`` apart (NaN where a foot is not seen)."""
    world = markers.space == "world"
    names = FOOT_LANDMARKS if world else FOOT_MARKERS
    column = {s.upper(): i for i, s in enumerate(markers.labels)}
    axes = [0, 2] if world else [0, 1]
    T = markers.n_frames
    h = max(1, int(round(0.5 * span_s * markers.rate)))
    a, b = np.maximum(np.arange(T) - h, 0), np.minimum(np.arange(T) + h, T - 1)
    dt = np.maximum(b - a, 1) / markers.rate
    out = np.full((T, 2), np.nan)
    for k, side in enumerate("LR"):
        cols = [column[n.upper()] for n in names[side] if n.upper() in column]
        if not cols:
            continue
        p = markers.positions[:, cols][:, :, axes]
        v = np.linalg.norm(p[b] - p[a], axis=2) / dt[:, None]
        with np.errstate(invalid="ignore"):
            if np.isfinite(v).any():
                out[:, k] = np.nanmin(np.where(np.isfinite(v), v, np.nan), axis=1)
    return out


def _check_up(markers, column, feet_z) -> None:
    """The lab's z must point up (C3D from Vicon and most systems): the shoulders above
    the feet."""
    top = [column[n] for n in ("LSHO", "RSHO", "C7", "CLAV") if n in column]
    if not top:
        return
    with np.errstate(invalid="ignore"):
        head = np.nanmedian(markers.positions[:, top, 2])
        feet = np.nanmedian(feet_z)
    if np.isfinite(head) and np.isfinite(feet) and not head > feet + 0.5:
        raise DataError("the support leg reads the feet's heights along the lab's z axis, "
                        "but the shoulders are not above the feet along z: is this "
                        "recording's vertical another axis (y up)?",
                        path=markers.source or None)


def decide(heights: np.ndarray, threshold: float = THRESHOLD, speeds: np.ndarray | None = None,
           max_speed: float = MAX_SPEED) -> np.ndarray:
    """The per-frame rule: BOTH, LEFT or RIGHT (T,) int8; a frame without a height keeps
    the previous decision (BOTH at the start). With ``speeds`` (T, 2), a frame the
    heights call both whose one foot moves faster than ``max_speed`` over the floor
    stands on the other (a step that stays low, a foot sliding to a new place)."""
    d = heights[:, 0] - heights[:, 1]
    out = np.where(np.abs(d) <= threshold, BOTH, np.where(d < 0, LEFT, RIGHT)).astype(np.int8)
    if speeds is not None:
        with np.errstate(invalid="ignore"):
            fast = speeds > max_speed
        out[(out == BOTH) & fast[:, 1] & ~fast[:, 0]] = LEFT
        out[(out == BOTH) & fast[:, 0] & ~fast[:, 1]] = RIGHT
    bad = ~np.isfinite(d)
    if bad.any():  # forward fill
        idx = np.maximum.accumulate(np.where(bad, -1, np.arange(len(d))))
        out = np.where(idx >= 0, out[np.maximum(idx, 0)], BOTH).astype(np.int8)
    return out


def majority(labels: np.ndarray, window: int = WINDOW) -> np.ndarray:
    """Each label replaced by the most frequent in the centred ``window`` (ties: its
    own)."""
    if window <= 1 or len(labels) < 2:
        return labels.copy()
    if window % 2 == 0:
        raise ValueError(f"the majority window must be odd, not {window}")
    h = window // 2
    padded = np.r_[np.full(h, labels[0]), labels, np.full(h, labels[-1])]
    counts = np.stack([np.convolve(padded == c, np.ones(window), "valid") for c in range(3)])
    best = counts.argmax(0).astype(np.int8)
    own = counts[labels, np.arange(len(labels))]
    return np.where(own >= counts.max(0), labels, best).astype(np.int8)


def through_both(labels: np.ndarray) -> np.ndarray:
    """``labels`` with a frame of double support wherever the support jumps from one leg
    straight to the other (the weight passes over both feet)."""
    out = labels.copy()
    jump = (out[1:] != BOTH) & (out[:-1] != BOTH) & (out[1:] != out[:-1])
    out[1:][jump] = BOTH
    return out


def shared(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The support two neighbouring frames share: a single leg where one of them stands
    on it (the other on both feet), else ``a``."""
    return np.where(a == BOTH, b, a).astype(np.int8)


def held(labels: np.ndarray, reach: int = 1) -> np.ndarray:
    """Per frame, the support to balance over: a double-support frame within ``reach``
    frames of a single-support one keeps the centre of mass over that leg (the nearer
    one's, where both legs are that near). The weight then moves between the feet while
    both are down, not in the frame where one lifts."""
    labels = np.asarray(labels, dtype=np.int8)
    out = labels.copy()
    T = len(labels)
    idx = np.arange(T)
    dist = {}
    for leg in (LEFT, RIGHT):
        where = np.flatnonzero(labels == leg)
        if not where.size:
            dist[leg] = np.full(T, np.inf)
            continue
        k = np.clip(np.searchsorted(where, idx), 0, where.size - 1)
        dist[leg] = np.minimum(np.abs(where[k] - idx), np.abs(where[np.maximum(k - 1, 0)] - idx))
    both = labels == BOTH
    # ties: the leg the weight was on before
    single = np.where(labels != BOTH, idx, -1)
    prev = labels[np.maximum(np.maximum.accumulate(single), 0)]
    tie_l = (dist[LEFT] == dist[RIGHT]) & (prev == LEFT)
    near_l = both & (dist[LEFT] <= reach) & ((dist[LEFT] < dist[RIGHT]) | tie_l)
    near_r = both & (dist[RIGHT] <= reach) & ((dist[RIGHT] < dist[LEFT]) |
                                             ((dist[LEFT] == dist[RIGHT]) & ~tie_l))
    out[near_l], out[near_r] = LEFT, RIGHT
    return out


def support_legs(markers, *, threshold: float = THRESHOLD, window: int = WINDOW,
                 max_speed: float | None = MAX_SPEED) -> np.ndarray:
    """The supporting leg(s) per frame (T,): BOTH, LEFT or RIGHT, never straight from
    one leg to the other. ``max_speed`` None: the heights alone (paper 002's rule)."""
    heights = foot_heights(markers)
    plain = through_both(majority(decide(heights, threshold), window))
    if not max_speed:
        return plain
    fast = through_both(majority(decide(heights, threshold, foot_speeds(markers), max_speed),
                                 window))
    frames = int(round(CROSS_S * markers.rate))
    # taps first: a crossing is then widened knowing every double support that stays
    taps = drop_taps(_with_time_to_cross(fast, plain, frames), int(round(TAP_S * markers.rate)))
    return widen_crossings(taps, frames)


def drop_taps(labels: np.ndarray, frames: int) -> np.ndarray:
    """``labels`` with every run of double support shorter than ``frames`` between two
    stances on the same leg given to that leg: a foot that only taps the floor (the
    weight stays on the other) is not put down. On cmu_135_02 at 12.43 s the left foot
    touches for three frames while NAO stands on the right; put flat on the floor there,
    it pushed NAO over the right sole's outer edge in MuJoCo."""
    out = labels.copy()
    for a, b in runs(labels == BOTH):
        if b - a < frames and a > 0 and b < len(labels) and labels[a - 1] == labels[b]:
            out[a:b] = labels[a - 1]
    return out


def widen_crossings(labels: np.ndarray, frames: int) -> np.ndarray:
    """``labels`` with every run of double support between stances on different legs
    that is shorter than ``frames`` widened to that many, evenly on both sides (not
    into another run of double support): the robot needs that long to carry its weight
    across, however fast the person hopped from one foot onto the other."""
    out = labels.copy()
    both = labels == BOTH
    for a, b in runs(both):
        if b - a >= frames or a == 0 or b == len(labels) or labels[a - 1] == labels[b]:
            continue
        more = frames - (b - a)
        lo, hi = max(a - more // 2, 0), min(b + more - more // 2, len(labels))
        # not across another double support: the stances around keep at least a frame
        prev = np.flatnonzero(out[:a] == BOTH)  # as widened so far
        nxt = np.flatnonzero(both[b:])
        lo = max(lo, prev[-1] + 2 if prev.size else 0)
        hi = min(hi, b + nxt[0] - 1 if nxt.size else len(labels))
        out[lo:hi] = BOTH
    return out


def _with_time_to_cross(labels: np.ndarray, plain: np.ndarray, frames: int) -> np.ndarray:
    """``labels`` where a run of double support between stances on different legs is
    shorter than ``frames`` (the weight cannot cross so fast) widened to the run of
    double support of ``plain`` that it lies in or touches."""
    out = labels.copy()
    both = labels == BOTH
    p_runs = runs(plain == BOTH)
    for a, b in runs(both):
        if b - a >= frames or a == 0 or b == len(labels) or labels[a - 1] == labels[b]:
            continue
        for pa, pb in p_runs:  # the one it lies in or next to
            if pa <= b + 1 and pb >= a - 1:
                out[min(pa, a):max(pb, b)] = BOTH
    return out


class SupportQueue:
    """The causal version for real time: the majority of the last ``window`` decisions
    (ties: the previous answer)."""

    def __init__(self, threshold: float = THRESHOLD, window: int = WINDOW):
        self.threshold = threshold
        self.queue = deque(maxlen=window)
        self.last = BOTH

    def step(self, left: float, right: float, left_speed: float = 0.0,
             right_speed: float = 0.0) -> int:
        """The support after one frame's foot heights [m] (and, optionally, the feet's
        speeds over the floor [m/s], :func:`foot_speeds`: a foot faster than
        :data:`MAX_SPEED` is stepping)."""
        d = left - right
        if np.isfinite(d):
            k = BOTH if abs(d) <= self.threshold else (LEFT if d < 0 else RIGHT)
            if k == BOTH and (left_speed > MAX_SPEED) != (right_speed > MAX_SPEED):
                k = RIGHT if left_speed > MAX_SPEED else LEFT
            self.queue.append(k)
        if self.queue:
            counts = np.bincount(np.fromiter(self.queue, dtype=np.int64), minlength=3)
            if counts.max() > counts[self.last]:
                self.last = int(counts.argmax())
        return self.last

"""Time-parameterisation with toppra (SPEC section 10), off-line.

The adapted joint path is a cubic spline through the samples, parameterised by the
capture time ``s``. toppra finds the fastest timing under the robot's velocity and
acceleration limits; for ``timing="human"`` (the default) the path carries one more
coordinate, ``s`` itself, with a velocity limit of 1, so the result is the fastest timing
that is never faster than the human: the human timing wherever it is feasible, slower
only where it is not. ``timing="optimal"`` drops that cap (time-optimal). The robot starts
and ends at rest.

toppra's parameterisation overshoots between its grid points where the path bends more
than the grid resolves, so the result is sampled densely (``DENSE`` times the output rate);
where a velocity or acceleration exceeds its limit, the path speed is first lowered
around those instants (up to three times, easing in and out over a few grid points: no
new solve), then the grid intervals there are split and toppra solves again once (the
slow-down stays local), then with the
limits tightened by the overshoot, and what is left is removed by stretching the whole
timing by the smallest factor that brings it back (velocity scales as 1/k, acceleration
as 1/k^2). ``source_time`` holds ``s`` at each
output sample.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..errors import MocaptkError
from ..trajectory import JointTrajectory
from . import kernels

TIMINGS = ("human", "optimal")
SAFETY = 0.97          # limits given to toppra, as a share of the robot's
MAX_GRIDPOINTS = 20000  # toppra's grid: every knot up to this many, then evenly spread
KNOT_RATE = 25.0        # [Hz] most knots per second of capture in the path
DENSE = 3               # dense check at this many times the output rate (the export
                        # checks the samples again at ten times)
REFINES = 1             # solves with the grid refined where the timing overshot
SPLIT = 8               # each grid interval there is split in this many
CRAWL = 3.0             # and up front where the path needs this many times a limit
ACCEPT = 1.0 + 1e-9     # a solve that keeps the limits everywhere is final
SHAVES = 3              # local slow-downs of a solve's overshoots before solving again
SHAVE_RAMP = 3          # grid points over which such a slow-down eases in and out
SHAVE_MARGIN = 0.995    # and a little more, so that it does not land on the limit
RESOLVES = 1            # then solves with tightened limits, before stretching the rest
HEADROOM = 0.99         # the dense check keeps 1 % below the limits, so that any smooth
                        # interpolation of the output samples stays inside them too
HERMITE_MAX = 0.999     # the cubic Hermite through the output samples stays below this


class _Timed:
    """The path played with toppra's parameterisation, evaluated for many instants at once
    (toppra's own parametriser loops in Python; :mod:`.kernels`): constant path
    acceleration between grid points, as ``ParametrizeConstAccel`` defines it."""

    def __init__(self, path, grid, sd):
        self.path, self.grid = path, grid
        sd = np.maximum(sd, 0.0)
        self.sd = sd
        ds = np.diff(grid)
        self.sd0 = sd[:-1]
        self.acc = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
        with np.errstate(divide="ignore"):
            dt = 2.0 * ds / (sd[:-1] + sd[1:])
        if not np.all(np.isfinite(dt)):
            raise MocaptkError("toppra's timing stops on the path (a joint may be asked to "
                               "move while its limit is zero)")
        self.t = np.r_[0.0, np.cumsum(dt)]
        self.duration = float(self.t[-1])

    def _timing(self) -> tuple:
        return self.t, self.grid, self.sd0, self.acc

    def _spline(self) -> tuple:
        spl = self.path.cspl
        return (np.ascontiguousarray(spl.x, dtype=np.float64),
                np.ascontiguousarray(spl.c, dtype=np.float64))

    def _state(self, t):
        """(path coordinate, path speed, path acceleration) at times ``t``."""
        return kernels.states(*self._timing(), np.ascontiguousarray(t, dtype=np.float64))

    def evaluate(self, t, *, positions: bool = True):
        """(positions or None, velocities, accelerations) at times ``t``, each (N, dof)."""
        q, v, a = kernels.evaluate(*self._timing(), *self._spline(),
                                   np.ascontiguousarray(t, dtype=np.float64))
        return (q if positions else None), v, a

    def ratios(self, t, vl, al):
        """|velocity| / ``vl`` and |acceleration| / ``al`` at times ``t`` (the joints)."""
        return kernels.limit_ratios(*self._timing(), *self._spline(),
                                    np.ascontiguousarray(t, dtype=np.float64),
                                    np.ascontiguousarray(vl, dtype=np.float64),
                                    np.ascontiguousarray(al, dtype=np.float64))


def _split(grid: np.ndarray, i: np.ndarray, parts: int) -> np.ndarray:
    """``grid`` with intervals ``i`` (and two either side) split in ``parts``."""
    i = np.unique(np.clip(i[:, None] + np.arange(-2, 3), 0, len(grid) - 2))
    extra = grid[i, None] + (grid[i + 1] - grid[i])[:, None] * (np.arange(1, parts) / parts)
    return np.unique(np.r_[grid, extra.ravel()])


def _dense_where_slow(path, grid: np.ndarray, lim) -> np.ndarray:
    """More grid points where the robot must crawl (the path needs several times its
    velocity or acceleration limits at the human's pace, as through an IK branch change):
    there the path speed changes fast, and toppra, which holds the limits at grid points
    only, would overshoot between coarse ones."""
    mid = 0.5 * (grid[1:] + grid[:-1])
    d1, d2 = np.abs(path(mid, 1)[:, :-1]), np.abs(path(mid, 2)[:, :-1])
    need = np.maximum(d1 / lim.velocity, np.sqrt(d2 / lim.acceleration)).max(1)
    slow = np.flatnonzero(need > CRAWL)
    if not slow.size or len(grid) >= MAX_GRIDPOINTS:
        return grid
    return _split(grid, slow, SPLIT)


def _overshoot(out: _Timed, rate: float, vl: np.ndarray, al: np.ndarray):
    """(instants (N,), |velocity| / ``vl``, |acceleration| / ``al`` (N, J)) of ``out``
    sampled at ``DENSE`` times ``rate`` (the path coordinate left out)."""
    dur = float(out.duration)
    td = np.linspace(0.0, dur, max(2, int(np.ceil(dur * rate * DENSE)) + 1))
    return (td, *out.ratios(td, vl, al))


def _shave_samples(out: _Timed, rate: float, lim, vl, al):
    """(``out`` slowed down around the output samples between which the cubic through
    them overshoots a velocity limit, as long as that keeps every limit; that cubic's
    remaining peak as a share of ``HERMITE_MAX`` of the limit)."""
    from ..export.check import hermite_peak

    for _ in range(SHAVES + 1):
        tau, pos, vel, _ = _sample(out, 1.0, rate, lim)
        if len(tau) < 2:
            return out, 0.0
        peaks = np.max(hermite_peak(tau, pos[:, :-1], vel[:, :-1], per_interval=True,
                                    scale=1.0 / lim.velocity), axis=1) / HERMITE_MAX
        h = float(peaks.max())
        if h <= 1.0:
            return out, h
        cand = _shave(out, 0.5 * (tau[1:] + tau[:-1]), peaks)
        _, over_v, over_a = _overshoot(cand, rate, vl, al)
        if max(float(over_v.max()), float(np.sqrt(over_a.max()))) > ACCEPT:
            return out, h
        out = cand
    return out, h


def _shave(out: _Timed, td: np.ndarray, need: np.ndarray) -> _Timed:
    """``out`` with its path speed lowered around the instants ``td`` where it runs over a
    limit by ``need`` (> 1): velocity scales with the path speed and acceleration about
    with its square, so each grid point near there takes ``1 / need`` of its speed (the
    neighbours a share of that, so the change is gradual)."""
    grid, sd = out.grid, out.sd
    over = need > 1.0
    i = np.clip(np.searchsorted(grid, out._state(td[over])[0]) - 1, 0, len(grid) - 2)
    factor = np.ones(len(grid))
    np.minimum.at(factor, i, 1.0 / need[over])
    np.minimum.at(factor, i + 1, 1.0 / need[over])
    for r in range(1, SHAVE_RAMP + 1):  # ease in and out over a few grid points
        ease = 1.0 - (1.0 - factor) * (1.0 - r / (SHAVE_RAMP + 1))
        factor = np.minimum(factor, np.minimum(np.r_[ease[r:], np.ones(r)],
                                               np.r_[np.ones(r), ease[:-r]]))
    return _Timed(out.path, grid, sd * np.where(factor < 1.0, factor * SHAVE_MARGIN, 1.0))


@lru_cache(maxsize=16)
def _constraints(vlim: bytes, alim: bytes) -> tuple:
    """toppra's velocity and acceleration constraints for limits (J, 2) given as bytes:
    they hold nothing of a path, and building one formats every joint's limits into a
    string (about 1 ms), so a batch of trials on one robot builds them once."""
    from toppra import constraint

    return (constraint.JointVelocityConstraint(np.frombuffer(vlim).reshape(-1, 2)),
            constraint.JointAccelerationConstraint(np.frombuffer(alim).reshape(-1, 2)))


def _solve(path, grid, lim, vcap, scale_v, scale_a):
    import toppra.algorithm as algo

    vlim = np.vstack([np.column_stack([-lim.velocity, lim.velocity]) * scale_v, [-vcap, vcap]])
    alim = np.vstack([np.column_stack([-lim.acceleration, lim.acceleration]) * scale_a,
                      [-1e9, 1e9]])
    instance = algo.TOPPRA(list(_constraints(np.ascontiguousarray(vlim, float).tobytes(),
                                             np.ascontiguousarray(alim, float).tobytes())),
                           path, gridpoints=grid, solver_wrapper="seidel")
    result = instance.compute_parameterization(0.0, 0.0)
    sd = result[1] if result is not None else None
    if sd is None or not np.all(np.isfinite(sd)):
        raise MocaptkError("toppra found no feasible timing for this path (a joint may be "
                           "asked to move while its limit is zero)")
    return _Timed(path, grid, sd)


def retime(traj: JointTrajectory, limits, *, timing: str = "human", rate: float | None = None,
           knot_rate: float = KNOT_RATE) -> JointTrajectory:
    """Re-time ``traj`` under ``limits`` (velocity and acceleration); output sampled at
    ``rate`` [Hz] (default: the input's rate), with velocities, accelerations and
    ``source_time``. ``knot_rate`` [Hz]: most knots per second of capture (every sample
    where the poses themselves must be kept, as balanced ones)."""
    import toppra as ta

    if timing not in TIMINGS:
        raise MocaptkError(f"timing must be one of {', '.join(TIMINGS)}, not {timing!r}")
    traj.require_finite("time-parameterisation")
    if traj.n_frames < 2:
        raise MocaptkError("time-parameterisation needs at least 2 frames")
    ta.setup_logging("WARNING")
    lim = limits.select(traj.joint_names)
    in_rate = traj.rate
    rate = rate or in_rate
    s = traj.time - traj.time[0]
    q = traj.positions
    vcap = 1.0 if timing == "human" else 1e9
    # the path's knots: every sample up to KNOT_RATE per second (the motion was low-passed
    # well below that; more knots only let the spline follow sample noise, which toppra
    # would then crawl through)
    step = max(1, round(in_rate / knot_rate))
    idx = np.r_[np.arange(0, len(s) - 1, step), len(s) - 1]
    # every sample near both ends, so that starting and stopping at rest takes one sample,
    # not one knot interval
    idx = np.unique(np.r_[idx, np.arange(min(step, len(s))), np.arange(max(len(s) - step, 0),
                                                                         len(s))])
    path = ta.SplineInterpolator(s[idx], np.column_stack([q[idx], s[idx]]))
    n_grid = min(len(idx), MAX_GRIDPOINTS)
    grid = s[idx] if n_grid == len(idx) else np.linspace(s[0], s[-1], n_grid)
    grid = _dense_where_slow(path, grid, lim)
    scale_v, scale_a, tries = SAFETY, SAFETY, []
    vl, al = lim.velocity * HEADROOM, lim.acceleration * HEADROOM
    for attempt in range(1 + REFINES + RESOLVES):
        out = _solve(path, grid, lim, vcap, scale_v, scale_a)
        # dense check: toppra overshoots between its grid points
        td, over_v, over_a = _overshoot(out, rate, vl, al)
        rv, ra = float(over_v.max()), float(over_a.max())
        k = max(1.0, rv, np.sqrt(ra))
        for _ in range(SHAVES):  # slow down locally where it overshot, no new solve
            if k <= ACCEPT:
                break
            out = _shave(out, td, np.maximum(over_v.max(1), np.sqrt(over_a.max(1))))
            td, over_v, over_a = _overshoot(out, rate, vl, al)
            rv, ra = float(over_v.max()), float(over_a.max())
            k = max(1.0, rv, np.sqrt(ra))
        dur = float(out.duration)
        if k <= ACCEPT:
            # the samples as the export check reads them, with the cubic between them:
            # where it runs over a velocity limit (a jump in acceleration between two
            # samples does that), slow down around those samples; what is left, solve
            # again with that limit lowered
            out, h = _shave_samples(out, rate, lim, vl, al)
            dur = float(out.duration)
            tries.append((max(1.0, h) * dur, max(1.0, h), out))
            if h <= 1.0:
                break
            scale_v = scale_v / h
            continue
        tries.append((k * dur, k, out))
        bad = (over_v > 1.0).any(1) | (over_a > 1.0).any(1)
        if attempt < REFINES and len(grid) < MAX_GRIDPOINTS:
            # where it overshoots, the grid is too coarse for the path's curvature:
            # split those intervals (and two either side) and solve again
            grid = _split(grid, np.unique(np.searchsorted(grid, out._state(td[bad])[0]) - 1),
                          SPLIT)
        else:
            # solve again with the limits tightened by what it overshot
            scale_v, scale_a = scale_v / max(rv, 1.0), scale_a / max(ra, 1.0)
    _, k, out = min(tries, key=lambda x: x[0])
    tau, pos, vel, acc = _sample(out, k, rate, lim)
    # what is left over is taken out by a stretch of the whole timing (the samples move
    # with it: check again)
    for _ in range(4):
        ratio = _hermite(tau, pos[:, :-1], vel[:, :-1], lim.velocity)
        if ratio <= HERMITE_MAX:
            break
        k *= ratio / HERMITE_MAX
        tau, pos, vel, acc = _sample(out, k, rate, lim)
    human = s[-1]
    return traj.with_stage(
        "timing",
        {"method": "toppra", "timing": timing, "rate_hz": rate, "stretch": k,
         "duration_s": float(tau[-1]), "capture_duration_s": float(human),
         "velocity": lim.sources["velocity"][0],
         "acceleration": lim.sources["acceleration"][0]},
        positions=pos[:, :-1], time=tau + traj.time[0], velocities=vel[:, :-1],
        accelerations=acc[:, :-1], source_time=pos[:, -1] + traj.time[0], flags={})


def _hermite(t, q, v, vmax) -> float:
    """The highest velocity of the cubic Hermite through the samples, as a share of the
    limit (what the export check reads, exactly)."""
    from ..export.check import hermite_peak

    return float(np.max(hermite_peak(t, q, v, scale=1.0 / vmax))) if len(t) > 1 else 0.0


def hermite_ratio(traj: JointTrajectory, limits) -> float:
    """:func:`_hermite` of a trajectory with velocities."""
    return _hermite(traj.time, traj.positions, traj.velocities,
                    limits.select(traj.joint_names).velocity)


def capture_clock(traj: JointTrajectory) -> JointTrajectory:
    """``traj`` played on its own clock: ``source_time`` its time, velocities and
    accelerations by central differences."""
    v = np.gradient(traj.positions, traj.time, axis=0)
    return traj.replace(source_time=traj.time.copy(), velocities=v,
                        accelerations=np.gradient(v, traj.time, axis=0))


def _sample(out: _Timed, k: float, rate: float, lim):
    """(times from 0, positions, velocities, accelerations) of ``out`` stretched by ``k``
    at ``rate``, the last sample exactly at the end."""
    dur = out.duration
    n_out = int(np.floor(dur * k * rate + 1e-9)) + 1
    tau = np.arange(n_out) / rate
    if tau[-1] < dur * k - 0.25 / rate:   # end exactly at the end, not a sliver after
        tau = np.r_[tau, dur * k]
    else:
        tau[-1] = dur * k
    u = np.minimum(tau / k, dur)
    pos, vel, acc = out.evaluate(u)
    vel, acc = vel / k, acc / (k * k)
    # the cubic path can bulge past a sample near a plateau at the end of a range: clamp,
    # and hold still where clamped (clamping only ever slows a joint down)
    inside = np.clip(pos[:, :-1], lim.lower, lim.upper)
    held = inside != pos[:, :-1]
    pos[:, :-1] = inside
    vel[:, :-1][held] = 0.0
    acc[:, :-1][held] = 0.0
    return tau, pos, vel, acc


def decimate(traj: JointTrajectory, every: int) -> JointTrajectory:
    """Every ``every``-th frame with its own time, as paper 000 does (a baseline: the
    robot's controller interpolates between the kept frames)."""
    if every < 1:
        raise MocaptkError(f"decimation factor must be at least 1, not {every}")
    idx = np.arange(0, traj.n_frames, every)
    if idx[-1] != traj.n_frames - 1:
        idx = np.r_[idx, traj.n_frames - 1]
    return traj.with_stage("timing", {"method": "decimate", "every": every},
                      positions=traj.positions[idx], time=traj.time[idx],
                      velocities=None, accelerations=None,
                      source_time=traj.time[idx].copy(),
                      flags={k: v[idx] for k, v in traj.flags.items()})

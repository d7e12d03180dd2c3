"""Jerk-limited moves with ruckig (SPEC section 10): from the robot's home pose to the
first frame and back to home at the end (a real robot starts from rest), and the on-line
tracking step the streaming mode uses.

ruckig ignores position limits (``max_position`` is silently dropped). A rest-to-rest
move between poses inside the range stays between its two ends (each joint's profile is
monotone); one that starts or ends under way can swing past a bound while it brakes
(paper 001's chain on btk_shd01 for Pepper: the elbow 0.06 deg past its range on the
way home), so :func:`move` eases such a joint's velocity there until its move stays
inside.
"""

from __future__ import annotations

import math

import numpy as np

from ..adapt.guard import guard_bounds
from ..errors import MocaptkError
from ..trajectory import JointTrajectory
from .retime import HEADROOM


#: Halvings of an end's velocity that make a move stay inside the range (then at rest).
EASE_TRIES = 8


def home_pose(robot, limits, names) -> np.ndarray:
    """The robot's home: ``[home]`` of its retarget map (degrees), else every joint at 0,
    moved inside its range by the guard's margin."""
    lim = limits.select(names)
    home = robot.retarget.get("home", {})
    q = np.array([math.radians(home.get(n, 0.0)) for n in names])
    return np.clip(q, *guard_bounds(lim))


def _at_rest(inp, start, limits, *, headroom: float = 1.0):
    """A ruckig input at rest at ``start``, with the velocity and acceleration limits
    (times ``headroom``) and the jerk limits."""
    n = len(start)
    inp.current_position = list(map(float, start))
    inp.current_velocity = [0.0] * n
    inp.current_acceleration = [0.0] * n
    inp.max_velocity = list(map(float, limits.velocity * headroom))
    inp.max_acceleration = list(map(float, limits.acceleration * headroom))
    inp.max_jerk = list(map(float, limits.jerk))
    return inp


def move(start: np.ndarray, goal: np.ndarray, limits, *, rate: float, start_state=None,
         goal_state=None):
    """Jerk-limited move sampled at ``rate``: (time from 0, positions, velocities,
    accelerations), the last sample exactly at ``goal``. Rest to rest, unless
    ``start_state`` or ``goal_state`` give ``(velocity, acceleration)`` there (a move
    into or out of a trajectory that is under way). A move that ends under way is sampled
    back from its end, so that its last step is exactly one sample (the trajectory it
    leads into goes on at that pace); the odd step is then its first, at rest."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    n = len(start)
    otg, traj = Ruckig(n), Trajectory(n)
    # 1 % below the limits, as toppra's timing: any smooth interpolation of the samples
    # then stays inside them
    inp = _at_rest(InputParameter(n), start, limits, headroom=HEADROOM)
    if start_state is not None:
        inp.current_velocity = list(map(float, start_state[0]))
        inp.current_acceleration = list(map(float, start_state[1]))
    inp.target_position = list(map(float, goal))
    gv, ga = goal_state if goal_state is not None else (np.zeros(n), np.zeros(n))
    inp.target_velocity = list(map(float, gv))
    inp.target_acceleration = list(map(float, ga))
    sv = np.array(inp.current_velocity, dtype=float)
    for tries in range(EASE_TRIES + 1):
        result = otg.calculate(inp, traj)
        if result not in (Result.Working, Result.Finished):
            raise MocaptkError(f"ruckig could not plan the move: {result}")
        ext = traj.position_extrema
        out = np.array([e.min < lo - 1e-12 or e.max > hi + 1e-12
                        for e, lo, hi in zip(ext, limits.lower, limits.upper)])
        if not out.any() or not (sv[out].any() or gv[out].any()):
            break
        # a joint under way at an end swings past a bound: that end's velocity halved
        # (at rest after EASE_TRIES halvings)
        keep = 0.5 if tries < EASE_TRIES - 1 else 0.0
        sv[out], gv = sv[out] * keep, np.where(out, gv * keep, gv)
        inp.current_velocity = list(map(float, sv))
        inp.target_velocity = list(map(float, gv))
    dur = traj.duration
    t = np.arange(int(np.ceil(dur * rate - 0.25)) + 1) / rate
    if len(t) > 1 and dur - t[-2] < 0.25 / rate:  # no sliver of a last step
        t = t[:-1]
    t[-1] = dur
    if goal_state is not None and len(t) > 2:
        t[1:] = dur - np.arange(len(t) - 2, -1, -1) / rate
    samples = [traj.at_time(min(x, dur)) for x in t]
    p, v, a = (np.array([s[k] for s in samples]) for k in range(3))
    p[-1], v[-1], a[-1] = goal, gv, ga
    return t, p, v, a


def with_home_moves(traj: JointTrajectory, robot, limits, *, rate: float | None = None
                    ) -> JointTrajectory:
    """``traj`` with a move from home to its first frame before it and from its last
    frame back home after it, each meeting the trajectory's own velocity there (at rest
    when it starts and ends at rest, or has no velocities). ``source_time``
    is NaN during both moves; the flag ``approach`` marks them."""
    traj.require_finite("the home moves")
    lim = limits.select(traj.joint_names)
    rate = rate or 1.0 / float(np.median(np.diff(traj.time)))
    home = home_pose(robot, limits, traj.joint_names)
    zeros = np.zeros_like(traj.positions)
    vel = traj.velocities if traj.velocities is not None else zeros
    acc = traj.accelerations if traj.accelerations is not None else zeros
    # the moves meet the trajectory's velocity at its ends (zero acceleration there: its
    # own, a finite difference, could make the move infeasible at the jerk limit)
    cap = lim.velocity * HEADROOM * 0.999
    v0, v1 = np.clip(vel[0], -cap, cap), np.clip(vel[-1], -cap, cap)
    nil = np.zeros(len(v0))
    t_in, p_in, v_in, a_in = move(home, traj.positions[0], lim, rate=rate,
                                  goal_state=(v0, nil) if np.any(v0) else None)
    t_out, p_out, v_out, a_out = move(traj.positions[-1], home, lim, rate=rate,
                                      start_state=(v1, nil) if np.any(v1) else None)
    # the moves end and start exactly on the trajectory's first and last sample: drop
    # those duplicates (the trajectory goes on from them one step later)
    approach_s, return_s = float(t_in[-1]), float(t_out[-1])
    t_in, p_in, v_in, a_in = t_in[:-1], p_in[:-1], v_in[:-1], a_in[:-1]
    body_t = traj.time - traj.time[0] + approach_s
    t_out, p_out, v_out, a_out = t_out[1:], p_out[1:], v_out[1:], a_out[1:]
    t_out = t_out + body_t[-1]
    src = traj.source_time if traj.source_time is not None else traj.time
    n_in, n_out = len(t_in), len(t_out)
    flags = {k: np.r_[np.zeros(n_in, bool), v, np.zeros(n_out, bool)]
             for k, v in traj.flags.items()}
    flags["approach"] = np.r_[np.ones(n_in, bool), np.zeros(traj.n_frames, bool),
                              np.ones(n_out, bool)]
    return traj.with_stage(
        "home_moves", {"method": "ruckig", "home_deg": np.degrees(home).round(3).tolist(),
                             "approach_s": approach_s, "return_s": return_s,
                             "jerk": lim.sources["jerk"][0]},
        positions=np.vstack([p_in, traj.positions, p_out]),
        time=np.r_[t_in, body_t, t_out],
        velocities=np.vstack([v_in, vel, v_out]), accelerations=np.vstack([a_in, acc, a_out]),
        source_time=np.r_[np.full(n_in, np.nan), src, np.full(n_out, np.nan)], flags=flags)


class Tracker:
    """On-line jerk-limited tracking of a moving target: one ruckig update per control
    cycle (``dt`` seconds). ``step(target)`` returns the next commanded position."""

    def __init__(self, start: np.ndarray, limits, *, dt: float):
        from ruckig import InputParameter, OutputParameter, Ruckig, RuckigError

        n = len(start)
        self._error = RuckigError
        self.otg, self.out = Ruckig(n, dt), OutputParameter(n)
        self.inp = _at_rest(InputParameter(n), start, limits)
        self.lower, self.upper = limits.lower, limits.upper
        self._zeros = [0.0] * n

    def step(self, target: np.ndarray, target_velocity: np.ndarray | None = None) -> np.ndarray:
        """Advance one cycle toward ``target`` (clamped into the range first)."""
        goal = np.clip(target, self.lower, self.upper)
        self.inp.target_position = goal.tolist()
        self.inp.target_velocity = (np.asarray(target_velocity, dtype=float).tolist()
                                    if target_velocity is not None else self._zeros)
        try:
            self.otg.update(self.inp, self.out)
        except self._error:  # ruckig's rare failure to synchronise the joints in time:
            from ruckig import Synchronization  # plan each joint on its own this cycle

            self.inp.synchronization = Synchronization.No
            try:
                self.otg.update(self.inp, self.out)
            finally:
                self.inp.synchronization = Synchronization.Time
        self.out.pass_to_input(self.inp)
        return np.clip(np.array(self.out.new_position), self.lower, self.upper)

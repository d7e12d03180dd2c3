"""The path the timing plays, balanced between the frames too.

toppra plays the joint path as a cubic spline through the frames (not-a-knot, as
:mod:`mocaptk.timing.retime` builds it); it only chooses how fast to go along it, so
every sample it puts out is a point of that spline. (Where the ZMP then needs it,
:func:`.zmp.slow_down` re-samples those samples more slowly, through a cubic that does
not overshoot them: the exported samples' margins are computed again after it, and
reported.) Where the balanced corrections change
fast from one frame to the next (at a change of support, or where a foot must be put
flat), the spline between two balanced frames can take the centre of mass out of the
margin although both frames keep it. :func:`densify` looks at the spline between every
two frames and, where it leaves the margin, inserts balanced poses between them (the
straight line between the two frames, a pose per :data:`STEP_DEG` of the joint that
moves most, each corrected as the frames are), until the whole spline keeps the margin.

The spline also takes a foot into the floor between frames that keep it on or above the
floor where it lands (on cmu_135_02's export up to 17.3 mm, 14.3 mm since the landing
leg is led into its pose: :func:`.correct._land`). The report gives the probes' lowest corner
(``probe_foot_min_mm``) and the export's (:func:`.correct.exported_margins`); mending it
with inserted poses made them alternate between corrections and multiply, round after
round, so it is not mended yet.
"""

from __future__ import annotations

import numpy as np

from . import support as sp
from .com import SIDES
from .correct import BETWEEN, MARGIN, STEP_DEG, blend_places, correct_pose, placement, setup
from .zmp import zmp_margins

PROBES = 4       # points of the spline checked between two frames
SLACK = 0.0005   # [m] the probes keep this much over the margin (the samples fall between)
ROUNDS = 4       # rounds of checking and inserting (an insertion bends the spline nearby)


def path_spline(time: np.ndarray, positions: np.ndarray):
    """The joint path as the timing plays it: the cubic spline (not-a-knot) through
    ``positions`` (T, J) over ``time`` (T,)."""
    from scipy.interpolate import CubicSpline

    return CubicSpline(time - time[0], positions, axis=0, bc_type="not-a-knot")


def between_labels(supports: np.ndarray, after: np.ndarray) -> np.ndarray:
    """The support of the instants just before frames ``after``: what the two frames
    around them share (as the exported samples are labelled)."""
    return sp.shared(supports[after], supports[np.maximum(after - 1, 0)])


def probe_margins(traj, robot, supports, body, probes: int = PROBES, bounds=None,
                  feet: bool = False):
    """(the interval of each probe (N,), the centre of mass's margin [m] at each probe
    (N,)) of ``traj``'s spline, ``probes`` points inside every interval between frames.
    ``bounds``: (lower, upper) (J,) the joints' ranges, where the timing clamps a spline
    that bulges past them (:func:`mocaptk.timing.retime._sample`): the probes are
    clamped the same way. ``feet``: also the other sole's lowest corner's height [m]
    over the standing sole's floor at each probe (N,), a third array: negative, the
    spline pushes that foot into the floor."""
    s = traj.time
    u = (np.arange(probes) + 1.0) / (probes + 1.0)
    at = (s[:-1, None] + u[None, :] * np.diff(s)[:, None]).ravel()
    interval = np.repeat(np.arange(len(s) - 1), probes)
    q = path_spline(s, traj.positions)(at - s[0])
    if bounds is not None:
        q = np.clip(q, *bounds)
    probe = traj.replace(positions=q, time=at, velocities=None, accelerations=None,
                         source_time=None, flags={})
    labels = between_labels(supports, interval + 1)
    placed = body.placements(body.angles_of(probe))  # once, for both checks
    m, _ = zmp_margins(probe, robot, labels, body, momentum=False, placed=placed)
    if not feet:
        return interval, m
    return interval, m, lowest_corner(body, placed, labels)


def lowest_corner(body, placed: tuple, labels: np.ndarray) -> np.ndarray:
    """(T,) [m] the height of the other sole's lowest corner over the floor of the
    standing one (the right's where ``labels`` is RIGHT, else the left's), at each pose
    of ``placed`` (:meth:`.com.Body.placements`)."""
    _, pos, rot = placed
    right = labels == sp.RIGHT
    out = np.empty(len(labels))
    for anchor in SIDES:
        other = SIDES[1 - SIDES.index(anchor)]
        mine = right if anchor == "right" else ~right
        if not mine.any():
            continue
        ra, ro = rot[anchor][mine], rot[other][mine]
        corners = np.hstack([body.soles_rects[other], np.zeros((4, 1))])
        world = np.einsum("tij,kj->tki", ro, corners) + pos[other][mine][:, None, :]
        rel = np.einsum("tji,tkj->tki", ra, world - pos[anchor][mine][:, None, :])
        out[mine] = rel[..., 2].min(axis=1)
    return out


def _spread(t: np.ndarray, origin: np.ndarray, frame_time: np.ndarray) -> np.ndarray:
    """The instants ``t`` (sorted) with the rows inserted after each frame (``origin``:
    the frame each row follows) spread evenly over that frame's interval: rounds of
    insertion between inserted poses would otherwise leave knots 0.1 us apart, which
    toppra cannot time."""
    out = t.copy()
    starts = np.flatnonzero(np.r_[True, origin[1:] != origin[:-1]])
    counts = np.diff(np.r_[starts, len(t)])
    for a, k in zip(starts, counts):
        o = origin[a]
        if k > 1 and o + 1 < len(frame_time):
            out[a:a + k] = frame_time[o] + np.arange(k) / k * (frame_time[o + 1] - frame_time[o])
    return out


def densify(traj, robot, supports: np.ndarray, limits, *, margin_m: float = MARGIN,
            guard_margin: float = 0.0, step_deg: float = STEP_DEG, rounds: int = ROUNDS
            ) -> tuple:
    """``traj`` (balanced frames, with their ``supports``) with balanced poses inserted
    where the spline between two frames takes the centre of mass less than ``margin_m``
    inside. Returns (the trajectory, its supports, a report: poses inserted, intervals
    mended (counted in each round that mends them), rounds, whether the probes all keep
    the margin at the end (else a warning says by how much they do not), the probes'
    least margin [mm] before and after)."""
    body, weights, free, lower, upper = setup(robot, traj.joint_names, limits, guard_margin)
    kw = {"weights": weights, "free": free, "lower": lower, "upper": upper}
    col = np.array([body.names.index(j) if j in body.names else -1 for j in traj.joint_names])
    held = sp.held(supports)
    target = margin_m + SLACK
    inserted, mended, first, least, r = 0, 0, None, np.inf, 0
    low_first, low = None, 0.0
    origin = np.arange(traj.n_frames)  # the frame each row's flags come from
    frame_time = traj.time.copy()
    flags = traj.flags
    sel = limits.select(traj.joint_names)
    for r in range(rounds + 1):
        interval, m, foot = probe_margins(traj, robot, supports, body,
                                          bounds=(sel.lower, sel.upper), feet=True)
        least = float(m.min()) if len(m) else np.inf
        first = least if first is None else first
        low = float(foot.min()) if len(foot) else 0.0
        low_first = low if low_first is None else low_first
        # (where the spline takes a foot into the floor is reported, not mended: poses
        # inserted for it alternated between corrections and multiplied, round after
        # round, on cmu_135_02, until toppra found no timing)
        bad = np.unique(interval[m < target])
        if not len(bad) or r == rounds:
            break
        angles = body.angles_of(traj)
        places = np.full((len(angles), 3), np.nan)
        for i in bad:
            for j in (i, i + 1):
                body.update(angles[j])
                places[j] = placement(body)
        times, poses, labels, helds = [traj.time], [traj.positions], [supports], [held]
        origins = [origin]
        for i in bad:
            a, b = angles[i], angles[i + 1]
            n = max(2, int(np.ceil(np.degrees(np.abs(b - a)).max() / step_deg)) + 1)
            label = sp.shared(supports[i + 1:i + 2], supports[i:i + 1])[0]
            u = np.linspace(0.0, 1.0, n + 1)[1:-1]
            rows = np.tile(traj.positions[i], (len(u), 1))
            overs = np.empty(len(u), dtype=np.int8)
            for k, w in enumerate(u):
                # on the leg one of the two frames stands on; both feet down, over the leg
                # the nearer frame keeps the weight on (both, if it does)
                overs[k] = label if label != sp.BOTH else (held[i] if w < 0.5 else held[i + 1])
                over = sp.NAMES[int(overs[k])]
                # both feet down: in their place
                hold = blend_places(places[i], places[i + 1], w) if label == sp.BOTH else None
                q, _ = correct_pose(body, (1 - w) * a + w * b, over,
                                    margin_m=margin_m + BETWEEN,
                                    other_down=bool(label == sp.BOTH), hold=hold, **kw)
                rows[k] = (1 - w) * traj.positions[i] + w * traj.positions[i + 1]
                rows[k, col >= 0] = q[col[col >= 0]]
            times.append(traj.time[i] + u * (traj.time[i + 1] - traj.time[i]))
            poses.append(rows)
            labels.append(np.full(len(u), label, dtype=np.int8))
            helds.append(overs)
            origins.append(np.full(len(u), origin[i]))
            inserted += len(u)
        mended += len(bad)
        t = np.concatenate(times)
        order = np.argsort(t, kind="stable")
        origin = np.concatenate(origins)[order]
        traj = traj.replace(time=_spread(t[order], origin, frame_time),
                            positions=np.vstack(poses)[order],
                            velocities=None, accelerations=None, source_time=None,
                            flags={k: np.asarray(v)[origin] for k, v in flags.items()})
        supports, held = np.concatenate(labels)[order], np.concatenate(helds)[order]
    converged = bool(least >= target)
    if not converged:
        import warnings

        from ..errors import MocaptkWarning

        warnings.warn(f"the path between NAO's balanced poses still takes the centre of "
                      f"mass {1e3 * least:.1f} mm inside the support (wanted "
                      f"{1e3 * margin_m:.0f} mm) after {rounds} rounds of inserted poses",
                      MocaptkWarning, stacklevel=2)
    report = {"poses_inserted": inserted, "intervals_mended": mended, "rounds": r,
              "converged": converged,
              "probe_margin_min_mm": {"before": 1e3 * first, "after": 1e3 * least},
              "probe_foot_min_mm": {"before": 1e3 * low_first, "after": 1e3 * low}}
    return traj, supports, report

"""Rerun views of every stage (the one place that calls Rerun: :mod:`.rerun_log`)."""

from __future__ import annotations

import numpy as np

from .rerun_log import STAGES, ClosesOnExit, Recording


def log_retarget(result, robot, raw, *, path=None, spawn=False, markerset="auto",
                 limits=None) -> object:
    """Log a whole ``retarget`` run: markers raw and rebuilt, skeleton, every stage's
    joints, the limits, the robot animated, the pose error per arm segment, the fidelity
    and the gap reports."""
    from ..pipeline import fidelity_table
    from ..rebuild.combine import resolve_markerset

    with Recording(path, spawn=spawn) as rec:
        if raw.space in ("lab", "world"):
            ms = _markerset(raw, markerset, resolve_markerset)
            rec.markers(raw, result.rebuilt, ms, robot=robot)
        for stage, traj in result.stages.items():
            rec.joints_stage(traj, stage)
        lim = limits or result.limits or robot.limits()
        rec.limits(lim, result.ik.joint_names, result.ik.time)
        rec.robot(robot, result.final)
        rec.place(result.rebuilt if result.rebuilt is not None else raw, robot)
        if "support_left" in result.final.flags:
            rec.balance(result.final, robot)
        rec.pose_errors(getattr(result, "pose_errors", {}) or {})
        rec.report("fidelity", fidelity_table(result.fidelity))
        rec.report("gaps", _gap_text(raw, result.rebuild_report))
    return rec.path


def log_markers(markers, rebuilt=None, *, path=None, spawn=False, markerset="auto",
                report=None):
    """Log markers (and their rebuilt version, and the rebuild's ``report``) alone."""
    from ..rebuild.combine import resolve_markerset

    with Recording(path, spawn=spawn) as rec:
        rec.markers(markers, rebuilt, _markerset(markers, markerset, resolve_markerset))
        rec.report("gaps", _gap_text(markers, report))
    return rec.path


def _gap_text(raw, report) -> str:
    """The gap figures: the rebuild's summary, or what was missing when nothing was."""
    if report is not None:
        return report.summary()
    missing = raw.missing
    if not missing.any():
        return f"no marker missing ({raw.n_frames} frames x {raw.n_markers} markers)"
    return (f"{int(missing.sum())} of {missing.size} samples missing "
            f"({100 * missing.mean():.2f} %); nothing was rebuilt")


def log_trajectory(traj, robot=None, *, path=None, spawn=False, stage="ik", markers=None):
    """Log one joint trajectory (and the robot moving, when it is known; and the markers
    it came from, when given)."""
    with Recording(path, spawn=spawn) as rec:
        if markers is not None and markers.space in ("lab", "world"):
            rec.markers(markers)
        elif traj.source_time is not None and traj.n_frames > 1:
            # an exported trajectory alone: it plays on its own (the robot's) clock
            rec.panel = ("robot_time", traj.rate)
        rec.joints_stage(traj, stage)
        if robot is not None:
            rec.limits(robot.limits(), traj.joint_names, traj.time)
            rec.robot(robot, traj)
    return rec.path


class StreamLog(ClosesOnExit):
    """A real-time stream's commands logged to Rerun as they come (stage ``streamed``
    and the robot moving), a batch every ``every`` seconds of stream time, with the
    ``limits`` the stream respects; the recording is complete (footer, blueprint, renamed
    into place) at :meth:`close`.

    >>> with StreamLog(robot, names, path="stream.rrd") as log:   # doctest: +SKIP
    ...     for command in commands:
    ...         log.add(command)
    """

    def __init__(self, robot, names, *, limits=None, path=None, spawn=False,
                 every: float = 0.5):
        self.robot, self.names, self.every = robot, tuple(names), float(every)
        self.limits = limits if limits is not None else robot.limits()
        self.rec = Recording(path, spawn=spawn)
        self.pending: list = []
        self.span = None  # (first, last) command time

    def add(self, command: dict) -> None:
        """One command ``{"t", "q", ...}`` (``q`` in :attr:`names` order)."""
        self.pending.append(command)
        if command["t"] - self.pending[0]["t"] >= self.every:
            self.flush()

    def flush(self) -> None:
        """Log the commands not yet logged."""
        from ..trajectory import JointTrajectory

        if not self.pending:
            return
        t = np.array([c["t"] for c in self.pending])
        traj = JointTrajectory(np.array([c["q"] for c in self.pending]), self.names, t,
                               self.robot.name)
        self.rec.joints_stage(traj, "streamed")
        self.rec.robot(self.robot, traj)
        self.span = (t[0] if self.span is None else self.span[0], t[-1])
        self.pending = []

    def close(self):
        """Log what is left, the limits, and write the recording."""
        self.flush()
        if self.span is not None:
            self.rec.limits(self.limits, self.names, np.array(self.span))
        return self.rec.close()

    def abort(self) -> None:
        """Drop the recording (nothing half-written is left)."""
        self.rec.abort()


def _markerset(markers, spec, resolve):
    try:
        return resolve(spec, markers.labels)
    except Exception:  # noqa: BLE001 - the view still works without a skeleton
        return None


__all__ = ["STAGES", "Recording", "StreamLog", "log_markers", "log_retarget", "log_trajectory"]

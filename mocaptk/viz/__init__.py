"""Rerun views of every stage (the one place that calls Rerun: :mod:`.rerun_log`)."""

from __future__ import annotations

from .rerun_log import STAGES, Recording


def log_retarget(result, robot, raw, *, path=None, spawn=False, markerset="auto",
                 limits=None) -> object:
    """Log a whole ``retarget`` run: markers raw and rebuilt, skeleton, every stage's
    joints, the limits, the robot animated and the fidelity report."""
    from ..pipeline import fidelity_table
    from ..rebuild.combine import resolve_markerset

    with Recording(path, spawn=spawn) as rec:
        if raw.space in ("lab", "world"):
            ms = _markerset(raw, markerset, resolve_markerset)
            rec.markers(raw, result.rebuilt, ms)
        for stage, traj in result.stages.items():
            rec.joints_stage(traj, stage)
        lim = limits or result.limits or robot.limits()
        rec.limits(lim, result.ik.joint_names, result.ik.time)
        rec.robot(robot, result.final)
        rec.report("fidelity", fidelity_table(result.fidelity))
    return rec.path


def log_markers(markers, rebuilt=None, *, path=None, spawn=False, markerset="auto"):
    """Log markers (and their rebuilt version) alone."""
    from ..rebuild.combine import resolve_markerset

    with Recording(path, spawn=spawn) as rec:
        rec.markers(markers, rebuilt, _markerset(markers, markerset, resolve_markerset))
    return rec.path


def log_trajectory(traj, robot=None, *, path=None, spawn=False, stage="ik", markers=None):
    """Log one joint trajectory (and the robot moving, when it is known; and the markers
    it came from, when given)."""
    with Recording(path, spawn=spawn) as rec:
        if markers is not None and markers.space in ("lab", "world"):
            rec.markers(markers)
        rec.joints_stage(traj, stage)
        if robot is not None:
            rec.limits(robot.limits(), traj.joint_names, traj.time)
            rec.robot(robot, traj)
    return rec.path


def _markerset(markers, spec, resolve):
    try:
        return resolve(spec, markers.labels)
    except Exception:  # noqa: BLE001 - the view still works without a skeleton
        return None


__all__ = ["STAGES", "Recording", "log_markers", "log_retarget", "log_trajectory"]

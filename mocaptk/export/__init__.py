"""Exports of robot trajectories: CSV and Parquet (wide), and NAOqi JSON. Every export is
preceded by the limits check; the file is written to a temporary name and renamed."""

from __future__ import annotations

import hashlib
from pathlib import Path

from ..errors import UnsupportedFormatError
from ..io import write_trajectory
from ..io.atomic import atomic_path, check_output
from ..trajectory import JointTrajectory
from .check import LimitsError, check_limits
from .naoqi import is_naoqi_name, naoqi_dict, write_naoqi

FORMATS = ("csv", "parquet", "naoqi")


def file_sha256(path) -> str:
    """SHA-256 of a file (or of the files of a folder, in name order)."""
    h = hashlib.sha256()
    p = Path(path)
    for f in sorted(p.rglob("*")) if p.is_dir() else [p]:
        if f.is_file():
            with open(f, "rb") as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    h.update(block)
    return h.hexdigest()


def export(traj: JointTrajectory, path, limits, *, fmt: str | None = None,
           rates: bool = True, force: bool = False) -> Path:
    """Check ``traj`` against ``limits`` and write it.

    Args:
        fmt: ``csv``, ``parquet`` or ``naoqi`` (default: from the name; ``*.naoqi.json``
            is NAOqi).
        rates: Keep the ``{joint}.vel`` / ``{joint}.acc`` columns (CSV, Parquet).
    """
    if fmt is None and is_naoqi_name(path):
        fmt = "naoqi"
    if fmt is not None and fmt not in FORMATS:
        raise UnsupportedFormatError(f"export format must be one of {', '.join(FORMATS)}",
                                     path=path)
    margins = check_limits(traj, limits)
    prov = dict(traj.provenance)
    src = prov.get("source")
    if src and Path(src).exists():
        prov["source_sha256"] = file_sha256(src)
    prov["limits"] = {q: {"profile": p, "source": s} for q, (p, s) in limits.sources.items()}
    prov["limits_check"] = margins
    traj = traj.replace(provenance=prov)
    if not rates:
        traj = traj.replace(velocities=None, accelerations=None)
    if fmt == "naoqi":
        out = check_output(path, inputs=(src,), force=force)
        with atomic_path(out) as tmp:
            write_naoqi(traj, tmp)
        return out
    return write_trajectory(traj, path, fmt=fmt, force=force)


__all__ = ["FORMATS", "LimitsError", "check_limits", "export", "file_sha256", "naoqi_dict",
           "write_naoqi"]

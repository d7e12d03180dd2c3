"""One trial of a batch, run where a worker is: read the input itself, run the command
with its options, write the trial's part of the dataset and its manifest row. Never
raises for a bad input: the row says ``failed`` with the error's one line."""

from __future__ import annotations

import math
import time
import traceback
import warnings
from pathlib import Path

from . import dataset
from .inputs import safe, sha256

COMMANDS = ("convert", "clean", "ik", "retarget")


def _headline(report: dict) -> dict:
    from ..pipeline.fidelity import worst_segment

    name, seg = worst_segment(report)
    return {"worst_segment": name,
            "worst_segment_deg": seg["final"]["median_deg"] if seg else math.nan,
            "playback_ratio": report["timing"]["playback_ratio"]}


def compute(command: str, path: Path, args):
    """(the result: Markers or a JointTrajectory; partition values before ``trial``;
    manifest extras) of one input."""
    from ..cli.options import reader_kwargs
    from ..io import read
    from ..markers import Markers

    data = read(path, **reader_kwargs(args))
    parts = {"subject": safe(getattr(data, "subject", "") or path.parent.name)}
    if command == "convert":
        return data, parts, {}
    if not isinstance(data, Markers):
        from ..errors import DataError

        raise DataError(f"{command} needs marker or landmark data; this file holds a joint "
                        "trajectory", path=path)
    if command == "clean":
        from ..cli.clean import compute as clean

        cleaned, report = clean(data, args)
        rm = report.expected_errors()
        return cleaned, parts, {
            "gaps_filled": sum(1 for f in report.fills if f.method),
            "expected_error_mm": 1e3 * rm[len(rm) // 2] if rm else math.nan}
    if command == "ik":
        from ..cli.ik import compute as ik

        return ik(data, args), parts, {}
    from ..cli.retarget import configuration
    from ..pipeline import retarget
    from ..robot import load_robot

    cfg, _ = configuration(args)
    result = retarget(data, load_robot(args.robot), config=cfg)
    return result.final, parts, _headline(result.fidelity)


def _table(result):
    """(the dataset's table of ``result``, its partition values)."""
    from ..markers import Markers

    if isinstance(result, Markers):
        return dataset.markers_table(result), {}
    return dataset.joints_table(result), {"robot": safe(result.robot)}


def run_trial(command: str, path: str, trial: str, out_dir: str, args,
              options_key: str) -> dict:
    """Run one trial; write its part and its row; return the row."""
    from ..errors import MocaptkError, MocaptkWarning

    t0 = time.perf_counter()
    p, out = Path(path), Path(out_dir)
    row = {"path": str(path), "trial": trial, "options": options_key,
           "worker": dataset.worker_name(), "status": "failed", "error": ""}
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        try:
            row["sha256"] = sha256(p)
            result, parts, extras = compute(command, p, args)
            table, robot = _table(result)
            parts = {**robot, **parts}
            target = dataset.part_path(out, {**parts, "trial": trial})
            dataset.write_part(table, target)
            t = result.time
            row.update(extras, status="ok", frames=int(result.n_frames),
                       duration_s=float(t[-1] - t[0]) if len(t) > 1 else 0.0,
                       subject=parts["subject"], robot=parts.get("robot"),
                       output=str(target.relative_to(out)))
        except MocaptkError as exc:
            row["error"] = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # a bug, not a bad file: still a row, with where it was
            where = traceback.extract_tb(exc.__traceback__)[-1]
            row["error"] = (f"{type(exc).__name__} at {Path(where.filename).name}:"
                            f"{where.lineno}: {str(exc).splitlines()[0] if str(exc) else ''}"
                            ).strip()
    notes = [str(w.message) for w in seen if issubclass(w.category, MocaptkWarning)]
    row["warnings"] = len(notes)
    row["warning"] = notes[0].splitlines()[0] if notes else ""
    row["seconds"] = time.perf_counter() - t0
    dataset.write_row(out, row)
    return row

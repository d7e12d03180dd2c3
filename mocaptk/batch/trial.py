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
    """(Arrow table, partition values before ``trial``, frames, duration [s], manifest
    extras) of one input."""
    from ..io import read
    from ..markers import Markers

    data = read(path, **_reader(args))
    subject = safe(getattr(data, "subject", "") or path.parent.name)
    if command == "convert":
        if isinstance(data, Markers):
            return (dataset.markers_table(data), {"subject": subject}, data.n_frames,
                    _span(data.time), {})
        return (dataset.joints_table(data), {"robot": safe(data.robot), "subject": subject},
                data.n_frames, _span(data.time), {})
    if not isinstance(data, Markers):
        from ..errors import DataError

        raise DataError(f"{command} needs marker or landmark data; this file holds a joint "
                        "trajectory", path=path)
    if command == "clean":
        from ..cli.clean import compute as clean

        cleaned, report = clean(data, args)
        rm = sorted(f.expected_rmse for f in report.fills
                    if f.method and f.expected_rmse is not None)
        extras = {"gaps_filled": sum(1 for f in report.fills if f.method),
                  "expected_error_mm": 1e3 * rm[len(rm) // 2] if rm else math.nan}
        return (dataset.markers_table(cleaned), {"subject": subject}, cleaned.n_frames,
                _span(cleaned.time), extras)
    if command == "ik":
        from ..cli.ik import compute as ik

        traj = ik(data, args)
        return (dataset.joints_table(traj), {"robot": safe(traj.robot), "subject": subject},
                traj.n_frames, _span(traj.time), {})
    from ..cli.retarget import configuration
    from ..pipeline import retarget
    from ..robot import load_robot

    cfg, _ = configuration(args)
    robot = load_robot(args.robot)
    result = retarget(data, robot, config=cfg)
    final = result.final
    return (dataset.joints_table(final), {"robot": safe(robot.name), "subject": subject},
            final.n_frames, _span(final.time), _headline(result.fidelity))


def _span(t) -> float:
    return float(t[-1] - t[0]) if len(t) > 1 else 0.0


def _reader(args) -> dict:
    from ..cli.options import reader_kwargs

    return reader_kwargs(args)


def run_trial(command: str, path: str, trial: str, out_dir: str, args,
              options_key: str) -> dict:
    """Run one trial; write its part and its row; return the row."""
    from ..errors import MocaptkError, MocaptkWarning

    t0 = time.perf_counter()
    p, out = Path(path), Path(out_dir)
    row = {"path": str(path), "trial": trial, "options": options_key,
           "worker": dataset.worker_name(), "status": "failed", "error": ""}
    caught = warnings.catch_warnings(record=True)
    seen = caught.__enter__()
    warnings.simplefilter("always")
    try:
        row["sha256"] = sha256(p)
        table, parts, frames, duration, extras = compute(command, p, args)
        target = dataset.part_path(out, {**parts, "trial": trial})
        dataset.write_part(table, target)
        row.update(extras, status="ok", frames=int(frames), duration_s=duration,
                   subject=parts.get("subject"), robot=parts.get("robot"),
                   output=str(target.relative_to(out)))
    except MocaptkError as exc:
        row["error"] = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a bug, not a bad file: still a row, with where it was
        where = traceback.extract_tb(exc.__traceback__)[-1]
        row["error"] = (f"{type(exc).__name__} at {Path(where.filename).name}:{where.lineno}:"
                        f" {str(exc).splitlines()[0] if str(exc) else ''}").strip()
    finally:
        caught.__exit__(None, None, None)
    notes = [str(w.message) for w in seen if issubclass(w.category, MocaptkWarning)]
    row["warnings"] = len(notes)
    row["warning"] = notes[0].splitlines()[0] if notes else ""
    row["seconds"] = time.perf_counter() - t0
    dataset.write_row(out, row)
    return row

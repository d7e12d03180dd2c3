"""``mocaptk clean IN OUT``: fill marker gaps and write the cleaned file."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..io import output_format, write_markers
from ..io.atomic import atomic_path
from ..rebuild.report import METHODS
from .options import add_rerun_options, read_recording

HELP = "fill marker gaps (spline, rigid, low-rank, combined) and write the cleaned file"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="input marker file (C3D, TRC, CSV, Parquet, MediaPipe ...)")
    p.add_argument("output", help="output file: .c3d, .trc, .csv or .parquet")
    p.add_argument("--markerset", default="auto", metavar="NAME|PATH|auto|none",
                   help="marker set giving clusters and constraints: a built-in name "
                        "(plugin_gait_upper, plugin_gait_full, mediapipe_pose33), a .toml "
                        "path, auto (match the labels; default) or none")
    p.add_argument("--method", default="auto", choices=METHODS,
                   help="auto (weighted combination; default) or one method alone")
    p.add_argument("--max-gap", default="0.5s", metavar="DURATION",
                   help="longest gap bridged by interpolation: '0.5s' (default), '250ms', "
                        "'40' frames, or 'none'; donor fills have no limit unless "
                        "--max-donor-gap says so")
    p.add_argument("--max-donor-gap", default=None, metavar="DURATION",
                   help="longest gap filled from other markers (default: no limit)")
    p.add_argument("--degree", type=int, choices=(3, 5), default=3,
                   help="degree of the smoothing spline (default 3)")
    p.add_argument("--extrapolate", action="store_true",
                   help="let the spline extend trajectories at the ends of the trial")
    p.add_argument("--no-constraints", action="store_true",
                   help="do not apply the marker set's distance constraints")
    p.add_argument("--report", metavar="JSON", help="also write the full report as JSON")
    p.add_argument("--to", dest="to_fmt", metavar="FORMAT",
                   help="output format instead of the extension's: c3d, trc, csv, parquet")
    p.add_argument("--units", help="length unit written to C3D/TRC (default: the source's)")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    add_rerun_options(p)


def compute(data, args: argparse.Namespace, progress=None):
    """(the cleaned markers, the rebuild report) of ``data`` with the command's options
    (also each trial of ``mocaptk batch clean``); ``progress`` as
    :func:`~mocaptk.rebuild.rebuild`'s."""
    from ..rebuild import rebuild

    none = ("none", "None", "")
    return rebuild(
        data, markerset=args.markerset, method=args.method,
        max_gap=None if args.max_gap in none else args.max_gap,
        max_donor_gap=None if args.max_donor_gap in none else args.max_donor_gap,
        degree=args.degree, extrapolate=args.extrapolate,
        constraints=not args.no_constraints, progress=progress)


class GapBar:
    """A progress bar of the gaps filled, on a terminal only (tqdm decides), made when
    the rebuild reports its first gap."""

    def __init__(self):
        self.bar = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="gap", desc="rebuilding", file=sys.stderr,
                            disable=None, dynamic_ncols=True, leave=False)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run(args: argparse.Namespace) -> int:
    output_format(args.output, args.to_fmt)  # fail before the work
    data, rrd, spawn = read_recording(args, "clean", outputs=[args.output, args.report])
    bar = GapBar()
    try:
        cleaned, report = compute(data, args, progress=bar)
    finally:
        bar.close()
    out = write_markers(cleaned, args.output, fmt=args.to_fmt, units=args.units,
                        force=args.force)
    if args.report:
        with atomic_path(Path(args.report)) as tmp:
            Path(tmp).write_text(json.dumps({"input": str(args.input), "output": str(out),
                                             **report.to_dict()}, indent=1, default=str))
    if rrd or spawn:
        from ..viz import log_markers

        log_markers(data, cleaned, path=rrd, spawn=spawn, markerset=args.markerset,
                    report=report)
    print(report.summary(), file=sys.stderr)
    print(f"wrote {out} ({cleaned.n_frames} frames x {cleaned.n_markers} markers, "
          f"{int(cleaned.missing.sum())} samples still missing)", file=sys.stderr)
    return 0

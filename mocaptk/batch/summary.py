"""What a batch's dataset holds: trials, hours of motion, failures, and per-robot
fidelity quantiles (from the manifest)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .dataset import read_manifest


def failures(df) -> str:
    """The failed trials, a line each (path and error), or ""."""
    bad = df[df["status"] == "failed"]
    return "\n".join(f"  failed  {r.error if str(r.error).startswith(str(r.path)) else f'{r.path}: {r.error}'}"
                     for r in bad.itertuples())


def summary(out_dir) -> str:
    """The dataset's table as text."""
    df = read_manifest(Path(out_dir))
    ok = df[df["status"].isin(["ok", "skipped"])]
    lines = [f"{out_dir}: {len(df)} trials, {len(ok)} ok, "
             f"{int((df['status'] == 'failed').sum())} failed; "
             f"{np.nansum(ok['duration_s'].to_numpy(float)) / 3600:.2f} h of motion, "
             f"{int(np.nansum(ok['frames'].to_numpy(float)))} frames"]
    if "robot" in ok and ok["robot"].notna().any():
        lines.append(f"  {'robot':10s} {'trials':>6s}  {'worst segment deg p50/p90':>26s}  "
                     f"{'playback p50/p90':>17s}")
        for robot, g in ok.groupby("robot"):
            seg = g["worst_segment_deg"].to_numpy(float)
            play = g["playback_ratio"].to_numpy(float)

            def q(x):
                x = x[np.isfinite(x)]
                return (f"{np.percentile(x, 50):.1f} / {np.percentile(x, 90):.1f}"
                        if x.size else "-")
            lines.append(f"  {robot:10s} {len(g):6d}  {q(seg):>26s}  {q(play):>17s}")
    fail = failures(df)
    if fail:
        lines.append(fail)
    return "\n".join(lines)

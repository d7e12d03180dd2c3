#!/usr/bin/env python3
"""Make sample_data/viewer.png: the Rerun viewer on a real recording (pycgm_Movement_trial retargeted to
iCub), rendered by the headless viewer with the recording's own blueprint.

Needs a Vulkan driver (Debian: ``apt-get install mesa-vulkan-drivers``). Run from the
repository: ``.venv/bin/python sample_data/make_screenshot.py``.
"""

from __future__ import annotations

import sys
import tempfile
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.pipeline import retarget  # noqa: E402
from mocaptk.robot import load_robot  # noqa: E402
from mocaptk.viz import log_retarget  # noqa: E402
from mocaptk.viz.headless import screenshot, unavailable  # noqa: E402

SOURCE = ROOT.parent / "shared" / "data" / "c3d" / "pycgm_Movement_trial.c3d"


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = read_markers(SOURCE)
    icub = load_robot("icub")
    result = retarget(raw, icub)
    out = ROOT / "sample_data" / "viewer.png"
    why = unavailable()
    if why:
        sys.exit(f"cannot render here: {why}")
    with tempfile.TemporaryDirectory() as d:
        rrd = log_retarget(result, icub, raw, path=Path(d) / "run.rrd")
        state = screenshot(rrd, out, size=(1600, 900), at=150)["state"]
    print(f"wrote {out}: {len(state.views)} views, "
          f"{sum(len(v.reports) for v in state.views)} visualiser reports")


if __name__ == "__main__":
    main()

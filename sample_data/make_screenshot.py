#!/usr/bin/env python3
"""Make the README's pictures of the Rerun viewer, rendered by the headless viewer with
each recording's own blueprint, at a mid-motion frame:

- ``sample_data/viewer.png``: pycgm_Movement_trial retargeted to iCub, frame 150;
- ``sample_data/viewer_nao.png``: cmu_135_02 retargeted to NAO (balanced), frame 400;
- ``sample_data/viewer_pepper.png``: the MediaPipe sample retargeted to Pepper, frame 150.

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

DATA = ROOT.parent / "shared" / "data"
PICTURES = (
    ("viewer.png", DATA / "c3d" / "pycgm_Movement_trial.c3d", "icub", 150, 12.0),
    ("viewer_nao.png", DATA / "c3d" / "cmu_135_02.c3d", "nao", 400, 25.0),
    ("viewer_pepper.png", ROOT / "sample_data" / "arm_head_exercise.mediapipe.json", "pepper",
     150, 12.0),
)


def main() -> None:
    why = unavailable()
    if why:
        sys.exit(f"cannot render here: {why}")
    for name, source, robot_name, frame, settle in PICTURES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            raw = read_markers(source)
            robot = load_robot(robot_name)
            result = retarget(raw, robot)
        out = ROOT / "sample_data" / name
        with tempfile.TemporaryDirectory() as d:
            rrd = log_retarget(result, robot, raw, path=Path(d) / "run.rrd")
            state = screenshot(rrd, out, size=(1600, 900), at=frame, settle=settle)["state"]
        print(f"wrote {out}: {len(state.views)} views, "
              f"{sum(len(v.reports) for v in state.views)} visualiser reports")


if __name__ == "__main__":
    main()

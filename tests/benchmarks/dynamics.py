#!/usr/bin/env python3
"""`make bench`: arm inverse dynamics (mocaptk.dynamics) on simulated arms filmed by a
known camera (tests/helpers/arm_sim.py): the time of the fit for 2 s of 30 fps video and
of the whole `mocaptk dynamics` command, how the fit's time grows to 60 s, and the
paper's checks with their errors (seeds 1-4)."""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from helpers import arm_sim as S  # noqa: E402

from mocaptk.dynamics.model import arm_model, positions, static_torques  # noqa: E402
from mocaptk.io import read_markers  # noqa: E402

CAM = ["--camera", "900", "900", "640", "360", "--image-size", "1280", "720"]


def film(mo, folder: Path, seed=1, **noise) -> Path:
    world, img = S.landmarks(mo, rng=np.random.default_rng(seed), **noise)
    return S.write_mediapipe(folder / f"arm_{len(mo.time)}_{seed}.json", mo.time, world, img)


def speed(folder: Path) -> None:
    from mocaptk.dynamics import arm_dynamics

    print("arm inverse dynamics, 30 fps, 4 knots per frame interval (goals: 2 s of video "
          "fitted in < 2 s, the whole command in < 3 s)")
    for seconds in (2, 10, 30, 60):
        mo = S.exercise(seconds)
        path = film(mo, folder)
        m = read_markers(path)
        runs = []
        for _ in range(3 if seconds <= 10 else 1):
            t0 = time.perf_counter()
            fit = arm_dynamics(m, side="left", camera=S.CAMERA)
            runs.append(time.perf_counter() - t0)
        err = S.rms_share(fit.torque, mo.tau, S.peaks(mo.tau))
        line = (f"  {seconds:3d} s ({len(mo.time):5d} frames): fit {min(runs):6.2f} s, "
                f"{fit.report['iterations']:2d} iterations ({fit.report['solver']}), "
                f"{fit.report['unknowns']} unknowns; torque RMSE {100 * err[0]:.1f} % / "
                f"{100 * err[1]:.1f} % of the peak (shoulder / elbow)")
        if seconds == 2:
            cmd = [sys.executable, "-m", "mocaptk", "dynamics", str(path), "--arm", "left",
                   "-o", str(folder / "out.csv"), "--force", *CAM]
            walls = []
            for _ in range(3):
                t0 = time.perf_counter()
                subprocess.run(cmd, check=True, capture_output=True)
                walls.append(time.perf_counter() - t0)
            line += f"; `mocaptk dynamics` {min(walls):.2f} s wall"
        print(line, flush=True)


def cases(folder: Path) -> None:
    print("paper 003's checks (goal in brackets), seeds 1-4")
    rows = {
        "free fall, RMS |tau| / static [< 5 %]": (S.free_fall(), "static", None),
        "free fall with friction, RMSE / peak [< 10 %]": (S.friction(), "peak", None),
        "reach by a known torque, RMSE / peak [< 10 %]": (S.reaching(), "peak", None),
        "static arm, lengths given: holding / truth - 1 [< 3 %]": (S.static_arm(), "hold",
                                                                   "given"),
        "static arm, lengths measured: holding / truth - 1": (S.static_arm(), "hold", None),
    }
    from mocaptk.dynamics import arm_dynamics

    for name, (mo, kind, body) in rows.items():
        figs = []
        for seed in (1, 2, 3, 4):
            fit = arm_dynamics(read_markers(film(mo, folder, seed)), side="left",
                               camera=S.CAMERA, body=mo.body if body else None)
            if kind == "hold":
                truth = np.linalg.norm(mo.tau[0, :3])
                held = np.linalg.norm(fit.torque[:, :3], axis=1).mean()
                model, data = arm_model(fit.body)
                pos = np.linalg.norm(positions(model, data, fit.q)
                                     - positions(mo.model, mo.data, mo.q), axis=2).mean()
                figs.append(f"{100 * (held / truth - 1):+.1f} %, {1e3 * pos:.1f} mm")
            else:
                scale = static_torques(fit.body) if kind == "static" else S.peaks(mo.tau)
                sh, el = S.rms_share(fit.torque, mo.tau, scale)
                figs.append(f"{100 * sh:.1f} / {100 * el:.1f} %")
        print(f"  {name:56s} " + "; ".join(figs), flush=True)
    mo = S.free_fall()
    scale = static_torques(mo.body)
    cd = S.rms_share(S.differentiated_torques(mo), mo.tau[1:-1], scale)
    fit = arm_dynamics(read_markers(film(mo, folder, 1, world_noise=0.0, px_noise=0.0,
                                         length_jitter=0.0)), side="left", camera=S.CAMERA,
                       body=mo.body)
    ft = S.rms_share(fit.torque, mo.tau, scale)
    print(f"  noise-free free fall, RMS |tau| / static: central differences of the frames "
          f"{100 * cd[0]:.1f} / {100 * cd[1]:.1f} %, the fit {100 * ft[0]:.1f} / "
          f"{100 * ft[1]:.1f} %")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        speed(Path(tmp))
        cases(Path(tmp))


if __name__ == "__main__":
    main()

"""The wheel: only `mocaptk` at the top level, formats/ and robots/ inside, works anywhere."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile

from conftest import C3D, ROOT


def test_wheel_contents_and_use_from_elsewhere(tmp_path):
    dist = tmp_path / "dist"
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(dist),
                        str(ROOT)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    wheel = next(dist.glob("mocaptk-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"mocaptk"}
    assert "mocaptk/formats/landmarks/mediapipe_pose33.toml" in names
    assert any(n.startswith("mocaptk/robots/") for n in names)
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                        str(target), str(wheel)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    env = {**os.environ, "PYTHONPATH": str(target)}
    code = ("import mocaptk, mocaptk.resources as r, sys;"
            "assert mocaptk.__file__.startswith(sys.argv[1]), mocaptk.__file__;"
            "print(r.data_dir('formats'))")
    r = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True,
                       text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(target / "mocaptk" / "formats")
    r = subprocess.run([sys.executable, "-m", "mocaptk", "info", str(C3D / "btk_shd01.c3d")],
                       capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0 and "250 Hz" in r.stdout
    assert "mocaptk/robots/icub/icub.urdf" in names
    # robots load from inside the installed wheel: limits listed, IK run on a real file
    r = subprocess.run([sys.executable, "-m", "mocaptk", "robots", "pepper"],
                       capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0 and str(target) in r.stdout and "LShoulderPitch" in r.stdout
    r = subprocess.run([sys.executable, "-m", "mocaptk", "ik", str(C3D / "btk_shd01.c3d"),
                        "-o", str(tmp_path / "q.csv")], capture_output=True, text=True,
                       cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr

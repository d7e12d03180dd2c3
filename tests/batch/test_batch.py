"""mocaptk batch against a real Dask scheduler and two workers on 127.0.0.1 (started here,
stopped at the end, pass or fail): the dataset equals a serial run's row for row, corrupt
files are failed rows naming their error, a worker killed mid-batch loses no trial, and
--resume redoes only what is unfinished."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import C3D, SAMPLES

from mocaptk import batch
from mocaptk.batch import dataset

SMALL = ("pycgm_Movement_trial.c3d", "btk_shd01.c3d", "ktk_tennis_serve.c3d")


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """``dask scheduler`` and ``dask worker`` processes, each in its own process group."""

    def __init__(self, n_workers: int = 2):
        self.port = _port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
        self.scheduler = self._start([sys.executable, "-m", "distributed.cli.dask_scheduler",
                                      "--host", "127.0.0.1", "--port", str(self.port),
                                      "--no-dashboard"], env)
        self.workers = [self._start([sys.executable, "-m", "distributed.cli.dask_worker",
                                     self.address, "--nthreads", "1", "--name", f"w{k}",
                                     "--no-dashboard", "--host", "127.0.0.1"], env)
                        for k in range(n_workers)]
        from distributed import Client

        with Client(self.address, timeout=60) as c:
            c.wait_for_workers(n_workers, timeout=60)

    @staticmethod
    def _start(cmd, env):
        return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)

    def kill_worker(self, k: int) -> None:
        os.killpg(self.workers[k].pid, signal.SIGKILL)

    def stop(self) -> None:
        for p in [*self.workers, self.scheduler]:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait(timeout=30)


@pytest.fixture
def cluster():
    c = Cluster(2)
    try:
        yield c
    finally:
        c.stop()


def _inputs(tmp_path: Path, copies: int) -> tuple[Path, list[str]]:
    """A folder of ``copies`` of each small real recording and the sample, in subject
    folders, plus corrupt files; returns it and the corrupt ones' names."""
    root = tmp_path / "in"
    for k in range(copies):
        d = root / f"S{k:02d}"
        d.mkdir(parents=True)
        for name in SMALL:
            shutil.copy(C3D / name, d / name)
        shutil.copy(SAMPLES / "wave_figure8.c3d", d / "wave_figure8.c3d")
    bad = root / "bad"
    bad.mkdir()
    (bad / "truncated.c3d").write_bytes((C3D / "btk_shd01.c3d").read_bytes()[:3000])
    (bad / "garbage.c3d").write_bytes(bytes(range(256)) * 40)
    (bad / "broken.json").write_text('{"frames": [[1, 2')
    return root, ["truncated", "garbage", "broken"]


def _dataset(out: Path) -> pd.DataFrame:
    d = pd.read_parquet(out)
    for c in ("robot", "subject", "trial"):
        d[c] = d[c].astype(str)
    return d.sort_values(["trial", "time", "joint"]).reset_index(drop=True)


def test_a_batch_on_a_scheduler_equals_a_serial_run(tmp_path, cluster):
    root, corrupt = _inputs(tmp_path, copies=7)  # 28 recordings and 3 corrupt files
    ser = batch.run("ik", [root], tmp_path / "serial", workers=0, progress=False,
                    robot="icub")
    dis = batch.run("ik", [root], tmp_path / "dask", scheduler=cluster.address,
                    progress=False, robot="icub")
    assert len(dis) == 31 and (dis["status"] == "ok").sum() == 28
    assert set(dis["worker"][dis["status"] == "ok"]) == {"w0", "w1"}  # both did work
    failed = dis[dis["status"] == "failed"].set_index("trial")
    assert sorted(failed.index) == sorted(corrupt)
    for name in corrupt:  # each names its file and what is wrong with it
        assert failed.loc[name, "error"].startswith(str(failed.loc[name, "path"]) + ": ")
    a, b = _dataset(tmp_path / "serial"), _dataset(tmp_path / "dask")
    assert len(a) > 100_000
    pd.testing.assert_frame_equal(a, b)
    # partitions: the C3D's subject where it names one, else the folder
    subjects = a.groupby("trial")["subject"].first()
    assert subjects["S03__btk_shd01"] == "AbcdeFghijk"  # BTK's sample names its subject
    assert subjects["S03__pycgm_Movement_trial"] == "S03"  # pyCGM's does not
    assert len(set(a["trial"])) == 28
    cols = ["path", "status", "frames", "sha256", "trial", "subject", "robot"]
    pd.testing.assert_frame_equal(ser[cols], dis[cols])


def test_killing_a_worker_mid_batch_loses_no_trial(tmp_path, cluster):
    root, _ = _inputs(tmp_path, copies=4)
    out = tmp_path / "out"
    result = {}
    run = threading.Thread(target=lambda: result.update(df=batch.run(
        "retarget", [root], out, scheduler=cluster.address, progress=False,
        robot="icub")))
    run.start()
    deadline = time.time() + 120
    while len(dataset.read_rows(out)) < 3 and time.time() < deadline:
        time.sleep(0.05)
    assert cluster.workers[0].poll() is None
    at_kill = len(dataset.read_rows(out))
    cluster.kill_worker(0)  # mid-batch: trials are still running and waiting
    run.join(timeout=600)
    df = result["df"]
    assert at_kill < len(df) - 3
    ok = df[df["status"] == "ok"]
    assert len(ok) == 16, df[["trial", "status", "error"]]
    assert (df["status"] == "failed").sum() == 3  # the corrupt files, nothing else
    assert "w1" in set(ok["worker"])
    for row in ok.itertuples():  # every trial's part is complete and readable
        part = pd.read_parquet(out / row.output)
        assert len(part) == row.frames * 14 and np.isfinite(part["position"]).all()


def test_resume_redoes_only_the_unfinished_trials(tmp_path, monkeypatch):
    root, _ = _inputs(tmp_path, copies=1)
    out = tmp_path / "out"
    first = batch.run("ik", [root], out, workers=0, progress=False, robot="icub")
    # a batch killed before two trials finished: their rows and parts are not there
    gone = ["btk_shd01", "wave_figure8"]
    for t in gone:
        dataset.row_path(out, t).unlink()
        shutil.rmtree(next(out.glob(f"robot=icub/subject=*/trial={t}")))
    again = batch.run("ik", [root], out, workers=0, progress=False, robot="icub",
                      resume=True)
    f, a = first.set_index("trial"), again.set_index("trial")
    for t in a.index:
        if t in gone or f.loc[t, "status"] == "failed":
            assert a.loc[t, "seconds"] != f.loc[t, "seconds"]  # run again
        else:
            assert a.loc[t, "seconds"] == f.loc[t, "seconds"]  # kept as it was
    assert list(a.loc[gone, "status"]) == ["ok", "ok"]
    assert (a["status"] == "skipped").sum() == (f["status"] == "ok").sum() - 2
    # another version of mocaptk is another result too: nothing is skipped
    with monkeypatch.context() as mp:
        mp.setattr(batch, "code_version", lambda: "an upgrade")
        upgraded = batch.run("ik", [root], out, workers=0, progress=False, robot="icub",
                             resume=True)
    assert not (upgraded["status"] == "skipped").any()
    a = upgraded.set_index("trial")
    # other options are another result: nothing is skipped
    third = batch.run("ik", [root], out, workers=0, progress=False, robot="icub",
                      resume=True, arm="left")
    assert not (third.set_index("trial")["seconds"] == a["seconds"]).any()
    assert not (third["status"] == "skipped").any()


def test_the_command_line_batch_and_summary(tmp_path):
    root, _ = _inputs(tmp_path, copies=1)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "mocaptk", "batch", "retarget", str(root / "S00"),
                        str(root / "bad" / "*.c3d"), "-o", str(out), "--robot", "icub",
                        "--workers", "0", "--no-progress"], capture_output=True, text=True)
    assert r.returncode == 1, r.stderr  # two corrupt files failed
    assert "6 trials: 4 ok, 0 skipped, 2 failed" in r.stderr
    s = subprocess.run([sys.executable, "-m", "mocaptk", "summary", str(out)],
                       capture_output=True, text=True, check=True).stdout
    assert "6 trials, 4 ok, 2 failed" in s and "icub" in s


def test_resume_after_killing_a_batch_runs_only_the_rest(tmp_path):
    root, _ = _inputs(tmp_path, copies=2)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "mocaptk", "batch", "retarget", str(root), "-o", str(out),
           "--robot", "icub", "--workers", "0", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 120
    while len(dataset.read_rows(out)) < 4 and time.time() < deadline:
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # no manifest, a trial maybe half-written
    proc.wait()
    before = {r["trial"]: r for r in dataset.read_rows(out)}
    assert 4 <= len(before) < 11 and not (out / dataset.MANIFEST).exists()
    for part in out.rglob("part-0.parquet"):  # what the kill left is whole, or hidden
        assert len(pd.read_parquet(part)) > 0
    assert len(pd.read_parquet(out)) > 0  # temporaries (.name.part-PID-*) are not read
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert r.returncode == 1  # the corrupt files
    df = pd.read_parquet(out / dataset.MANIFEST).set_index("trial")
    assert len(df) == 11
    for t, row in before.items():
        want = "skipped" if row["status"] == "ok" else "failed"
        assert df.loc[t, "status"] == want, t
    redone = df[df["status"] != "skipped"]
    assert len(redone) == 11 - sum(r["status"] == "ok" for r in before.values())
    assert (df["status"] == "failed").sum() == 3


def test_fail_fast_stops_at_the_first_failure(tmp_path):
    root, _ = _inputs(tmp_path, copies=1)
    df = batch.run("ik", [root / "bad", root / "S00"], tmp_path / "out", workers=0,
                   progress=False, fail_fast=True, robot="icub")
    assert list(df["status"]) == ["failed"]

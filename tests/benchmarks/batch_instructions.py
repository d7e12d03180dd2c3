#!/usr/bin/env python3
"""`make bench-instructions`: the batch engine's per-trial overhead counted in machine
instructions (valgrind's callgrind), which the machine's neighbours do not change as
they change wall and CPU time. The same retarget trials (iCub; copies of real
recordings) run in a plain loop of the library and on a Dask LocalCluster of one worker,
each with 0 and with ``--trials`` trials after warming up (a trial of each recording,
so that every code path has loaded its compiled kernels); every process is counted
(``--trace-children``: the client with the scheduler, the worker, the resource tracker),
the worker dumped before the cluster stops it. Per trial = (count with N - count with 0)
/ N, so imports, start-up and the warm-up cancel.

Under valgrind a trial takes about 50 times as long, so the engine's periodic work (its
event loops' ticks, heartbeats) is counted about 50 times over: the overhead printed is
an upper bound. Takes 15-20 minutes (the first run also compiles the kernels for
valgrind's CPU, which numba caches apart from the real CPU's: 20 minutes more)."""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "c3d"
FILES = (DATA / "pycgm_Movement_trial.c3d", DATA / "btk_shd01.c3d",
         DATA / "ktk_tennis_serve.c3d", ROOT / "sample_data" / "wave_figure8.c3d")
THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def child(mode: str, n: int) -> None:
    """Run inside valgrind: the warm-up trials, then ``n`` trials, in a loop or on Dask."""
    for k in THREADS:
        os.environ.setdefault(k, "1")
    sys.path.insert(0, str(ROOT))
    warnings.simplefilter("ignore")
    from mocaptk import batch

    d = Path(tempfile.mkdtemp())
    try:
        for k in range(n):
            src = FILES[k % len(FILES)]
            sub = d / "in" / f"S{k:03d}"
            sub.mkdir(parents=True)
            shutil.copy(src, sub / src.name)
        for k, src in enumerate(FILES):  # a warm-up trial of each recording: every code
            (d / "warm" / f"W{k}").mkdir(parents=True)  # path's kernels loaded before
            shutil.copy(src, d / "warm" / f"W{k}" / src.name)
        client = cluster = None
        if mode == "dask":
            client, cluster = batch.local_cluster(1)
        kw = {"progress": False, "robot": "icub", "workers": 1 if client else 0,
              "client": client}
        batch.run("retarget", [d / "warm"], d / "out-warm", **kw)
        if n:
            df = batch.run("retarget", [d / "in"], d / "out", **kw)
            if (df["status"] != "ok").any():
                raise SystemExit(f"{(df['status'] != 'ok').sum()} trials failed")
        if client is not None:
            for pid in client.run(os.getpid).values():  # its counts, before it is stopped
                subprocess.run(["callgrind_control", "-d", str(pid)], check=False,
                               capture_output=True)
            client.close()
            cluster.close()
    finally:
        shutil.rmtree(d, ignore_errors=True)


def count(mode: str, n: int, out: Path) -> int:
    """Instructions of one run under callgrind, summed over its processes and dumps."""
    folder = out / f"{mode}-{n}"
    folder.mkdir(parents=True)
    env = dict(os.environ, PYTHONPATH=str(ROOT),
               DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT="600s",
               DASK_DISTRIBUTED__DEPLOY__LOST_WORKER_TIMEOUT="600s")
    cmd = ["valgrind", "--tool=callgrind", "--trace-children=yes",
           f"--callgrind-out-file={folder}/cg.%p", sys.executable, __file__, "--child",
           mode, str(n)]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
    total = 0
    for f in folder.glob("cg.*"):
        with open(f, errors="replace") as fh:
            for line in fh:
                m = re.match(r"(summary|totals):\s+(\d+)", line)
                if m:
                    total += int(m.group(2))
                    break
    return total


def main(argv=()) -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--trials", type=int, default=4)
    p.add_argument("--child", nargs=2, metavar=("MODE", "N"))
    a = p.parse_args(argv)
    if a.child:
        child(a.child[0], int(a.child[1]))
        return
    if shutil.which("valgrind") is None:
        raise SystemExit("valgrind is not installed (apt-get install valgrind)")
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        t0 = time.perf_counter()
        count("loop", 0, out / "warm-up")  # compiles the kernels for valgrind's CPU, once
        runs = {(m, n): count(m, n, out) for m in ("loop", "dask") for n in (0, a.trials)}
        per = {m: (runs[(m, a.trials)] - runs[(m, 0)]) / a.trials for m in ("loop", "dask")}
        print(f"mocaptk batch retarget, iCub, {a.trials} trials after warming up, counted by "
              f"callgrind ({time.perf_counter() - t0:.0f} s)")
        for m, label in (("loop", "loop (in-process)"), ("dask", "Dask, 1 worker")):
            print(f"  {label:18s} {per[m] / 1e9:7.3f} G instructions a trial "
                  f"(runs: {runs[(m, 0)] / 1e9:.2f} G with 0, {runs[(m, a.trials)] / 1e9:.2f} G "
                  f"with {a.trials})")
        print(f"  the engine's overhead a trial: {100 * (per['dask'] / per['loop'] - 1):+.2f} % "
              "(goal under 5 %; an upper bound: its periodic work is counted ~50x over)")


if __name__ == "__main__":
    main(sys.argv[1:])

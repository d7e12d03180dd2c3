#!/usr/bin/env python3
"""`make bench`: mocaptk batch's scaling. 200 retarget trials (copies of real recordings
and the sample) run in a plain loop of the library (in this process), then on a Dask
LocalCluster of 1 and of 2 workers: trials per minute, the speed-up, and the engine's
per-trial overhead against the loop (single-threaded, as each worker is). A new cluster
first runs a trial of each recording on every worker (each code path loads its compiled
kernels then, once), timed apart as the cluster's start. Best of three interleaved runs
each; then this machine's own ceiling (the same trials in 1 and 2 plain processes). The
overhead also in CPU time (this process, the workers and their nannies), which the
machine's neighbours do not shift as they shift wall time. ``--trials N`` for another
count. `make bench-instructions` counts the overhead in instructions."""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
# the loop single-threaded like each worker (one process per core), set before numpy
# loads its BLAS: the comparison is of the engine, not of BLAS threads
for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_k, "1")

from mocaptk import batch  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
REPEAT = 3
FILES = (DATA / "pycgm_Movement_trial.c3d", DATA / "btk_shd01.c3d",
         DATA / "ktk_tennis_serve.c3d", ROOT / "sample_data" / "wave_figure8.c3d")


def _half(args) -> float:
    """One process of the ceiling: the library's loop over its share of the trials."""
    inputs, out = args
    import warnings as w

    w.simplefilter("ignore")
    from mocaptk import batch as b

    t0 = time.perf_counter()
    b.run("retarget", inputs, out, progress=False, robot="icub", workers=0)
    return time.perf_counter() - t0


def _warm(folders, out) -> None:
    """On a worker (``client.run``): a trial of each warm-up folder, into ``out``."""
    import warnings as w

    w.simplefilter("ignore")
    from mocaptk import batch as b

    b.run("retarget", folders, Path(out) / os.urandom(4).hex(), progress=False,
          robot="icub", workers=0)


def ceiling(folders, out: Path, processes: int) -> float:
    """Wall time of the trials split over ``processes`` plain processes (no Dask, spawned
    like Dask's workers, single-threaded): what this machine itself gives."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    parts = [(folders[k::processes], out / f"part{k}") for k in range(processes)]
    with ProcessPoolExecutor(processes, mp_context=mp.get_context("spawn")) as pool:
        list(pool.map(_half, [(folders[:len(FILES)], out / f"warm{k}")  # imports, kernels
                              for k in range(processes)]))
        t0 = time.perf_counter()
        list(pool.map(_half, parts))
        return time.perf_counter() - t0


def cpu(client) -> float:
    """CPU seconds used so far by this process (the loop, or the client with the
    LocalCluster's scheduler) and, with a ``client``, by every worker and its nanny."""
    total = time.process_time()
    if client is not None:
        total += sum(client.run(time.process_time).values())
        total += sum(client.run(time.process_time, nanny=True).values())
    return total


def main(argv=()) -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--trials", type=int, default=200)
    p.add_argument("--repeat", type=int, default=REPEAT)
    a = p.parse_args(argv)
    warnings.simplefilter("ignore")
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        for k in range(a.trials):
            src = FILES[k % len(FILES)]
            sub = d / "in" / f"S{k // len(FILES):03d}"
            sub.mkdir(parents=True, exist_ok=True)
            shutil.copy(src, sub / src.name)
        for k, src in enumerate(FILES):  # the warm-up: a trial of each recording
            (d / "warm" / f"W{k}").mkdir(parents=True)
            shutil.copy(src, d / "warm" / f"W{k}" / src.name)
        print(f"mocaptk batch retarget, {a.trials} trials (copies of {len(FILES)} recordings), "
              "iCub")
        # best of REPEAT runs each, interleaved (loop, 1 worker, 2 workers, loop, ...): the
        # machine's neighbours shift a single run by 10 % either way
        runs, starts, info, cpus = {}, {}, {}, {}
        for rep in range(a.repeat):
            for workers in (0, 1, 2):
                out = d / "out" / f"{workers}-{rep}"
                client = cluster = None
                if workers:
                    # a new cluster, then on every worker a trial of each recording:
                    # each code path loads its compiled kernels from the cache with its
                    # first trial (2-3 s, once per worker, as the loop's process did
                    # before its best run)
                    t0 = time.perf_counter()
                    client, cluster = batch.local_cluster(workers)
                    client.run(_warm, [str(p) for p in sorted((d / "warm").iterdir())],
                               str(d / "out" / f"warm{workers}-{rep}"))
                    start = time.perf_counter() - t0
                    starts[workers] = min(starts.get(workers, start), start)
                c0 = cpu(client)
                t0 = time.perf_counter()
                df = batch.run("retarget", [d / "in"], out, progress=False, robot="icub",
                               workers=workers, client=client)
                wall = time.perf_counter() - t0
                used = cpu(client) - c0
                if client is not None:
                    client.close()
                    cluster.close()
                cpus[workers] = min(cpus.get(workers, used), used)
                if wall < runs.get(workers, float("inf")):
                    runs[workers] = wall
                    info[workers] = (int((df["status"] == "ok").sum()), df["seconds"].sum())
        # the machine's own ceiling: the same trials in 1 and 2 plain processes
        folders = sorted(p for p in (d / "in").iterdir())
        plain = {n: min(ceiling(folders, d / "out" / f"plain{n}-{r}", n) for r in range(a.repeat))
                 for n in (1, 2)}
        for workers, label in ((0, "loop (in-process)"), (1, "Dask, 1 worker"),
                               (2, "Dask, 2 workers")):
            ok, own = info[workers]
            start = (f", cluster start and each worker's first trial {starts[workers]:.1f} s"
                     if workers else "")
            print(f"  {label:20s} {runs[workers]:7.1f} s  "
                  f"{60 * a.trials / runs[workers]:7.1f} trials/min  (best of {a.repeat}; {ok} ok; "
                  f"the trials' own time {own:.1f} s{start})")
        print(f"  speed-up 2 workers / 1 worker: {runs[1] / runs[2]:.2f}x (goal 1.8x); the "
              f"engine's overhead per trial against the loop: "
              f"{1e3 * (runs[1] - runs[0]) / a.trials:+.1f} ms = "
              f"{100 * (runs[1] / runs[0] - 1):+.1f} % (goal under 5 %), plus starting the "
              f"cluster and loading the kernels once per worker ({starts[1]:.1f} s)")
        print(f"  CPU time (unlike wall time, blind to what the machine's neighbours take): the "
              f"loop {cpus[0]:.1f} s; the engine with 1 worker {cpus[1]:.1f} s (this process "
              f"with the scheduler, the worker and its nanny): {100 * (cpus[1] / cpus[0] - 1):+.1f}"
              f" % (goal under 5 %); with 2 workers {cpus[2]:.1f} s")
        print(f"  the machine itself: the same trials in 1 and 2 plain processes (no Dask) "
              f"take {plain[1]:.1f} s and {plain[2]:.1f} s: a speed-up of "
              f"{plain[1] / plain[2]:.2f}x; Dask's {runs[1] / runs[2]:.2f}x is "
              f"{100 * (runs[1] / runs[2]) / (plain[1] / plain[2]):.0f} % of it")


if __name__ == "__main__":
    main(sys.argv[1:])

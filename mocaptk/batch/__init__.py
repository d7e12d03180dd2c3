"""A whole database of trials in one call, on all local cores or on a Dask cluster, into
one Parquet dataset (:mod:`.dataset`).

>>> from mocaptk import batch                                          # doctest: +SKIP
>>> manifest = batch.run("retarget", ["cmu/"], "out/", robot="icub")   # doctest: +SKIP

The engine is Dask distributed: by default a ``LocalCluster`` with one single-threaded
worker process per core; ``client=`` (or ``scheduler="tcp://host:8786"``) an existing
cluster, the same code. Each worker reads its inputs itself and writes its trial's part
and manifest row (:func:`.trial.run_trial`), so nothing big goes through the scheduler. A
worker that dies mid-trial has its trial retried elsewhere (Dask reschedules the tasks
of a lost worker, ``retries`` more on failure); a trial whose input is bad is a
``failed`` row and the batch goes on (``fail_fast`` to stop).
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import json
import os
import sys
import uuid
from pathlib import Path

from ..errors import MocaptkError
from . import dataset
from .inputs import expand, sha256, trial_names
from .trial import COMMANDS, run_trial

RETRIES = 2           # a task that raised (a lost worker's own, a bug) runs again
THREAD_LIMITS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                 "NUMBA_NUM_THREADS")
#: options that do not change a trial's result (left out of the resume key)
IGNORED = {"input", "output", "force", "rrd", "spawn", "report"}


def command_args(command: str, argv=(), **options) -> argparse.Namespace:
    """The command's parsed options: ``argv`` as its command line gives them (after the
    input and output), then ``options`` by their Python names (``robot="pepper"``)."""
    if command not in COMMANDS:
        raise MocaptkError(f"batch runs one of {', '.join(COMMANDS)}, not {command!r}")
    from ..cli import clean, convert, ik, retarget
    from ..cli.options import add_reader_options

    mod = {"convert": convert, "clean": clean, "ik": ik, "retarget": retarget}[command]
    p = argparse.ArgumentParser(prog=f"mocaptk batch {command}", add_help=False)
    mod.add_arguments(p)
    add_reader_options(p)
    head = ["IN", "OUT.parquet"] if command in ("convert", "clean") else ["IN", "-o",
                                                                            "OUT.parquet"]
    args = p.parse_args(head + list(argv))
    for k, v in options.items():
        if not hasattr(args, k):
            raise MocaptkError(f"{command} has no option {k!r}")
        setattr(args, k, v)
    return args


def options_key(command: str, args: argparse.Namespace) -> str:
    """A hash of the command and every option that changes a trial's result (and of the
    configuration files' contents, and of the code that computes it: a ``--resume`` after
    an upgrade redoes the trials rather than mixing two versions' results)."""
    d = {k: v for k, v in sorted(vars(args).items()) if k not in IGNORED}
    for f in d.get("config") or []:
        d[f"config:{f}"] = Path(f).read_text() if Path(f).exists() else ""
    d["code"] = code_version()
    return hashlib.sha256(json.dumps([command, d], default=str).encode()).hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """A hash of mocaptk's sources and its ``formats/`` and ``robots/`` definitions."""
    from ..resources import data_dir

    h = hashlib.sha256()
    root = Path(__file__).resolve().parents[1]
    files = sorted(root.rglob("*.py"))
    for name in ("formats", "robots"):
        try:
            files += sorted(p for p in data_dir(name).rglob("*") if p.is_file())
        except MocaptkError:
            pass
    for p in files:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


# Dask's defaults that cost a CPU-bound trial time (measured: a retarget took 102 ms in a
# default worker against 78 ms in-process, 78 ms with these): the statistical profiler
# samples the worker's threads every 10 ms, and MALLOC_TRIM_THRESHOLD_ turns off glibc's
# dynamic mmap threshold, so every array over 128 kB is mapped and unmapped afresh
WORKER_CONFIG = {"distributed.worker.profile.enabled": False,
                 "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                 # the event loop's housekeeping wakes the worker's process every 20 ms (the
                 # tick) and 100-500 ms (the monitors), each time taking the GIL from the
                 # trial's thread: seconds are enough for trials of seconds
                 "distributed.admin.tick.interval": "2s", "distributed.admin.tick.limit": "60s",
                 "distributed.admin.system-monitor.interval": "10s",
                 "distributed.admin.system-monitor.gil.enabled": False,
                 "distributed.worker.memory.monitor-interval": "1s"}


def local_cluster(workers: int | None = None):
    """(client, cluster): a Dask LocalCluster of ``workers`` single-threaded processes
    (default: one per core) with :data:`WORKER_CONFIG`, what :func:`run` starts when
    given no client or scheduler."""
    import dask
    from distributed import Client, LocalCluster

    for k in THREAD_LIMITS:  # one thread per worker process, inherited by the workers
        os.environ.setdefault(k, "1")
    n = workers or os.cpu_count() or 1
    with dask.config.set(WORKER_CONFIG):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run(command: str, inputs, out_dir, *, client=None, scheduler: str | None = None,
        workers: int | None = None, resume: bool = False, fail_fast: bool = False,
        progress: bool = True, argv=(), **options):
    """Run ``command`` on every input into the dataset ``out_dir``; returns the manifest
    (a DataFrame, also written as ``out_dir/_manifest.parquet``).

    Args:
        inputs: Files, folders (searched recursively) or globs.
        client: A ``distributed.Client`` to use; else ``scheduler`` (an address), else a
            ``LocalCluster`` of ``workers`` processes (default: one per core).
            ``workers=0``: in this process, one trial after another (no Dask).
        resume: Skip the inputs whose SHA-256 and options match an ``ok`` row.
        fail_fast: Stop at the first failed trial.
        argv, options: The command's options (see :func:`command_args`).
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise MocaptkError("the batch output must be a folder", path=out)
    out.mkdir(parents=True, exist_ok=True)
    args = command_args(command, argv, **options)
    key = options_key(command, args)
    paths = expand(inputs)
    if not paths:
        raise MocaptkError("no input files")
    names = trial_names(paths)
    done = {}
    if resume:
        for r in dataset.read_rows(out):
            if r.get("status") == "ok" and r.get("options") == key:
                done[r["path"]] = r
    todo, skipped = [], []
    for p, name in zip(paths, names):
        prev = done.get(str(p))
        if prev is not None and prev.get("sha256") == sha256(p):
            skipped.append({**prev, "status": "skipped"})  # its row file stays ok
        else:
            todo.append((p, name))
    bar = _Progress(len(paths), progress, initial=len(skipped))
    rows = list(skipped)
    try:
        if workers == 0 and client is None and scheduler is None:
            for p, name in todo:
                rows.append(run_trial(command, str(p), name, str(out), args, key))
                if bar.tick(rows[-1]) and fail_fast:
                    break
        else:
            rows += _distributed(command, todo, out, args, key, client, scheduler, workers,
                                 fail_fast, bar)
    finally:
        bar.close()
        merged = {r["trial"]: r for r in dataset.read_rows(out)}
        merged.update({r["trial"]: r for r in rows})
        wanted = set(names)
        df = dataset.write_manifest(out, [r for t, r in merged.items() if t in wanted])
    return df


def preload() -> None:
    """What every trial imports, loaded once on a worker before its first trial (runs on
    each worker through ``client.run``)."""
    from .. import io, pipeline, rebuild  # noqa: F401
    from ..cli import clean, ik, retarget  # noqa: F401


def _distributed(command, todo, out, args, key, client, scheduler, workers, fail_fast,
                 bar) -> list[dict]:
    from distributed import Client, as_completed

    own = None
    if client is None:
        if scheduler:
            client = Client(scheduler)
            own = (client, None)
        else:
            client, cluster = local_cluster(workers)
            own = (client, cluster)
    rows = []
    run_id = uuid.uuid4().hex[:8]  # keys unique to this run, on a shared scheduler too
    try:
        client.run(preload)
        futures = {client.submit(run_trial, command, str(p), name, str(out), args, key,
                                 key=f"mocaptk-{run_id}-{name}", pure=False,
                                 retries=RETRIES):
                   (p, name) for p, name in todo}
        for fut in as_completed(list(futures)):
            p, name = futures[fut]
            try:
                row = fut.result()
            except Exception as exc:  # lost workers past the retries: the trial failed
                row = {"path": str(p), "trial": name, "options": key, "status": "failed",
                       "error": f"{type(exc).__name__}: {str(exc).splitlines()[0]}"
                       if str(exc) else type(exc).__name__}
                dataset.write_row(out, row)
            rows.append(row)
            if bar.tick(row) and fail_fast:
                for f in futures:
                    f.cancel()
                break
    finally:
        if own is not None:
            own[0].close()
            if own[1] is not None:
                own[1].close()
    return rows


class _Progress:
    """The bar (tqdm, when ``on``): trials done, the failures so far, rate and ETA."""

    def __init__(self, total: int, on: bool, initial: int = 0):
        self.failed = 0
        self.bar = None
        if on:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, unit="trial", file=sys.stderr,
                            dynamic_ncols=True, smoothing=0.1)

    def tick(self, row: dict) -> bool:
        """Count ``row``; whether it failed."""
        failed = row["status"] == "failed"
        self.failed += failed
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(failed=self.failed, refresh=False)
        return failed

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


__all__ = ["COMMANDS", "command_args", "local_cluster", "run"]

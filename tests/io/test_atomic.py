"""No debris: a write killed with SIGKILL leaves its temporary behind (nothing can run
then), and the next write to the same output removes it (issue 20)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

from conftest import ROOT

from mocaptk.io.atomic import atomic_path


def parts(folder, stem):
    return sorted(p.name for p in folder.glob(f".{stem}.part-*"))


def test_a_temporary_left_by_a_killed_write_is_removed_by_the_next_write(tmp_path):
    out = tmp_path / "trial.parquet"
    child = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time\n"
         "from mocaptk.io.atomic import atomic_path\n"
         f"with atomic_path({str(out)!r}) as tmp:\n"
         "    tmp.write_bytes(b'x' * 1000)\n"
         "    print('ready', flush=True)\n"
         "    time.sleep(60)\n"],
        stdout=subprocess.PIPE, text=True, cwd=ROOT)
    assert child.stdout.readline().strip() == "ready"
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    assert len(parts(tmp_path, "trial")) == 1 and not out.exists()
    # another writer that is still running keeps its temporary
    live = tmp_path / f".trial.part-{os.getpid()}-keep.parquet"
    live.write_bytes(b"y")
    with atomic_path(out) as tmp:
        tmp.write_bytes(b"done")
    assert out.read_bytes() == b"done"
    assert parts(tmp_path, "trial") == [live.name]
    # an old temporary from before process ids were in the names goes after an hour
    old = tmp_path / ".trial.part-abc123.parquet"
    old.write_bytes(b"z")
    os.utime(old, (time.time() - 7200, time.time() - 7200))
    with atomic_path(out) as tmp:
        tmp.write_bytes(b"again")
    assert parts(tmp_path, "trial") == [live.name]


def test_outputs_keep_the_users_umask(tmp_path):
    old = os.umask(0o027)
    try:
        out = tmp_path / "x.json"
        with atomic_path(out) as tmp:
            tmp.write_text("{}")
        assert out.stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(old)

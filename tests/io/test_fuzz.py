"""The readers' contract under hostile input (issue 20): a few hundred mutants of real
files in every format (tests/fuzz/mutate.py), each read by a worker process under a
memory limit and a timeout (tests/fuzz/run.py). Every read returns data whose invariants
hold (finite or NaN) or raises mocaptk's error naming the file: no traceback, no hang, no
memory bomb, no infinite value. `make fuzz N=20000` runs the long version."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "fuzz"))

import run as fuzz  # noqa: E402


def test_mutants_of_every_format_are_read_or_refused_with_the_file_named():
    res = fuzz.run(300, seed=20)
    counts = res["counts"]
    assert len(counts) >= 7  # every format took part
    assert sum(c["ok"] for c in counts.values()) > 50  # mostly-intact files still read
    assert sum(c["error"] for c in counts.values()) > 50
    assert not res["findings"], fuzz.table(counts) + "\n" + "\n".join(
        f"{f[0]} {f[1]} {f[2]}: {f[3]} {f[4]}" for f in res["findings"][:20])

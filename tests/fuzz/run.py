#!/usr/bin/env python3
"""`make fuzz N=...`: mutants of real files in every input format, each read by a worker
process under a 3 GB memory limit and a 10 s timeout; prints the outcomes by format.

The contract (SPEC/STYLE): a read returns data whose invariants hold (finite or NaN,
shapes, rate), or raises mocaptk's error naming the file. Anything else is a finding:
``crash`` (a traceback), ``hang``, ``bomb`` (memory), ``inf`` (infinite values as data),
``noname`` (mocaptk's error without the file), ``bad`` (an invariant broken).
"""

from __future__ import annotations

import argparse
import collections
import json
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mutate  # noqa: E402

TIMEOUT = 10.0
FINDINGS = ("crash", "hang", "bomb", "inf", "noname", "bad")


class Worker:
    """The reading worker, restarted when it dies or hangs."""

    def __init__(self):
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen([sys.executable, str(Path(__file__).with_name("worker.py"))],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.DEVNULL, text=True, bufsize=1,
                                     cwd=str(ROOT))

    def read(self, path: Path) -> dict:
        if self.proc is None or self.proc.poll() is not None:
            self.start()
        self.proc.stdin.write(f"{path}\n")
        self.proc.stdin.flush()
        import selectors

        sel = selectors.DefaultSelector()
        sel.register(self.proc.stdout, selectors.EVENT_READ)
        ready = sel.select(TIMEOUT)
        sel.close()
        if not ready:
            self.stop()
            return {"outcome": "hang", "detail": f"no answer in {TIMEOUT:g} s"}
        line = self.proc.stdout.readline()
        if not line:  # the worker died: killed by the memory limit, or a hard crash
            code = self.proc.wait()
            self.proc = None
            return {"outcome": "bomb" if code in (-9, -6) else "crash",
                    "detail": f"worker died with status {code}"}
        return json.loads(line)

    def stop(self):
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None


def run(n: int, seed: int = 0, *, verbose: bool = False) -> dict:
    """Outcome counts ``{format: Counter}`` over ``n`` mutants, and the findings."""
    rng = np.random.default_rng(seed)
    counts: dict = collections.defaultdict(collections.Counter)
    findings = []
    worker = Worker()
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            seeds = mutate.seeds(d)
        try:
            for i in range(n):
                name, fmt, data, how = mutate.mutant(seeds, rng, d)
                path = d / f"m{i:05d}{mutate.SUFFIX[fmt]}"
                path.write_bytes(data)
                out = worker.read(path)
                counts[fmt][out["outcome"]] += 1
                if out["outcome"] in FINDINGS:
                    findings.append((fmt, name, how, out["outcome"], out["detail"]))
                    if verbose:
                        print(f"  {fmt:9s} {name:28s} {how:24s} {out['outcome']:7s} "
                              f"{out['detail'][:110]}", flush=True)
                path.unlink()
        finally:
            worker.stop()
    return {"counts": counts, "findings": findings}


def table(counts: dict) -> str:
    cols = ["ok", "error", *FINDINGS]
    lines = [f"{'format':10s} " + " ".join(f"{c:>7s}" for c in cols)]
    for fmt in sorted(counts):
        lines.append(f"{fmt:10s} " + " ".join(f"{counts[fmt][c]:7d}" for c in cols))
    total = collections.Counter()
    for c in counts.values():
        total.update(c)
    lines.append(f"{'all':10s} " + " ".join(f"{total[c]:7d}" for c in cols))
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=2000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("-v", "--verbose", action="store_true", help="print every finding")
    args = p.parse_args()
    res = run(args.n, args.seed, verbose=args.verbose)
    print(table(res["counts"]))
    kinds = collections.Counter((f[3], f[4].split(":")[0][:60]) for f in res["findings"])
    for (kind, what), k in kinds.most_common(40):
        print(f"  {k:5d} {kind:7s} {what}")
    sys.exit(1 if res["findings"] else 0)


if __name__ == "__main__":
    main()

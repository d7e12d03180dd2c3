"""A reading worker for the fuzz harness: one input path per line on standard input,
one JSON verdict per line on standard output. Runs under a memory limit, so that a
memory bomb is a MemoryError here, not a machine brought to its knees.

Verdicts: ``ok`` (markers or a trajectory whose invariants hold), ``error`` (mocaptk's
error, naming the file), ``noname`` (mocaptk's error without the file), ``inf`` (an
infinite value returned as data), ``bad`` (an invariant broken), ``bomb`` (MemoryError),
``crash`` (any other exception: a traceback for the user).
"""

from __future__ import annotations

import json
import resource
import sys
import traceback
import warnings
from pathlib import Path

MEMORY = 3 * 1024 ** 3


def verdict(path: Path) -> dict:
    import numpy as np

    from mocaptk.errors import MocaptkError
    from mocaptk.io import read
    from mocaptk.markers import Markers

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = read(path)
    except MocaptkError as exc:
        text = str(exc)
        named = path.name in text or str(path) in text
        return {"outcome": "error" if named else "noname", "detail": text[:200]}
    except MemoryError:
        return {"outcome": "bomb", "detail": "MemoryError"}
    except BaseException as exc:  # noqa: BLE001 - the point is to see every escape
        tb = traceback.extract_tb(exc.__traceback__)
        where = next((f"{Path(f.filename).name}:{f.lineno}" for f in reversed(tb)
                      if "mocaptk" in f.filename), "?")
        return {"outcome": "crash", "detail": f"{type(exc).__name__} at {where}: {exc}"[:200]}
    arr = data.positions
    if np.isinf(arr).any():
        return {"outcome": "inf", "detail": f"{int(np.isinf(arr).sum())} infinite values"}
    if isinstance(data, Markers):
        ok = (arr.ndim == 3 and arr.shape[1] == len(data.labels) and arr.shape[2] == 3
              and np.isfinite(data.rate) and data.rate > 0)
    else:
        ok = arr.ndim == 2 and arr.shape[1] == len(data.joint_names)
    return {"outcome": "ok" if ok else "bad", "detail": str(arr.shape)}


def main() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    for line in sys.stdin:
        path = Path(line.strip())
        try:
            out = verdict(path)
        except MemoryError:
            out = {"outcome": "bomb", "detail": "MemoryError"}
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()

"""``mocaptk stream --robot R``: JSON lines of frames in, JSON lines of commands out.

Input, one object per line: ``{"t": seconds, "markers": {"LSHO": [x, y, z] or null,
...}}`` (metres, or ``--units mm``). Output, one line per command, flushed:
``{"t": seconds, "q": {joint: rad}, "qd": {joint: rad/s}}``. A malformed line is reported
on standard error with its number and skipped. ``--replay FILE`` feeds a recording at its
own rate (``--fast``: as fast as possible) instead of standard input.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from ..errors import MocaptkError

HELP = "real time: frames as JSON lines in, safe robot commands as JSON lines out"
READS = False  # reads standard input or --replay, with its own options

_SCALE = {"m": 1.0, "cm": 0.01, "mm": 0.001}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", default="icub", metavar="icub|PATH",
                   help="a robot with arms in its retarget map (default icub)")
    p.add_argument("--arm", default="both", choices=("left", "right", "both"))
    p.add_argument("--labels", help="marker labels, comma-separated, in a fixed order "
                                    "(default: the first frame's keys)")
    p.add_argument("--rate", type=float, default=100.0, help="input frame rate, Hz")
    p.add_argument("--rate-out", type=float, help="command rate, Hz (default: the input's)")
    p.add_argument("--units", default="m", choices=tuple(_SCALE), help="marker units")
    p.add_argument("--replay", metavar="FILE", help="feed this recording instead of stdin")
    p.add_argument("--fast", action="store_true", help="with --replay: no waiting")


def _command(names, c) -> str:
    return json.dumps({"t": round(float(c["t"]), 6),
                       "q": {n: round(float(v), 7) for n, v in zip(names, c["q"])},
                       "qd": {n: round(float(v), 7) for n, v in zip(names, c["qd"])}})


def run(args: argparse.Namespace) -> int:
    from ..realtime import RealtimeRetargeter

    out = sys.stdout
    if args.replay:
        from ..io import read_markers

        m = read_markers(args.replay)
        rt = RealtimeRetargeter(args.robot, m.labels, m.rate, arm=args.arm,
                                rate_out=args.rate_out)
        start = time.perf_counter()
        n = 0
        for i in range(m.n_frames):
            if not args.fast:
                wait = (m.time[i] - m.time[0]) - (time.perf_counter() - start)
                if wait > 0:
                    time.sleep(wait)
            for c in rt.step(float(m.time[i]), m.positions[i]):
                out.write(_command(rt.names, c) + "\n")
                n += 1
            out.flush()
        elapsed = time.perf_counter() - start
        print(f"stream: {m.n_frames} frames in {elapsed:.2f} s "
              f"({m.n_frames / max(elapsed, 1e-9):.0f} frames/s), {n} commands",
              file=sys.stderr)
        return 0
    scale = _SCALE[args.units]
    labels = args.labels.split(",") if args.labels else None
    rt = None
    for lineno, line in enumerate(sys.stdin, start=1):
        line = line.strip()
        if not line:
            continue
        try:
            obj = json.loads(line)
            t = float(obj["t"])
            markers = obj["markers"]
            if not isinstance(markers, dict):
                raise TypeError("'markers' must be an object of label: [x, y, z] or null")
            if rt is None:
                labels = labels or list(markers)
                rt = RealtimeRetargeter(args.robot, labels, args.rate, arm=args.arm,
                                        rate_out=args.rate_out)
            frame = np.full((len(labels), 3), np.nan)
            for i, name in enumerate(labels):
                v = markers.get(name)
                if v is not None:
                    xyz = np.asarray(v, dtype=float)
                    if xyz.shape != (3,):
                        raise ValueError(f"marker {name!r} must be [x, y, z] or null")
                    frame[i] = xyz * scale
        except MocaptkError:
            raise
        except (ValueError, KeyError, TypeError) as exc:
            print(f"mocaptk: warning: stdin line {lineno}: {exc}; skipped", file=sys.stderr)
            continue
        for c in rt.step(t, frame):
            out.write(_command(rt.names, c) + "\n")
        out.flush()
    return 0

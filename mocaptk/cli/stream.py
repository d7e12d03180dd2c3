"""``mocaptk stream --robot R``: JSON lines of frames in, JSON lines of commands out.

Input, one object per line: ``{"t": seconds, "markers": {"LSHO": [x, y, z] or null,
...}}`` (metres, or ``--units mm``), or with ``--source landmarks`` (Pepper)
``{"t": seconds, "landmarks": [[x, y, z, visibility] x 33]}`` (MediaPipe world
landmarks, or image landmarks with ``--space image --image-size W H``; an empty list or
null: no detection). Output, one line per command, flushed:
``{"t": seconds, "q": {joint: rad}, "qd": {joint: rad/s}}``. A malformed line is reported
on standard error with its number and skipped. ``--replay FILE`` feeds a recording at its
own rate (``--fast``: as fast as possible) instead of standard input. ``--rrd FILE`` logs
the commands to Rerun as the stream runs; Ctrl-C ends the stream and completes it.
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
    p.add_argument("--robot", default="icub", metavar="icub|pepper|nao|PATH",
                   help="a robot with arms in its retarget map, pepper or nao (default icub)")
    p.add_argument("--source", default="markers", choices=("markers", "landmarks"),
                   help="input lines carry markers (default) or 33 MediaPipe landmarks")
    p.add_argument("--arm", choices=("left", "right", "both"),
                   help="iCub / URDF arms (default both, or the configuration's)")
    p.add_argument("--base", metavar="LINK", help="URDF arm: the link the arm hangs from")
    p.add_argument("--tip", metavar="LINK", help="URDF arm: the hand link")
    p.add_argument("--config", action="append", default=[], metavar="TOML",
                   help="a retarget configuration (mocaptk config init): its parameters in "
                        "their causal form; several merge in order")
    p.add_argument("--labels", help="marker labels, comma-separated, in a fixed order "
                                    "(default: the first frame's keys)")
    p.add_argument("--rate", type=float, default=100.0, help="input frame rate, Hz")
    p.add_argument("--rate-out", type=float, help="command rate, Hz (default: the input's)")
    p.add_argument("--units", default="m", choices=tuple(_SCALE), help="marker units")
    p.add_argument("--space", choices=("world", "image", "pixels"),
                   help="landmarks: MediaPipe world (metres, the default), image "
                        "(normalised; needs --image-size) or pixels; with --replay, the "
                        "recording's own unless given")
    p.add_argument("--image-size", type=int, nargs=2, metavar=("W", "H"),
                   help="the video's size in pixels, for normalised image landmarks")
    p.add_argument("--replay", metavar="FILE", help="feed this recording instead of stdin")
    p.add_argument("--fast", action="store_true", help="with --replay: no waiting")
    p.add_argument("--rrd", metavar="FILE", help="also log the commands (and the robot "
                                                 "moving) to a Rerun recording as it runs")
    p.add_argument("--force", action="store_true", help="overwrite an existing --rrd")


def _command(names, c) -> str:
    return json.dumps({"t": round(float(c["t"]), 6),
                       "q": {n: round(float(v), 7) for n, v in zip(names, c["q"])},
                       "qd": {n: round(float(v), 7) for n, v in zip(names, c["qd"])}})


def _frame(obj: dict, labels, source: str) -> np.ndarray:
    """One input line's positions, (M, 3), NaN where missing; ValueError when malformed."""
    frame = np.full((len(labels or ()), 3), np.nan)
    if source == "landmarks":
        lms = obj.get("landmarks")
        if lms:
            arr = np.asarray(lms, dtype=float)
            if arr.ndim != 2 or arr.shape[0] != 33 or arr.shape[1] < 3:
                raise ValueError("'landmarks' must be 33 [x, y, z, visibility] lists")
            frame = arr[:, :3].copy()
        return frame
    markers = obj["markers"]
    if not isinstance(markers, dict) or labels is None:
        raise TypeError("'markers' must be an object of label: [x, y, z] or null")
    for i, name in enumerate(labels):
        v = markers.get(name)
        if v is not None:
            xyz = np.asarray(v, dtype=float)
            if xyz.shape != (3,):
                raise ValueError(f"marker {name!r} must be [x, y, z] or null")
            frame[i] = xyz
    return frame


def _retargeter(args, labels, rate, **options):
    """The real-time retargeter the options ask for (``--config``: from a retarget
    configuration; else the real-time defaults)."""
    from ..realtime import RealtimeRetargeter

    common = {"rate_out": args.rate_out, "image_size": args.image_size, **options}
    if args.config:
        from ..pipeline import load_config

        cfg = load_config(args.config, preserve="timing")  # real time keeps the clock
        for key in ("arm", "base", "tip"):
            if getattr(args, key):
                cfg["ik"][key] = getattr(args, key)
        return RealtimeRetargeter.from_config(args.robot, labels, rate, cfg, **common)
    return RealtimeRetargeter(args.robot, labels, rate, arm=args.arm or "both", base=args.base,
                              tip=args.tip, **common)


def run(args: argparse.Namespace) -> int:
    if args.rrd:
        from ..io.atomic import check_output

        check_output(args.rrd, inputs=[args.replay], force=args.force)
    out = _Output(args.rrd)
    try:
        if args.replay:
            from ..io import read_markers

            m = read_markers(args.replay, **({"space": args.space} if args.space else {}))
            try:
                rt = _retargeter(args, m.labels, m.rate, space=m.space)
            except MocaptkError as exc:
                if exc.path:
                    raise
                raise type(exc)(exc.message, path=args.replay) from None
            start = time.perf_counter()
            for i in range(m.n_frames):
                if not args.fast:
                    wait = (m.time[i] - m.time[0]) - (time.perf_counter() - start)
                    if wait > 0:
                        time.sleep(wait)
                out.write(rt, rt.step(float(m.time[i]), m.positions[i]))
            elapsed = time.perf_counter() - start
            print(f"stream: {m.n_frames} frames in {elapsed:.2f} s "
                  f"({m.n_frames / max(elapsed, 1e-9):.0f} frames/s), {out.n} commands",
                  file=sys.stderr)
        else:
            _stdin(args, out)
    except KeyboardInterrupt:  # the usual end of a live stream: finish what was logged
        print("stream: interrupted", file=sys.stderr)
    except BaseException:
        out.abort()  # no half-written recording
        raise
    out.close()
    return 0


class _Reports:
    """Each kind of odd input line reported once on standard error, with its number."""

    def __init__(self):
        self.seen = set()

    def __call__(self, kind: str, lineno: int, text: str) -> None:
        if kind not in self.seen:
            self.seen.add(kind)
            print(f"mocaptk: warning: stdin line {lineno}: {text} (reported once)",
                  file=sys.stderr)


def _stdin(args, out) -> None:
    import warnings

    from ..errors import MocaptkWarning
    from ..io import ABSURD

    scale = _SCALE[args.units]
    labels = args.labels.split(",") if args.labels else None
    if args.source == "landmarks":
        from ..io.mediapipe import landmark_labels

        labels = list(landmark_labels())
    rt, report = None, _Reports()
    for lineno, line in enumerate(sys.stdin, start=1):
        line = line.strip()
        if not line:
            continue
        try:
            obj = json.loads(line)
            if not isinstance(obj, dict):
                raise TypeError(f"a line must be a JSON object, not {type(obj).__name__}")
            t = float(obj["t"])
            if rt is None and labels is None:
                markers = obj.get("markers")
                labels = list(markers) if isinstance(markers, dict) else None
            frame = _frame(obj, labels, args.source) * scale
            if rt is None:
                try:
                    rt = _retargeter(args, labels, args.rate, space=args.space or (
                        "world" if args.source == "landmarks" else "lab"))
                except MocaptkError as exc:
                    raise type(exc)(f"stdin line {lineno}: {exc.message}",
                                    path=exc.path) from None
        except MocaptkError:
            raise
        except (ValueError, KeyError, TypeError, OverflowError, RecursionError) as exc:
            print(f"mocaptk: warning: stdin line {lineno}: {str(exc)[:200]}; skipped",
                  file=sys.stderr)
            continue
        bad = ~np.isfinite(frame) | (np.abs(np.nan_to_num(frame)) > ABSURD)
        if bad.any():
            report("values", lineno, "non-finite or absurd coordinates read as missing")
            frame = np.where(bad.any(-1, keepdims=True), np.nan, frame)
        if args.source == "markers" and isinstance(obj.get("markers"), dict):
            unknown = set(obj["markers"]) - set(labels)
            if unknown:
                report("names", lineno, f"unknown marker names ignored: "
                                        f"{', '.join(sorted(unknown)[:5])}")
        if not rt.accepts(t):
            report("time", lineno, f"t = {t:.6g} is not a time after the last frame's; "
                                   "frame ignored")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", MocaptkWarning)
            commands = rt.step(t, frame)
        for w in caught:
            report(str(w.message)[:40], lineno, str(w.message))
        out.write(rt, commands)


class _Output:
    """Commands to standard output (a line each, flushed per frame) and, with ``--rrd``,
    to a Rerun recording as the stream runs (:class:`~mocaptk.viz.StreamLog`)."""

    def __init__(self, rrd):
        self.rrd, self.log, self.n = rrd, None, 0

    def write(self, rt, commands) -> None:
        for c in commands:
            sys.stdout.write(_command(rt.names, c) + "\n")
            self.n += 1
            if self.rrd:
                if self.log is None:
                    from ..viz import StreamLog

                    self.log = StreamLog(rt.robot, rt.names, limits=rt.limits, path=self.rrd)
                self.log.add(c)
        sys.stdout.flush()

    def close(self) -> None:
        if self.log is not None:
            self.log.close()
            print(f"wrote {self.rrd}", file=sys.stderr)

    def abort(self) -> None:
        if self.log is not None:
            self.log.abort()

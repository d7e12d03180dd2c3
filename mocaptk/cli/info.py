"""``mocaptk info FILE``: what a file holds."""

from __future__ import annotations

import argparse
import json

from ..gaps import longest_gaps
from ..io import read
from ..markers import Markers
from .options import reader_kwargs

HELP = "show format, rate, markers, gaps and events of a file"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="input file (or OpenPose-style folder)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def summary(m: Markers) -> dict:
    """The facts ``info`` reports, as a JSON-ready dict."""
    missing = m.missing
    longest = longest_gaps(missing)
    params = m.provenance.get("parameters", {}).get("MANUFACTURER", {})
    vendor = " ".join(v for k, v in params.items() if k in ("COMPANY", "SOFTWARE", "VERSION_LABEL"))
    return {
        "file": m.source,
        "format": m.provenance.get("format", ""),
        "layout": m.provenance.get("layout", ""),
        "vendor": vendor,
        "subject": m.subject,
        "rate_hz": m.rate,
        "n_frames": m.n_frames,
        "first_frame": m.first_frame,
        "duration_s": m.duration,
        "units": m.units,
        "space": m.space,
        "n_markers": m.n_markers,
        "labels": list(m.labels),
        "missing_fraction": float(missing.mean()) if missing.size else 0.0,
        "markers": {lab: {"missing_fraction": float(missing[:, i].mean()) if m.n_frames else 0.0,
                          "longest_gap_frames": int(longest[i])}
                    for i, lab in enumerate(m.labels)},
        "events": [{"label": e.label, "context": e.context, "time": e.time} for e in m.events],
        "model_outputs": (None if m.outputs is None else
                          {k: m.outputs.kinds.count(k) for k in dict.fromkeys(m.outputs.kinds)}),
        "analog": (None if m.analog is None else
                   {"channels": len(m.analog.labels), "rate_hz": m.analog.rate,
                    "samples": int(m.analog.values.shape[0])}),
        "notes": list(m.provenance.get("notes", [])),
    }


def _trajectory_summary(t, path) -> dict:
    return {"file": str(path), "format": "joint-trajectory", "robot": t.robot,
            "n_frames": t.n_frames, "n_joints": t.n_joints, "joints": list(t.joint_names),
            "duration_s": float(t.time[-1] - t.time[0]) if t.n_frames else 0.0}


def run(args: argparse.Namespace) -> int:
    data = read(args.file, **reader_kwargs(args))
    if not isinstance(data, Markers):
        s = _trajectory_summary(data, args.file)
        print(json.dumps(s, indent=2) if args.json else
              "\n".join(f"{k:<10} {v}" for k, v in s.items()))
        return 0
    s = summary(data)
    if args.json:
        print(json.dumps(s, indent=2))
        return 0
    lines = [
        f"file       {s['file']}",
        f"format     {s['format']} (layout {s['layout']})" + (f", {s['vendor']}" if s["vendor"] else ""),
        f"subject    {s['subject'] or '-'}",
        f"rate       {s['rate_hz']:g} Hz, {s['n_frames']} frames from frame {s['first_frame']}, "
        f"{s['duration_s']:.3f} s",
        f"markers    {s['n_markers']} ({s['space']}"
        f"{', source units ' + s['units'] if s['units'] else ', no length unit'}), "
        f"{100 * s['missing_fraction']:.1f} % of samples missing",
    ]
    if s["events"]:
        lines.append("events     " + ", ".join(f"{e['context']} {e['label']} @ {e['time']:.3f} s".strip()
                                               for e in s["events"]))
    if s["model_outputs"]:
        lines.append("outputs    " + ", ".join(f"{n} {k.lower()}" for k, n in s["model_outputs"].items()))
    if s["analog"]:
        a = s["analog"]
        lines.append(f"analog     {a['channels']} channels at {a['rate_hz']:g} Hz")
    for note in s["notes"]:
        lines.append(f"note       {note}")
    width = max([6] + [len(x) for x in data.labels])
    lines.append("")
    lines.append(f"{'marker':<{width}}  missing  longest gap (frames)")
    for lab, d in s["markers"].items():
        lines.append(f"{lab:<{width}}  {100 * d['missing_fraction']:6.1f} %  {d['longest_gap_frames']}")
    print("\n".join(lines))
    return 0


__all__ = ["summary"]

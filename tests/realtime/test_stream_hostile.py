"""`mocaptk stream` under hostile input lines (issue 20): it survives every case, keeps
sending commands inside the limits, and reports each kind of bad line once with its
line number."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
from conftest import ROOT


def pose(t: float) -> dict:
    """Plug-in Gait upper-body markers of a person with hanging arms [m]."""
    p = {"LSHO": [0, 0.18, 1.42], "RSHO": [0, -0.18, 1.42], "T10": [-0.1, 0, 1.22],
         "STRN": [0.1, 0, 1.22]}
    for s, y in (("L", 0.18), ("R", -0.18)):
        p.update({s + "ELB": [0, y, 1.12], s + "WRA": [0.025, y, 0.86],
                  s + "WRB": [-0.025, y, 0.86], s + "FIN": [0.0, y, 0.77]})
    return {"t": t, "markers": p}


def stream(lines: list[str]):
    r = subprocess.run([sys.executable, "-m", "mocaptk", "stream", "--robot", "icub",
                        "--rate", "100"], input="\n".join(lines) + "\n", text=True,
                       capture_output=True, cwd=ROOT, timeout=120)
    cmds = [json.loads(x) for x in r.stdout.splitlines()]
    return r, cmds


def test_stream_survives_every_hostile_line_and_reports_each_kind_once():
    good = [json.dumps(pose(i / 100)) for i in range(50)]
    bad_values = pose(0.5)
    bad_values["markers"]["LELB"] = [float("nan"), 1e308, 1.0]
    unknown = pose(0.51)
    unknown["markers"]["XYZ"] = [0, 0, 0]
    lines = good + [
        "[" * 5000 + "]" * 5000,                       # deeply nested JSON
        '{"t": 1' + "0" * 400 + ', "markers": {}}',   # t = 10**400
        json.dumps(bad_values).replace("NaN", "1" + "0" * 400),  # a coordinate of 10**400
        json.dumps(bad_values),                         # NaN and 1e308 coordinates
        json.dumps(unknown),                            # an unknown marker name
        json.dumps(pose(0.2)),                          # t backwards
        json.dumps({**pose(0.6), "t": float("nan")}).replace("NaN", "NaN"),
        '"just a string"',
    ] + [json.dumps(pose(0.52 + i / 100)) for i in range(20)] + [
        json.dumps(pose(1e6)),                          # a jump far ahead
        json.dumps(pose(1e308)),                        # a time no clock reaches
    ] + [json.dumps(pose(1e6 + i / 100)) for i in range(1, 20)]
    r, cmds = stream(lines)
    assert r.returncode == 0, r.stderr
    err = r.stderr
    n = len(good)
    for lineno, what in ((n + 1, "skipped"), (n + 2, "skipped"), (n + 3, "skipped"),
                         (n + 4, "read as missing"), (n + 5, "unknown marker names"),
                         (n + 6, "not a time after"), (n + 8, "skipped")):
        assert f"stdin line {lineno}: " in err and what in err, (lineno, what, err)
    assert err.count("read as missing") == 1 and err.count("not a time after") == 1
    assert "command clock restarts" in err
    q = np.array([list(c["q"].values()) for c in cmds])
    t = np.array([c["t"] for c in cmds])
    assert np.isfinite(q).all() and len(cmds) < 200  # no hours of catching up
    assert t.max() < 1e6 + 1.0


def test_a_first_line_without_a_needed_marker_names_its_line():
    first = pose(0.0)
    del first["markers"]["LFIN"]
    r, _ = stream([json.dumps(first), json.dumps(pose(0.01))])
    assert r.returncode == 2 and "stdin line 1: " in r.stderr and "LFIN" in r.stderr

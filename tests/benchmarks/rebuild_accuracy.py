#!/usr/bin/env python3
"""Gap-filling accuracy on complete real recordings (part of ``make bench``).

Artificial gaps of 5 to 240 frames are cut into arm and head markers at random
positions (fixed seed) of recordings whose markers are complete there; every method
fills them and its RMSE against the removed samples is printed in mm. Baselines,
computed in the same run: linear interpolation, an interpolating cubic spline through
all measured samples (``scipy.interpolate.CubicSpline``), and a rigid-body fill from
the best three or four donors with one average cluster shape. "single" cuts one marker
at a time; "multi" cuts three markers of the same body part over overlapping frames.
The calibration of the report's expected error over all those gaps is printed after
them (actual / expected per gap).

Also the ground-truth pair ktk_tennis_serve_nan.c3d / ktk_tennis_serve.c3d.

Usage: ``python tests/benchmarks/rebuild_accuracy.py [--quick]``.
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.rebuild import rebuild  # noqa: E402
from mocaptk.rebuild.continuity import fill_cubic_global, fill_linear  # noqa: E402
from mocaptk.rebuild.rigid import MAX_DONOR_SD, donor_ranking, fill_rigid  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
LENGTHS = (5, 10, 30, 60, 120, 240)
PIG_ARMS = ["LSHO", "LELB", "LWRA", "LWRB", "LFIN", "RSHO", "RELB", "RWRA", "RWRB", "RFIN",
            "LUPA", "LFRM", "RUPA", "RFRM"]
PIG_HEAD = ["LFHD", "RFHD", "LBHD", "RBHD"]
QUALISYS = ["L_HDF", "L_HDB", "R_HDB", "R_HDF", "L_HLE", "L_HME", "L_UHE", "L_RSP",
            "L_HM2", "L_HM5", "R_HLE", "R_HME", "R_UHE", "R_RSP", "R_HM2", "R_HM5"]
# Groups cut together in "multi" mode (markers of one body part, likely to be occluded
# together).
GROUPS = {
    "pig": [["LFHD", "RFHD", "LBHD"], ["LELB", "LWRA", "LFIN"], ["RWRA", "RWRB", "RFIN"],
            ["RSHO", "RELB", "RWRB"], ["LWRB", "LFRM", "LUPA"]],
    "pig_arms": [["LELB", "LWRA", "LFIN"], ["RWRA", "RWRB", "RFIN"], ["LSHO", "LUPA", "LFRM"],
                 ["RSHO", "RELB", "RFRM"]],
    "qualisys": [["L_HDF", "R_HDB", "L_HDB"], ["L_HLE", "L_UHE", "L_HM2"],
                 ["R_RSP", "R_HM5", "R_HME"]],
}
SETS = [
    ("btk_shd01", DATA / "btk_shd01.c3d", PIG_ARMS + PIG_HEAD, "pig"),
    ("ktk_tennis_serve", DATA / "ktk_tennis_serve.c3d", PIG_ARMS + PIG_HEAD, "pig"),
    ("ezc3d_Qualisys", DATA / "ezc3d_Qualisys.c3d", QUALISYS, "qualisys"),
    ("pycgm_Movement arms", DATA / "pycgm_Movement_trial.c3d", PIG_ARMS, "pig_arms"),
    ("sample wave_figure8", ROOT / "sample_data" / "wave_figure8.c3d", PIG_ARMS + PIG_HEAD,
     "pig"),
]
BASELINES = ("linear", "cubic", "rigid")


def rigid_baseline(pos, seen, m, s, e):
    """Rigid-body fill: best three or four measured donors, one average shape."""
    order, sd = donor_ranking(pos, seen, m)
    span = slice(max(s - 1, 0), min(e + 1, pos.shape[0]))
    donors = [int(c) for c, v in zip(order, sd) if v <= MAX_DONOR_SD and seen[span, c].all()]
    return fill_rigid(pos, seen, m, donors[:4], s, e, reference="mean")


def baseline(name, pos, seen, m, s, e):
    if name == "linear":
        return fill_linear(pos[:, m], seen[:, m], s, e)
    if name == "cubic":
        return fill_cubic_global(pos[:, m], seen[:, m], s, e)
    return rigid_baseline(pos, seen, m, s, e)


def cuts(markers, names, group_key, n, rng, trials, multi):
    """Lists of (column, start) to remove together, each a fully measured stretch."""
    T = markers.n_frames
    seen = ~markers.missing
    cols = {s: markers.index(s) for s in names if s in markers.labels}
    out = []
    pool = GROUPS[group_key] if multi else [[s] for s in cols]
    pool = [[cols[s] for s in g if s in cols] for g in pool]
    pool = [g for g in pool if g]
    for _ in range(trials * 20):
        if len(out) >= trials:
            break
        g = pool[rng.integers(len(pool))]
        s0 = int(rng.integers(1, T - n - 1)) if T - n - 2 > 1 else None
        if s0 is None:
            break
        jit = [0] + [int(rng.integers(-n // 4, n // 4 + 1)) for _ in g[1:]]
        trial = [(c, min(max(1, s0 + j), T - n - 1)) for c, j in zip(g, jit)]
        if all(seen[s - 1:s + n + 1, c].all() for c, s in trial):
            out.append(trial)
    return out


def evaluate(markers, trial, n):
    """Squared errors (sum, count) of every method for one set of cuts."""
    pos = markers.positions.copy()
    truth = {}
    for c, s in trial:
        truth[(c, s)] = pos[s:s + n, c].copy()
        pos[s:s + n, c] = np.nan
    cut = markers.replace(positions=pos, filled_by=None)
    seen = ~cut.missing
    sums = {}
    for name in BASELINES:
        for c, s in trial:
            f = baseline(name, pos, seen, c, s, s + n)
            if f is None:
                f = np.full((n, 3), np.nan)  # a method that cannot fill scores as missing
            sums.setdefault(name, []).append(f - truth[(c, s)])
    rebuilt, report = rebuild(cut, max_gap=None)
    fills = {(markers.index(f.marker), f.start, f.length): f for f in report.fills}
    ratios = []
    for c, s in trial:
        e = rebuilt.positions[s:s + n, c] - truth[(c, s)]
        sums.setdefault("mocaptk", []).append(e)
        f = fills.get((c, s, n))  # (a cut that merged with a real gap is left out)
        if f is not None and f.expected_rmse and np.isfinite(e).all():
            ratios.append(np.sqrt(np.mean(np.sum(e ** 2, axis=1))) / f.expected_rmse)
    return sums, ratios


def rmse_mm(errs):
    e = np.concatenate([x.reshape(-1, 3) for x in errs])
    ok = np.isfinite(e).all(axis=1)
    if not ok.any():
        return np.nan, 0.0
    return 1000 * np.sqrt(np.mean(np.sum(e[ok] ** 2, axis=1))), ok.mean()


def run_set(label, path, names, group_key, rng, trials):
    markers = read_markers(path)
    print(f"\n{label}: {markers.n_frames} frames at {markers.rate:g} Hz "
          f"({'units ' + markers.units})")
    print(f"  {'gap':>5} {'mode':<6}" + "".join(f"{k:>9}" for k in (*BASELINES, "mocaptk"))
          + f"{'ratio':>8}  (RMSE mm; ratio = mocaptk / best baseline)")
    worst, all_ratios = 0.0, []
    for n in LENGTHS:
        for multi in (False, True):
            plan = cuts(markers, names, group_key, n, rng, trials, multi)
            if not plan:
                continue
            errs = {}
            for trial in plan:
                sums, ratios = evaluate(markers, trial, n)
                for k, v in sums.items():
                    errs.setdefault(k, []).extend(v)
                all_ratios.extend(ratios)
            scores = {k: rmse_mm(v) for k, v in errs.items()}
            # A baseline that leaves samples missing is not a usable best.
            usable = [scores[k][0] for k in BASELINES if scores[k][1] == 1.0]
            best = min(usable) if usable else np.nan
            ratio = scores["mocaptk"][0] / best
            worst = max(worst, ratio) if np.isfinite(ratio) else worst
            cells = "".join(
                f"{scores[k][0]:9.2f}" if scores[k][1] == 1.0 else
                (f"{scores[k][0]:8.2f}*" if scores[k][1] > 0 else f"{'-':>9}")
                for k in (*BASELINES, "mocaptk"))
            print(f"  {n:>5} {'multi' if multi else 'single':<6}{cells}{ratio:8.2f}"
                  f"   ({len(plan)} cuts)")
    return worst, all_ratios


def tennis_pair():
    full = read_markers(DATA / "ktk_tennis_serve.c3d")
    gappy = read_markers(DATA / "ktk_tennis_serve_nan.c3d")
    hole = gappy.missing & ~full.missing
    rebuilt, report = rebuild(gappy, max_gap=None)
    e = rebuilt.positions[hole] - full.positions[hole]
    j = gappy.index("RSHO")
    seen = ~gappy.missing
    base = {}
    for name in BASELINES:
        errs = []
        for f in report.fills:
            f_ = baseline(name, gappy.positions, seen, j, f.start, f.start + f.length)
            truth = full.positions[f.start:f.start + f.length, j]
            errs.append((f_ if f_ is not None else np.full_like(truth, np.nan)) - truth)
        base[name] = rmse_mm(errs)[0]
    ours = 1000 * np.sqrt(np.mean(np.sum(e ** 2, axis=1)))
    print(f"\nktk_tennis_serve_nan rebuilt vs ktk_tennis_serve: {hole.sum()} samples in "
          f"{len(report.fills)} gaps of RSHO")
    print("  " + "   ".join(f"{k} {v:.2f}" for k, v in base.items())
          + f"   mocaptk {ours:.2f} mm (ratio {ours / min(base.values()):.2f})")
    methods = {}
    for f in report.fills:
        methods[f.method] = methods.get(f.method, 0) + 1
    print(f"  methods: {methods}")


def main(argv=None) -> None:
    quick = "--quick" in (argv or sys.argv[1:])
    warnings.simplefilter("ignore")
    rng = np.random.default_rng(20261212)
    trials = 4 if quick else 12
    t0 = time.perf_counter()
    print("Gap filling: RMSE in mm against the removed samples (* = some samples left "
          "missing by that method)")
    runs = [run_set(*s, rng, trials) for s in SETS]
    worst = max(w for w, _ in runs)
    r = np.array([x for _, ratios in runs for x in ratios])
    print(f"\nexpected error (the report's, per gap), all {r.size} cut gaps above: "
          f"{np.mean((r >= 0.5) & (r <= 2)):.0%} of actual errors within 0.5-2x of it, "
          f"{np.mean(r > 3):.0%} more than 3x above, {np.mean(r < 0.5):.0%} below half; "
          f"median actual/expected {np.median(r):.2f}")
    tennis_pair()
    print(f"\nworst mocaptk / best-baseline ratio over all sets and lengths: {worst:.2f} "
          f"(goal <= 0.8); {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Gap filling on complete full-body recordings, with whole-limb occlusions (``make bench``).

``cmu_135_02`` and ``hdm05_HDM_bd_05-01_01_120`` have no gaps. Known stretches are cut
out of them (fixed seed) and filled again:

- ``single``: one marker at a time, gaps of 10, 40 and 200 frames, spread over the trial
  so that no two overlap;
- ``limb``: three to five markers of one arm or leg missing together, each over a window
  of 40 or 200 frames shifted by up to a quarter of its length against the others.

Every gap is also filled by three baselines computed in the same run: linear
interpolation, an interpolating cubic spline through all the marker's measured samples
(``scipy.interpolate.CubicSpline``) and a rigid-body fill from the best three or four
donors measured throughout the gap, with one average cluster shape. The RMSE (mm, over
every removed sample) of each is printed beside mocaptk's, with the goal of issue 21,
and the calibration of the report's expected error: per gap, actual / expected. Beside
it, the same measure for the hidden stretches themselves: each one's error against the
typical error of the gap's other stretches, how widely single gaps' errors scatter.

Last, a synthetic arm whose forearm is hidden while the arm swings and the elbow bends
as nowhere else in its trial: the hard case of the expected error, with known truth.

The noise floor is sqrt(3) x sigma, with sigma the recording's measurement noise per
coordinate, from the second differences of every marker (the median over markers):
a perfect fill of a noisy truth scores that.

Usage: ``python tests/benchmarks/rebuild_limbs.py [--quick]``.
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).parent))

from mocaptk.io import read_markers  # noqa: E402
from mocaptk.rebuild import rebuild  # noqa: E402
from mocaptk.rebuild.continuity import noise_sd  # noqa: E402
from rebuild_accuracy import BASELINES, baseline  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"
FILES = ("cmu_135_02", "hdm05_HDM_bd_05-01_01_120")
LIMBS = {
    "left arm": ["LSHO", "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN"],
    "right arm": ["RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB", "RFIN"],
    "left leg": ["LTHI", "LKNE", "LSHN", "LANK", "LHEE", "LTOE", "LMT5"],
    "right leg": ["RTHI", "RKNE", "RSHN", "RANK", "RHEE", "RTOE", "RMT5"],
}
CASES = (("single", 10), ("single", 40), ("single", 200), ("limb", 40), ("limb", 200))


def plan(markers, mode, n, rng, count):
    """Events: lists of (column, start) cut together; events do not overlap in time."""
    T = markers.n_frames
    labelled = [i for i, s in enumerate(markers.labels) if not s.startswith("*")]
    span = int(n * 1.5) + 20  # an event with its jitter and some measured frames around
    slots = max(1, (T - 20) // span)
    picks = rng.choice(slots, size=min(count, slots), replace=False)
    events = []
    for k in sorted(picks):
        s0 = 10 + k * span + n // 4 + 5
        if mode == "single":
            events.append([(int(rng.choice(labelled)), s0)])
            continue
        limb = LIMBS[list(LIMBS)[rng.integers(len(LIMBS))]]
        cols = [markers.index(s) for s in limb]
        size = int(rng.integers(3, 6))
        chosen = rng.choice(cols, size=size, replace=False)
        jit = [0] + [int(rng.integers(-n // 4, n // 4 + 1)) for _ in chosen[1:]]
        events.append([(int(c), s0 + j) for c, j in zip(chosen, jit)])
    return events


def rms_mm(e):
    e = e.reshape(-1, 3)
    return 1000 * float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))


def run_case(markers, mode, n, rng, count):
    events = plan(markers, mode, n, rng, count)
    pos = markers.positions.copy()
    gaps = [g for ev in events for g in ev]
    for c, s in gaps:
        pos[s:s + n, c] = np.nan
    cut = markers.replace(positions=pos, filled_by=None)
    seen = ~cut.missing
    errs = {k: [] for k in (*BASELINES, "mocaptk")}
    for name in BASELINES:
        for c, s in gaps:
            f = baseline(name, pos, seen, c, s, s + n)
            f = np.full((n, 3), np.nan) if f is None else f
            errs[name].append(f - markers.positions[s:s + n, c])
    t0 = time.perf_counter()
    rebuilt, report = rebuild(cut, max_gap=None)
    took = time.perf_counter() - t0
    fills = {(markers.labels.index(f.marker), f.start): f for f in report.fills}
    ratios = []
    for c, s in gaps:
        e = rebuilt.positions[s:s + n, c] - markers.positions[s:s + n, c]
        errs["mocaptk"].append(e)
        f = fills.get((c, s))
        if f is not None and f.expected_rmse and np.isfinite(e).all():
            ratios.append(rms_mm(e) / (1000 * f.expected_rmse))
    scores = {}
    for k, v in errs.items():
        e = np.concatenate(v).reshape(-1, 3)
        ok = np.isfinite(e).all(axis=1)
        scores[k] = (rms_mm(e[ok]) if ok.any() else np.nan, ok.mean())
    return scores, np.array(ratios), len(gaps), took


class StretchScatter:
    """While active, records each gap's hidden stretches' errors (3D RMSE, with the
    gap's final weights) from the solver's cross-validation, to tell how far one
    stretch's error falls from the others' typical error: the scatter of single gaps'
    errors that no expected error learned from stretches can beat."""

    def __init__(self):
        from mocaptk.rebuild import solver

        self.solver, self.ratios = solver, []

    def __enter__(self):
        S, ratios = self.solver, self.ratios
        self.weigh = weigh = S.GapSolver.weigh

        def recorded(solver, m, s, e, names, cands=None):
            before = len(solver._cache)
            w, rmse = weigh(solver, m, s, e, names, cands)
            # the gap's own cross-validation, made by this call (a second call, for the
            # candidates complete over the gap, reuses it: not counted again)
            cv = next((v for k, v in list(solver._cache.items())[before:]
                       if k[0] == "cv" and k[1][:2] == (m, s)), None)
            if cands is None or rmse is None or cv is None or not all(
                    k in cv[S.RAW] for k in names):
                return w, rmse
            wide = S.scaled({k: cv[S.RAW][k] for k in names}, cv[S.RATIO],
                            S.CALIBRATION_CLIP)
            x = np.stack([wide[k] for k in names], axis=1)
            ok = np.isfinite(x).all(axis=1)
            fill = x[ok] @ np.array([w[k] for k in names])
            win = cv[S.WINDOW][ok]
            each = np.array([np.sqrt(3 * np.mean(fill[win == j] ** 2)) for j in np.unique(win)])
            if each.size >= 3 and (each > 0).all():
                for j in range(each.size):
                    ratios.append(each[j] / np.exp(np.mean(np.log(np.delete(each, j)))))
            return w, rmse

        S.GapSolver.weigh = recorded
        return self

    def __exit__(self, *exc):
        self.solver.GapSolver.weigh = self.weigh


def goal(mode, n, best, floor):
    if mode == "limb":
        return 0.5 * best, "0.5 x best"
    if n <= 10:
        return max(1.05 * best, floor), "max(1.05 x best, floor)"
    if n <= 40:
        return 0.8 * best, "0.8 x best"
    return min(0.8 * best, 40.0), "min(0.8 x best, 40 mm)"


def main(argv=None) -> None:
    quick = "--quick" in (argv or sys.argv[1:])
    warnings.simplefilter("ignore")
    count = 6 if quick else 14
    t_all = time.perf_counter()
    print("Gap filling with limb occlusions: RMSE in mm against the removed samples "
          "(* = that method left some samples missing)")
    all_ratios, met, scatter = [], [], StretchScatter()
    for name in FILES:
        markers = read_markers(DATA / f"{name}.c3d")
        sigma = float(np.median([noise_sd(markers.positions[:, j])
                                 for j in range(markers.n_markers)]))
        floor = 1000 * np.sqrt(3) * sigma
        rng = np.random.default_rng(20261215)
        print(f"\n{name}: {markers.n_frames} frames x {markers.n_markers} markers at "
              f"{markers.rate:g} Hz; noise sigma {1000 * sigma:.2f} mm, floor "
              f"{floor:.2f} mm")
        print(f"  {'case':<11}" + "".join(f"{k:>9}" for k in (*BASELINES, "mocaptk"))
              + f"{'goal':>9}  met  calibration (actual/expected)")
        for mode, n in CASES:
            with scatter:
                scores, ratios, gaps, took = run_case(markers, mode, n, rng, count)
            usable = [scores[k][0] for k in BASELINES if scores[k][1] == 1.0]
            best = min(usable) if usable else np.nan
            g, _ = goal(mode, n, best, floor)
            ours, complete = scores["mocaptk"]
            ok = bool(ours <= g and complete == 1.0)
            met.append(ok)
            all_ratios.append(ratios)
            cells = "".join(
                f"{scores[k][0]:9.2f}" if scores[k][1] == 1.0 else
                (f"{scores[k][0]:8.2f}*" if scores[k][1] > 0 else f"{'-':>9}")
                for k in (*BASELINES, "mocaptk"))
            inside = np.mean((ratios >= 0.5) & (ratios <= 2.0)) if ratios.size else np.nan
            worst = ratios.max() if ratios.size else np.nan
            print(f"  {mode + ' ' + str(n):<11}{cells}{g:9.2f}  {'yes' if ok else 'NO ':<4}"
                  f" {inside:5.0%} in 0.5-2x, worst {worst:4.1f}x  ({gaps} gaps, "
                  f"rebuild {took:.1f} s)")
    r = np.concatenate(all_ratios)
    print(f"\nexpected error, all {r.size} gaps: {np.mean((r >= 0.5) & (r <= 2)):.0%} "
          f"within 0.5-2x (goal >= 80 %), {np.mean(r > 3):.0%} more than 3x above "
          f"(goal 0), worst {r.max():.1f}x; median actual/expected {np.median(r):.2f}")
    edges = [0, 0.25, 0.5, 1, 2, 3, 5, np.inf]
    counts = np.histogram(r, bins=edges)[0]
    print("  actual/expected: " + "  ".join(
        f"{a:g}-{b:g}: {c}" for a, b, c in zip(edges[:-1], edges[1:], counts)))
    q = np.array(scatter.ratios)
    print(f"  the same measure for each hidden stretch against the others' typical error "
          f"(geometric mean), {q.size} stretches: {np.mean((q >= 0.5) & (q <= 2)):.0%} "
          f"within 0.5-2x, {np.mean(q > 3):.0%} more than 3x above: how widely single "
          "gaps' errors scatter")
    print(f"accuracy goals met: {sum(met)} of {len(met)}; {time.perf_counter() - t_all:.0f} s")
    swing()


def swing() -> None:
    """The hard case of the expected error, with known truth: a forearm hidden while the
    arm swings and the elbow bends as nowhere else in the trial (:func:`synthetic.
    swinging_arm`)."""
    from synthetic import swinging_arm

    m, truth = swinging_arm()
    out, report = rebuild(m, max_gap=None)
    cells = []
    for f in report.fills:
        j, s, e = m.labels.index(f.marker), f.start, f.start + f.length
        actual = rms_mm(out.positions[s:e, j] - truth[s:e, j])
        cells.append(f"{f.marker} {actual:.0f} mm, expected {1000 * f.expected_rmse:.0f} "
                     f"({actual / (1000 * f.expected_rmse):.1f}x)")
    print("synthetic forearm hidden over a fast swing and elbow bend (60 frames): "
          + "; ".join(cells))


if __name__ == "__main__":
    main()

"""Per-gap logic of the combined rebuilder (see :mod:`mocaptk.rebuild.combine`).

One :class:`GapSolver` per recording holds what every gap reuses: donor rankings, the
low-rank and whole-body models, cluster shapes.

Each gap's weights and expected error come from its own cross-validation: measured
stretches of the same marker and the same length are hidden in the gap's situation (the
near markers missing during the gap hidden in the same frames, as much measured
context on each side), half of them the nearest to the gap, half spread over the trial.
Every candidate fills them; the models they use were learned on the other half of the
trial, so a hidden stretch never took part in training its filler. An interpolation's
error (the splines', and the kinematic fill's, which interpolates the segment's turn
through the gap) is scaled by how far the motion departs from what an interpolation
would draw (:meth:`GapSolver._bend`) during the gap against during the stretch (on
visible neighbours). Candidates more than
:data:`PRUNE` times worse than the best are left out, the others are weighted by the
minimum variance of their mean (:func:`shrunk_weights`), and the expected error is what
those weights, learned on the other stretches, reach on each one, corrected by how much
more the candidates disagree in the real gap than on the stretches
(:meth:`GapSolver._harder`).
"""

from __future__ import annotations

import functools

import numpy as np

from ..gaps import gap_runs
from .continuity import context as measured_context
from .continuity import end_correction, fill_linear, fill_spline, noise_sd
from .kinematic import fill_body, fill_kinematic, fit_body
from .lowrank import fill_lowrank, fit_lowrank
from .report import GapFill
from .rigid import MAX_DONOR_SD, cluster_shape, donor_ranking, fill_parallelogram, fill_rigid

#: Typical error in [m] of each donor method, used to weigh candidates when no measured
#: stretch of the marker can serve for cross-validation (continuity: 0.5 mm per frame).
PRIOR_RMSE = {"rigid:ends": 0.002, "rigid:mean": 0.004, "parallelogram": 0.003,
              "lowrank": 0.004, "body": 0.01, "kinematic": 0.01}
#: Predictors of the whole-body fill, the most distance-stable first.
BODY_PREDICTORS = 24
#: Gaps shorter than this are not given the whole-body or kinematic fill (the splines
#: and rigid fills are within the noise there).
MIN_LIMB_GAP = 24
#: From this length on they are tried even where a rigid fill from the marker's own
#: cluster is complete.
LONG_GAP = 60
#: Markers, besides the first donors and cluster mates, whose absence during a gap is
#: reproduced in its cross-validation: the most distance-stable ones.
NEAR = 8
#: Candidates whose cross-validated RMSE is more than this times the best one's are not
#: weighed in.
PRUNE = 2.0
#: The most measured frames on either side of a gap that any candidate uses.
MAX_CONTEXT = 60
#: The families whose cross-validated errors are scaled by the motion's departure from
#: an interpolation (see :meth:`GapSolver._cross_validate`): the splines, and the
#: kinematic fill, which interpolates the segment's rotation through the gap (scaled at
#: half the exponent with the rigid fills, hdm05's 200-frame limb occlusions were filled
#: to 44.8 mm; fully, 37.0).
INTERPOLATING = ("spline", "linear", "kinematic")
#: Key of the cross-validation results holding each sample's stretch number.
WINDOW = "_window"
#: Key of the cross-validation results holding the candidates' errors (unscaled).
RAW = "_raw"
#: Key of the cross-validation results holding each sample's ratio of the motion's
#: departure from an interpolation, in the gap against on its stretch.
RATIO = "_ratio"
#: The ratio is clipped to this for the weights (a stretch that moved far less than the
#: gap tells little about which candidate follows it best) ...
BEND_CLIP = 5.0
#: ... and to this for the expected error (which it should not understate).
CALIBRATION_CLIP = 10.0
#: Candidates within this factor of the best one's cross-validated RMSE are compared
#: with each other to tell how much harder a gap is than its hidden stretches.
SPREAD_PRUNE = 5.0
#: The expected error is at least this part of the compared candidates' spread around
#: the fill in the real gap.
SPREAD_FLOOR = 0.35
#: The candidates' error covariance, learned on a few stretches, is shrunk this far
#: toward its diagonal before the weights are solved for (:func:`shrunk_weights`):
#: 1 would ignore their correlations (inverse-variance weights), 0 trust them fully.
#: Measured alone (with the departure below from a straight line), 0.5 gave hdm05's
#: limb occlusions of 40 frames in ``make bench`` 10.7 mm against 12.3 (0: 10.3), its
#: single 10-frame gaps 0.27 against 0.28, and left rebuild_accuracy's 58 rows
#: unchanged on the whole (geometric mean 0.998).
SHRINK = 0.5
#: Below this length (frames) the motion's departure is measured from a cubic fitted
#: to :data:`CUBIC_CONTEXT` samples on each side, where those are measured, instead of
#: from a straight line: a spline follows a motion that only curves, and misses one
#: that turns. Over longer gaps that cubic swings wide and says little (hdm05's
#: 200-frame limb occlusions, with the interpolating cubic: 43.7 mm against 36.4 with
#: the straight line). The gap and its hidden stretches share one reference
#: (:meth:`GapSolver._cubic_contexts`).
CUBIC_BEND_MAX = 100
#: The samples on each side the cubic is fitted to, by least squares: with 4 (the
#: interpolating spline's own) it threads their noise, and on cmu_135_02 the single
#: 10- and 40-frame gaps were filled to 1.56 and 4.55 mm against 1.39 and 3.92.
CUBIC_CONTEXT = 8
_SPLINES = (("spline:smooth", None, True), ("spline:cubic", 3, False),
            ("spline:quintic", 5, False))


class GapSolver:
    """Candidates, weights and the final fill of each gap of one recording."""

    def __init__(self, markers, ms, *, wanted, degree, extrapolate, max_gap,
                 max_donor_gap, cv_windows):
        self.pos = markers.positions
        self.seen = ~markers.missing
        self.labels = markers.labels
        self.T, self.M = self.seen.shape
        self.wanted, self.degree, self.extrapolate = set(wanted), degree, extrapolate
        self.max_gap, self.max_donor_gap, self.cv_windows = (
            max_gap, max_donor_gap, cv_windows)
        self.mates: dict[int, list[int]] = {}
        self.parallelograms: dict[int, tuple] = {}
        if ms is not None:
            cols = ms.match(self.labels)
            for cl in ms.clusters:
                idx = [cols[s] for s in cl.markers if s in cols]
                for i in idx:
                    self.mates.setdefault(i, [])
                    self.mates[i] += [j for j in idx if j != i and j not in self.mates[i]]
                if cl.parallelogram and all(s in cols for s in cl.markers):
                    diag = tuple(tuple(cols[s] for s in pair) for pair in cl.parallelogram)
                    for i in idx:
                        self.parallelograms[i] = diag
        self.half = self.T // 2
        self._cache: dict[tuple, object] = {}

    def _cached(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    # ------------------------------------------------------------ donors and models
    def ranking(self, m):
        return self._cached(("rank", m), lambda: donor_ranking(self.pos, self.seen, m))

    def donor_order(self, m) -> list[int]:
        """Usable donors of ``m``, declared cluster mates first, then by data."""
        def make():
            order, sd = self.ranking(m)
            good = [int(c) for c, v in zip(order, sd) if v <= MAX_DONOR_SD]
            mates = [c for c in good if c in self.mates.get(m, ())]
            return mates + [c for c in good if c not in mates]
        return self._cached(("donors", m), make)

    def lowrank(self, m, part=None):
        """The model of ``m``: from all frames (``part`` None), or from the half of the
        trial that does not contain half ``part`` (0 or 1), for cross-validation."""
        def make():
            seen = self.seen
            if part is not None:
                seen = seen.copy()  # train on the other half only
                seen[slice(None, self.half) if part == 0 else slice(self.half, None)] = False
            return fit_lowrank(self.pos, seen, m, ranking=self.ranking(m))
        return self._cached(("lowrank", m, part), make)

    def situation(self, m, s, e, seen) -> tuple[tuple, tuple]:
        """What the kinematic and whole-body fills of gap [s, e) of ``m`` are built from
        under ``seen``: the reference frame's donors and the predictors, the first of
        the markers measured throughout [s - 1, e] by distance stability."""
        order = self.ranking(m)[0]
        span = slice(max(s - 1, 0), min(e + 1, self.T))
        visible = seen[span].all(axis=0)
        preds = tuple(int(c) for c in order if visible[c])[:BODY_PREDICTORS]
        return preds[:4], preds

    def body(self, m, fd, preds, part):
        """The whole-body model of ``m`` on ``preds`` in the frame of ``fd``, trained on
        all frames or, for cross-validation (``part`` 0 or 1), on the other half."""
        if len(preds) < 3:
            return None
        exclude = None if part is None else (
            slice(None, self.half) if part == 0 else slice(self.half, None))
        return self._cached(("body", m, preds, fd, part), lambda: fit_body(
            self.pos, self.seen, m, preds, fd, exclude=exclude))

    def chain(self, preds) -> tuple[int, ...]:
        """The kinematic fill's chain among the visible ``preds`` (ordered by distance
        stability to the target): the first, then twice the one most distance-stable
        to the last taken (on an arm: the wrist bar, its other marker, the forearm)."""
        out = [preds[0]]
        for _ in range(2):
            order = self.ranking(out[-1])[0]
            nxt = next((int(c) for c in order if c in preds and c not in out), None)
            if nxt is None:
                return tuple(preds[:3])
            out.append(nxt)
        return tuple(out)

    def near(self, m) -> set[int]:
        """Markers whose absence during a gap of ``m`` its cross-validation reproduces:
        :meth:`relevant` and the :data:`NEAR` most distance-stable others."""
        return self._cached(("near", m), lambda: self.relevant(m) | {
            int(c) for c in self.ranking(m)[0][:NEAR]})

    def relevant(self, m) -> set[int]:
        """Markers whose absence changes ``m``'s fills most: its first donors."""
        def make():
            return set(self.donor_order(m)[:5]) | set(self.mates.get(m, ()))
        return self._cached(("relevant", m), make)

    # ------------------------------------------------------------ candidates
    def candidates(self, m, s, e, seen, *, part=None, situation=None) -> tuple[dict, tuple]:
        """Candidate name -> fill (shape (e - s, 3), NaN rows where it cannot) of
        frames [s, e) of marker ``m`` under the visibility ``seen``; ``part`` selects
        the cross-validation models, ``situation`` the :meth:`situation` to use (by
        default this gap's own)."""
        pos, T, n, want = self.pos, self.T, e - s, self.wanted
        out, donors = {}, ()
        interior = s > 0 and e < T
        spline_ok = self.max_gap is None or n <= self.max_gap
        if spline_ok and (interior or self.extrapolate):
            sides = min(context(seen[:, m], s, n)) if interior else 0
            for name, degree, smooth in _SPLINES:
                # A quintic from a few samples on one side swings wide.
                if name in want and (degree != 5 or sides >= 10 or not interior):
                    f = fill_spline(pos[:, m], seen[:, m], s, e, degree=degree or self.degree,
                                    smooth=smooth, extrapolate=self.extrapolate)
                    if f is not None:
                        out[name] = f
        if "linear" in want and spline_ok:
            f = fill_linear(pos[:, m], seen[:, m], s, e)
            if f is not None:
                out["linear"] = f
        if self.max_donor_gap is not None and n > self.max_donor_gap:
            return out, donors
        if "rigid:ends" in want or "rigid:mean" in want:
            span = slice(max(s - 1, 0), min(e + 1, T))
            order = self.donor_order(m)
            # Donors seen at a reference frame and in most of the gap.
            usable = [c for c in order if seen[span, c].mean() >= 0.5]
            mates = [c for c in usable if c in self.mates.get(m, ())]
            # A declared cluster is used alone when it can be; others only make up numbers.
            picked = (mates if len(mates) >= 3 else usable)[:5]
            for name in ("rigid:ends", "rigid:mean"):
                # One average shape only pays on long gaps, where the ends are far apart.
                if name in want and len(picked) >= 3 and (name == "rigid:ends" or n >= 30):
                    shape = None
                    if name == "rigid:mean":
                        members = (m, *picked)
                        shape = self._cached(("shape", members),
                                             lambda: cluster_shape(pos, self.seen, members))
                    if name == "rigid:ends":  # exact at both ends already
                        f = fill_rigid(pos, seen, m, picked, s, e)
                    else:
                        f = self._meet(m, s, e, seen, lambda a, b: fill_rigid(
                            pos, seen, m, picked, a, b, reference="mean", shape=shape))
                    if f is not None:
                        out[name] = f
                        donors = tuple(self.labels[c] for c in picked)
        if "parallelogram" in want and m in self.parallelograms and not donors:
            diag = self.parallelograms[m]
            f = self._meet(m, s, e, seen,
                           lambda a, b: fill_parallelogram(pos, seen, m, diag, a, b))
            if f is not None:
                out["parallelogram"] = f
                donors = tuple(self.labels[c] for c in sum(diag, ()) if c != m)
        rigid_full = any(k in out and np.isfinite(out[k]).all()
                         for k in ("rigid:ends", "rigid:mean", "parallelogram"))
        limb = n >= LONG_GAP or (n >= MIN_LIMB_GAP and not rigid_full)
        if limb and interior and ("kinematic" in want or "body" in want):
            fd, preds = situation or self.situation(m, s, e, seen)
            if len(fd) >= 3 and "kinematic" in want:
                chain = self.chain(preds)
                f = fill_kinematic(pos, seen, m, chain, s, e)
                if f is not None:
                    out["kinematic"] = f
                    donors = donors or tuple(self.labels[c] for c in chain)
            if len(fd) >= 3 and "body" in want:
                model = self.body(m, fd, preds, part)
                if model is not None:
                    f = self._meet(m, s, e, seen,
                                   lambda a, b: fill_body(model, pos, seen, a, b))
                    if f is not None:
                        out["body"] = f
                        donors = donors or tuple(self.labels[c] for c in model.predictors)
        if "lowrank" in want:
            model = self.lowrank(m, part)
            if model is not None:
                f = self._meet(m, s, e, seen, lambda a, b: fill_lowrank(model, pos, seen, a, b))
                if f is not None:
                    out["lowrank"] = f
                    if not donors:
                        donors = tuple(self.labels[c] for c in model.columns[1:])
        return out, donors

    def _meet(self, m, s, e, seen, method):
        """``method(a, b)`` over the gap, shifted to meet the measured samples beside it.

        The method is run one frame wider on each side, where the marker was measured;
        its error there is the offset taken out (linearly across the gap), so the fill
        has no step. A side where the method cannot run is left uncorrected.
        """
        n, T = e - s, self.T
        a, b = max(s - 1, 0), min(e + 1, T)
        ends = np.full((2, 3), np.nan)
        f = None
        wide = method(a, b) if (a, b) != (s, e) else None
        if wide is not None:
            f = wide[s - a:s - a + n]
            ends[0] = wide[0] if a < s else np.nan
            ends[1] = wide[-1] if b > e else np.nan
        else:
            if a < s and (left := method(a, e)) is not None:
                f, ends[0] = left[1:], left[0]
            if b > e and (right := method(s, b)) is not None:
                ends[1] = right[-1]
                f = right[:-1] if f is None else f
            if f is None:
                f = method(s, e)
        if f is None:
            return None
        ok = np.isfinite(f).all(axis=1)
        if not ok.any():
            return None
        seen_m = seen[:, m].copy()
        if s > 0 and not (ok[0] and np.isfinite(ends[0]).all()):
            seen_m[s - 1] = False  # the fill does not reach this end: leave it alone
        if e < T and not (ok[-1] and np.isfinite(ends[1]).all()):
            seen_m[e] = False
        return f + end_correction(self.pos[:, m], seen_m, s, e, np.nan_to_num(ends))

    # ------------------------------------------------------------ one gap
    def fill(self, m, s, e) -> tuple[GapFill, np.ndarray | None]:
        """The report entry and the values (NaN rows left missing) of one real gap."""
        label, n = self.labels[m], e - s
        if n == self.T:
            return GapFill(label, s, n, reason="never measured"), None
        cands, donors = self.candidates(m, s, e, self.seen)
        if not cands:
            return GapFill(label, s, n, reason=self._why_not(s, e)), None
        names = sorted(cands)
        weights, rmse = self.weigh(m, s, e, names, cands)
        complete = sorted(k for k, v in cands.items() if np.isfinite(v).all())
        backup = None
        if complete and len(complete) < len(names):
            # Where a fill stops part-way, the complete ones carry on: with the weights
            # that are best for them alone.
            backup, rmse_c = self.weigh(m, s, e, complete, cands)
            every = np.isfinite(np.stack(list(cands.values()))).all(axis=(0, 2)).mean()
            if rmse is not None and rmse_c is not None:
                rmse = float(np.sqrt(every * rmse ** 2 + (1 - every) * rmse_c ** 2))
        values = combine(cands, weights, backup)
        unfilled = int(np.isnan(values).any(axis=1).sum())
        if unfilled == n:
            return GapFill(label, s, n, reason="too few donors in any frame"), None
        families = {k.split(":")[0] for k, w in weights.items() if w > 1e-3}
        method = families.pop() if len(families) == 1 else "combined"
        return GapFill(label, s, n, method,
                       {k: round(float(v), 4) for k, v in weights.items()},
                       rmse, donors, unfilled=unfilled,
                       reason="too few donors in some frames" if unfilled else ""), values

    def _why_not(self, s, e) -> str:
        n = e - s
        if (s == 0 or e == self.T) and not self.extrapolate:
            return "at a trial end, no donors"
        if self.max_gap is not None and n > self.max_gap:
            return "longer than max_gap, no donors"
        if self.max_donor_gap is not None and n > self.max_donor_gap:
            return "longer than max_donor_gap"
        return "no donors, too few samples around"

    # ------------------------------------------------------------ weights
    def weigh(self, m, s, e, names, cands=None) -> tuple[dict, float | None]:
        """Non-negative weights (sum 1) minimising the error on hidden measured
        stretches, and the expected error; given the gap's candidates ``cands``, that
        error is corrected by how much more they disagree in the gap than on the
        stretches (:meth:`_harder`)."""
        n = e - s
        if n <= 2 and any(k.startswith("spline") for k in names):
            # One or two frames: the splines are within the noise; not worth a test.
            spl = [k for k in names if k.startswith("spline")]
            return {k: (1.0 / len(spl) if k in spl else 0.0) for k in names}, None
        # This gap's own situation: its length, and every other marker missing during
        # it, in the same frames.
        near = self.near(m)
        co = tuple(int(c) for c in np.flatnonzero(~self.seen[s:e].all(axis=0))
                   if c != m and c in near)
        pattern = self.seen[s:e, list(co)]
        span = slice(max(s - 1, 0), min(e + 1, self.T))
        visible = tuple(int(c) for c in np.flatnonzero(self.seen[span].all(axis=0))
                        if c in near)
        # (Below MIN_LIMB_GAP no candidate depends on more than the marker's own
        # cluster and first donors, whose absence ``co`` holds.)
        limb = n >= MIN_LIMB_GAP
        sit = self.situation(m, s, e, self.seen) if limb else ((), ())
        key = (m, s, n, co, pattern.tobytes(), visible if limb else (), sit)
        cv = self._cached(("cv", key), lambda: self._cross_validate(m, s, n, co, pattern,
                                                                    visible, sit))
        errors = None
        if cv is not None and all(k in cv[RAW] for k in names):
            # the errors scaled for the weights, and less clipped for the expected error
            raw = {k: cv[RAW][k] for k in names}
            errors, wide = (np.stack([v[k] for k in names], axis=1)
                            for v in (scaled(raw, cv[RATIO], BEND_CLIP),
                                      scaled(raw, cv[RATIO], CALIBRATION_CLIP)))
            ok = np.isfinite(errors).all(axis=1)
            errors, wide, win = errors[ok], wide[ok], cv[WINDOW][ok]
            errors = errors if errors.size else None
        if errors is None:
            if len(names) == 1:
                return {names[0]: 1.0}, None
            inv = {k: 1.0 / PRIOR_RMSE.get(k, 0.0005 * n) ** 2 for k in names}
            total = sum(inv.values())
            return {k: v / total for k, v in inv.items()}, None
        # A candidate far worse than the best on the hidden stretches is left out: its
        # errors are heavy-tailed (a spline over a long gap), and a weight that its
        # correlations earn on a few stretches is a gamble on the real gap.
        rms = np.sqrt(np.mean(errors ** 2, axis=0))
        keep = rms <= PRUNE * rms.min() + 1e-6
        w_keep, mse = best_weights(errors[:, keep])
        ids = np.unique(win)
        rmse = self._loo(wide[:, keep], win, ids) if ids.size >= 2 else float(np.sqrt(3 * mse))
        w = np.zeros(len(names))
        w[keep] = w_keep
        if cands is not None:
            near = [k for k, r in zip(names, rms) if r <= SPREAD_PRUNE * rms.min() + 1e-6]
            rmse = self._harder(rmse, cands, dict(zip(names, w)), near, cv)
        return dict(zip(names, w)), max(rmse, np.sqrt(3) * self.noise(m))

    @staticmethod
    def _harder(rmse, cands, weights, names, cv) -> float:
        """``rmse`` corrected by the candidates' disagreement.

        The spread of the candidates ``names`` around their weighted mean, in the gap
        and on each hidden stretch, tells how much harder the gap is than the
        stretches, which cannot reproduce its motion: the expected error is scaled by
        the square root of their ratio (0.2-10), and is at least :data:`SPREAD_FLOOR`
        of the gap's spread. On the limb occlusions of ``make bench`` this brings the
        gaps whose actual error is within 0.5-2x of the expected from 65 to 75 %.
        """
        def spread(values: dict) -> float:
            ks = [k for k in names if k in values and np.isfinite(values[k]).all()]
            if len(ks) < 2:
                return np.nan
            w = np.array([weights.get(k, 0.0) for k in ks])
            w = w / w.sum() if w.sum() > 0 else np.full(len(ks), 1.0 / len(ks))
            x = np.stack([values[k].reshape(-1, 3) for k in ks])  # (K, samples, 3)
            d = x - np.einsum("k,kic->ic", w, x)
            return float(np.sqrt(np.mean(np.sum(d ** 2, axis=-1))))

        gap = spread(cands)
        raw, win = cv[RAW], cv[WINDOW]
        stretches = np.array([spread({k: v[win == j] for k, v in raw.items()})
                              for j in np.unique(win)])
        stretches = stretches[np.isfinite(stretches)]
        if not np.isfinite(gap) or not stretches.size or gap <= 0:
            return rmse
        ratio = gap / max(float(np.sqrt(np.mean(stretches ** 2))), 1e-12)
        return max(rmse * float(np.sqrt(np.clip(ratio, 0.2, 10.0))), SPREAD_FLOOR * gap)

    @staticmethod
    def _loo(errors, win, ids) -> float:
        """The typical error (3D RMSE, m) of the weighted fill on a hidden stretch, the
        weights learned on the others (all the stretches at once): the geometric mean
        over the stretches (a gap's error is one draw; the pooled RMSE is dominated by
        the worst stretch)."""
        onehot = win[None, :] == ids[:, None]  # (stretches, samples)
        # each stretch's second moments of the candidates' errors, (stretches, K, K)
        prod = np.einsum("js,sk,sl->jkl", onehot.astype(float), errors, errors)
        count = onehot.sum(axis=1)
        rest = (prod.sum(axis=0) - prod) / np.maximum(count.sum() - count, 1)[:, None, None]
        mse = np.array([np.mean((errors[onehot[j]] @ shrunk_weights(rest[j])[0]) ** 2)
                        for j in range(ids.size)])
        return float(np.exp(np.mean(0.5 * np.log(3 * mse + 1e-30))))

    def noise(self, m) -> float:
        """The marker's measurement noise per coordinate [m] (second differences)."""
        def make():
            ok = np.flatnonzero(self.seen[:, m])
            return noise_sd(self.pos[ok[:5000], m]) if ok.size >= 5 else 0.0
        return self._cached(("noise", m), make)

    def _cross_validate(self, m, s, n, co, pattern, visible, sit) -> dict | None:
        """Errors of every candidate on hidden stretches: ``{RAW: name -> (samples,)
        unscaled, NaN where that candidate had no value; WINDOW: each sample's stretch;
        RATIO: each sample's ratio of the motion's departure from an interpolation
        (:meth:`_bend`), in the gap against on its stretch}`` (:func:`scaled` applies it).

        In each stretch the marker is hidden, and the markers ``co`` that are missing
        during the real gap are hidden in the same frames (``pattern``, shape
        (n, len(co)), True where seen). The stretches are chosen, where the trial has
        them, where those markers and the ones ``visible`` throughout the real gap are
        all measured, so that every candidate meets the gap's own situation; else where
        the marker's first donors are, else anywhere the marker is measured. The
        kinematic and whole-body fills are built from the real gap's ``sit`` (see
        :meth:`situation`) where it is measured, else from the stretch's own.
        """
        raw: dict[str, list] = {}
        scales: list[float] = []
        seen0 = self.seen
        prefs = [seen0[:, list(set(co) | set(visible) | set(sit[1]))].all(axis=1)]
        present = [c for c in self.relevant(m) if c not in co]
        if present:
            prefs.append(seen0[:, present].all(axis=1))
        starts = windows(seen0[:, m], n, self.cv_windows, self.half, also=prefs,
                         gap=(s, s + n))
        left, right = context(seen0[:, m], s, n)
        # Proxies with the cubic's samples around the gap and every stretch where there
        # are such, else measured throughout them only (and the straight line).
        every = [s, *starts]
        proxies = self._proxies(m, every, n, margin=CUBIC_CONTEXT)
        fits = self._cubic_contexts(proxies, every, n) if proxies else None
        if fits is None:
            proxies, fits = self._proxies(m, every, n), [None] * len(every)
        bend = self._bend(proxies, s, n, fits[0]) if proxies else None
        for w, fit in zip(starts, fits[1:]):
            seen = seen0.copy()
            seen[w:w + n, list(co)] &= pattern
            seen[w:w + n, m] = False
            # As much of the marker's own trajectory around the stretch as around the gap.
            if left < MAX_CONTEXT and w - left - 1 >= 0:
                seen[w - left - 1, m] = False
            if right < MAX_CONTEXT and w + n + right < self.T:
                seen[w + n + right, m] = False
            own = seen[max(w - 1, 0):w + n + 1, list(sit[1])].all() if sit[1] else False
            cands, _ = self.candidates(m, w, w + n, seen, part=0 if w < self.half else 1,
                                       situation=sit if own else None)
            truth = self.pos[w:w + n, m]
            # An interpolation's error grows with how far the motion departs from what
            # it draws over the stretch: measured on visible neighbours, in the
            # stretch and in the real gap, and the ratio applied.
            scale = 1.0
            if bend is not None:
                scale = float(bend / max(self._bend(proxies, w, n, fit), 1e-6))
            count = len(scales)
            for name in set(raw) | set(cands):
                e = (cands[name] - truth).ravel() if name in cands else np.full(3 * n, np.nan)
                raw.setdefault(name, [np.full(3 * n * count, np.nan)] if count else []).append(e)
            scales.append(scale)
        if not raw:
            return None
        return {RAW: {k: np.concatenate(v) for k, v in raw.items()},
                WINDOW: np.repeat(np.arange(len(scales)), 3 * n),
                RATIO: np.repeat(np.array(scales), 3 * n)}

    def _proxies(self, m, starts, n, count: int = 3, margin: int = 1) -> list[int]:
        """The first ``count`` markers (by distance stability to ``m``) measured
        throughout every one of the stretches of ``n`` frames at ``starts`` and
        ``margin`` frames on each side."""
        ok = np.ones(self.M, dtype=bool)
        for a in starts:
            ok &= self.seen[max(a - margin, 0):min(a + n + margin, self.T)].all(axis=0)
        return [int(c) for c in self.ranking(m)[0] if ok[c]][:count]

    def _cubic_contexts(self, cols, starts, n) -> list[np.ndarray] | None:
        """The frames the cubic of :meth:`_bend` is fitted to, for each stretch of ``n``
        frames at ``starts`` (the gap's and its hidden stretches'):
        :data:`CUBIC_CONTEXT` on each side. None (the straight line for all) for gaps
        of :data:`CUBIC_BEND_MAX` frames or more, or where the trial or the markers
        ``cols`` do not measure them around every stretch: one reference for all, or
        their ratio would compare a cubic's departure with a line's."""
        if n >= CUBIC_BEND_MAX:
            return None
        k, out = CUBIC_CONTEXT, []
        for a in starts:
            if a - k < 0 or a + n + k > self.T:
                return None
            ctx = np.r_[a - k:a, a + n:a + n + k]
            if not self.seen[np.ix_(ctx, cols)].all():
                return None
            out.append(ctx)
        return out

    def _bend(self, cols, a, n, fit: np.ndarray | None = None) -> float:
        """RMS departure [m] of the markers ``cols`` over frames [a, a + n) from what an
        interpolation across them would draw: given the frames ``fit`` (from
        :meth:`_cubic_contexts`), the cubic fitted to them, else the straight line
        between the samples just before and just after."""
        if fit is not None:
            cubic = np.einsum("nk,kmc->nmc", _cubic_across(CUBIC_CONTEXT, n),
                              self.pos[fit][:, cols])
            d = self.pos[a:a + n][:, cols] - cubic
            return float(np.sqrt(np.mean(np.sum(d ** 2, axis=-1))))
        lo, hi = max(a - 1, 0), min(a + n, self.T - 1)
        x = self.pos[lo:hi + 1][:, cols]
        lam = np.linspace(0.0, 1.0, x.shape[0])[:, None, None]
        line = (1 - lam) * x[0] + lam * x[-1]
        return float(np.sqrt(np.mean(np.sum((x - line) ** 2, axis=-1))))


@functools.lru_cache(maxsize=1024)
def _cubic_across(k: int, n: int) -> np.ndarray:
    """Weights, shape (n, 2k), that evaluate over a gap of ``n`` frames the cubic fitted
    by least squares to ``k`` samples on each side of it."""
    x = np.r_[np.arange(-k, 0), np.arange(n, n + k)] / (n + 1.0)
    W = np.vander(np.arange(n) / (n + 1.0), 4) @ np.linalg.pinv(np.vander(x, 4))
    W.flags.writeable = False
    return W


def scaled(errors: dict, ratio: np.ndarray, clip: float) -> dict:
    """Cross-validated ``errors`` (name -> (samples,)) scaled by how much more the motion
    departs from an interpolation in the gap than on each sample's stretch (``ratio``,
    clipped to 0.2-``clip``): an interpolation's (:data:`INTERPOLATING`) by the ratio,
    the others' (rigid, low-rank, body) by its square root: skin and joint centres move
    more when the limb does, but they follow it."""
    per = np.clip(ratio, 0.2, clip)
    return {k: e * (per if k.split(":")[0] in INTERPOLATING else np.sqrt(per))
            for k, e in errors.items()}


def combine(cands: dict, weights: dict, backup: dict | None = None) -> np.ndarray:
    """Weighted mean of the candidates, without steps where some of them stop.

    A candidate may be NaN in frames (a rigid fill where too few donors are seen). In
    the frames where every candidate has a value the weighted mean is used; elsewhere
    the mean of the candidates complete over the whole gap (with the weights
    ``backup``, by default ``weights``), shifted linearly to meet the first on each
    side, so the result stays continuous. NaN remains only in frames that no candidate
    reaches (when none is complete).
    """
    names = list(cands)
    stack = np.stack([cands[k] for k in names])  # (K, n, 3)
    w = np.array([max(weights[k], 1e-6) for k in names])
    have = np.isfinite(stack).all(axis=2)  # (K, n)
    every = have.all(axis=0)
    out = np.einsum("k,knc->nc", w, np.where(have[..., None], stack, 0.0))
    with np.errstate(invalid="ignore"):  # frames no candidate reaches: NaN, set below
        out /= np.where(have, w[:, None], 0.0).sum(axis=0)[:, None]
    if every.all():
        return out
    full = have.all(axis=1)
    if not full.any():
        out[~have.any(axis=0)] = np.nan
        return out
    if backup is not None:
        w = np.array([max(backup.get(k, 0.0), 1e-6) for k in names])
    wf = w * full
    carry = np.einsum("k,knc->nc", wf, np.nan_to_num(stack)) / wf.sum()
    out[~every] = np.nan
    last = every.size - 1
    for _, a, length in gap_runs(~every[:, None]):
        b = a + length
        ends = carry[[max(a - 1, 0), min(b, last)]]
        out[a:b] = carry[a:b] + end_correction(out, every, a, b, ends)
    return out


def context(seen_m: np.ndarray, s: int, n: int) -> tuple[int, int]:
    """Measured frames next to gap [s, s + n) of a marker (``seen_m``, shape (T,)) on
    each side, up to :data:`MAX_CONTEXT`: a trial's end or another gap stops them."""
    idx = measured_context(seen_m, s, s + n, MAX_CONTEXT)
    left = int(np.count_nonzero(idx < s))
    return left, int(idx.size) - left


def windows(seen_m: np.ndarray, n: int, k: int, half: int, also=(),
            gap: tuple[int, int] | None = None) -> np.ndarray:
    """Up to ``k`` starts of measured stretches of ``n`` frames, each with a measured
    frame on both sides and entirely within one half of the trial.

    The stretches are also kept within the frames where the first of the masks
    ``also`` (each shape (T,)) holds that leaves room for ``k`` separate stretches; if
    none does, the one (or none) that leaves the most. Given the real ``gap`` (start,
    stop), half of them are the nearest to it (the same phase of the movement) that
    leave the gap's own context alone, the others spread evenly over the trial; none
    overlap.
    """
    T = seen_m.shape[0]
    idx = np.arange(T)

    def starts_in(mask):
        ok = np.zeros(T, dtype=bool)
        room = 0
        for _, a, length in gap_runs(mask[:, None]):
            lo, hi = a + 1, a + length - n - 1  # inclusive range of valid starts
            if hi >= lo:
                ok[lo:hi + 1] = True
                room += (length - 2) // n
        return ok & ((idx + n <= half) | (idx >= half)), room

    options = [starts_in(seen_m & mask) for mask in also] + [starts_in(seen_m)]
    ok = next((o for o, room in options if room >= k and o.any()), None)
    if ok is None:
        ok = max(options, key=lambda o: (o[1], o[0].any()))[0]
    if gap is not None:
        ctx = int(np.clip(n, 10, 60))  # the splines' context on each side
        ok = ok & ((idx + n + ctx <= gap[0]) | (idx >= gap[1] + ctx))
    valid = np.flatnonzero(ok)
    if valid.size == 0:
        return valid
    spread = valid[np.round(np.linspace(0, valid.size - 1, k + 2)[1:-1]).astype(int)]
    order = list(spread)
    if gap is not None:
        nearest = valid[np.argsort(np.abs(valid - gap[0]), kind="stable")]
        order = [v for pair in zip(nearest, spread) for v in pair] + list(nearest[len(spread):])
    chosen: list[int] = []
    for v in order:
        if all(abs(int(v) - c) >= n for c in chosen):
            chosen.append(int(v))
            if len(chosen) == k:
                break
    return np.array(sorted(chosen), dtype=np.int64)


def best_weights(errors: np.ndarray) -> tuple[np.ndarray, float]:
    """Weights of candidates with errors ``errors``, shape (samples, candidates), and
    the mean squared error of their weighted mean (:func:`shrunk_weights` on the
    errors' second moments)."""
    return shrunk_weights(errors.T @ errors / max(errors.shape[0], 1))


def shrunk_weights(cov: np.ndarray) -> tuple[np.ndarray, float]:
    """Non-negative weights summing to one that minimise ``w @ C @ w``, with ``C`` the
    candidates' error covariance ``cov`` shrunk by :data:`SHRINK` toward its diagonal,
    and the mean squared error of the weighted mean, ``w @ cov @ w``.

    Learned on four stretches, the full covariance fits their noise (NNLS on it: a
    noisy rigid head 1.8 mm against 1.3), and the diagonal alone gives correlated
    candidates (the three splines) too much weight together; halfway between pays on
    both. Candidates whose optimal weight comes out negative are dropped together and
    the rest solved again (within 0.03 % of the exact constrained minimum on 20,000
    random cases).
    """
    var = np.diag(cov).copy()
    if not (var > 0).all():  # an exact candidate takes it all
        w = (var <= 0) / max(int((var <= 0).sum()), 1)
        return w, 0.0
    scale = float(var.mean())  # solved on a scale of one: no overflow at tiny errors
    C = ((1 - SHRINK) * cov + SHRINK * np.diag(var)) / scale
    active = np.ones(var.size, dtype=bool)
    while active.any():
        w = np.zeros(var.size)
        x = np.linalg.solve(C[np.ix_(active, active)], np.ones(int(active.sum())))
        if not (np.isfinite(x).all() and x.sum() > 0):
            break
        w[active] = x / x.sum()
        if (w >= 0).all():
            return w, float(w @ cov @ w)
        active &= w > 0
    w = (1.0 / var) / np.sum(1.0 / var)  # inverse-variance, which cannot fail
    return w, float(w @ cov @ w)

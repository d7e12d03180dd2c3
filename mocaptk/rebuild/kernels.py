"""The causal gap filler's per-frame step, compiled (numba): :class:`.causal.CausalFiller`
calls it once a frame, off-line (:func:`.causal.fill_causal`) and in real time alike.

The filler's state lives in :class:`State`'s arrays, updated in place. What the step
does is described in :mod:`.causal`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .report import FILL_CODES

CAUSAL, RIGID = FILL_CODES["causal"], FILL_CODES["rigid"]


class State(NamedTuple):
    """The filler's memory (M markers, C clusters)."""

    last: np.ndarray        # (M, 3) last output
    prev: np.ndarray        # (M, 3) last measurement
    prev_seen: np.ndarray   # (M,) bool: seen in the last frame
    vel: np.ndarray         # (M, 3) velocity estimate per frame
    gap: np.ndarray         # (M,) frames missing so far
    offset: np.ndarray      # (M, 3) estimate minus measurement of a returning marker
    blend_left: np.ndarray  # (M,) frames of its fade still to go
    ref: np.ndarray         # (C, M, 3) the last frame each cluster was whole
    ref_age: np.ndarray     # (C,) frames since then
    rigid_offset: np.ndarray  # (M, 3) a rigid fill's deformation carried from the start
    filled: np.ndarray      # (M,) int8 the last frame's fill codes
    steady: np.ndarray      # (1,) bool: the last frame whole and nothing blending back


def new_state(M: int, C: int) -> State:
    return State(np.full((M, 3), np.nan), np.full((M, 3), np.nan), np.zeros(M, np.bool_),
                 np.zeros((M, 3)), np.zeros(M, np.int64), np.zeros((M, 3)),
                 np.zeros(M, np.int64), np.full((C, M, 3), np.nan), np.zeros(C, np.int64),
                 np.zeros((M, 3)), np.zeros(M, np.int8), np.zeros(1, np.bool_))


@njit(cache=True)
def _finite_row(x, m):
    return math.isfinite(x[m, 0]) and math.isfinite(x[m, 1]) and math.isfinite(x[m, 2])


@njit(cache=True)
def _kabsch_place(ref, cur, w, target):  # pragma: no cover - compiled
    """Where ``ref[target]`` goes when the points ``ref`` (M, 3) with weights ``w`` (M,)
    are fitted onto ``cur`` (least squares rotation and translation, Kabsch's SVD)."""
    M = ref.shape[0]
    total = 0.0
    for m in range(M):
        total += w[m]
    total = max(total, 1e-300)
    rc = np.zeros(3)
    cc = np.zeros(3)
    for m in range(M):
        if w[m] > 0:
            wm = w[m] / total
            for k in range(3):
                rc[k] += wm * ref[m, k]
                cc[k] += wm * cur[m, k]
    H = np.zeros((3, 3))
    for m in range(M):
        if w[m] > 0:
            wm = w[m] / total
            for i in range(3):
                a = wm * (ref[m, i] - rc[i])
                for j in range(3):
                    H[i, j] += a * (cur[m, j] - cc[j])
    U, _, Vt = np.linalg.svd(H)
    V = Vt.T.copy()
    d = np.linalg.det(V @ U.T)
    if d < 0:
        V[:, 2] *= -1.0
    elif d == 0:
        V[:, 2] *= 0.0
    R = V @ U.T
    out = np.empty(3)
    for i in range(3):
        out[i] = cc[i] + R[i, 0] * (ref[target, 0] - rc[0]) + R[i, 1] * (
            ref[target, 1] - rc[1]) + R[i, 2] * (ref[target, 2] - rc[2])
    return out


@njit(cache=True)
def _rigid(idx, x, seen, members, ref, clusters, choose):  # pragma: no cover - compiled
    """Rigid estimates (K, 3) of markers ``idx`` in frame ``x`` (NaN where none is
    possible), each from its cluster with the most visible donors (at least three) when
    ``choose``, else from ``clusters`` (K,), which is updated to the clusters used (-1
    for none)."""
    K, C, M = idx.size, members.shape[0], members.shape[1]
    est = np.full((K, 3), np.nan)
    if C == 0 or K == 0:
        clusters[:] = -1
        return est
    if choose:
        count = np.zeros(C, np.int64)
        for c in range(C):
            for m in range(M):
                if members[c, m] and seen[m]:
                    count[c] += 1
        for k in range(K):
            best, arg = -2, 0
            for c in range(C):
                s = count[c] if members[c, idx[k]] and math.isfinite(ref[c, idx[k], 0]) else -1
                if s > best:
                    best, arg = s, c
            clusters[k] = arg if best >= 3 else -1
    any_good = False
    any_enough = False
    w = np.zeros(M)
    for k in range(K):
        c = clusters[k]
        if c < 0:
            continue
        any_good = True
        n = 0
        for m in range(M):
            w[m] = 1.0 if (members[c, m] and seen[m] and m != idx[k]) else 0.0
            n += int(w[m])
        if n < 3:
            continue
        any_enough = True
        est[k] = _kabsch_place(ref[c], x, w, idx[k])
    if any_good and not any_enough:
        for k in range(K):
            clusters[k] = -1
    return est


@njit(cache=True)
def causal_step(x, out, codes, st_last, st_prev, st_prev_seen, st_vel, st_gap, st_offset,
                st_blend_left, st_ref, st_ref_age, st_rigid_offset, st_filled, st_steady,
                members, blend_frames, decay, max_gap, alpha):  # pragma: no cover - compiled
    """One frame ``x`` (M, 3), NaN where missing, into ``out`` (filled) and ``codes``
    (what filled each marker); the state arrays (see :class:`State`) in place.
    ``max_gap`` < 0: no limit on extrapolation."""
    M, C = x.shape[0], members.shape[0]
    seen = np.empty(M, np.bool_)
    all_seen = True
    for m in range(M):
        seen[m] = _finite_row(x, m)
        all_seen = all_seen and seen[m]
    out[:] = x
    codes[:] = 0
    if st_steady[0] and all_seen:  # the common case: the same updates, no masks
        for m in range(M):
            for k in range(3):
                st_vel[m, k] = (1 - alpha) * st_vel[m, k] + alpha * (x[m, k] - st_prev[m, k])
        for c in range(C):
            st_ref[c] = x
            st_ref_age[c] = 0
        st_prev[:] = x
        st_last[:] = x
        st_filled[:] = 0
        return
    for m in range(M):
        if seen[m] and st_prev_seen[m]:
            for k in range(3):
                st_vel[m, k] = (1 - alpha) * st_vel[m, k] + alpha * (x[m, k] - st_prev[m, k])
    miss = ~seen
    n_miss = 0
    for m in range(M):
        n_miss += int(miss[m])
    if n_miss:
        _fill_missing(x, seen, miss, out, codes, st_last, st_vel, st_gap, st_blend_left,
                      st_ref, st_ref_age, st_rigid_offset, st_filled, members, decay, max_gap)
    back = np.flatnonzero(seen & (st_gap > 0))
    if back.size:  # a marker returns: start fading this frame's estimate onto it
        est = np.empty((back.size, 3))
        for j in range(back.size):
            m = back[j]
            for k in range(3):
                est[j, k] = st_last[m, k] + st_vel[m, k] * decay
        was = np.array([j for j in range(back.size) if st_filled[back[j]] == RIGID],
                       dtype=np.int64)
        if was.size:
            i = back[was]
            donors = seen.copy()
            donors[back] = False
            cl = np.empty(i.size, np.int64)
            r = _rigid(i, x, donors, members, st_ref, cl, True)
            for j in range(i.size):
                if _finite_row(r, j):
                    for k in range(3):
                        est[was[j], k] = r[j, k] + st_rigid_offset[i[j], k]
        for j in range(back.size):
            m = back[j]
            for k in range(3):
                e = est[j, k] - x[m, k]
                st_offset[m, k] = e if math.isfinite(e) else 0.0
            st_blend_left[m] = blend_frames
            st_vel[m] = 0.0  # the next velocity comes from measurements only
    any_blend = False
    for m in range(M):
        if seen[m] and st_blend_left[m] > 0:
            kk = st_blend_left[m] / (blend_frames + 1)
            for k in range(3):
                out[m, k] = x[m, k] + kk * st_offset[m, k]
            codes[m] = CAUSAL
            st_blend_left[m] -= 1
        any_blend = any_blend or st_blend_left[m] > 0
    for c in range(C):
        whole = True
        for m in range(M):
            if members[c, m] and miss[m]:
                whole = False
                break
        st_ref_age[c] += 1
        if whole:
            st_ref[c] = x
            st_ref_age[c] = 0
    for m in range(M):
        st_gap[m] = 0 if seen[m] else st_gap[m] + 1
        if seen[m]:
            st_prev[m] = x[m]
    st_prev_seen[:] = seen
    st_last[:] = out
    st_filled[:] = codes
    st_steady[0] = all_seen and not any_blend


@njit(cache=True)
def _fill_missing(x, seen, miss, out, codes, st_last, st_vel, st_gap, st_blend_left, st_ref,
                  st_ref_age, st_rigid_offset, st_filled, members,
                  decay, max_gap):  # pragma: no cover - compiled
    idx = np.flatnonzero(miss)
    cl = np.empty(idx.size, np.int64)
    est = _rigid(idx, x, seen, members, st_ref, cl, True)
    rigid = np.zeros(x.shape[0], np.bool_)
    ok = np.array([j for j in range(idx.size) if _finite_row(est, j)], dtype=np.int64)
    if ok.size:
        i, c = idx[ok], cl[ok]
        new = np.array([j for j in range(i.size)
                        if st_filled[i[j]] != RIGID and st_ref_age[c[j]] > 0], dtype=np.int64)
        for j in range(i.size):
            if st_filled[i[j]] != RIGID:
                st_rigid_offset[i[j]] = 0.0
        if new.size:
            # Carry the cluster's deformation at the last frame, so the switch does not
            # jump: the same cluster placed the marker there with this error.
            last_seen = np.empty(x.shape[0], np.bool_)
            for m in range(x.shape[0]):
                last_seen[m] = _finite_row(st_last, m)
            cn = c[new].copy()
            prev = _rigid(i[new], st_last, last_seen, members, st_ref, cn, False)
            for j in range(new.size):
                m = i[new[j]]
                for k in range(3):
                    off = st_last[m, k] - prev[j, k]
                    st_rigid_offset[m, k] = off if math.isfinite(off) else 0.0
        for j in range(i.size):
            m = i[j]
            for k in range(3):
                out[m, k] = est[ok[j], k] + st_rigid_offset[m, k]
            codes[m] = RIGID
            rigid[m] = True
    for m in range(x.shape[0]):
        if miss[m] and not rigid[m]:
            finite = True
            for k in range(3):
                st_vel[m, k] *= decay
                e = st_last[m, k] + st_vel[m, k]
                if max_gap >= 0 and st_gap[m] >= max_gap:
                    e = np.nan
                out[m, k] = e
                finite = finite and math.isfinite(e)
            codes[m] = CAUSAL if finite else 0
        if miss[m]:
            st_blend_left[m] = 0

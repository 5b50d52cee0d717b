"""The in-range spans of a solution curve's pieces: where lo <= da <= hi on each monotone piece.

A monotone piece meets an aileron range in one interval, whose ends are the piece's ends or where da
equals lo or hi. Those crossings are real roots of N(p, target) (one polynomial per target, every
curve and target of a batch in one :func:`pss.core.polynomial.roots.real_roots_many` call), assigned to the
piece whose interval and sheet hold them; Illinois bracketing and a sampled search are the
fallbacks where rounding hides a root.
"""

from __future__ import annotations

import numpy as np

from .curve import NODE_GAP, SolutionCurve
from .roots import _polyadd, illinois, real_roots_many


def _da_rows(curves: list, owner: np.ndarray, x: np.ndarray, sheet: np.ndarray) -> np.ndarray:
    """da of curve ``curves[owner[j]]`` at the points x[j] (rows of x) on ``sheet[j]``: one
    :meth:`SolutionCurve.da_of_p` call per curve on all its rows (elementwise, so the same values as
    one call per row). ``sheet`` broadcasts against x's rows (e.g. shape (n, 1) for 2-D x)."""
    out = np.empty(np.shape(x))
    if len(curves) == 1:
        c = curves[0]
        out[...] = c.da_of_p(x, 0 if c.affine else sheet)
        return out
    group = {}  # a curve listed more than once is still evaluated once
    for o, c in enumerate(curves):
        group.setdefault(id(c), (c, []))[1].append(o)
    gid = np.empty(len(curves), int)
    for g, (c, os_) in enumerate(group.values()):
        gid[os_] = g
    row_g = gid[owner]
    for g, (c, _) in enumerate(group.values()):
        sel = row_g == g
        if np.any(sel):
            out[sel] = c.da_of_p(x[sel], 0 if c.affine else sheet[sel])
    return out


def _span_ends(curve: SolutionCurve, R: float):
    """The pieces within |p| <= R, their sheets, ends moved in by ~1e-12 (to where da is finite) and
    da there: what every aileron range's :func:`_spans` starts from (the labels' range and the one
    asked for), computed once per curve and bound. None if no piece reaches into |p| <= R."""
    return _span_ends_many([(curve, R)])[0]


def _span_ends_many(items: list) -> list:
    """:func:`_span_ends` of several (curve, R): the ones not yet memoised share one da evaluation
    per curve (both ends of every piece at once)."""
    out: list = [None] * len(items)
    todo = []  # (item, pieces)
    same: dict = {}  # (curve, R) met again in this call -> its first item
    for i, (curve, R) in enumerate(items):
        memo = curve.__dict__.setdefault("_span_ends_memo", {})  # emptied when the pieces change
        key = float(R)
        if key in memo:
            out[i] = memo[key]
            continue
        if (id(curve), key) in same:
            continue
        same[(id(curve), key)] = i
        pcs = [pc for pc in curve.pieces if max(pc.p_lo, -R) < min(pc.p_hi, R)]
        if not pcs:
            memo[key] = None
            continue
        todo.append((i, pcs))
    if not todo:
        return out
    curves, xs, shs, own, meta = [], [], [], [], []
    for t, (i, pcs) in enumerate(todo):
        curve, R = items[i]
        a = np.array([max(pc.p_lo, -R) for pc in pcs])
        b = np.array([min(pc.p_hi, R) for pc in pcs])
        sheet = np.array([pc.sheet for pc in pcs])
        w = b - a
        eps = np.minimum(1e-12 * (1 + np.maximum(np.abs(a), np.abs(b))), 1e-3 * w)
        a_in, b_in = a + eps, b - eps
        # at a node da is rounding noise (or NaN) within ~1e-8: start just outside (curve.NODE_GAP)
        na, nb = curve.at_node(a), curve.at_node(b)
        a_in = np.where(na, a + np.minimum(NODE_GAP * (1 + np.abs(a)), 0.25 * w), a_in)
        b_in = np.where(nb, b - np.minimum(NODE_GAP * (1 + np.abs(b)), 0.25 * w), b_in)
        meta.append((sheet, eps, a_in, b_in))
        curves.append(curve)
        xs.append(np.concatenate([a_in, b_in]))
        shs.append(np.concatenate([sheet, sheet]))
        own.append(np.full(2 * len(pcs), t))
    f_all = _da_rows(curves, np.concatenate(own), np.concatenate(xs), np.concatenate(shs))
    pos = 0
    for t, (i, pcs) in enumerate(todo):
        curve, R = items[i]
        sheet, eps, a_in, b_in = meta[t]
        n = len(pcs)
        fa, fb = f_all[pos: pos + n].copy(), f_all[pos + n: pos + 2 * n].copy()
        pos += 2 * n
        bad_a, bad_b = np.flatnonzero(~np.isfinite(fa)), np.flatnonzero(~np.isfinite(fb))
        if len(bad_a) or len(bad_b):  # rounding at a discriminant root: step inside (both ends at once)
            bad = np.concatenate([bad_a, bad_b])
            lo_end = np.arange(len(bad)) < len(bad_a)
            x_ = curve.finite_ends([pcs[k] for k in bad], lo_end, np.full(len(bad), R)) \
                + np.where(lo_end, 1.0, -1.0) * eps[bad]
            f_ = curve.da_of_p(x_, 0 if curve.affine else sheet[bad])
            a_in[bad_a], fa[bad_a] = x_[: len(bad_a)], f_[: len(bad_a)]
            b_in[bad_b], fb[bad_b] = x_[len(bad_a):], f_[len(bad_a):]
        curve.__dict__["_span_ends_memo"][float(R)] = out[i] = (pcs, sheet, a_in, b_in, fa, fb)
    for i, (curve, R) in enumerate(items):
        if out[i] is None:
            out[i] = curve.__dict__["_span_ends_memo"].get(float(R))
    return out


def _spans(curve: SolutionCurve, lo: float, hi: float, R: float) -> list:
    """[(piece, (p_a, p_b))]: the part of each piece where lo <= da <= hi (vectorised).

    A monotone piece meets the range in one interval; its ends are the piece's ends or where da
    equals lo or hi (Illinois on da(p) - target, to 1e-15). The batch of one of :func:`_spans_many`.
    """
    return _spans_many([(curve, lo, hi, R)])[0]


def _spans_many(items: list) -> list:
    """:func:`_spans` of several (curve, lo, hi, R) (curves of one airplane; a curve may come with
    several ranges): one :func:`real_roots_many` call for the crossing targets of every item
    (:func:`_crossings_many`), one da evaluation per curve and stage. Each item's spans are the
    ones it gets alone (the same elementwise operations on the same numbers)."""
    Es = _span_ends_many([(c, R) for c, _, _, R in items])
    out: list = [[] for _ in items]
    work = []  # (item, E, ok, p_lo, p_hi, kk, tt, end)
    for i, ((curve, lo, hi, R), E) in enumerate(zip(items, Es)):
        if E is None:
            continue
        pcs, sheet, a_in, b_in, fa, fb = E
        ok = (a_in < b_in) & np.isfinite(fa) & np.isfinite(fb)
        vmin, vmax = np.minimum(fa, fb), np.maximum(fa, fb)
        ok &= ~((vmax < lo) | (vmin > hi))
        inc = fb >= fa
        # p at the low-da and the high-da end of the in-range part
        p_lo = np.where(inc, a_in, b_in)
        p_hi = np.where(inc, b_in, a_in)
        # jobs (piece k, target, which end), in piece order, the low end first
        k_lo, k_hi = np.flatnonzero(ok & (vmin < lo)), np.flatnonzero(ok & (vmax > hi))
        kk = np.concatenate([k_lo, k_hi])
        end = np.concatenate([np.zeros(len(k_lo), int), np.ones(len(k_hi), int)])
        order = np.lexsort((end, kk))
        kk, end = kk[order], end[order]
        tt = np.where(end == 0, float(lo), float(hi))
        work.append((i, E, ok, p_lo, p_hi, kk, tt, end))
    jobs = [w for w in work if len(w[5])]
    if jobs:
        xs = _crossings_many([(items[i][0], kk, tt, E[1], E[2], E[3]) for i, E, _, _, _, kk, tt, _ in jobs])
        # a crossing found among the roots has a finite da there (its error was); only the bracketed
        # ones are checked, with one da call per curve
        fins = [np.ones(len(x), bool) for x in xs]
        curves, owner, xx, sh, lefts = [], [], [], [], []
        for t, ((i, E, ok, p_lo, p_hi, kk, tt, end), x) in enumerate(zip(jobs, xs)):
            left = np.flatnonzero(~np.isfinite(x))
            if not len(left):
                continue
            # no polynomial root on the piece (rounding at a near-double root): bracket
            curve = items[i][0]
            pcs, sheet, a_in, b_in, fa, fb = E
            g = lambda x_, idx, curve=curve, kl=kk[left], tl=tt[left], sheet=sheet: (  # noqa: E731
                curve.da_of_p(x_, 0 if curve.affine else sheet[kl[idx]]) - tl[idx])
            x[left] = illinois(g, a_in[kk[left]], b_in[kk[left]], fa[kk[left]] - tt[left],
                               fb[kk[left]] - tt[left], xtol=1e-15)
            curves.append(curve)
            owner.append(np.full(len(left), len(curves) - 1))
            xx.append(x[left])
            sh.append(sheet[kk[left]])
            lefts.append((t, left))
        if curves:
            with np.errstate(all="ignore"):  # elementwise: the values one call per job gave
                fin_left = np.isfinite(_da_rows(curves, np.concatenate(owner), np.concatenate(xx),
                                                np.concatenate(sh)))
            pos = 0
            for t, left in lefts:
                fins[t][left] = fin_left[pos: pos + len(left)]
                pos += len(left)
        for (i, E, ok, p_lo, p_hi, kk, tt, end), x, fin in zip(jobs, xs, fins):
            curve = items[i][0]
            pcs, sheet, a_in, b_in, fa, fb = E
            for k, t, e, xj, fj in zip(kk.tolist(), tt.tolist(), end.tolist(), x, fin.tolist()):
                if not fj:  # NaN inside: scalar path
                    xj = _solve_on_piece(curve, pcs[k], t, a_in[k], b_in[k])
                if e == 0:
                    p_lo[k] = xj
                else:
                    p_hi[k] = xj
    for i, E, ok, p_lo, p_hi, kk, tt, end in work:
        pcs = E[0]
        out[i] = [(pcs[k], (float(min(p_lo[k], p_hi[k])), float(max(p_lo[k], p_hi[k])))) for k in np.flatnonzero(ok)]
    return out


def _crossings(curve: SolutionCurve, kk: np.ndarray, tt: np.ndarray, sheet: np.ndarray, a_in: np.ndarray,
               b_in: np.ndarray) -> np.ndarray:
    """p where piece kk[j] (sheet, open interval (a_in, b_in)) reaches da = tt[j]; NaN if not found.

    For a fixed da the curve's points are the real roots of N(p, da) = N0 + da N1 + da^2 N2 (one
    polynomial per target, :func:`real_roots`, Newton-polished), so every crossing of every piece
    comes from one companion-matrix eigenvalue problem per target. A root belongs to the piece whose
    interval holds it and whose sheet gives da = target there (to 1e-9 of |da|). The batch of one
    of :func:`_crossings_many`.
    """
    return _crossings_many([(curve, kk, tt, sheet, a_in, b_in)])[0]


def _crossings_many(jobs: list) -> list:
    """:func:`_crossings` of several (curve, kk, tt, sheet, a_in, b_in): the polynomials of every
    (curve, target) in one :func:`real_roots_many` call (each one's roots as alone), the
    candidate roots of every job in one padded table (a row per job, NaN padding after its
    target's roots, so a row's first best root is the one the unpadded row gives), evaluated with
    one da call per curve."""
    polys, key_of = [], {}
    per_job = []  # per job: (targets, their polynomial indices)
    fresh: dict = {}  # curve id -> (curve, new targets)
    for curve, kk, tt, sheet, a_in, b_in in jobs:
        targets = np.unique(tt)
        ids = []
        for t in targets.tolist():
            key = (id(curve), t)
            if key not in key_of:
                key_of[key] = len(polys)
                polys.append(None)
                fresh.setdefault(id(curve), (curve, []))[1].append(t)
            ids.append(key_of[key])
        per_job.append((targets, ids))
    for curve, ts in fresh.values():
        for t in ts:
            polys[key_of[(id(curve), t)]] = _polyadd(_polyadd(curve.N0, t * curve.N1), t * t * curve.N2)
    all_roots = real_roots_many(polys)
    # one row per (job, piece-target pair)
    rows_x, rows_t, rows_lo, rows_hi, rows_sh, rows_own = [], [], [], [], [], []
    width = max((len(r) for r in all_roots), default=0)
    curves = [j[0] for j in jobs]
    for g, ((curve, kk, tt, sheet, a_in, b_in), (targets, ids)) in enumerate(zip(jobs, per_job)):
        X = np.full((len(kk), max(width, 1)), np.nan)
        for t, pid in zip(targets, ids):
            r = all_roots[pid]
            if len(r):
                X[tt == t, : len(r)] = r
        rows_x.append(X)
        rows_t.append(tt)
        rows_lo.append(a_in[kk])
        rows_hi.append(b_in[kk])
        rows_sh.append(sheet[kk])
        rows_own.append(np.full(len(kk), g))
    X = np.concatenate(rows_x)
    T = np.concatenate(rows_t)
    inside = (X > np.concatenate(rows_lo)[:, None]) & (X < np.concatenate(rows_hi)[:, None])
    with np.errstate(all="ignore"):
        err = np.abs(_da_rows(curves, np.concatenate(rows_own), X, np.concatenate(rows_sh)[:, None]) - T[:, None])
    err = np.where(inside & np.isfinite(err), err, np.inf)
    m = np.argmin(err, axis=1)
    hit = err[np.arange(len(X)), m] <= 1e-9 * (1 + np.abs(T))
    x_all = np.where(hit, X[np.arange(len(X)), m], np.nan)
    out, pos = [], 0
    for curve, kk, *_ in jobs:
        out.append(x_all[pos: pos + len(kk)].copy())
        pos += len(kk)
    return out


def _solve_on_piece(curve, pc, target, a_in, b_in):
    """da(p) = target on a piece with NaNs inside (rounding at a discriminant root): bracket on samples."""
    # scipy.optimize is imported only on this rare path: it is the largest import of the predictor's
    # start-up, which the linear path does not otherwise need
    from scipy.optimize import brentq

    g = lambda p: float(curve.da_of_p(p, pc.sheet)) - target  # noqa: E731
    xs = np.linspace(a_in, b_in, 4001)
    gs = curve.da_of_p(xs, pc.sheet) - target
    okk = np.isfinite(gs[:-1]) & np.isfinite(gs[1:]) & (np.sign(gs[:-1]) != np.sign(gs[1:]))
    if not np.any(okk):
        return float(xs[int(np.nanargmin(np.abs(gs)))])
    j = int(np.flatnonzero(okk)[0])
    return brentq(g, xs[j], xs[j + 1], xtol=1e-14, rtol=1e-14)

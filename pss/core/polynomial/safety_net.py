"""The solution curve's safety net: sampled monotonicity checks of every piece.

The pieces of :class:`pss.core.polynomial.curve.SolutionCurve` are monotone in da by construction (their ends
are the real roots of the fold polynomial, the poles and the discriminant). The net samples every
piece anyway; where da(p) reverses, it looks for a fold the polynomial roots missed there (polished
and verified like every fold, :func:`pss.core.polynomial.folds.verified_folds`) and splits the piece.
Expected to add nothing: a positive count means the roots missed a fold.
"""

from __future__ import annotations

import numpy as np

from .curve import SolutionCurve
from .folds import verified_folds


def _split_nonmonotone(curve: SolutionCurve, R: float, max_rounds: int = 2, da_max: float = np.inf) -> int:
    """Safety net: sample every piece; where da(p) is not monotone, look for a fold the polynomial
    roots missed there (polished and verified like every fold) and split the piece at it.

    Differences below 1e-10 of the piece's da span are rounding noise and ignored; a reversal that
    does not verify as a fold (a kink at a node, rounding next to a root of Q) is counted in
    ``curve.safety_rejected`` and leaves the piece alone. Returns the number of folds the net added
    (expected 0: a positive count means the polynomial roots missed a fold). The batch of one of
    :func:`_split_nonmonotone_many`.
    """
    return _split_nonmonotone_many([curve], [R], da_max, max_rounds)[0]


def _split_nonmonotone_many(curves: list, Rs, da_max: float = np.inf, max_rounds: int = 2) -> list:
    """:func:`_split_nonmonotone` of several curves (bounds ``Rs``): each round samples the pieces of
    every curve still refining and judges all their rows in one pass (:func:`_reversals`); the
    candidates are verified per curve. Each curve gets what it gets alone (its rows' samples and
    verdicts do not depend on the other rows). Returns the folds added per curve."""
    added, rejected = [0] * len(curves), [0] * len(curves)
    active = list(range(len(curves)))
    for _ in range(max_rounds):
        if not active:
            break
        found = _reversals([curves[i] for i in active], [Rs[i] for i in active], da_max)
        nxt = []
        for i, cands in zip(active, found):
            if not cands:  # no piece within the bound, or no reversal
                continue
            curve = curves[i]
            n_before = len(curve.verified["p"])
            ver = verified_folds(curve, cands)
            new = [x for x in ver["p"] if not np.any(np.abs(curve.breaks - x) <= 1e-12 * (1 + abs(x)))]
            if not new:
                rejected[i] += len(cands)
                continue
            curve.verified = ver
            added[i] += len(ver["p"]) - n_before
            curve.breaks = np.unique(np.concatenate([curve.breaks, new]))
            curve._build_pieces()
            nxt.append(i)
        active = nxt
    for curve, a, r in zip(curves, added, rejected):
        curve.safety_splits = a
        curve.safety_rejected = r
    return added


#: The safety net's samples on each piece (in the piece's span within the bound): 513 interior points.
_NET_U = np.linspace(0.0, 1.0, 515)[1:-1]


def _reversals(curves: list, Rs, da_max: float) -> list:
    """The safety net's sampling and verdicts for several curves: per curve, the list of (p, da)
    where a piece's sampled da first reverses (empty if none, or no piece within the bound).

    Every piece within |p| <= R is sampled at :data:`_NET_U`; the two sheets of a quadratic curve
    over one interval share their samples, so N0, N1, N2 and the discriminant are evaluated once
    per interval (elementwise, the same values) and only the root choice is made per sheet. A row
    counts where da is finite and within reach of the aileron range (|da| <= 2 da_max + 0.1: next
    to a pole da is huge and its rounding noise is too), over its longest such run (the first of
    equal ones); a reversal is a change of sign between differences above 1e-10 of the run's da
    span. Rows that count throughout come first, then the others, each in piece order.
    """
    u = _NET_U
    Vs, Ps, row_of = [], [], []  # per curve: da rows, p rows (per interval), row -> interval
    for curve, R in zip(curves, Rs):
        spans = [(pc, max(pc.p_lo, -R), min(pc.p_hi, R)) for pc in curve.pieces]
        spans = [(pc, a, b) for pc, a, b in spans if a < b]
        if not spans:
            Vs.append(np.zeros((0, len(u))))
            Ps.append(np.zeros((0, len(u))))
            row_of.append(np.zeros(0, int))
            continue
        ivl: dict = {}
        iu = np.array([ivl.setdefault((a, b), len(ivl)) for _, a, b in spans])
        a_, b_ = np.array(list(ivl)).T
        P = a_[:, None] + (b_ - a_)[:, None] * u
        with np.errstate(all="ignore"):
            if curve.affine:  # one sheet: the intervals are the pieces
                V = curve.da_of_p(P, 0)
                V = V if len(V) == len(iu) else V[iu]
            else:
                js = np.array([0 if pc.sheet > 0 else 1 for pc, _, _ in spans])
                V = curve.da_of_p(P[:, None, :], np.array([1, -1])[None, :, None])[iu, js]
        Vs.append(V)
        Ps.append(P)
        row_of.append(iu)
    V = np.concatenate(Vs)
    owner = np.concatenate([np.full(len(v), g) for g, v in enumerate(Vs)])
    rows = np.concatenate([np.arange(len(v)) for v in Vs])
    lim = 2.0 * da_max + 0.1
    with np.errstate(invalid="ignore"):  # a finite limit is failed by NaN and inf alike
        fin = np.abs(V) <= lim if np.isfinite(lim) else np.isfinite(V) & (np.abs(V) <= lim)
    n_fin = np.count_nonzero(fin, axis=1)
    whole = n_fin == V.shape[1]
    flagged = []  # (curve, whole first, row, j)
    w = np.flatnonzero(whole)
    if len(w):  # the usual case, one vectorised pass: rows finite throughout
        Vw = V[w]
        dv = np.diff(Vw, axis=1)
        thr = 1e-10 * (np.ptp(Vw, axis=1) + 1e-300)[:, None]
        # |dv| > thr with dv > 0, resp. < 0 (thr > 0): a reversal is both signs in a row
        up, down = dv > thr, dv < -thr
        for r in np.flatnonzero(np.any(up, axis=1) & np.any(down, axis=1)).tolist():
            big = up[r] | down[r]
            first_up = up[r][int(np.argmax(big))]
            j_ = int(np.argmax(down[r] if first_up else up[r]))  # first reversal: near an extremum
            flagged.append((owner[w[r]], 0, rows[w[r]], j_))
    part = np.flatnonzero(~whole & (n_fin >= 3))
    if len(part):  # the longest finite run of each other row, all at once
        F = fin[part]
        L = F.shape[1]
        edge = np.diff(np.pad(F.astype(np.int8), ((0, 0), (1, 1))), axis=1)
        r_s, c_s = np.nonzero(edge == 1)  # run starts, row-major: paired with the run ends below
        _, c_e = np.nonzero(edge == -1)
        length = c_e - c_s
        order = np.lexsort((c_s, -length, r_s))  # per row: longest first, the first of equal ones
        head = order[np.concatenate([[True], np.diff(r_s[order]) != 0])]
        s = np.zeros(len(part), int)
        e = np.zeros(len(part), int)
        s[r_s[head]], e[r_s[head]] = c_s[head], c_e[head]
        col = np.arange(L)
        inrun = (col >= s[:, None]) & (col < e[:, None])
        Vp = V[part]
        with np.errstate(invalid="ignore"):
            ptp = np.max(np.where(inrun, Vp, -np.inf), axis=1) - np.min(np.where(inrun, Vp, np.inf), axis=1)
            dv = np.diff(Vp, axis=1)
            thr = 1e-10 * (ptp + 1e-300)[:, None]
            valid = inrun[:, 1:] & inrun[:, :-1]
            up, down = valid & (dv > thr), valid & (dv < -thr)
        live = (e - s) >= 3
        for r in np.flatnonzero(live & np.any(up, axis=1) & np.any(down, axis=1)).tolist():
            big = up[r] | down[r]
            first_up = up[r][int(np.argmax(big))]
            j_ = int(np.argmax(down[r] if first_up else up[r]))  # first reversal
            flagged.append((owner[part[r]], 1, rows[part[r]], j_))
    out: list = [[] for _ in curves]
    for g, _, k, j_ in sorted(flagged, key=lambda f: (f[0], f[1], f[2])):
        out[g].append((float(Ps[g][row_of[g][k], j_]), float(Vs[g][k, j_])))
    return out

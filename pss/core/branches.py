"""Branches over an aileron range and their labels (I = basic, II, III, ...).

Labels are assigned once per (airplane, de, dr, degree) over |da| <= :data:`LABEL_DA` on the shared
curve (:func:`prepared_curve`), then restricted to the range asked for, so a branch keeps its numeral.

"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from .airplane import Airplane
from .memo import BatchMemo
from .bifurcations import bifurcations
from .curve import NEAR_Q0_TOL, SolutionCurve, _defined_at_q0
from .roots import _poly_scale
from .safety_net import _split_nonmonotone_many
from .spans import _spans_many
from .stability import DEFAULT_ATTRACTOR_GROWTH, _stability


ROMAN = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII", "XIII", "XIV", "XV",
         "XVI", "XVII", "XVIII", "XIX", "XX"]


#: Branch labels are assigned once per (airplane, de, dr, degree) over |da| <= LABEL_DA (rad) (or the
#: requested range if wider), then restricted, so that a branch keeps its numeral whatever range is
#: asked for. 90 degrees holds every aileron deflection a campaign uses.
LABEL_DA = math.pi / 2


#: The prepared curves (curve, root bound, labels) by (airplane, de, dr, degree, da_max).
_PREPARED = BatchMemo(256)


def prepared_curves(ap: Airplane, des, dr: float, degree: int = 5, da_max: float = LABEL_DA) -> list:
    """:func:`prepared_curve` for several elevator values ``des`` (rad) at once: one batch builds their
    curves (:meth:`SolutionCurve.many`), runs the safety net and finds their label spans, each curve
    identical, bit for bit, to the one built alone. Memoised per elevator value with the single call."""
    dr, da_max = float(dr), float(da_max)
    keys = [(ap, float(de), dr, degree, da_max) for de in des]

    def build(missing):
        curves = SolutionCurve.many(ap, [(de, dr, degree) for _, de, *_ in missing])  # fresh: refined below
        Rs = [c.root_bound(da_max) for c in curves]  # Fujiwara: every real solution with |da| <= da_max has |p| <= R
        _split_nonmonotone_many(curves, Rs, da_max=da_max)
        spans = _spans_many([(c, -da_max, da_max, R) for c, R in zip(curves, Rs)])
        return [(c, R, _label_spans(c, s, da_max)) for c, R, s in zip(curves, Rs, spans)]

    return _PREPARED.get_many(keys, build)


def prepared_curve(ap: Airplane, de: float, dr: float, degree: int = 5, da_max: float = LABEL_DA):
    """The solution curve refined by the safety net over |da| <= da_max, its root bound and labels.

    Returns (curve, R, labels). Memoised (:data:`_PREPARED`): callers must not modify the curve.
    """
    return prepared_curves(ap, (de,), dr, degree, da_max)[0]


prepared_curve.cache_clear = _PREPARED.cache_clear


@functools.lru_cache(maxsize=512)
def solution_labels(ap: Airplane, de: float, dr: float, degree: int = 5) -> dict:
    """Segment -> branch label of the shared curve (the labels :func:`branches` uses)."""
    return prepared_curve(ap, float(de), float(dr), degree, LABEL_DA)[2]


def solution_curve(ap: Airplane, de: float, dr: float, degree: int = 5) -> SolutionCurve:
    """The shared curve of :func:`prepared_curve` (the one whose segments the labels name)."""
    return prepared_curve(ap, float(de), float(dr), degree, LABEL_DA)[0]


def _fold_distance(curve: SolutionCurve, segs: list, counts) -> dict:
    """Segment -> number of folds (those at a da for which ``counts(da)``) between it and the basic
    branch, by breadth-first search over fold adjacency (inf: not reached from branch I)."""
    adj: dict = {s: set() for s in segs}
    for _, da, ia, ib in curve.fold_points:
        sa, sb = curve.pieces[ia].segment, curve.pieces[ib].segment
        if counts(da) and sa in adj and sb in adj:
            adj[sa].add(sb)
            adj[sb].add(sa)
    dist = {s: np.inf for s in segs}
    if curve.basic_segment is not None and curve.basic_segment in adj:
        dist[curve.basic_segment] = 0
        frontier = [curve.basic_segment]
        while frontier:
            nxt = []
            for s in frontier:
                for t in adj[s]:
                    if dist[t] == np.inf:
                        dist[t] = dist[s] + 1
                        nxt.append(t)
            frontier = nxt
    return dist


def _label_spans(curve: SolutionCurve, spans: list, da_max: float) -> dict:
    """Roman numerals: I for the basic branch, then branches reached from I through folds (II is the
    one I folds into), then the rest: positive roll rate first, by increasing mid-|p| of their
    extent; mirror images (same |p| extent, opposite sign) share a numeral.

    Statistics are taken from the p-extent of each segment over |da| <= da_max (the ends of its
    monotone pieces), which does not depend on how rounding split a branch into pieces.
    """
    ext: dict = {}
    for pc, (a, b) in spans:
        lo_, hi_ = ext.get(pc.segment, (np.inf, -np.inf))
        ext[pc.segment] = (min(lo_, a), max(hi_, b))
    segs = sorted(ext)
    dist = _fold_distance(curve, segs, lambda da: abs(da) <= da_max)
    stats = {}
    for s in segs:
        a, b = ext[s]
        amin = 0.0 if a <= 0 <= b else min(abs(a), abs(b))
        amax = max(abs(a), abs(b))
        stats[s] = (0.5 * (amin + amax), 0.5 * (a + b), amin, amax)
    order = sorted(segs, key=lambda s: (dist[s], 0 if stats[s][1] >= 0 else 1, stats[s][0]))

    def mirror(s, t):
        return (stats[t][1] * stats[s][1] < 0
                and abs(stats[t][2] - stats[s][2]) <= 1e-6 * (1 + stats[s][3])
                and abs(stats[t][3] - stats[s][3]) <= 1e-6 * (1 + stats[s][3]))

    return _numerals(order, order, mirror)


def _numerals(order: list, partners: list, mirror) -> dict:
    """Roman numerals in ``order``; each segment's first mirror image (``mirror(s, t)``) among
    ``partners`` that has none yet shares its numeral (the diagram's odd symmetry)."""
    labels: dict = {}
    k = 0
    for s in order:
        if s in labels:
            continue
        labels[s] = ROMAN[k] if k < len(ROMAN) else f"B{k + 1}"
        k += 1
        for t in partners:
            if t not in labels and mirror(s, t):
                labels[t] = labels[s]
                break
    return labels


def _label_segments(curve: SolutionCurve, pts: dict, da_range: tuple[float, float]) -> dict:
    """Roman numerals as in the paper: I for the basic branch, then the branches reached from I
    through folds inside the range (II is the one I folds into), then the rest: first those whose
    roll rate has the sign the sweep's aileron gives, by increasing mean |p|, then the others.
    Mirror images (same mean |p|, opposite sign) share a numeral.
    """
    segs = [int(s) for s in np.unique(pts["segment"])]
    lo, hi = da_range
    side = 1.0 if (lo + hi) >= 0 else -1.0
    dist = _fold_distance(curve, segs, lambda da: lo <= da <= hi)  # folds inside the range
    stats = {}
    for s in segs:
        m = pts["segment"] == s
        stats[s] = (float(np.mean(np.abs(pts["p"][m]))), float(np.mean(pts["p"][m])))
    order = sorted(segs, key=lambda s: (dist[s], 0 if side * stats[s][1] >= 0 else 1, stats[s][0]))

    def mirror(s, t):
        return abs(stats[t][0] - stats[s][0]) <= 1e-6 * (1 + stats[s][0]) and stats[t][1] * stats[s][1] < 0

    return _numerals(order, segs, mirror)


# --- branches over an aileron range -------------------------------------------------------
@dataclass
class BranchSet:
    """Every branch in an aileron range, sampled, with stability; plus folds and Hopf points."""

    curve: SolutionCurve
    da_range: tuple[float, float]
    labels: dict  # segment -> roman numeral
    points: dict  # column -> array (segment, da, p, q, r, beta, dalpha, stable, attractor, max_real_eig)
    folds: dict
    bifurcations: object = None  # the pss.core.bifurcations.Bifurcations it was built from

    @property
    def hopf(self) -> dict:
        """Hopf points (computed on first use)."""
        return self.bifurcations.hopf


def branches(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], degree: int = 5,
             points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH,
             jacobian_kind: str = "exact") -> BranchSet:
    """Every PSS branch for aileron in ``da_range`` (rad), sampled by arc length, with stability.

    Returns a :class:`BranchSet`; the public wrapper :func:`pss.branches` turns it into a table.
    References: Eqs. (15)-(17); branch labels as in the paper (I = basic), independent of the range.
    """
    lo, hi = da_range
    bif = bifurcations(ap, de, dr, (lo, hi), degree, growth, jacobian_kind)
    curve, spans = bif.curve, bif.spans
    p_scale = max([max(abs(a), abs(b)) for _, (a, b) in spans] + [1e-3])
    da_scale = hi - lo
    cols = {k: [] for k in ("segment", "da", "p")}
    for pc, (a, b) in spans:
        fine = np.linspace(a, b, 2001)
        v = curve.da_of_p(fine, pc.sheet)
        keep = np.isfinite(v)
        fine, v = fine[keep], v[keep]
        if len(fine) < 2:
            continue
        a, b = fine[0], fine[-1]
        s = np.concatenate([[0], np.cumsum(np.hypot(np.diff(v) / da_scale, np.diff(fine) / p_scale))])
        n = max(8, int(math.ceil(points_per_branch * min(s[-1], 10.0) / 1.5))) if np.isfinite(s[-1]) \
            else points_per_branch
        ps = np.interp(np.linspace(0, s[-1], n), s, fine) if s[-1] > 0 else fine[[0, -1]]
        ps[0], ps[-1] = a, b
        das = curve.da_of_p(ps, pc.sheet)
        tol = 1e-9 * (hi - lo)
        inside = (das >= lo - tol) & (das <= hi + tol)  # rounding at the range ends only
        cols["segment"].append(np.full(int(inside.sum()), pc.segment))
        cols["p"].append(ps[inside])
        cols["da"].append(np.clip(das[inside], lo, hi))
    if spans:
        pts = {k: np.concatenate(v) for k, v in cols.items()}
        order = np.lexsort((pts["p"], pts["segment"]))
        pts = {k: v[order] for k, v in pts.items()}
        q, r, beta, dalpha, eig, stable, attractor, max_re = _stability(curve, pts["p"], pts["da"], growth,
                                                                        jacobian_kind)
        good = np.isfinite(q) & np.isfinite(r) & np.isfinite(beta) & np.isfinite(dalpha)
        good &= _defined_at_q0(ap, pts["p"], q, r, beta, dalpha, pts["da"], de, dr, degree)
        if not np.all(good):  # samples on a root of Q, where Eq. (9) is undefined (as in solve)
            pts = {k: v[good] for k, v in pts.items()}
            q, r, beta, dalpha, stable, attractor, max_re = (v[good] for v in
                                                              (q, r, beta, dalpha, stable, attractor, max_re))
        pts.update(q=q, r=r, beta=beta, dalpha=dalpha, stable=stable, attractor=attractor, max_real_eig=max_re)
        if degree == 9:
            pts["near_q0"] = np.abs(npoly.polyval(pts["p"], curve.Q)) / _poly_scale(curve.Q, pts["p"]) < NEAR_Q0_TOL
    else:
        pts = {k: np.zeros(0) for k in ("segment", "da", "p", "q", "r", "beta", "dalpha", "max_real_eig")}
        pts.update(stable=np.zeros(0, bool), attractor=np.zeros(0, bool))
    return BranchSet(curve, (lo, hi), bif.labels, pts, bif.folds, bif)

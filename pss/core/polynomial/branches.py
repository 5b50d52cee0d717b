"""Branches over an aileron range, sampled by arc length, with stability (Eqs. 15-17).

Their labels (I = basic, II, III, ...) are those of the shared curve
(:func:`pss.core.polynomial.bifurcations.prepared_curve`, numbered by :mod:`pss.core.labels` over
|da| <= :data:`pss.core.labels.LABEL_DA`), restricted to the range asked for, so a branch keeps its
numeral whatever range is asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.airplane import Airplane
from .bifurcations import bifurcations
from .curve import NEAR_Q0_TOL, SolutionCurve, _defined_at_q0
from .roots import _poly_scale
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH, _stability


# --- branches over an aileron range -------------------------------------------------------
@dataclass
class BranchSet:
    """Every branch in an aileron range, sampled, with stability; plus folds and Hopf points."""

    curve: SolutionCurve
    da_range: tuple[float, float]
    labels: dict  # segment -> roman numeral
    points: dict  # column -> array (segment, da, p, q, r, beta, dalpha, stable, attractor, max_real_eig)
    folds: dict
    bifurcations: object = None  # the pss.core.polynomial.bifurcations.Bifurcations it was built from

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

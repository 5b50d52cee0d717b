"""All PSS solutions on a (da, de) grid, vectorised (:func:`solve_grid`): fifth or ninth degree,
linear aerodynamics (the Appendix-B grid is :func:`pss.core.appendix_b.predictor.solve_grid`).
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.airplane import Airplane
from .curve import SolutionCurve, _check_degree, _defined_at_q0, polish_on_equations
from .roots import _hval, _poly_scale, illinois
from .spans import _spans_many
from ..model.pss_equations import jacobian_exact_entries, polynomials, pss_state
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH, classify_hurwitz


# --- many control settings at once ----------------------------------------------------------
def _brackets(curve: SolutionCurve, targets: np.ndarray, R: float):
    """For every piece and every target da it reaches: a bracket [p1, p2] and a first guess of p.

    All pieces are sampled in one vectorised call (Chebyshev-clustered towards the ends, where
    poles and folds are); a monotone piece reaches a target at most once.
    """
    u = 0.5 * (1 - np.cos(np.pi * np.linspace(0.0, 1.0, 129)))
    spans = []
    for pc in curve.pieces:
        a, b = max(pc.p_lo, -R), min(pc.p_hi, R)
        if a < b:
            eps = min(1e-12 * (1 + max(abs(a), abs(b))), 1e-6 * (b - a))
            spans.append((pc, a + eps, b - eps))
    if not spans:
        return []
    S = np.array([lo + (hi - lo) * u for _, lo, hi in spans])
    if curve.affine:
        V = curve.da_of_p(S, 0)
    else:
        V = np.stack([curve.da_of_p(S[i], pc.sheet) for i, (pc, _, _) in enumerate(spans)])
    out = []
    for i, (pc, _, _) in enumerate(spans):
        s, v = S[i], V[i]
        if v[0] > v[-1]:
            s, v = s[::-1], v[::-1]
        ok = np.flatnonzero(np.isfinite(targets) & (targets >= v[0]) & (targets <= v[-1]))
        if not len(ok):
            continue
        t = targets[ok]
        j = np.clip(np.searchsorted(v, t), 1, len(v) - 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(v[j] > v[j - 1], (t - v[j - 1]) / (v[j] - v[j - 1]), 0.5)
        out.append((pc, ok, np.minimum(s[j - 1], s[j]), np.maximum(s[j - 1], s[j]),
                    s[j - 1] + frac * (s[j] - s[j - 1])))
    return out


def _horner(c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Polynomial values with shared coefficients c (deg+1,) or one row of c (n, deg+1) per point
    (:func:`pss.core.polynomial.roots._hval` on the coefficient axis)."""
    return _hval(c if c.ndim == 1 else c.T, x)


def _newton_affine(A: np.ndarray, B: np.ndarray, t, p, pmin, pmax, iters: int = 8):
    """Roots of A_i(p) + t_i B(p) = 0 by Newton kept inside [pmin, pmax]; A has a row per point.

    Returns the roots and a mask of those whose residual is at rounding level.
    """
    dA = A[:, 1:] * np.arange(1, A.shape[1])  # row-wise derivative
    dB = npoly.polyder(B)
    for _ in range(iters):
        g = _horner(A, p) + t * _horner(B, p)
        gp = _horner(dA, p) + t * _horner(dB, p)
        with np.errstate(divide="ignore", invalid="ignore"):
            p_new = p - g / gp
        p = np.where(np.isfinite(p_new), np.clip(p_new, pmin, pmax), p)
    g = _horner(A, p) + t * _horner(B, p)
    scale = _horner(np.abs(A), np.abs(p)) + np.abs(t) * _horner(np.abs(B), np.abs(p))
    return p, np.abs(g) <= 1e-12 * scale


def _state_from_numerators(ap: Airplane, p, da, de, dr):
    """Eq. (10), x_i = N_i(p)/Q(p), evaluated from the exact polynomials (vectorised).

    Near a root of Q the ratio loses accuracy, so there the linear system of Eq. (9) is solved.
    """
    P = polynomials(ap)
    Qp = npoly.polyval(p, P.Q)
    u = (np.ones_like(p), da, de, np.full_like(p, dr))
    x = [sum(u[k] * npoly.polyval(p, P.numer[k, i]) for k in range(4)) / Qp for i in range(4)]
    weak = np.abs(Qp) < 1e-6 * _poly_scale(P.Q, p)
    if np.any(weak):
        xs = pss_state(ap, p[weak], da[weak], de[weak], dr)
        for i in range(4):
            x[i][weak] = xs[:, i]
    return x


def solve_grid(ap: Airplane, da: np.ndarray, de: np.ndarray, dr: float = 0.0, degree: int = 5,
               growth: float = DEFAULT_ATTRACTOR_GROWTH) -> dict:
    """All PSS solutions and their stability on a grid da x de (rad), vectorised.

    ``degree`` 5 (Eq. 16) or 9 (Eq. 15, with the q r term). For each de the solution curve (explicit
    da(p), monotone pieces) gives a bracket and a first guess for every da it reaches; one vectorised
    pass polishes all of them at once; states come from Eq. (10) and stability from the
    Lienard-Chipart test (:func:`classify_hurwitz`). Returns flat arrays: i_da, i_de, da, de, p, q,
    r, beta, dalpha, stable, attractor, basic.

    Linear aerodynamics: an Appendix-B airplane's grid is :func:`pss.core.appendix_b.predictor.solve_grid`
    (same keys); ``predictor_for(ap).grid(...)`` picks the right one.
    """
    _check_degree(degree)
    if degree == 9:
        return _solve_grid9(ap, np.asarray(da, dtype=float), np.asarray(de, dtype=float), dr, growth)
    da = np.asarray(da, dtype=float)
    de = np.asarray(de, dtype=float)
    dmax = float(np.max(np.abs(da))) if da.size else 0.0
    P = polynomials(ap)
    parts = {k: [] for k in ("i_da", "i_de", "p", "pmin", "pmax", "basic")}
    curves = SolutionCurve.many(ap, [(float(de_k), dr, 5) for de_k in de])  # one batch: shared root finding
    for k, curve in enumerate(curves):
        for pc, ok, pmin, pmax, p0 in _brackets(curve, da, curve.root_bound(dmax)):
            parts["i_da"].append(ok)
            parts["i_de"].append(np.full(len(ok), k))
            parts["p"].append(p0)
            parts["pmin"].append(pmin)
            parts["pmax"].append(pmax)
            parts["basic"].append(np.full(len(ok), pc.segment == curve.basic_segment))
    keys = ("i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic")
    if not parts["p"]:
        return {k: np.zeros(0) for k in keys}
    out = {k: np.concatenate(v) for k, v in parts.items()}
    i_da, i_de = out["i_da"].astype(int), out["i_de"].astype(int)
    A = (P.V[0] + dr * P.V[3])[None, :] + de[i_de][:, None] * P.V[2][None, :]
    p, conv = _newton_affine(A, P.V[1], da[i_da], out["p"], out["pmin"], out["pmax"])
    for j in np.flatnonzero(~conv):  # rare: finish by bracketing on the explicit curve
        # scipy.optimize is imported only here: it is the largest import of the predictor's start-up
        # and this fallback is rarely taken
        from scipy.optimize import brentq

        c, target = curves[i_de[j]], da[i_da[j]]
        try:
            p[j] = brentq(lambda x: float(c.da_of_p(x, 0)) - target, out["pmin"][j], out["pmax"][j],
                          xtol=1e-15, rtol=1e-15)
        except ValueError:
            pass
    # the paper's rule, as in solve(): a simple root on a root of Q is spurious
    on_q = np.abs(npoly.polyval(p, P.Q)) < 1e-10 * _poly_scale(P.Q, p)
    if np.any(on_q):
        keep = ~on_q
        i_da, i_de, p = i_da[keep], i_de[keep], p[keep]
        out["basic"] = out["basic"][keep]
    res = dict(i_da=i_da, i_de=i_de, da=da[i_da], de=de[i_de], p=p, basic=out["basic"].astype(bool))
    res["q"], res["r"], res["beta"], res["dalpha"] = _state_from_numerators(ap, p, res["da"], res["de"], dr)
    ent = jacobian_exact_entries(ap, p, res["q"], res["r"], res["dalpha"], res["beta"], qr=0.0)
    res["stable"], res["attractor"] = classify_hurwitz(ent, p.shape, growth)
    return res


# --- ninth degree -------------------------------------------------------------------------------
def _solve_grid9(ap: Airplane, da: np.ndarray, de: np.ndarray, dr: float, growth: float) -> dict:
    """:func:`solve_grid` for Eq. (15): N = N0(p) + da N1(p) + da^2 N2(p) for each de.

    Each piece of the curve is monotone in da on its in-range span (:func:`pss.core.polynomial.spans._spans`),
    so a target da is reached at most once per piece: it is bracketed on samples of the piece and
    found by a vectorised Illinois iteration on da(p) - target (on the piece's own sheet, so the two
    roots of the quadratic never swap), then polished by Newton on N(p) itself. Every real root of N
    with |da| <= max|da| lies within the Fujiwara bound, which the spans cover. Roots on a root of Q
    where the state of Eq. (9) is undefined are dropped, as in :func:`pss.core.polynomial.solutions.solve`.
    """
    keys = ("i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic")
    P = polynomials(ap)
    dmax = float(np.max(np.abs(da))) if da.size else 0.0
    u = 0.5 * (1 - np.cos(np.pi * np.linspace(0.0, 1.0, 129)))
    rows = {k: [] for k in ("i_da", "i_de", "a", "b", "fa", "fb", "sheet", "basic", "curve")}
    curves = SolutionCurve.many(ap, [(float(de_k), dr, 9) for de_k in de])  # one batch: shared root finding
    # spans a little wider than the grid, so that its end values are strictly inside
    if curves:
        lo, hi = float(np.min(da)) - 1e-7, float(np.max(da)) + 1e-7
    spans = _spans_many([(c, lo, hi, c.root_bound(max(dmax, 1e-12))) for c in curves])
    for k, curve in enumerate(curves):
        for pc, (a, b) in spans[k]:
            s = a + (b - a) * u
            with np.errstate(all="ignore"):
                v = curve.da_of_p(s, 0 if curve.affine else pc.sheet)
            ok = np.isfinite(v)
            s, v = s[ok], v[ok]
            if len(s) < 2:
                continue
            if v[0] > v[-1]:
                s, v = s[::-1], v[::-1]
            # a piece ends a rounding step (1e-12 relative) inside its breakpoint: a target within
            # 1e-9 beyond its end values is taken to its end sample, and the polish below finishes it
            # (the same root found from the neighbouring piece is removed as a duplicate)
            tol = 1e-9 * (1 + np.abs(da))
            hit = np.flatnonzero((da >= v[0] - tol) & (da <= v[-1] + tol))
            if not len(hit):
                continue
            j = np.clip(np.searchsorted(v, da[hit]), 1, len(v) - 1)
            rows["i_da"].append(hit)
            rows["i_de"].append(np.full(len(hit), k))
            rows["a"].append(s[j - 1])
            rows["b"].append(s[j])
            rows["fa"].append(v[j - 1] - da[hit])
            rows["fb"].append(v[j] - da[hit])
            rows["sheet"].append(np.full(len(hit), 0 if curve.affine else pc.sheet))
            rows["basic"].append(np.full(len(hit), pc.segment == curve.basic_segment))
            rows["curve"].append(np.full(len(hit), k))
    if not rows["i_da"]:
        return {k: np.zeros(0) for k in keys}
    g = {k: np.concatenate(v) for k, v in rows.items()}
    i_da, i_de, sheet = g["i_da"], g["i_de"], g["sheet"]
    t = da[i_da]
    # coefficients of N(p) at each (da, de), one row per root sought
    N0, N1, N2 = (np.array(c) for c in zip(*(P.N9_quadratic(float(x), dr) for x in de)))
    Nrow = N0[i_de] + t[:, None] * N1[i_de] + (t * t)[:, None] * N2[i_de]

    def f(x, idx):
        out = np.empty(len(idx))
        for k in np.unique(i_de[idx]):  # one curve per de
            m = i_de[idx] == k
            out[m] = curves[k].da_of_p(x[m], sheet[idx][m]) - t[idx][m]
        return out

    outside = g["fa"] * g["fb"] > 0  # a target within tol beyond the piece's end values
    exact = g["fa"] == 0
    p = illinois(f, g["a"], g["b"], np.where(outside, -1.0, g["fa"]), np.where(outside, 1.0, g["fb"]),
                 xtol=1e-15) if np.any(~outside) else g["a"].copy()
    p[exact] = g["a"][exact]
    end_lo = np.abs(g["fa"]) <= np.abs(g["fb"])
    p[outside] = np.where(end_lo, g["a"], g["b"])[outside]
    # Newton on the polynomial itself (well conditioned at a simple root), kept only if it stays put
    dN = Nrow[:, 1:] * np.arange(1, Nrow.shape[1])
    for _ in range(3):
        with np.errstate(all="ignore"):
            step = _horner(Nrow, p) / _horner(dN, p)
        small = np.isfinite(step) & (np.abs(step) <= 1e-9 * (1 + np.abs(p)))
        p = np.where(small, p - step, p)
    # a root polished to rounding, once per grid point (a junction of two pieces gives it twice)
    scale = _horner(np.abs(Nrow), np.abs(p))
    root = np.abs(_horner(Nrow, p)) <= 1e-11 * scale
    order = np.lexsort((p, i_de, i_da))
    same = np.zeros(len(p), bool)
    o = order
    same[o[1:]] = ((i_da[o[1:]] == i_da[o[:-1]]) & (i_de[o[1:]] == i_de[o[:-1]])
                   & (np.abs(p[o[1:]] - p[o[:-1]]) <= 1e-9 * (1 + np.abs(p[o[1:]]))))
    sel = root & ~same
    i_da, i_de, t, p, sheet = i_da[sel], i_de[sel], t[sel], p[sel], sheet[sel]
    g["basic"] = g["basic"][sel]
    de_r = de[i_de]
    p = polish_on_equations(ap, p, t, de_r, dr, 9)  # the roots next to Q = 0 (see there)
    x = _state_from_numerators(ap, p, t, de_r, dr)
    q, r, beta, dalpha = x
    keep = np.isfinite(q) & np.isfinite(r) & np.isfinite(beta) & np.isfinite(dalpha)
    keep &= _defined_at_q0(ap, p, q, r, beta, dalpha, t, de_r, dr, 9)
    res = dict(i_da=i_da[keep], i_de=i_de[keep], da=t[keep], de=de_r[keep], p=p[keep],
               q=q[keep], r=r[keep], beta=beta[keep], dalpha=dalpha[keep], basic=g["basic"][keep].astype(bool))
    ent = jacobian_exact_entries(ap, res["p"], res["q"], res["r"], res["dalpha"], res["beta"], qr=1.0)
    res["stable"], res["attractor"] = classify_hurwitz(ent, res["p"].shape, growth)
    return {k: res[k] for k in keys}

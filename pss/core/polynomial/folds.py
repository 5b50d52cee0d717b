"""Verified folds of the PSS solution curve (fixed de, dr): candidates, polish, verification.

Folds. On the curve N(p, da) = N0(p) + da N1(p) + da^2 N2(p) = 0 (Eq. 15; Eq. 16 has N2 = 0) a fold
(an extremum of da along the branch) is a point where N = 0 and dN/dp = 0 while the curve is regular
there (dN/dda != 0). Candidates are the real roots of the resultant in da of N and dN/dp (for the
affine case, of A'B - AB'); each is polished by Newton on (N, dN/dp) = 0 and then *verified*:

- regular point: |dN/dda| above :data:`NODE_TOL` of its terms. Where every numerator of Eq. (10)
  vanishes at once (p a root of Q = det(pI - M) and c + p b in the range of pI - M), two branches
  of the plane curve cross in a node with dN/dp = dN/dda = 0; the resultant vanishes there too
  (a multiple root, whose computed copies scatter by ~sqrt(eps)). Those crossings are not folds: the
  state x = N/Q is 0/0 and the two branches carry different states. This was the source of the
  false folds at p = +-3.696902 (B, degree 9): rounding decided whether a node looked like an extremum;
- zero eigenvalue: the exact Jacobian of the model whose equilibria the solutions are (without the
  q r term for degree 5, with it for degree 9) has an eigenvalue with |lambda| <= :data:`FOLD_EIG_TOL`
  times max(1, its largest |lambda|). A genuine fold has lambda = 0 exactly; at the polished points
  it is 1e-12 to 1e-10 relative (rounding of the state), the node copies have |lambda| >= 1;
- once: copies within 1e-9 (relative) in both p and da are merged.

The curve (:class:`pss.core.polynomial.curve.SolutionCurve`) calls this while it is built (its verified folds
are exact breakpoints), so this module reads a curve only through its attributes (``N0``, ``N1``,
``N2``, ``fold_roots``, ``affine``, ``ap``, ``de``, ``dr``, ``degree``) and imports nothing above it.

All angles are radians, rates rad/s.
"""

from __future__ import annotations

import numpy as np

from ..model.pss_equations import pss_state
from .roots import _hval, _pder
from ..model.stability import jacobian

#: A fold is kept only if the exact Jacobian has |lambda| <= FOLD_EIG_TOL * max(1, max |lambda|).
FOLD_EIG_TOL = 1e-7
#: A fold candidate is a node (two branches crossing), not a fold, when |dN/dda| is below this
#: fraction of the sum of the magnitudes of its terms.
NODE_TOL = 1e-7


def _derivs(coefs):
    """Rows (c, c', c'') for each of N0, N1, N2, padded to one length: a (3, 3, n) array."""
    n = max(len(c) for c in coefs)
    out = np.zeros((3, 3, n))
    for k, c in enumerate(coefs):
        c = np.asarray(c, dtype=float)
        out[k, 0, : len(c)] = c
        if len(c) > 1:
            d = _pder(c)
            out[k, 1, : len(d)] = d
            if len(d) > 1:
                dd = _pder(d)
                out[k, 2, : len(dd)] = dd
    return out


def _val(coefs, p, da, D=None):
    """N, N_p, N_pp, N_da, N_pda and the term scales of N, N_p, N_da at (p, da) (scalars or 1-d arrays)."""
    if D is None:
        D = _derivs(coefs)
    p, da = np.asarray(p, dtype=float), np.asarray(da, dtype=float)
    return _combine(*_products(D, p), da)


def _products(D: np.ndarray, p: np.ndarray, scales: bool = True):
    """The values (..., 3 coefficient sets, 3 derivative orders) at p of the rows of D, and of |D| at
    |p| (the term scales; None if not ``scales``): one matrix product each.

    The one step of :func:`_val` that is not elementwise: BLAS's result for a row depends on the
    number of rows (a one-row product takes another kernel), so batches call it per item group with
    the rows that group has alone.
    """
    n = D.shape[-1]
    pw = p[..., None] ** np.arange(n)  # (..., n)
    v = (pw @ D.reshape(9, n).T).reshape(p.shape + (3, 3))
    s = (np.abs(pw) @ np.abs(D).reshape(9, n).T).reshape(p.shape + (3, 3)) if scales else None
    return v, s


def _combine(v, s, da):
    """:func:`_val`'s N, N_p, N_pp, N_da, N_pda (and the scales sN, sNp, sNd if s is not None) from
    the products of :func:`_products`: elementwise."""
    d2 = da * da
    N, Np, Npp = (v[..., 0, k] + da * v[..., 1, k] + d2 * v[..., 2, k] for k in range(3))
    Nd = v[..., 1, 0] + 2 * da * v[..., 2, 0]
    Npd = v[..., 1, 1] + 2 * da * v[..., 2, 1]
    if s is None:
        return N, Np, Npp, Nd, Npd
    ada = np.abs(da)
    sN = s[..., 0, 0] + ada * s[..., 1, 0] + d2 * s[..., 2, 0]
    sNp = s[..., 0, 1] + ada * s[..., 1, 1] + d2 * s[..., 2, 1]
    sNd = s[..., 1, 0] + 2 * ada * s[..., 2, 0]
    return N, Np, Npp, Nd, Npd, sN, sNp, sNd


def fold_candidates(curve) -> np.ndarray:
    """(p, da) of every real solution of N = dN/dp = 0, polished, before verification: (n, 2)."""
    return fold_candidates_many([curve])[0]


def fold_candidates_many(curves: list, Ds: list | None = None) -> list:
    """:func:`fold_candidates` of several curves, polished together (:func:`_polish_many`).
    ``Ds``: their :func:`_derivs` (N0, N1, N2), if known."""
    if Ds is None:
        Ds = [_derivs((c.N0, c.N1, c.N2)) for c in curves]
    # N0, N1, N2 and their p-derivatives (rows of D) at every curve's fold roots (real roots of
    # fold_polynomial, computed once with the curve's breakpoints), one Horner loop for all: the
    # operations of npoly.polyval on each (zero coefficients above a polynomial's own, at a finite p,
    # leave its values alone)
    n_ps = [len(c.fold_roots) for c in curves]
    x = np.concatenate([np.asarray(c.fold_roots, dtype=float) for c in curves]) if curves else np.zeros(0)
    L = max((D.shape[-1] for D in Ds), default=1)
    Cs = np.zeros((L, 6, len(curves)))
    for k, D in enumerate(Ds):
        Cs[: D.shape[-1], :, k] = D[:, :2].transpose(1, 0, 2).reshape(6, -1).T  # N0 N1 N2 N0' N1' N2'
    V = _hval(Cs[:, :, np.repeat(np.arange(len(curves)), n_ps)], x)  # (6, points)
    ends = np.concatenate([[0], np.cumsum(n_ps)]).astype(int)
    units, owner = [], []
    for k, curve in enumerate(curves):
        ps = curve.fold_roots
        n0, n1, n2, m0, m1, m2 = V[:, ends[k]: ends[k + 1]]
        if curve.affine:
            with np.errstate(divide="ignore", invalid="ignore"):
                das = -n0 / n1
            cand = [(p, d) for p, d in zip(ps, das) if np.isfinite(d)]
        else:
            den = n1 * m2 - n2 * m1
            simple = np.abs(den) > 1e-6 * (np.abs(n1 * m2) + np.abs(n2 * m1))
            with np.errstate(divide="ignore", invalid="ignore"):
                # the common root of N(p, .) and dN/dp(p, .), eliminating da^2
                cand = list(zip(ps[simple], ((n2 * m0 - n0 * m2) / den)[simple]))
            for j in np.flatnonzero(~simple):
                # degenerate: both roots of N(p, .) = 0; the fold's is the one where dN/dp vanishes
                roots = np.roots([n2[j], n1[j], n0[j]]) if n2[j] != 0 else np.array([-n0[j] / n1[j]])
                for d in roots:
                    if abs(d.imag) <= 1e-3 * (1 + abs(d)):
                        cand.append((ps[j], d.real))
        if cand:
            units.append((Ds[k], *np.array(cand, dtype=float).T))
            owner.append(k)
    out = [np.zeros((0, 2)) for _ in curves]
    for k, (p, d) in zip(owner, _polish_many(units)):
        ok = np.isfinite(p) & np.isfinite(d)
        out[k] = np.stack([p[ok], d[ok]], axis=1)
    return out


def _polish(curve, p, da, iters: int = 16, D=None):
    """Newton on (N, dN/dp) = 0 in (p, da), vectorised over candidates (arrays p, da).

    A candidate that leaves its neighbourhood (> 1e-2 relative) becomes NaN. Each stops when its step
    reaches rounding level (4e-16 relative) or stops shrinking below 1e-12.
    """
    if D is None:
        D = _derivs((curve.N0, curve.N1, curve.N2))
    return _polish_many([(D, p, da)], iters)[0]


def _polish_many(units: list, iters: int = 16) -> list:
    """:func:`_polish` of several groups of candidates [(D, p, da)] (D: the :func:`_derivs` of their
    curve) in one loop: [(p, da)] per group. Every step is elementwise except the matrix products,
    taken per group on its active candidates (:func:`_products`), so each candidate takes the steps,
    and stops where, it would alone."""
    ps = [np.array(p, dtype=float, ndmin=1) for _, p, _ in units]
    das = [np.array(d, dtype=float, ndmin=1) for _, _, d in units]
    sizes = [len(p) for p in ps]
    if not units:
        return []
    p = np.concatenate(ps)
    da = np.concatenate(das)
    unit = np.repeat(np.arange(len(units)), sizes)
    p0, d0 = p.copy(), da.copy()
    last = np.full(p.shape, np.inf)
    act = np.ones(p.shape, bool)
    for _ in range(iters):
        if not act.any():
            break
        i = np.flatnonzero(act)
        cut = np.searchsorted(unit[i], np.arange(len(units) + 1))  # i is sorted, groups are contiguous
        v = np.empty((len(i), 3, 3))
        for u in range(len(units)):
            if cut[u] < cut[u + 1]:
                v[cut[u]: cut[u + 1]] = _products(units[u][0], p[i[cut[u]: cut[u + 1]]], False)[0]
        N, Np, Npp, Nd, Npd = _combine(v, None, da[i])
        det = Np * Npd - Nd * Npp
        good = (det != 0) & np.isfinite(det)
        with np.errstate(all="ignore"):
            dp = (N * Npd - Nd * Np) / det
            dd = (Np * Np - N * Npp) / det
        size = np.abs(dp) / (1 + np.abs(p[i])) + np.abs(dd) / (1 + np.abs(da[i]))
        floor = (size >= last[i]) & (size < 1e-12)  # at the rounding floor
        step = good & ~floor
        p[i[step]] -= dp[step]
        da[i[step]] -= dd[step]
        last[i] = np.where(step, size, last[i])
        away = (np.abs(p - p0) > 1e-2 * (1 + np.abs(p0))) | (np.abs(da - d0) > 1e-2 * (1 + np.abs(d0)))
        p[away], da[away] = np.nan, np.nan
        act[i[~step | (size <= 4e-16)]] = False
        act &= ~away
    ends = np.concatenate([[0], np.cumsum(sizes)])
    return [(p[a:b], da[a:b]) for a, b in zip(ends[:-1], ends[1:])]


def verified_folds(curve, extra=(), kind: str = "exact") -> dict:
    """Every fold of the curve (any da), verified as the module docstring says, sorted by da.

    ``extra``: further (p, da) candidates (the sampled safety net's), polished and verified alike.

    Returns arrays p, da, q, r, beta, dalpha, min_abs_eig, rel_eig (min / max(1, max) |lambda|),
    and the candidates rejected (``rejected``: list of (p, da, reason)).
    """
    return verified_folds_many([curve], kind, [extra])[0]


def verified_folds_many(curves: list, kind: str = "exact", extras: list | None = None) -> list:
    """:func:`verified_folds` of several curves (``extras``: each curve's ``extra``): the candidates
    of all polished in one loop, their regular points' Jacobians (one call per airplane and degree)
    in one eigenvalue call. The states come from one :func:`pss_state` call per curve (its matrix
    product's bits depend on the number of rows)."""
    if extras is None:
        extras = [()] * len(curves)
    Ds = [_derivs((c.N0, c.N1, c.N2)) for c in curves]
    keeps, rejecteds, cands, fresh = [], [], [None] * len(curves), []
    for k, (curve, extra) in enumerate(zip(curves, extras)):
        base = getattr(curve, "verified", None)
        if base is not None and len(extra):  # only the new candidates; keep what is verified
            cands[k] = np.zeros((0, 2))
            keeps.append([tuple(base[n][i] for n in ("p", "da", "q", "r", "beta", "dalpha", "min_abs_eig",
                                                      "rel_eig")) for i in range(len(base["p"]))])
            rejecteds.append(list(base["rejected"]))
        else:
            fresh.append(k)
            keeps.append([])
            rejecteds.append([])
    for k, c in zip(fresh, fold_candidates_many([curves[k] for k in fresh], [Ds[k] for k in fresh])):
        cands[k] = c
    ext = [k for k, e in enumerate(extras) if len(e)]
    units = [(Ds[k], *np.array(extras[k], dtype=float).reshape(-1, 2).T) for k in ext]
    for k, (pe, de_) in zip(ext, _polish_many(units)):
        ok = np.isfinite(pe) & np.isfinite(de_)
        cands[k] = np.vstack([cands[k], np.stack([pe[ok], de_[ok]], axis=1)])
    regs, states = [], []  # per curve: its regular candidates (p, da) and their states
    for k, curve in enumerate(curves):
        cand = cands[k]
        N, Np, _, Nd, _, sN, sNp, sNd = _combine(*_products(Ds[k], cand[:, 0]), cand[:, 1])
        unconv = (np.abs(N) > 1e-10 * sN) | (np.abs(Np) > 1e-8 * np.maximum(sNp, 1e-300))
        node = ~unconv & (np.abs(Nd) <= NODE_TOL * np.maximum(sNd, 1e-300))
        for j in np.flatnonzero(unconv | node):
            rejecteds[k].append((cand[j, 0], cand[j, 1], "not converged" if unconv[j]
                                 else "node (dN/dda = 0): two branches cross"))
        regular = cand[~unconv & ~node]
        regs.append(regular)
        if len(regular):
            ps, das = regular.T
            with np.errstate(all="ignore"):
                states.append(pss_state(curve.ap, ps, das, curve.de, curve.dr))  # NaN where p is an eigenvalue of M
    n_reg = [len(r) for r in regs]
    if sum(n_reg):
        ps = np.concatenate([r[:, 0] for r in regs])
        x = np.concatenate(states)
        q, r, beta, dalpha = x.T
        # the Jacobian is elementwise in its arguments: one call per airplane and degree (the model)
        models = {}
        for c in curves:
            models.setdefault((id(c.ap), c.degree), (len(models), c))
        grp = np.repeat([models[(id(c.ap), c.degree)][0] for c in curves], n_reg)
        J = np.empty((len(ps), 5, 5))
        for g, c in models.values():
            m = grp == g
            if m.any():
                J[m] = jacobian(c.ap, ps[m], q[m], r[m], dalpha[m], beta[m], c.degree, kind)
        fin = np.all(np.isfinite(J), axis=(-2, -1))
        J[~fin] = 0.0
        ev = np.abs(np.linalg.eigvals(J))
        emin = ev.min(axis=1)
        rels = emin / np.where(ev.max(axis=1) > 1.0, ev.max(axis=1), 1.0)  # min / max(1, max)
    start = 0
    for k in range(len(curves)):
        keep, rejected = keeps[k], rejecteds[k]
        for j in range(start, start + n_reg[k]):
            p, da = ps[j], regs[k][j - start, 1]
            if not fin[j]:
                rejected.append((p, da, "state undefined (p is an eigenvalue of M)"))
                continue
            rel = rels[j]
            if rel > FOLD_EIG_TOL:
                rejected.append((p, da, f"no zero eigenvalue (min |lambda| = {emin[j]:.3g})"))
                continue
            if any(abs(p - k_[0]) <= 1e-9 * (1 + abs(p)) and abs(da - k_[1]) <= 1e-9 * (1 + abs(da))
                   for k_ in keep):
                continue  # the same fold found twice
            keep.append((p, da, q[j], r[j], beta[j], dalpha[j], emin[j], rel))
        start += n_reg[k]
    out = []
    keys = ("p", "da", "q", "r", "beta", "dalpha", "min_abs_eig", "rel_eig")
    for keep, rejected in zip(keeps, rejecteds):
        keep.sort(key=lambda k: (k[1], k[0]))
        o = {k: np.array([row[i] for row in keep], dtype=float) for i, k in enumerate(keys)}
        o["rejected"] = rejected
        out.append(o)
    return out



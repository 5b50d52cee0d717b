"""Folds and Hopf points of the PSS solution curve (fixed de, dr), computed once and verified.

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

Hopf points. Along each monotone piece of the curve the Hurwitz determinant Delta_4 of the
characteristic polynomial of the exact Jacobian is sampled (one vectorised evaluation for all pieces;
no sample within :data:`HOPF_QGAP` of a real root of Q, where the state is 0/0 and Delta_4 rounding
noise), every sign change is refined by a vectorised Illinois (regula falsi) iteration to
:data:`HOPF_XTOL`, and a point is kept only if the Jacobian has a complex pair on the imaginary axis
there (a root of Delta_4 can also be a real pair +-lambda, a neutral saddle). Several curves of one
airplane share that work (:func:`hopf_points_many`: one sampling pass, one refinement, one eigenvalue
check; every operation elementwise per point, so each curve gets the bits it gets alone).

All angles are radians, rates rad/s.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from .airplane import Airplane
from .memo import BatchMemo
from .curve import NEAR_Q0_TOL, SolutionCurve, _check_degree
from .roots import _pder, _poly_scale
from .spans import _spans, _spans_many
from .stability import DEFAULT_ATTRACTOR_GROWTH, _stability

#: A fold is kept only if the exact Jacobian has |lambda| <= FOLD_EIG_TOL * max(1, max |lambda|).
FOLD_EIG_TOL = 1e-7
#: A fold candidate is a node (two branches crossing), not a fold, when |dN/dda| is below this
#: fraction of the sum of the magnitudes of its terms.
NODE_TOL = 1e-7
#: Samples of Delta_4 per monotone piece when bracketing Hopf points.
HOPF_SAMPLES = 257
#: Roll-rate spacing (rad/s) of those samples on long pieces.
HOPF_DP = 0.01
#: Relative half-width of the interval skipped around each real root of Q (see :func:`hopf_points`):
#: a Hopf point closer than this to a root of Q is not looked for (the state is 0/0 there).
HOPF_QGAP = 1e-6
#: Relative tolerance on p of the Hopf refinement. Delta_4 is computed to ~1e-12 near its roots,
#: which with its slope there (~1e2) places a root to ~1e-14: a tighter bracket only chases noise.
HOPF_XTOL = 1e-14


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
    from .roots import _hval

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
    from .pss_equations import pss_state
    from .stability import jacobian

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


# --- Hopf points -------------------------------------------------------------------------------
def _delta4(c: np.ndarray) -> np.ndarray:
    """Hurwitz determinant Delta_4 of monic quintics c (..., 6), high to low (closed form)."""
    a1, a2, a3, a4, a5 = (c[..., k] for k in range(1, 6))
    return (a1 * a2 - a3) * (a3 * a4 - a2 * a5) - (a1 * a4 - a5) ** 2


def _batch_constants(curves) -> tuple:
    """(ap, de, dr, degree, qr) of a batch of curves of one airplane: each a number if every curve has
    the same, else an array with one value per curve (indexed by :func:`_at`)."""
    from .stability import qr_factor

    ap = curves[0].ap
    if any(c.ap is not ap and c.ap != ap for c in curves):  # equal copies (caches key by value) are one
        raise ValueError("a batch of curves must belong to one airplane")
    out = [ap]
    for attr in ("de", "dr", "degree"):
        v = [getattr(c, attr) for c in curves]
        out.append(v[0] if all(x == v[0] for x in v) else np.array(v, dtype=float))
    return (*out, qr_factor(out[3]))


def _at(v, owner):
    """A batch constant at each point: the number itself, or the value of each point's curve."""
    return v[owner] if isinstance(v, np.ndarray) else v


def _delta4_at(curves, owner, ps: np.ndarray, sheets, kind: str, const: tuple | None = None):
    """Delta_4 at p[i] on curves[owner[i]] (sheet[i]), vectorised over points of several curves of
    one airplane (per-point de, dr and q r factor; the bits of each point are those of its curve alone).
    ``const``: :func:`_batch_constants` of the curves, if known."""
    from .curve import da_of_p_many
    from .pss_equations import jacobian_eq17, jacobian_exact_entries
    from .stability import charpoly, charpoly_sparse

    ap, de, dr, _, qr = const or _batch_constants(curves)
    da = da_of_p_many(curves, owner, ps, sheets)
    q, r, beta, dalpha = _states(ap, ps, da, _at(de, owner), _at(dr, owner))
    if kind == "eq17":
        c = charpoly(jacobian_eq17(ap, ps, q, r, dalpha, beta))
    else:  # from the entries (structural zeros skipped), no stacked 5x5 matrices
        ent = jacobian_exact_entries(ap, ps, q, r, dalpha, beta, qr=_at(qr, owner))
        c = charpoly_sparse(ent, np.shape(ps))
    return _delta4(c), da


def _states(ap, ps, da, de, dr):
    from .pss_equations import pss_state

    with np.errstate(all="ignore"):
        try:
            x = pss_state(ap, ps, da, de, dr)
        except np.linalg.LinAlgError:
            x = np.full(ps.shape + (4,), np.nan)
    return x[..., 0], x[..., 1], x[..., 2], x[..., 3]


def _real_roots_q(curve) -> np.ndarray:
    """Real roots of Q (Eq. 11), once per curve."""
    from .roots import real_roots

    rq = curve.__dict__.get("_rq")
    if rq is None:
        rq = curve._rq = real_roots(curve.Q, 1e-9)
    return rq


def _hopf_samples(spans, rq):
    """Where Delta_4 is sampled on spans [(piece, (p_a, p_b)), ...] (of one curve, or of several curves
    one after another) away from the real roots ``rq`` of their Q: p, the span of each sample, and
    whether a root of Q lies between a sample and the next (no sign change is looked for across it).
    Every value is computed per sample or per span, so spans of several curves get their own bits."""
    # samples per piece: one per HOPF_DP of roll rate, at least 9 and at most HOPF_SAMPLES (tiny
    # pieces next to nodes and poles get few)
    lo = np.array([a for _, (a, b) in spans])
    hi = np.array([b for _, (a, b) in spans])
    n = np.clip(np.ceil((hi - lo) / HOPF_DP).astype(int) + 1, 9, HOPF_SAMPLES)
    piece = np.repeat(np.arange(len(spans)), n)
    start = np.concatenate([[0], np.cumsum(n)[:-1]])
    u = (np.arange(n.sum()) - np.repeat(start, n)) / np.repeat(n - 1, n)
    P = lo[piece] + (hi - lo)[piece] * u
    # At a real root of Q the state x = N/Q is 0/0 (a node: pieces end there) or infinite, and Delta_4
    # computed within ~1e-7 of it is rounding noise (1e7-1e16 next to B's p = +-3.6969) whose sign
    # changes are no Hopf points but cost the refinement many iterations. So no sample lies within
    # HOPF_QGAP (relative) of a root of Q, samples are added at p_Q -+ HOPF_QGAP, and no sign change
    # is looked for across a root of Q.
    gap = np.zeros(len(P), bool)
    if len(rq):
        d = HOPF_QGAP * (1 + np.abs(rq))
        extra = np.concatenate([rq - d, rq + d])
        on = (extra[None, :] >= lo[:, None]) & (extra[None, :] <= hi[:, None])
        ii, mm = np.nonzero(on)
        P = np.concatenate([P, extra[mm]])
        piece = np.concatenate([piece, ii])
        order = np.lexsort((P, piece))
        P, piece = P[order], piece[order]
        far = np.all(np.abs(P[:, None] - rq[None, :]) >= d[None, :] * (1 - 1e-9), axis=1)
        P, piece = P[far], piece[far]
        gap = np.zeros(len(P), bool)
        gap[:-1] = np.any((rq[None, :] > P[:-1, None]) & (rq[None, :] < P[1:, None]), axis=1)
    return P, piece, gap


def hopf_points(curve, spans, growth, kind: str = "exact") -> dict:
    """Hopf points on the in-range spans [(piece, (p_a, p_b)), ...] of the curve."""
    return hopf_points_many([(curve, spans)], growth, kind)[0]


def hopf_points_many(items: list, growth, kind: str = "exact") -> list[dict]:
    """Hopf points of several curves of one airplane: items [(curve, spans), ...], spans as
    :func:`pss.core.spans._spans` gives them; one table per item, each exactly :func:`hopf_points`'s.

    One sampling pass of Delta_4, one vectorised Illinois refinement (which stops each bracket by its
    own test, so every item gets the iterations it gets alone) and one eigenvalue check serve all.
    """
    from .curve import da_of_p_many
    from .roots import illinois
    from .stability import _stability_at, hopf_frequency

    if not items:
        return []
    curves = [c for c, _ in items]
    const = _batch_constants(curves)
    live = [k for k, (_, spans) in enumerate(items) if spans]
    if not live:
        return [hopf_table([]) for _ in items]
    span_of = [(k, sp) for k in live for sp in items[k][1]]  # one numbering of the spans of every item
    # Q (Eq. 11) depends only on the airplane: one set of real roots serves every curve of the batch
    P, piece, gap = _hopf_samples([sp for _, sp in span_of], _real_roots_q(items[live[0]][0]))
    owner = np.array([k for k, _ in span_of])[piece]
    sheet = np.array([sp[0].sheet for _, sp in span_of], dtype=float)[piece]
    rows: list[list] = [[] for _ in items]
    with np.errstate(all="ignore"):
        H, _ = _delta4_at(curves, owner, P, sheet, kind, const)
    j = np.flatnonzero((np.sign(H[:-1]) * np.sign(H[1:]) < 0) & (piece[:-1] == piece[1:]) & ~gap[:-1])
    if len(j):
        i, own, sh = piece[j], owner[j], sheet[j]
        p = illinois(lambda x, idx: _delta4_at(curves, own[idx], x, sh[idx], kind, const)[0],
                     P[j], P[j + 1], H[j], H[j + 1], xtol=HOPF_XTOL)
        da = da_of_p_many(curves, own, p, sh)
        ap, de, dr, degree, _ = const
        qq, rr, bb, aa, eig, *_ = _stability_at(ap, p, da, _at(de, own), _at(dr, own), _at(degree, own), growth,
                                                kind)
        for k in range(len(p)):
            omega = hopf_frequency(eig[k]) if np.all(np.isfinite(eig[k])) else None
            if omega is None:
                continue
            item, (pc, _) = span_of[i[k]]
            if any(abs(p[k] - r_[0]) <= 1e-9 * (1 + abs(p[k])) and abs(da[k] - r_[1]) <= 1e-9
                   for r_ in rows[item]):
                continue
            rows[item].append((float(p[k]), float(da[k]), pc.segment, omega, qq[k], rr[k], bb[k], aa[k]))
    return [hopf_table(r_) for r_ in rows]


# --- one branch computation serving folds and Hopf points -----------------------------------
@dataclass
class Bifurcations:
    """Folds and Hopf points of every branch in an aileron range, from one branch computation."""

    curve: SolutionCurve
    da_range: tuple[float, float]
    labels: dict
    folds: dict
    root_bound: float
    growth: float = DEFAULT_ATTRACTOR_GROWTH
    jacobian_kind: str = "exact"

    @functools.cached_property
    def spans(self) -> list:
        """The in-range part of every piece (computed on first use: folds alone do not need it)."""
        return _spans(self.curve, self.da_range[0], self.da_range[1], self.root_bound)

    @functools.cached_property
    def hopf(self) -> dict:
        """Hopf points, computed on first use (critical controls need only the folds)."""
        return hopf_points(self.curve, self.spans, self.growth, self.jacobian_kind)


#: Bifurcations by (airplane, de, dr, da_range, degree, growth, jacobian kind).
_BIFURCATIONS = BatchMemo(256)


def bifurcations_many(ap: Airplane, des, dr: float, da_range: tuple[float, float], degree: int = 5,
                      growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact",
                      hopf: bool = True) -> list:
    """:func:`bifurcations` for several elevator values ``des`` (rad) at once, one
    :class:`Bifurcations` each, identical bit for bit to the single calls' (and memoised with them).

    The curves of the batch are prepared together (:func:`pss.core.branches.prepared_curves`), and
    with ``hopf`` their in-range spans and Hopf points are found in one pass for all of them, so
    that one root finding, one fold verification and one Hopf refinement serve every elevator value.
    ``hopf=False`` leaves the Hopf points to be computed on first use, curve by curve (critical
    controls need only the folds).
    """
    from .branches import LABEL_DA, prepared_curves

    _check_degree(degree)
    lo, hi, dr = float(da_range[0]), float(da_range[1]), float(dr)
    da_max = max(LABEL_DA, abs(lo), abs(hi))
    keys = [(ap, float(de), dr, lo, hi, degree, growth, jacobian_kind) for de in des]

    def build(missing):
        prepared = prepared_curves(ap, [k[1] for k in missing], dr, degree, da_max)
        return [Bifurcations(curve, (lo, hi), labels, _folds(curve, lo, hi, growth, jacobian_kind), R, growth,
                             jacobian_kind) for curve, R, labels in prepared]

    out = _BIFURCATIONS.get_many(keys, build)
    if hopf:
        # the cached properties, filled for the batch (a value given twice is one object, done once)
        todo = list({id(b): b for b in out if "hopf" not in b.__dict__}.values())
        need = [b for b in todo if "spans" not in b.__dict__]
        for b, s in zip(need, _spans_many([(b.curve, lo, hi, b.root_bound) for b in need])):
            b.__dict__["spans"] = s
        for b, h in zip(todo, hopf_points_many([(b.curve, b.spans) for b in todo], growth, jacobian_kind)):
            b.__dict__["hopf"] = h
    return out


def bifurcations(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], degree: int = 5,
                 growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact") -> Bifurcations:
    """Every fold and Hopf point for aileron in ``da_range`` (rad); labels as :func:`branches`.

    One curve (memoised per airplane, de, dr, degree) serves folds, Hopf points, branches and
    critical controls. Folds are verified (:mod:`pss.core.bifurcations`); the Hopf points and spans
    are computed on first use. The batch of one of :func:`bifurcations_many`.
    """
    return bifurcations_many(ap, (de,), dr, da_range, degree, growth, jacobian_kind, hopf=False)[0]


bifurcations.cache_clear = _BIFURCATIONS.cache_clear


def _folds(curve: SolutionCurve, lo, hi, growth, kind) -> dict:
    """The verified folds of the curve with lo <= da <= hi, with the two segments that meet there."""
    v = curve.verified
    seg = {(round(p, 12), round(da, 12)): (curve.pieces[ia].segment, curve.pieces[ib].segment)
           for p, da, ia, ib in curve.fold_points}
    rows = []
    for p, da in zip(v["p"], v["da"]):
        if not lo <= da <= hi:
            continue
        sa, sb = seg.get((round(p, 12), round(da, 12)), (None, None))
        if sa is None:  # not at a junction of two pieces (should not happen): locate either side
            h = 1e-7 * (1 + abs(p))
            sa, sb = curve.locate(p - h, da), curve.locate(p + h, da)
        rows.append((p, da, sa, sb))
    if not rows:
        z = np.zeros(0)
        return dict(p=z, da=z, seg_a=z.astype(int), seg_b=z.astype(int), q=z, r=z, beta=z, dalpha=z,
                    min_abs_eig=z, near_q0=z.astype(bool))
    p, da, sa, sb = (np.array(v) for v in zip(*rows))
    q, r, beta, dalpha, eig, *_ = _stability(curve, p, da, growth, kind)
    near = np.abs(npoly.polyval(p, curve.Q)) / _poly_scale(curve.Q, p) < NEAR_Q0_TOL
    return dict(p=p, da=da, seg_a=sa.astype(int), seg_b=sb.astype(int), q=q, r=r, beta=beta,
                dalpha=dalpha, min_abs_eig=np.abs(eig).min(axis=1),
                near_q0=near if curve.degree == 9 else np.zeros(len(p), bool))


def hopf_table(rows: list) -> dict:
    """Hopf rows (p, da, segment, omega, q, r, beta, dalpha) as a dict of arrays."""
    keys = ("p", "da", "segment", "omega", "q", "r", "beta", "dalpha")
    if not rows:
        return {k: np.zeros(0) for k in keys}
    return {k: np.array(v) for k, v in zip(keys, zip(*rows))}

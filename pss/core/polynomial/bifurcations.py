"""Hopf points and the one computation of a curve's bifurcations (fixed de, dr).

The curve of :func:`prepared_curve` (refined by the safety net over |da| <= ``LABEL_DA``, with its
range-independent labels) serves folds, Hopf points, branches, solutions and critical controls; its
folds are verified by :mod:`pss.core.polynomial.folds`.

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

from ..model.airplane import Airplane
from .curve import NEAR_Q0_TOL, SolutionCurve, _check_degree, da_of_p_many
from ..labels import LABEL_DA, label_extents
from ..memo import BatchMemo
from ..model.pss_equations import jacobian_eq17, jacobian_exact_entries, pss_state
from .roots import _poly_scale, illinois, real_roots
from .safety_net import _split_nonmonotone_many
from .spans import _spans, _spans_many
from ..model.stability import (DEFAULT_ATTRACTOR_GROWTH, _stability, _stability_at, charpoly, charpoly_sparse,
                        hopf_frequency, qr_factor)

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


# --- the shared curve of an airplane and (de, dr, degree) ------------------------------------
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
        return [(c, R, label_extents(c, ((pc.segment, a, b) for pc, (a, b) in s), da_max))
                for c, R, s in zip(curves, Rs, spans)]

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


# --- Hopf points -------------------------------------------------------------------------------
def _delta4(c: np.ndarray) -> np.ndarray:
    """Hurwitz determinant Delta_4 of monic quintics c (..., 6), high to low (closed form)."""
    a1, a2, a3, a4, a5 = (c[..., k] for k in range(1, 6))
    return (a1 * a2 - a3) * (a3 * a4 - a2 * a5) - (a1 * a4 - a5) ** 2


def _batch_constants(curves) -> tuple:
    """(ap, de, dr, degree, qr) of a batch of curves of one airplane: each a number if every curve has
    the same, else an array with one value per curve (indexed by :func:`_at`)."""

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

    with np.errstate(all="ignore"):
        try:
            x = pss_state(ap, ps, da, de, dr)
        except np.linalg.LinAlgError:
            x = np.full(ps.shape + (4,), np.nan)
    return x[..., 0], x[..., 1], x[..., 2], x[..., 3]


def _real_roots_q(curve) -> np.ndarray:
    """Real roots of Q (Eq. 11), once per curve."""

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
    :func:`pss.core.polynomial.spans._spans` gives them; one table per item, each exactly :func:`hopf_points`'s.

    One sampling pass of Delta_4, one vectorised Illinois refinement (which stops each bracket by its
    own test, so every item gets the iterations it gets alone) and one eigenvalue check serve all.
    """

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

    The curves of the batch are prepared together (:func:`prepared_curves`), and
    with ``hopf`` their in-range spans and Hopf points are found in one pass for all of them, so
    that one root finding, one fold verification and one Hopf refinement serve every elevator value.
    ``hopf=False`` leaves the Hopf points to be computed on first use, curve by curve (critical
    controls need only the folds).
    """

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
    critical controls. Folds are verified (:mod:`pss.core.polynomial.bifurcations`); the Hopf points and spans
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

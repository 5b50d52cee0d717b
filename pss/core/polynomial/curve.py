"""The explicit PSS solution curve for fixed (de, dr): monotone pieces da(p), joined into segments.

Design (why it cannot miss a branch). For fixed (de, dr) the PSS polynomial is affine in da
(fifth degree, Eq. 16) or quadratic in da (ninth degree, Eq. 15). So the whole solution set in
the (da, p) plane is explicit: da = -A(p)/B(p), or the two roots of N0 + da N1 + da^2 N2 = 0. The real
p axis is cut at the real roots of a few exact polynomials: the fold condition d(da)/dp = 0 (the
numerator A'B - AB', or the resultant of N and dN/dp in da), the poles (B = 0, or N2 = 0), and the
discriminant of the quadratic. On each interval, da(p) is smooth and monotone, so it is one
*piece* of a branch. Pieces that continue each other are joined (where more than two ends meet, at
a node of the curve, by their tangents); pieces that meet at a *verified* fold (a regular point of
the curve with a zero eigenvalue of the exact Jacobian, :mod:`pss.core.polynomial.folds`) stay apart.
The ninth-degree curve's nodes are the real roots of Q, where its two sheets cross (the
discriminant's double roots): each is one exact breakpoint (:func:`_snap_to_nodes`), and its ends
are evaluated just outside the rounding zone there (:data:`NODE_GAP`).
Every real p within the Fujiwara root bound (:meth:`SolutionCurve.root_bound`) is covered, so every
branch inside the da range is found, without marching. The root finding and the bound are
:mod:`pss.core.polynomial.roots`; the sampled check of every piece, :mod:`pss.core.polynomial.safety_net`; the part of each
piece inside an aileron range, :mod:`pss.core.polynomial.spans`. Curves of one airplane are built in batches
(:meth:`SolutionCurve.many`), each identical, bit for bit, to the one built alone.

Stability is from the exact Jacobian of the gravity-free equations (:func:`jacobian_exact`) of the
model whose equilibria the solutions are: without the q r term for degree 5 (so a fold has an exact
zero eigenvalue), with it for degree 9. ``jacobian="eq17"`` uses Eq. (17) as printed instead.

All angles are radians, rates rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.airplane import Airplane
from ..model.appendix_a import rates5, residual_scale5
from .folds import verified_folds, verified_folds_many
from ..model.pss_equations import polynomials, pss_state, roll_residual
from .roots import (_horner_columns, _hval, _pder, _poly_scale, _polyadd, _polyder, _polymul, _polysub,
                    _sign_changes, _sign_changes_many, fujiwara_bound, real_roots, real_roots_many)
from ..model.stability import qr_factor
from ..errors import ArgumentError


#: A ninth-degree root is "near Q = 0" (one of the paper's four extra, divergent solutions) when
#: |Q(p)| is below this fraction of the sum of the magnitudes of its terms.
NEAR_Q0_TOL = 1e-3


#: Breakpoints of a quadratic (degree-9) curve within this fraction of (1 + |p|) of a node (a real
#: root of Q) are copies of it and become the node (:func:`_snap_to_nodes`).
NODE_SNAP = 1e-5
#: Piece ends at a node are evaluated this fraction of (1 + |p|) inside the piece: outside the
#: rounding zone of the discriminant's double root there (B: noise ~5e-6 against a discriminant of
#: ~1e10 (p - p_node)^2, so da is NaN or noise within ~1e-8 of the node and exact to ~1e-9 at 1e-7).
NODE_GAP = 1e-7


def _snap_to_nodes(breaks: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Breakpoints with every node among them and the copies of each (within :data:`NODE_SNAP`) removed.

    At a real root of Q the two roots of the ninth-degree quadratic in da are equal: the discriminant
    has a double root there, and the ordinary branch crosses the near-vertical one of the extra,
    divergent solutions (a node; the solutions there are near Q = 0). The fold resultant's multiple
    root and the discriminant's scanned sign changes scatter around it by up to ~6e-6 (B). Left
    apart, the copies cut the node into slivers whose ends are rounding noise, and where none fell
    on the node a piece ran through it on one sheet, kinked (the sheets swap at a node): rounding
    decided how the branches were joined, and mirror nodes were joined differently. With the node as
    the one breakpoint, the four ends there are paired by their tangents (:meth:`SolutionCurve._ends`).
    """
    if not len(nodes):
        return breaks
    near = np.any(np.abs(breaks[:, None] - nodes[None, :]) <= NODE_SNAP * (1 + np.abs(nodes[None, :])), axis=1)
    return np.unique(np.concatenate([breaks[~near], nodes]))


def _check_degree(degree: int) -> None:
    if degree not in (5, 9):
        raise ArgumentError(f"degree must be 5 (Eq. 16) or 9 (Eq. 15), got {degree!r}")


def fold_polynomial(a0: np.ndarray, a1: np.ndarray, a2: np.ndarray, affine: bool) -> np.ndarray:
    """A polynomial in p whose real roots include every fold of N = a0 + da a1 + da^2 a2 = 0.

    Affine (a2 = 0): da = -a0/a1, d(da)/dp = 0 at the roots of a0' a1 - a0 a1'. Quadratic: the
    resultant in da of N and dN/dp, (a2 b0 - a0 b2)^2 - (a2 b1 - a1 b2)(a1 b0 - a0 b1) with b = a'.
    """
    # numpy.polynomial's arithmetic exactly as before (its operations, without its per-call series
    # conversion): the resultant's near-multiple roots at the nodes are rounding-sensitive, and the
    # breakpoints (hence the pieces) should not move
    m, sub, der = _polymul, _polysub, _polyder
    if affine:
        return sub(m(der(a0), a1), m(a0, der(a1)))
    b0, b1, b2 = der(a0), der(a1), der(a2)
    r1 = sub(m(a2, b0), m(a0, b2))
    return sub(m(r1, r1), m(sub(m(a2, b1), m(a1, b2)), sub(m(a1, b0), m(a0, b1))))


def _defined_at_q0(ap, p, q, r, beta, dalpha, da, de, dr, degree) -> np.ndarray:
    """False for points within rounding of a root of Q where the state of Eq. (9) is not a solution.

    There the 4x4 system is (numerically) singular; such a point is kept only if the five PSS
    equations still hold to 1e-9 (relative to their terms).
    """
    P = polynomials(ap)
    p = np.asarray(p, dtype=float)
    qrel = np.abs(npoly.polyval(p, P.Q)) / _poly_scale(P.Q, p)
    ok = np.ones(p.shape, bool)
    near = qrel < 1e-6
    if np.any(near):
        qr_ = qr_factor(degree)
        sel = [np.asarray(v)[near] if np.ndim(v) else v for v in (p, q, r, dalpha, beta, da, de, dr)]
        with np.errstate(all="ignore"):
            res = np.max(np.abs(np.array(rates5(ap, *sel, qr_))) / np.array(residual_scale5(ap, *sel, qr_)), axis=0)
        ok[near] = res < 1e-9
    return ok


def polish_on_equations(ap, p, da, de, dr, degree) -> np.ndarray:
    """One Newton step on the rolling equation itself (Eq. 12 with the state of Eq. 9) at roots p of
    V or N (arrays p, da, de broadcast; dr a float).

    The roots of the ninth-degree polynomial next to a root of Q are ill-conditioned: the rounding
    of N's coefficients moves them by ~1e-13 (hundreds of ulps; B, degree 9, p = 3.6968: 3.5e-13
    from the exact root of the rounded polynomial, whose exact state still leaves a p-dot residual
    of 3e-9 relative to its terms). Eq. (12) evaluated directly has no such coefficient rounding, so
    one step on it brings the residual to the conditioning of the state map (~1e-12). The
    derivative is a central difference over a step of 1e-4 of the distance to the nearest pole
    |Q/Q'| (its error only scales the already tiny step); a step larger than 1e-9 (relative) is a
    jump, not a polish, and is not taken.
    """
    P = polynomials(ap)
    p = np.asarray(p, dtype=float)
    if not p.size:
        return p
    qr = qr_factor(degree)

    def f(x):
        with np.errstate(all="ignore"):
            st = pss_state(ap, x, da, de, dr)
            return roll_residual(ap, x, st, da, dr, qr)

    with np.errstate(all="ignore"):
        dist = np.abs(_hval(P.Q, p) / _hval(_pder(P.Q), p))
        h = np.clip(1e-4 * dist, 1e-12 * (1 + np.abs(p)), 1e-6 * (1 + np.abs(p)))
        fp = (f(p + h) - f(p - h)) / (2 * h)
        step = f(p) / fp
    ok = np.isfinite(step) & (np.abs(step) <= 1e-9 * (1 + np.abs(p)))
    return np.where(ok, p - step, p)


# --- the explicit solution curve for fixed (de, dr) ----------------------------------------
@dataclass
class Piece:
    """An interval of p on which da(p) is one smooth monotone function (``sheet`` picks the root)."""

    p_lo: float
    p_hi: float
    sheet: int  # 0 for degree 5; +1 / -1 for the two roots of the degree-9 quadratic
    segment: int = -1


class SolutionCurve:
    """The whole PSS solution set over da, for fixed (de, dr), as explicit pieces da(p)."""

    def __init__(self, ap: Airplane, de: float, dr: float, degree: int = 5):
        self._setup(ap, de, dr, degree)
        SolutionCurve._build([self])

    @classmethod
    def many(cls, ap: Airplane, cases: list) -> list:
        """The curves of one airplane for several (de, dr, degree) at once: ``[SolutionCurve(ap, de, dr,
        degree) for de, dr, degree in cases]``, the same curves bit for bit, with the root finding
        (:func:`real_roots_many`, :func:`_sign_changes_many`) and the fold verification
        (:func:`pss.core.polynomial.folds.verified_folds_many`) done for all of them together."""
        curves = []
        for de, dr, degree in cases:
            c = cls.__new__(cls)
            c._setup(ap, de, dr, degree)
            curves.append(c)
        cls._build(curves)
        return curves

    def _setup(self, ap: Airplane, de: float, dr: float, degree: int) -> None:
        """The polynomials of the curve: N0, N1, N2 (A, B, 0 when affine), the discriminant D."""
        _check_degree(degree)
        self.ap, self.de, self.dr, self.degree = ap, de, dr, degree
        P = polynomials(ap)
        self.Q = P.Q
        if degree == 9:
            N0, N1, N2 = P.N9_quadratic(de, dr)
        # The ninth-degree N is quadratic in da only through the q r term's da-da part; when the
        # aileron moves neither q nor r at fixed p (N_da = y_da = 0), N2 vanishes and N is affine.
        self.affine = degree == 5 or np.max(np.abs(N2)) <= 1e-14 * max(np.max(np.abs(N1)), 1e-300)
        if self.affine:
            A, B = P.V5_affine(de, dr) if degree == 5 else (N0, N1)
            if not np.any(B):
                raise ValueError(f"airplane {ap.name}: aileron has no effect (L_da = N_da = y_da = 0)")
            self.N0, self.N1, self.N2 = A, B, np.zeros(1)
        else:
            self.N0, self.N1, self.N2 = N0, N1, N2
            self.D = _polysub(_polymul(self.N1, self.N1), 4 * _polymul(self.N0, self.N2))

    @staticmethod
    def _build(curves: list) -> None:
        """Breakpoints, verified folds and pieces of set-up curves (:meth:`_setup`), together.

        The breakpoints of p are the real roots of the fold polynomial, of the pole polynomial B
        (affine) or the sign changes of the discriminant D and of N2 (quadratic). Polynomials that
        depend on the controls (fold polynomials, D, N at da = 0) go through one batched call for all
        curves; those that do not (B, N2) through the memoised one-by-one calls, which compute them
        once per airplane.
        """
        fold_polys = [fold_polynomial(c.N0, c.N1, c.N2, c.affine) for c in curves]
        # High-degree polynomials: accept near-real roots generously; a spurious breakpoint only
        # splits a piece (joined again below), while a missed fold would merge two branches.
        fold_roots = real_roots_many(fold_polys, 1e-3, np.inf)
        quad = [c for c in curves if not c.affine]
        disc = dict(zip(map(id, quad), _sign_changes_many([c.D for c in quad])))
        for c, fr in zip(curves, fold_roots):
            c.fold_roots = fr
            if c.affine:
                breaks = [fr, real_roots(c.N1, 1e-3, np.inf)]
            else:
                breaks = [fr, disc[id(c)], _sign_changes(c.N2)]
            c.breaks = np.unique(np.concatenate(breaks)) if any(len(b) for b in breaks) else np.zeros(0)
            if not c.affine:  # the nodes: real roots of Q, where the two sheets cross
                c.nodes = real_roots(c.Q, 1e-9)
                c.breaks = _snap_to_nodes(c.breaks, c.nodes)
        for c, s0 in zip(curves, SolutionCurve._roots_at_many(curves, 0.0)):
            c._sol0 = s0  # the basic segment's da = 0 solutions (:meth:`_join_pieces`)
        for c, v in zip(curves, verified_folds_many(curves)):
            c._place_folds(v)
        for c in curves:
            c._build_pieces()

    # da(p) on a sheet
    def da_of_p(self, p, sheet):
        """da on the curve at p; ``sheet`` is 0 (affine), +1 / -1 (the two roots), or an array of those."""
        p = np.asarray(p, dtype=float)
        if self.affine:
            return _da_affine(*self.n012(p, 2))  # N2 = 0 is not needed
        return _da_quadratic(*self.n012(p), sheet)

    def n012(self, p, rows: int = 3):
        """N0(p), N1(p), N2(p) by one Horner loop on the stacked coefficients: the same operations,
        hence the same bits, as Horner on each (:func:`_hval`, which polishes the breakpoints, so that
        at a polished pole the denominator is exactly what the polish left), a third of the calls.
        ``rows=2``: N0 and N1 only (the same bits for those two)."""
        return _horner_columns(self._coef_columns(rows), np.asarray(p, dtype=float))

    def _coef_columns(self, rows: int = 3) -> np.ndarray:
        """(n, rows) low-to-high coefficients of N0, N1 (, N2), zero-padded to one length; cached."""
        key = "_C" if rows == 3 else "_C2"
        C = self.__dict__.get(key)
        if C is None:
            n = max(len(self.N0), len(self.N1), len(self.N2))
            C = np.zeros((n, 3))
            for k, c in enumerate((self.N0, self.N1, self.N2)):
                C[: len(c), k] = c
            if rows != 3:
                C = np.ascontiguousarray(C[:, :rows])
            self.__dict__[key] = C
        return C

    def root_bound(self, da_max: float) -> float:
        """Fujiwara bound on |p| for every root with |da| <= da_max (:func:`fujiwara_bound`)."""
        return fujiwara_bound(self.N0, self.N1, self.N2, da_max)

    def _build_pieces(self) -> None:
        self.__dict__.pop("_span_ends_memo", None)  # :func:`_span_ends` of the previous pieces
        sheets = (0,) if self.affine else (1, -1)
        # breaks closer than 1e-9 (relative) are one junction (copies of a multiple root): pieces
        # between them would be too short for their tangents to mean anything; folds are kept
        br = np.sort(self.breaks)
        if len(br) > 1:
            fp = self.verified["p"] if hasattr(self, "verified") else np.zeros(0)
            keep = [br[0]]
            for x in br[1:]:
                if x - keep[-1] <= 1e-9 * (1 + abs(x)):
                    if np.any(np.abs(fp - x) <= 1e-15 * (1 + abs(x))):
                        keep[-1] = x  # a verified fold wins
                    continue
                keep.append(x)
            self.breaks = np.array(keep)
        edges = np.concatenate([[-np.inf], self.breaks, [np.inf]])
        mids = np.array([_mid(lo, hi) for lo, hi in zip(edges[:-1], edges[1:])])
        if self.affine:
            fin = {0: np.isfinite(self.da_of_p(mids, 0))}
        else:  # both sheets in one evaluation (elementwise: the values of one call per sheet)
            both = np.isfinite(self.da_of_p(np.concatenate([mids, mids]), np.repeat([1, -1], len(mids))))
            fin = {1: both[: len(mids)], -1: both[len(mids):]}
        self.pieces: list[Piece] = []
        for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
            for s in sheets:
                if fin[s][k]:
                    self.pieces.append(Piece(float(lo), float(hi), s))
        self._join_pieces()

    def _place_folds(self, verified: dict | None = None) -> None:
        """Verified folds (:func:`pss.core.polynomial.folds.verified_folds`, or ``verified`` if given: its
        result for this curve) become exact breakpoints.

        The companion-matrix root nearest each fold is replaced by the polished fold, so that two
        pieces meet exactly at it.
        """
        if verified is None:
            verified = verified_folds(self)
        self.verified = verified
        br = list(self.breaks)
        for pf in self.verified["p"]:
            if br:
                j = int(np.argmin(np.abs(np.array(br) - pf)))
                if abs(br[j] - pf) <= 1e-6 * (1 + abs(pf)):
                    br.pop(j)
            br.append(float(pf))
        self.breaks = np.unique(np.array(br, dtype=float))

    def finite_end(self, piece: Piece, end: str, bound: float = np.inf) -> float:
        """The piece's end (clipped to |p| <= bound), moved inside just enough that da is finite."""
        return float(self.finite_ends([piece], np.array([end == "lo"]), np.array([bound]))[0])

    def finite_ends(self, pieces: list, lo_end: np.ndarray, bound: np.ndarray) -> np.ndarray:
        """:meth:`finite_end` for many piece ends at once (``lo_end``: True for the low end).

        At a discriminant root the computed discriminant may be slightly negative (NaN) and at a
        pole da is infinite; stepping in by up to a few ulps-times-1e4 (doubling, 40 steps at most)
        recovers the limit.
        """
        plo = np.array([pc.p_lo for pc in pieces], dtype=float)
        phi = np.array([pc.p_hi for pc in pieces], dtype=float)
        sheet = np.array([pc.sheet for pc in pieces])
        lo_end = np.asarray(lo_end, bool)
        p_end = np.where(lo_end, np.maximum(plo, -bound), np.minimum(phi, bound))
        other = np.where(lo_end, np.minimum(phi, bound), np.maximum(plo, -bound))
        x = p_end.copy()
        act = np.flatnonzero(np.isfinite(p_end) & np.isfinite(other))
        if not len(act):
            return x
        # the points tried, x_0 = p_end and x_j = p_end + sgn step 2^(j-1) (exact doublings), all in
        # one evaluation; the result is the first finite one, or the first past the other end (not
        # evaluated), or x_40: what stepping in one doubling at a time gives
        pa, sg, oa = p_end[act], np.where(lo_end, 1.0, -1.0)[act], other[act]
        step = np.ldexp((1e-13 * (1 + np.abs(p_end)))[act][:, None], np.arange(40))
        X = np.concatenate([pa[:, None], pa[:, None] + sg[:, None] * step], axis=1)  # (m, 41)
        with np.errstate(all="ignore"):
            fin = np.isfinite(self.da_of_p(X[:, :40], 0 if self.affine else sheet[act][:, None]))
        crossed = (X - oa[:, None]) * (pa - oa)[:, None] <= 0
        stop = np.zeros(X.shape, bool)
        stop[:, 0] = fin[:, 0]
        stop[:, 1:] = crossed[:, 1:]
        stop[:, 1:40] |= fin[:, 1:]
        stop[:, 40] = True
        x[act] = X[np.arange(len(act)), np.argmax(stop, axis=1)]
        return x

    def _ends(self):
        """Every finite piece end: arrays p, da, inward unit tangent (tp, tda), piece index.

        The tangent is taken over a short chord into the piece (a quarter of its width, at most
        1e-5 relative): it tells which ends continue each other where more than two meet.
        """
        n = len(self.pieces)
        if not n:
            return None
        lohi = np.array([(pc.p_lo, pc.p_hi) for pc in self.pieces], dtype=float)  # (n, 2)
        pe = lohi.ravel()  # piece by piece, the low end before the high end
        fin_end = np.isfinite(pe)
        if not fin_end.any():
            return None
        pe = pe[fin_end]
        idx = np.repeat(np.arange(n), 2)[fin_end]
        sgn = np.tile([1.0, -1.0], n)[fin_end]
        w = np.repeat(lohi[:, 1] - lohi[:, 0], 2)[fin_end]
        sheet = np.array([pc.sheet for pc in self.pieces])[idx]
        h = np.where(np.isfinite(w), np.minimum(0.25 * w, 1e-5 * (1 + np.abs(pe))), 1e-5 * (1 + np.abs(pe)))
        # da at the ends and a chord's length inside, in one evaluation (elementwise: the same values)
        m = len(pe)
        both = self.da_of_p(np.concatenate([pe, pe + sgn * h]), 0 if self.affine else np.concatenate([sheet, sheet]))
        ve, vin = both[:m], both[m:]
        at = self.at_node(pe)
        bad = np.flatnonzero(~np.isfinite(ve) & ~at)
        if len(bad):  # rounding at a discriminant root: step inside
            x = self.finite_ends([self.pieces[idx[k]] for k in bad], sgn[bad] > 0,
                                 np.abs(pe[bad]) + 2 * np.abs(w[bad]) + 1)
            ve[bad] = self.da_of_p(x, 0 if self.affine else sheet[bad])
        tp, tv = sgn * h, vin - ve
        k = np.flatnonzero(at)
        if len(k):  # at a node: a chord from just outside its rounding zone, extrapolated to the node
            g = np.minimum(NODE_GAP * (1 + np.abs(pe[k])), 0.25 * h[k])
            v1, v2 = np.split(self.da_of_p(np.concatenate([pe[k] + sgn[k] * g, pe[k] + sgn[k] * (g + h[k])]),
                                           np.concatenate([sheet[k], sheet[k]])), 2)
            ve[k] = v1 - (v2 - v1) * (g / h[k])
            tv[k] = v2 - v1
        nrm = np.hypot(tp, tv)
        with np.errstate(invalid="ignore", divide="ignore"):
            return pe, ve, tp / nrm, tv / nrm, idx

    def at_node(self, p) -> np.ndarray:
        """Whether each p is one of the curve's nodes (exactly: nodes are breakpoints)."""
        nodes = self.__dict__.get("nodes")
        p = np.asarray(p, dtype=float)
        return np.isin(p, nodes) if nodes is not None and len(nodes) else np.zeros(p.shape, bool)

    def _join_pieces(self) -> None:
        """Join pieces that continue each other; pieces meeting at a verified fold stay apart.

        Ends meet where their p and da agree. Where more than two ends meet (two branches crossing
        at a node, or rounding-split pieces) each end is paired with the one whose inward tangent
        is most nearly opposite (a smooth continuation). A pair is a fold only if a verified fold
        lies there (zero eigenvalue, regular point: see :mod:`pss.core.polynomial.folds`), never because
        of the sign of a rounding-level difference of da.
        """
        n = len(self.pieces)
        parent = list(range(n))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        self.fold_points: list[tuple[float, float, int, int]] = []
        E = self._ends()
        if E is not None:
            pe, ve, tp, tv, idx = E
            ok = np.isfinite(ve) & np.isfinite(tp) & np.isfinite(tv)
            with np.errstate(invalid="ignore"):
                same_p = np.abs(pe[:, None] - pe[None, :]) <= 1e-9 * (1 + np.abs(pe[:, None]))
                same_v = np.abs(ve[:, None] - ve[None, :]) <= 1e-6 * (1 + np.abs(ve[:, None]))
            cand = same_p & same_v & ok[:, None] & ok[None, :] & (idx[:, None] != idx[None, :])
            a_, b_ = np.nonzero(np.triu(cand, 1))
            cost = np.hypot(tp[a_] + tp[b_], tv[a_] + tv[b_])
            fp, fd = self.verified["p"], self.verified["da"]
            # scalar loop on Python floats (the same IEEE operations as on float64, without numpy's
            # per-call cost on the few verified folds)
            fpl, fdl, pel, vel, idxl = fp.tolist(), fd.tolist(), pe.tolist(), ve.tolist(), idx.tolist()
            folds_ = list(zip(fpl, fdl))
            al, bl = a_.tolist(), b_.tolist()
            usedl = [False] * len(pel)
            for k in np.argsort(cost, kind="stable").tolist():
                a, b = al[k], bl[k]
                if usedl[a] or usedl[b]:
                    continue
                usedl[a] = usedl[b] = True
                ia, ib = idxl[a], idxl[b]
                pa, va = pel[a], vel[a]
                tp_, tv_ = 1e-9 * (1 + abs(pa)), 1e-6 * (1 + abs(va))
                hit = next(((f, d) for f, d in folds_ if abs(f - pa) <= tp_ and abs(d - va) <= tv_), None)
                if hit is not None:
                    self.fold_points.append((hit[0], hit[1], ia, ib))
                else:
                    parent[find(ia)] = find(ib)
        roots = sorted({find(i) for i in range(n)})
        for i, pc in enumerate(self.pieces):
            pc.segment = roots.index(find(i))
        self.n_segments = len(roots)
        # basic segment: the one through the solution of smallest |p| at da = 0
        sol0 = self.__dict__.get("_sol0")  # set by :meth:`_build` for a batch (N does not change)
        if sol0 is None:
            sol0 = self._sol0 = self._roots_at(0.0)
        self.basic_segment = None
        if len(sol0):
            p0 = sol0[np.argmin(np.abs(sol0))]
            self.basic_segment = self.locate(p0, 0.0)

    @property
    def fold_links(self) -> list:
        """(da, segment_a, segment_b) of every verified fold between two pieces: the fold adjacency
        :mod:`pss.core.labels` numbers the branches by."""
        return [(da, self.pieces[ia].segment, self.pieces[ib].segment) for _, da, ia, ib in self.fold_points]

    def _roots_at(self, da: float) -> np.ndarray:
        """p of every solution at aileron da (ninth degree: without those next to a root of Q)."""
        return SolutionCurve._roots_at_many([self], da)[0]

    @staticmethod
    def _roots_at_many(curves: list, da: float) -> list:
        """:meth:`_roots_at` of several curves: their polynomials' roots in one :func:`real_roots_many`."""
        coefs = [_polyadd(_polyadd(c.N0, da * c.N1), da * da * c.N2) for c in curves]
        out = []
        for c, ps in zip(curves, real_roots_many(coefs)):
            if c.degree == 9 and len(ps):
                qrel = np.abs(npoly.polyval(ps, c.Q)) / _poly_scale(c.Q, ps)
                ps = ps[qrel >= NEAR_Q0_TOL]
            out.append(ps)
        return out

    def locate(self, p: float, da: float) -> int:
        """Segment index of the solution (p, da); -1 if it lies on no piece (should not happen)."""
        tol = 1e-9 * (1 + abs(p))
        on = [pc for pc in self.pieces if pc.p_lo - tol <= p <= pc.p_hi + tol]
        if not on:
            return -1
        # every candidate piece in one evaluation (elementwise: the values one call each gives)
        with np.errstate(all="ignore"):
            v = self.da_of_p(np.full(len(on), float(p)), np.array([pc.sheet for pc in on]))
        err = np.abs(v - da)
        err = np.where(err < np.inf, err, np.inf)  # NaN never wins
        k = int(np.argmin(err))  # the first of the smallest, as a strict < scan keeps
        return on[k].segment if err[k] < np.inf else -1


def _da_affine(n0, n1):
    """da = -N0 / N1 on an affine curve (Eq. 16, or Eq. 15 with N2 = 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return -n0 / n1


def _da_quadratic(n0, n1, n2, sheet):
    """The root ``sheet`` (+1 / -1, scalar or per point) of N0 + da N1 + da^2 N2 = 0 (Eq. 15)."""
    disc = n1 * n1 - 4 * n0 * n2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        # numerically stable quadratic roots: q = -(n1 + sign(n1) sq)/2 ; roots q/n2, n0/q
        s = np.where(n1 >= 0, 1.0, -1.0)
        qq = -0.5 * (n1 + s * sq)
        r_big, r_small = qq / n2, n0 / qq
        # sheet +1 is the root (-n1 + sq)/(2 n2), sheet -1 the root (-n1 - sq)/(2 n2)
        if np.ndim(sheet) == 0:
            if sheet > 0:
                return np.where(s < 0, r_big, r_small)
            return np.where(s < 0, r_small, r_big)
        return np.where((s < 0) == (np.asarray(sheet) > 0), r_big, r_small)


def da_of_p_many(curves: list, owner, p, sheet) -> np.ndarray:
    """da on several curves at once: point i is on ``curves[owner[i]]`` at p[i], on sheet[i] (or one
    scalar sheet; ignored on affine curves). 1-d owner, p (and sheet).

    Element for element the bits of ``curves[owner[i]].da_of_p(p[i], sheet[i])``: one Horner loop on
    per-point coefficient columns for each group of curves of one kind (affine or quadratic) and one
    coefficient length, then the same root formula (:func:`_da_affine`, :func:`_da_quadratic`).
    """
    p = np.asarray(p, dtype=float)
    if len(curves) == 1:
        c = curves[0]
        return c.da_of_p(p, 0 if c.affine else sheet)
    owner = np.asarray(owner)
    groups: dict = {}
    for k, c in enumerate(curves):
        groups.setdefault((c.affine, c._coef_columns(2 if c.affine else 3).shape[0]), []).append(k)
    out = np.empty(p.shape)
    for (affine, _), ks in groups.items():
        rows = 2 if affine else 3
        stack = np.stack([curves[k]._coef_columns(rows) for k in ks], axis=-1)  # (n, rows, curves)
        if len(groups) == 1:  # every point in this group
            n = _horner_columns(stack[:, :, owner], p)
            return _da_affine(*n) if affine else _da_quadratic(*n, sheet)
        lut = np.full(len(curves), -1)
        lut[ks] = np.arange(len(ks))
        local = lut[owner]
        m = np.flatnonzero(local >= 0)
        n = _horner_columns(stack[:, :, local[m]], p[m])
        if affine:
            out[m] = _da_affine(*n)
        else:
            sh = sheet if np.ndim(sheet) == 0 else np.asarray(sheet)[m]
            out[m] = _da_quadratic(*n, sh)
    return out


def _mid(lo: float, hi: float) -> float:
    if np.isfinite(lo) and np.isfinite(hi):
        return 0.5 * (lo + hi)
    if np.isfinite(lo):
        return lo + 1.0 + abs(lo)
    if np.isfinite(hi):
        return hi - 1.0 - abs(hi)
    return 0.0

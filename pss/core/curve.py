"""The explicit PSS solution curve for fixed (de, dr): monotone pieces da(p), root bound, safety net.

Design (why it cannot miss a branch). For fixed (de, dr) the PSS polynomial is affine in da
(fifth degree, Eq. 16) or quadratic in da (ninth degree, Eq. 15). So the whole solution set in
the (da, p) plane is explicit: da = -A(p)/B(p), or the two roots of N0 + da N1 + da^2 N2 = 0. The real
p axis is cut at the real roots of a few exact polynomials: the fold condition d(da)/dp = 0 (the
numerator A'B - AB', or the resultant of N and dN/dp in da), the poles (B = 0, or N2 = 0), and the
discriminant of the quadratic. On each interval, da(p) is smooth and monotone, so it is one
*piece* of a branch. Pieces that continue each other are joined (where more than two ends meet, at
a node of the curve, by their tangents); pieces that meet at a *verified* fold (a regular point of
the curve with a zero eigenvalue of the exact Jacobian, :mod:`pss.core.bifurcations`) stay apart.
Every real p within the Fujiwara root bound (:meth:`SolutionCurve.root_bound`) is covered, so every
branch inside the da range is found, without marching.

Stability is from the exact Jacobian of the gravity-free equations (:func:`jacobian_exact`) of the
model whose equilibria the solutions are: without the q r term for degree 5 (so a fold has an exact
zero eigenvalue), with it for degree 9. ``jacobian="eq17"`` uses Eq. (17) as printed instead.

All angles are radians, rates rad/s.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly
from scipy.optimize import brentq

from .airplane import Airplane
from .appendix_a import rates5, residual_scale5
from .pss_equations import _add2, polynomials, pss_state


#: A ninth-degree root is "near Q = 0" (one of the paper's four extra, divergent solutions) when
#: |Q(p)| is below this fraction of the sum of the magnitudes of its terms.
NEAR_Q0_TOL = 1e-3


def _check_degree(degree: int) -> None:
    if degree not in (5, 9):
        raise ValueError(f"degree must be 5 (Eq. 16) or 9 (Eq. 15), got {degree!r}")


def _hval(c: np.ndarray, x):
    """Polynomial value by Horner's rule (low-to-high c), the same operations as npoly.polyval
    without its per-call overhead."""
    y = c[-1] + 0.0 * x
    for k in range(len(c) - 2, -1, -1):
        y = y * x + c[k]
    return y


def _pder(c: np.ndarray) -> np.ndarray:
    """Derivative of a low-to-high coefficient array (numpy's polyder without its per-call overhead)."""
    c = np.asarray(c, dtype=float)
    return c[1:] * np.arange(1, len(c)) if len(c) > 1 else np.zeros(1)


def _trimz(c: np.ndarray) -> np.ndarray:
    """c without trailing zeros (at least one coefficient kept), as numpy.polynomial trims."""
    nz = np.flatnonzero(c)
    return c[: nz[-1] + 1] if len(nz) else c[:1]


def _polyadd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polyadd (inputs and result trimmed of trailing zeros, the same additions),
    without its per-call series conversion: the coefficients of N at a given da are built per target."""
    return _trimz(_add2(_trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))))


def _polymul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polymul: the convolution of the trimmed inputs, trimmed."""
    return _trimz(np.convolve(_trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))))


def _polysub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polysub, operation for operation (the shorter minuend adds to -b)."""
    a, b = _trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))
    if len(a) > len(b):
        out = a.copy()
        out[: len(b)] -= b
    else:
        out = -b
        out[: len(a)] += a
    return _trimz(out)


def _polyder(c: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polyder (first derivative): j c_j, or c[:1] * 0 for a constant."""
    c = np.asarray(c, dtype=float)
    return c[:1] * 0 if len(c) < 2 else _pder(c)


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


def _poly_scale(coef: np.ndarray, p) -> np.ndarray:
    """Sum of |c_k p^k|: the natural scale of a polynomial's value at p."""
    return npoly.polyval(np.abs(np.asarray(p)), np.abs(coef))


def real_roots(coef: np.ndarray, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> np.ndarray:
    """:func:`_real_roots`, memoised on the coefficients' bytes: polynomials that do not depend on the
    controls (Q, the aileron's V[1], the q r term's N2) recur in every curve of an airplane."""
    c = np.ascontiguousarray(coef, dtype=float)
    return _real_roots_cached(c.tobytes(), float(imag_tol), float(res_tol)).copy()


@functools.lru_cache(maxsize=4096)
def _real_roots_cached(key: bytes, imag_tol: float, res_tol: float) -> np.ndarray:
    return _real_roots(np.frombuffer(key, dtype=float), imag_tol, res_tol)


def _real_roots(coef: np.ndarray, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> np.ndarray:
    """Real roots of one polynomial (low-to-high coefficients): :func:`real_roots_many` of one."""
    return real_roots_many([coef], imag_tol, res_tol)[0]


def real_roots_many(coefs: list, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> list:
    """Real roots of each polynomial (low-to-high coefficients), Newton-polished, sorted, de-duplicated.

    A companion-matrix root is accepted as real when its imaginary part is small *and* the
    polynomial vanishes at its real part to ``res_tol`` relative to the size of its terms. At a
    fold the two real roots merge into a near-double root whose computed imaginary parts are
    about sqrt(machine epsilon); the residual test is what decides, so a solution exactly at a
    fold is still returned (once). Leading coefficients below 1e-13 of the largest are dropped
    (lost to cancellation, they would give spurious roots beyond 1e13).

    Batched: polynomials whose companion matrices have one size share one stacked eigenvalue call,
    those of one length one polish loop. Per polynomial it is the matrix np.roots builds, the same
    LAPACK call and the same elementwise operations, so a polynomial's roots do not depend on the
    batch it is in (np.roots strips low-order zero coefficients and appends their roots at 0; so here).
    """
    out: list = [None] * len(coefs)
    trimmed: dict = {}  # i -> (c, number of zero low-order coefficients)
    eig_groups: dict = {}  # companion size -> [i]
    for i, coef in enumerate(coefs):
        c = np.asarray(coef, dtype=float)
        big = np.max(np.abs(c)) if len(c) else 0.0
        if not np.isfinite(big):
            raise ValueError(f"polynomial coefficients must be finite, got {c!r}")
        if big == 0.0:  # the zero polynomial (or none): no roots to report
            out[i] = np.zeros(0)
            continue
        c = c[: np.flatnonzero(np.abs(c) > 1e-13 * big)[-1] + 1]
        if len(c) < 2:
            out[i] = np.zeros(0)  # a non-zero constant
            continue
        z = int(np.flatnonzero(c)[0])
        trimmed[i] = (c, z)
        eig_groups.setdefault(len(c) - z - 1, []).append(i)
    roots: dict = {}
    for m, idx in eig_groups.items():
        if m == 0:  # c = c_z p^z: roots at 0 only
            for i in idx:
                roots[i] = np.zeros(0)
            continue
        Ph = np.array([trimmed[i][0][trimmed[i][1]:][::-1] for i in idx])  # high to low, as np.roots takes them
        A = np.zeros((len(idx), m, m))
        if m > 1:
            A[:, np.arange(1, m), np.arange(m - 1)] = 1.0  # np.roots' diag(ones(N - 2), -1)
        A[:, 0, :] = -Ph[:, 1:] / Ph[:, :1]
        ev = np.linalg.eigvals(A)
        for g, i in enumerate(idx):
            roots[i] = ev[g]
    pol_groups: dict = {}  # length -> [(i, candidates)]
    for i, (c, z) in trimmed.items():
        r = roots[i]
        if z:
            r = np.hstack((r, np.zeros(z, r.dtype)))
        pol_groups.setdefault(len(c), []).append((i, r[np.abs(r.imag) <= imag_tol * (1 + np.abs(r))].real))
    for L, items in pol_groups.items():
        Cg = np.array([trimmed[i][0] for i, _ in items])  # (g, L) low to high
        cand = np.concatenate([cg for _, cg in items])
        own = np.concatenate([np.full(len(cg), g) for g, (_, cg) in enumerate(items)])
        if len(cand):
            S = np.zeros((L, 2, len(cand)))
            S[:, 0, :] = Cg[own].T
            S[:-1, 1, :] = (Cg[:, 1:] * np.arange(1, L))[own].T
            with np.errstate(over="ignore", invalid="ignore"):
                for _ in range(4):  # the polish of _real_roots, each candidate with its own coefficients
                    y = S[-1] + 0.0 * cand
                    for k in range(L - 2, -1, -1):
                        y = y * cand + S[k]
                    f, fp = y
                    step = np.where(fp != 0, f / np.where(fp == 0, 1, fp), 0.0)
                    new = np.where(np.abs(step) < 1e-6 * (1 + np.abs(cand)), cand - step, cand)
                    if np.array_equal(new, cand):
                        break
                    cand = new
                if np.isfinite(res_tol):
                    Co, Ca = S[:, 0, :], np.abs(S[:, 0, :])
                    v = Co[-1] + 0.0 * cand
                    w = Ca[-1] + 0.0 * np.abs(cand)
                    for k in range(L - 2, -1, -1):
                        v = v * cand + Co[k]
                        w = w * np.abs(cand) + Ca[k]
                    keep = np.abs(v) <= res_tol * w
                    cand, own = cand[keep], own[keep]
        for g, (i, _) in enumerate(items):
            cg = np.sort(cand[own == g])
            if len(cg) > 1:
                cg = cg[np.concatenate([[True], np.diff(cg) > 1e-7 * (1 + np.abs(cg[1:]))])]
            out[i] = cg
    return out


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
        qr_ = 0.0 if degree == 5 else 1.0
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
    from .pss_equations import roll_residual

    P = polynomials(ap)
    p = np.asarray(p, dtype=float)
    if not p.size:
        return p
    qr = 0.0 if degree == 5 else 1.0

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
        (:func:`pss.core.bifurcations.verified_folds_many`) done for all of them together."""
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
        for c, s0 in zip(curves, SolutionCurve._roots_at_many(curves, 0.0)):
            c._sol0 = s0  # the basic segment's da = 0 solutions (:meth:`_join_pieces`)
        from .bifurcations import verified_folds_many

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
        """Verified folds (:func:`pss.core.bifurcations.verified_folds`, or ``verified`` if given: its
        result for this curve) become exact breakpoints.

        The companion-matrix root nearest each fold is replaced by the polished fold, so that two
        pieces meet exactly at it.
        """
        if verified is None:
            from .bifurcations import verified_folds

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
        bad = np.flatnonzero(~np.isfinite(ve))
        if len(bad):  # rounding at a discriminant root: step inside
            x = self.finite_ends([self.pieces[idx[k]] for k in bad], sgn[bad] > 0,
                                 np.abs(pe[bad]) + 2 * np.abs(w[bad]) + 1)
            ve[bad] = self.da_of_p(x, 0 if self.affine else sheet[bad])
        tp, tv = sgn * h, vin - ve
        nrm = np.hypot(tp, tv)
        with np.errstate(invalid="ignore", divide="ignore"):
            return pe, ve, tp / nrm, tv / nrm, idx

    def _join_pieces(self) -> None:
        """Join pieces that continue each other; pieces meeting at a verified fold stay apart.

        Ends meet where their p and da agree. Where more than two ends meet (two branches crossing
        at a node, or rounding-split pieces) each end is paired with the one whose inward tangent
        is most nearly opposite (a smooth continuation). A pair is a fold only if a verified fold
        lies there (zero eigenvalue, regular point: see :mod:`pss.core.bifurcations`), never because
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



def _horner_columns(C: np.ndarray, x: np.ndarray) -> tuple:
    """Rows of Horner's rule on coefficient columns: C is (n, rows) low to high, one set for every x,
    or (n, rows) + x.shape, a set per point. Per element the operations are the same either way
    (``y = c[-1] + 0 x``, then ``y = y x + c[k]``), hence the same bits."""
    Ct = C.reshape(C.shape + (1,) * x.ndim) if C.ndim == 2 else C  # long inner loops over the points
    y = Ct[-1] + 0.0 * x  # a new array of the full shape: updated in place (the same operations)
    for k in range(C.shape[0] - 2, -1, -1):
        y *= x
        y += Ct[k]
    return tuple(y)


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


def fujiwara_bound(N0: np.ndarray, N1: np.ndarray, N2: np.ndarray, da_max: float) -> float:
    """Fujiwara bound on |p| for every root of N0(p) + da N1(p) + da^2 N2(p) with |da| <= da_max.

    2 max_k |c_{n-k}/c_n|^(1/k) (the last term halved), with |c_k| bounded over the da range by
    |N0_k| + da_max |N1_k| + da_max^2 |N2_k| (the leading coefficient is N0's; N1, N2 have lower
    degree, as for Eqs. 15 and 16). Much tighter than Cauchy's 1 + max|c_k/c_n|, which for these
    polynomials can reach 1e3-1e4 rad/s. The one root bound of the project: the polynomial curve's
    safety net and the Appendix B search region (:func:`pss.core.appendix_b.search_region`) use it.
    """
    N0 = np.asarray(N0, dtype=float)
    nz = np.flatnonzero(N0)
    deg = int(nz[-1])  # N0's degree; its leading coefficient is the polynomial's
    c = np.abs(N0[: deg + 1])
    for Nk, w in ((N1, da_max), (N2, da_max ** 2)):
        Nk = np.asarray(Nk, dtype=float)[: deg + 1]
        c[: len(Nk)] += w * np.abs(Nk)
    c = c / abs(N0[deg])
    k = np.arange(1, deg + 1)
    terms = np.concatenate([c[deg - k[:-1]], [c[0] / 2]]) ** (1.0 / k)
    return 2.0 * float(terms.max())

def _sign_changes(c: np.ndarray, n: int = 4001) -> np.ndarray:
    """:func:`_sign_changes_of`, memoised on the coefficients' bytes (N2 does not depend on de, dr)."""
    c = np.ascontiguousarray(c, dtype=float)
    return _sign_changes_cached(c.tobytes(), int(n)).copy()


@functools.lru_cache(maxsize=1024)
def _sign_changes_cached(key: bytes, n: int) -> np.ndarray:
    return _sign_changes_of(np.frombuffer(key, dtype=float), n)


def _sign_changes_of(c: np.ndarray, n: int = 4001) -> np.ndarray:
    """Real roots of a polynomial where it changes sign: companion roots plus a sampled scan.

    For the high-degree discriminant of the ninth-degree case, companion-matrix roots can be off
    by more than the width of the region they bound; a scan of n samples over the polynomial's own
    Fujiwara bound (every root, real or complex, lies inside it: :func:`fujiwara_bound`) catches
    every sign change the sampling resolves, and a vectorised Illinois iteration pins each to
    rounding. (The Fujiwara bound of the discriminant is 7-18 rad/s for A-D, where Cauchy's capped
    at 1e3: 4001 samples over it are 15-90 times finer than the 20001 over [-1e3, 1e3] used before.)
    """
    return _sign_changes_many([c], n)[0]


def _sign_changes_many(cs: list, n: int = 4001) -> list:
    """:func:`_sign_changes_of` of several polynomials: their companion roots in one
    :func:`real_roots_many`, the scans of those of one length in one stacked Horner loop, and every
    bracket's Illinois iteration in one call (each item with its own coefficients: elementwise the
    operations, and the per-item stopping, of one polynomial alone)."""
    out: list = [None] * len(cs)
    cs = [np.asarray(c, dtype=float) for c in cs]
    live = []
    for i, c in enumerate(cs):
        if not np.any(c):  # identically zero (e.g. no q r coupling through da): no breakpoints
            out[i] = np.zeros(0)
        else:
            live.append(i)
    comp = dict(zip(live, real_roots_many([cs[i] for i in live], 1e-3, np.inf)))
    scans = {}  # length of the trimmed polynomial -> [(i, ct, xs)]
    for i in live:
        c = cs[i]
        ct = c[: np.flatnonzero(np.abs(c) > 1e-13 * np.max(np.abs(c)))[-1] + 1]
        if len(ct) < 2:
            out[i] = np.array(list(comp[i]), dtype=float)
            continue
        R = fujiwara_bound(ct, np.zeros(1), np.zeros(1), 0.0) * (1 + 1e-12)
        scans.setdefault(len(ct), []).append((i, ct, np.linspace(-R, R, n)))
    cands = {i: list(comp[i]) for i in live}
    for L, items in scans.items():
        Ct = np.array([ct for _, ct, _ in items]).T  # (L, g): one column per polynomial
        X = np.array([xs for _, _, xs in items])  # (g, n)
        V = _hval(Ct[:, :, None], X)  # each row the Horner values of its polynomial alone
        ja, jb, fa, fb, own = [], [], [], [], []
        for g, (i, ct, xs) in enumerate(items):
            v = V[g]
            j = np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)
            if len(j) and len(cands[i]):  # a bracket holding one companion root already has its root
                cr = np.array(cands[i])
                n_in = np.sum((cr[None, :] >= xs[j, None]) & (cr[None, :] <= xs[j + 1, None]), axis=1)
                j = j[n_in != 1]
            ja.append(xs[j]), jb.append(xs[j + 1]), fa.append(v[j]), fb.append(v[j + 1])
            own.append(np.full(len(j), g))
        own = np.concatenate(own)
        if len(own):
            Co = Ct[:, own]  # each bracket's coefficients
            x = illinois(lambda x, idx: _hval(Co[:, idx], x), np.concatenate(ja), np.concatenate(jb),
                         np.concatenate(fa), np.concatenate(fb), xtol=1e-15)
            for g, (i, _, _) in enumerate(items):
                cands[i].extend(x[own == g])
        for i, _, _ in items:
            out[i] = np.unique(np.round(np.array(cands[i], dtype=float), 15))
    return out


def _mid(lo: float, hi: float) -> float:
    if np.isfinite(lo) and np.isfinite(hi):
        return 0.5 * (lo + hi)
    if np.isfinite(lo):
        return lo + 1.0 + abs(lo)
    if np.isfinite(hi):
        return hi - 1.0 - abs(hi)
    return 0.0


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
    from .bifurcations import verified_folds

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


def illinois(f, a, b, fa, fb, xtol: float = 1e-15, maxit: int = 100):
    """Roots of f in brackets [a, b] (arrays, f(a) f(b) < 0) by the Illinois method, vectorised.

    ``f(x, idx)`` evaluates item ``idx`` (an index array) at x. Only unconverged items are evaluated
    again; each keeps a bracket, so the result is within it whatever f does (a pole's sign change
    converges to the pole, which callers must screen out).
    """
    a, b, fa, fb = (np.array(v, dtype=float) for v in (a, b, fa, fb))
    act = np.flatnonzero(np.abs(b - a) > xtol * (1 + np.abs(b)))
    for _ in range(maxit):
        if not len(act):
            break
        A, B, FA, FB = a[act], b[act], fa[act], fb[act]
        with np.errstate(all="ignore"):
            c = B - FB * (B - A) / (FB - FA)
        lo_, hi_ = np.minimum(A, B), np.maximum(A, B)
        c = np.where(np.isfinite(c) & (c > lo_) & (c < hi_), c, 0.5 * (A + B))
        with np.errstate(all="ignore"):
            fc = np.asarray(f(c, act), dtype=float)
        same = np.sign(fc) == np.sign(FB)
        a[act] = np.where(same, A, B)
        fa[act] = np.where(same, 0.5 * FA, FB)
        b[act], fb[act] = c, fc
        done = ((fc == 0) | (np.abs(c - a[act]) <= xtol * (1 + np.abs(c))) | ~np.isfinite(fc)
                | (np.abs(c - B) <= xtol * (1 + np.abs(c))))
        act = act[~done]
    return b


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
    g = lambda p: float(curve.da_of_p(p, pc.sheet)) - target  # noqa: E731
    xs = np.linspace(a_in, b_in, 4001)
    gs = curve.da_of_p(xs, pc.sheet) - target
    okk = np.isfinite(gs[:-1]) & np.isfinite(gs[1:]) & (np.sign(gs[:-1]) != np.sign(gs[1:]))
    if not np.any(okk):
        return float(xs[int(np.nanargmin(np.abs(gs)))])
    j = int(np.flatnonzero(okk)[0])
    return brentq(g, xs[j], xs[j + 1], xtol=1e-14, rtol=1e-14)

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
    """Real roots of a polynomial (low-to-high coefficients), Newton-polished, sorted, de-duplicated.

    A companion-matrix root is accepted as real when its imaginary part is small *and* the
    polynomial vanishes at its real part to ``res_tol`` relative to the size of its terms. At a
    fold the two real roots merge into a near-double root whose computed imaginary parts are
    about sqrt(machine epsilon); the residual test is what decides, so a solution exactly at a
    fold is still returned (once).
    """
    c = np.asarray(coef, dtype=float)
    big = np.max(np.abs(c)) if len(c) else 0.0
    if big == 0.0:
        return np.zeros(0)
    # leading coefficients lost to cancellation would give spurious roots beyond 1e13
    c = c[: np.flatnonzero(np.abs(c) > 1e-13 * big)[-1] + 1]
    if len(c) < 2:
        return np.zeros(0)
    roots = np.roots(c[::-1])
    cand = roots[np.abs(roots.imag) <= imag_tol * (1 + np.abs(roots))].real
    if not len(cand):
        return cand
    # c and c' stacked (c' padded with a leading zero: the same Horner operations, hence the same
    # bits, as evaluating each alone), one loop per polish step instead of two
    S = np.zeros((len(c), 2, 1))
    S[:, 0, 0] = c
    S[:-1, 1, 0] = _pder(c)
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(4):  # polish; never let a step jump towards another root
            y = S[-1] + 0.0 * cand
            for k in range(len(c) - 2, -1, -1):
                y = y * cand + S[k]
            f, fp = y
            step = np.where(fp != 0, f / np.where(fp == 0, 1, fp), 0.0)
            new = np.where(np.abs(step) < 1e-6 * (1 + np.abs(cand)), cand - step, cand)
            if np.array_equal(new, cand):  # a fixed point: the remaining steps would change nothing
                break
            cand = new
        if np.isfinite(res_tol):
            cand = cand[np.abs(_hval(c, cand)) <= res_tol * _hval(np.abs(c), np.abs(cand))]
    cand = np.sort(cand)
    if len(cand) > 1:
        keep = np.concatenate([[True], np.diff(cand) > 1e-7 * (1 + np.abs(cand[1:]))])
        cand = cand[keep]
    return cand


def real_roots_many(coefs: list, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> list:
    """:func:`_real_roots` of several polynomials. Those of one length with a non-zero constant term
    share one stacked companion-matrix eigenvalue call and one polish loop: per polynomial the same
    matrix, the same LAPACK call and the same elementwise operations, hence the same roots; the
    others go one by one."""
    out: list = [None] * len(coefs)
    groups: dict = {}
    for i, coef in enumerate(coefs):
        c = np.asarray(coef, dtype=float)
        big = np.max(np.abs(c)) if len(c) else 0.0
        if big == 0.0 or not np.isfinite(big):
            out[i] = _real_roots(c, imag_tol, res_tol)
            continue
        c = c[: np.flatnonzero(np.abs(c) > 1e-13 * big)[-1] + 1]
        if len(c) < 3 or c[0] == 0.0:  # constant / linear, or a root at 0 (np.roots strips it)
            out[i] = _real_roots(c, imag_tol, res_tol)
            continue
        groups.setdefault(len(c), []).append((i, c))
    for L, items in groups.items():
        idx = [i for i, _ in items]
        Cg = np.array([c for _, c in items])  # (g, L) low to high
        Ph = Cg[:, ::-1]  # high to low, as np.roots takes them
        A = np.zeros((len(items), L - 1, L - 1))
        if L > 2:
            A[:, np.arange(1, L - 1), np.arange(L - 2)] = 1.0  # np.roots' diag(ones(N - 2), -1)
        A[:, 0, :] = -Ph[:, 1:] / Ph[:, :1]
        roots = np.linalg.eigvals(A)
        cands, owner = [], []
        for g in range(len(items)):
            r = roots[g]
            cg = r[np.abs(r.imag) <= imag_tol * (1 + np.abs(r))].real
            cands.append(cg)
            owner.append(np.full(len(cg), g))
        cand = np.concatenate(cands)
        own = np.concatenate(owner)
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
        for g, i in enumerate(idx):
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
            self.fold_roots = real_roots(fold_polynomial(A, B, self.N2, True), 1e-3, np.inf)
            breaks = [self.fold_roots, real_roots(B, 1e-3, np.inf)]
        else:
            self.N0, self.N1, self.N2 = N0, N1, N2
            D = _polysub(_polymul(self.N1, self.N1), 4 * _polymul(self.N0, self.N2))
            self.D = D
            # High-degree polynomials: accept near-real roots generously; a spurious breakpoint only
            # splits a piece (joined again below), while a missed fold would merge two branches.
            self.fold_roots = real_roots(fold_polynomial(N0, N1, N2, False), 1e-3, np.inf)
            breaks = [self.fold_roots, _sign_changes(D), _sign_changes(N2)]
        self.lead = float(np.trim_zeros(npoly.polyadd(self.N0, 0 * self.N1), "b")[-1])
        pts = np.unique(np.concatenate(breaks)) if any(len(b) for b in breaks) else np.zeros(0)
        self.breaks = pts
        self._place_folds()
        self._build_pieces()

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
        fin = {s: np.isfinite(self.da_of_p(mids, s)) for s in sheets}
        self.pieces: list[Piece] = []
        for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
            for s in sheets:
                if fin[s][k]:
                    self.pieces.append(Piece(float(lo), float(hi), s))
        self._join_pieces()

    def _place_folds(self) -> None:
        """Verified folds (:func:`pss.core.bifurcations.verified_folds`) become exact breakpoints.

        The companion-matrix root nearest each fold is replaced by the polished fold, so that two
        pieces meet exactly at it.
        """
        from .bifurcations import verified_folds

        self.verified = verified_folds(self)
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
        step = 1e-13 * (1 + np.abs(p_end))
        sgn = np.where(lo_end, 1.0, -1.0)
        for _ in range(40):
            if not len(act):
                break
            with np.errstate(all="ignore"):
                fin = np.isfinite(self.da_of_p(x[act], 0 if self.affine else sheet[act]))
            act = act[~fin]
            if not len(act):
                break
            xn = p_end[act] + sgn[act] * step[act]
            step[act] *= 2
            crossed = (xn - other[act]) * (p_end[act] - other[act]) <= 0
            x[act] = xn
            act = act[~crossed]
        return x

    def _ends(self):
        """Every finite piece end: arrays p, da, inward unit tangent (tp, tda), piece index.

        The tangent is taken over a short chord into the piece (a quarter of its width, at most
        1e-5 relative): it tells which ends continue each other where more than two meet.
        """
        rows = []
        for i, pc in enumerate(self.pieces):
            width = pc.p_hi - pc.p_lo
            for end, sgn in (("lo", 1.0), ("hi", -1.0)):
                p_end = pc.p_lo if end == "lo" else pc.p_hi
                if not np.isfinite(p_end):
                    continue
                rows.append((i, end, sgn, p_end, width))
        if not rows:
            return None
        idx = np.array([r[0] for r in rows])
        sgn = np.array([r[2] for r in rows])
        pe = np.array([r[3] for r in rows])
        w = np.array([r[4] for r in rows])
        sheet = np.array([self.pieces[i].sheet for i in idx])
        h = np.where(np.isfinite(w), np.minimum(0.25 * w, 1e-5 * (1 + np.abs(pe))), 1e-5 * (1 + np.abs(pe)))

        def da_at(x):
            return self.da_of_p(x, 0 if self.affine else sheet)

        ve = da_at(pe)
        bad = np.flatnonzero(~np.isfinite(ve))
        if len(bad):  # rounding at a discriminant root: step inside
            x = self.finite_ends([self.pieces[idx[k]] for k in bad], sgn[bad] > 0,
                                 np.abs(pe[bad]) + 2 * np.abs(w[bad]) + 1)
            ve[bad] = self.da_of_p(x, 0 if self.affine else sheet[bad])
        vin = da_at(pe + sgn * h)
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
        sol0 = self._roots_at(0.0)
        self.basic_segment = None
        if len(sol0):
            p0 = sol0[np.argmin(np.abs(sol0))]
            self.basic_segment = self.locate(p0, 0.0)

    def _roots_at(self, da: float) -> np.ndarray:
        coef = _polyadd(_polyadd(self.N0, da * self.N1), da * da * self.N2)
        ps = real_roots(coef)
        if self.degree == 9 and len(ps):
            qrel = np.abs(npoly.polyval(ps, self.Q)) / _poly_scale(self.Q, ps)
            ps = ps[qrel >= NEAR_Q0_TOL]
        return ps

    def locate(self, p: float, da: float) -> int:
        """Segment index of the solution (p, da); -1 if it lies on no piece (should not happen)."""
        best, best_err = -1, np.inf
        for pc in self.pieces:
            if pc.p_lo - 1e-9 * (1 + abs(p)) <= p <= pc.p_hi + 1e-9 * (1 + abs(p)):
                err = abs(float(self.da_of_p(p, pc.sheet)) - da)
                if err < best_err:
                    best, best_err = pc.segment, err
        return best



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
    c = np.asarray(c, dtype=float)
    if not np.any(c):  # identically zero (e.g. no q r coupling through da): no breakpoints
        return np.zeros(0)
    cands = list(real_roots(c, 1e-3, np.inf))
    ct = c[: np.flatnonzero(np.abs(c) > 1e-13 * np.max(np.abs(c)))[-1] + 1]
    if len(ct) < 2:
        return np.array(cands, dtype=float)
    R = fujiwara_bound(ct, np.zeros(1), np.zeros(1), 0.0) * (1 + 1e-12)
    xs = np.linspace(-R, R, n)
    v = _hval(ct, xs)
    j = np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)
    if len(j) and len(cands):  # a bracket holding one companion root already has its root
        cr = np.array(cands)
        n_in = np.sum((cr[None, :] >= xs[j, None]) & (cr[None, :] <= xs[j + 1, None]), axis=1)
        j = j[n_in != 1]
    if len(j):
        cands.extend(illinois(lambda x, idx: _hval(ct, x), xs[j], xs[j + 1], v[j], v[j + 1], xtol=1e-15))
    return np.unique(np.round(np.array(cands, dtype=float), 15))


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
    (expected 0: a positive count means the polynomial roots missed a fold).
    """
    from .bifurcations import verified_folds

    added, rejected = 0, 0
    u = np.linspace(0.0, 1.0, 515)[1:-1]
    for _ in range(max_rounds):
        spans = [(pc, max(pc.p_lo, -R), min(pc.p_hi, R)) for pc in curve.pieces]
        spans = [(pc, a, b) for pc, a, b in spans if a < b]
        if not spans:
            break
        a_, b_ = np.array([[a, b] for _, a, b in spans]).T
        P = a_[:, None] + (b_ - a_)[:, None] * u
        sh = np.array([pc.sheet for pc, _, _ in spans])[:, None]
        with np.errstate(all="ignore"):
            V = curve.da_of_p(P, 0 if curve.affine else sh)
        # only what can matter: finite (rounding NaNs sit at discriminant roots) and within reach of
        # the aileron range (next to a pole da is huge and its rounding noise is too)
        fin = np.isfinite(V) & (np.abs(V) <= 2.0 * da_max + 0.1)
        cands = []
        whole = np.all(fin, axis=1)
        if np.any(whole):  # the usual case, one vectorised pass: rows finite throughout
            Vw, Pw = V[whole], P[whole]
            dv = np.diff(Vw, axis=1)
            big = np.abs(dv) > 1e-10 * (np.ptp(Vw, axis=1) + 1e-300)[:, None]
            sg = np.where(big, np.sign(dv), 0.0)
            first = np.take_along_axis(sg, np.argmax(big, axis=1)[:, None], axis=1)[:, 0]
            rev = big & (sg == -first[:, None])
            for r in np.flatnonzero(np.any(rev, axis=1)):
                j_ = int(np.argmax(rev[r]))  # first reversal: near an extremum
                cands.append((float(Pw[r, j_]), float(Vw[r, j_])))
        for k in np.flatnonzero(~whole):
            ps, v = P[k], V[k]
            if fin[k].sum() < 3:
                continue
            run = np.flatnonzero(fin[k])
            cut = np.flatnonzero(np.diff(run) > 1)
            longest = max(np.split(run, cut + 1), key=len)
            if len(longest) < 3:
                continue
            ps, v = ps[longest], v[longest]
            dv = np.diff(v)
            big = np.abs(dv) > 1e-10 * (np.ptp(v) + 1e-300)
            sg = np.sign(dv[big])
            if len(sg) and np.any(sg != sg[0]):
                j_ = int(np.flatnonzero(big & (np.sign(dv) == -sg[0]))[0])  # first reversal
                cands.append((float(ps[j_]), float(v[j_])))
        if not cands:
            break
        n_before = len(curve.verified["p"])
        ver = verified_folds(curve, cands)
        new = [x for x in ver["p"] if not np.any(np.abs(curve.breaks - x) <= 1e-12 * (1 + abs(x)))]
        if not new:
            rejected += len(cands)
            break
        curve.verified = ver
        added += len(ver["p"]) - n_before
        curve.breaks = np.unique(np.concatenate([curve.breaks, new]))
        curve._build_pieces()
    curve.safety_splits = added
    curve.safety_rejected = rejected
    return added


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


def _span_ends(curve: SolutionCurve, R: float):
    """The pieces within |p| <= R, their sheets, ends moved in by ~1e-12 (to where da is finite) and
    da there: what every aileron range's :func:`_spans` starts from (the labels' range and the one
    asked for), computed once per curve and bound. None if no piece reaches into |p| <= R."""
    memo = curve.__dict__.setdefault("_span_ends_memo", {})  # emptied when the pieces change
    key = float(R)
    if key in memo:
        return memo[key]
    pcs = [pc for pc in curve.pieces if max(pc.p_lo, -R) < min(pc.p_hi, R)]
    if not pcs:
        memo[key] = None
        return None
    a = np.array([max(pc.p_lo, -R) for pc in pcs])
    b = np.array([min(pc.p_hi, R) for pc in pcs])
    sheet = np.array([pc.sheet for pc in pcs])
    w = b - a
    eps = np.minimum(1e-12 * (1 + np.maximum(np.abs(a), np.abs(b))), 1e-3 * w)

    def da_at(x, idx):
        return curve.da_of_p(x, 0 if curve.affine else sheet[idx])

    all_idx = np.arange(len(pcs))
    a_in, b_in = a + eps, b - eps
    fa, fb = da_at(a_in, all_idx), da_at(b_in, all_idx)
    for f_, x_, lo_end, sg in ((fa, a_in, True, 1.0), (fb, b_in, False, -1.0)):
        bad = np.flatnonzero(~np.isfinite(f_))
        if len(bad):  # rounding at a discriminant root: step inside
            x_[bad] = curve.finite_ends([pcs[k] for k in bad], np.full(len(bad), lo_end),
                                        np.full(len(bad), R)) + sg * eps[bad]
            f_[bad] = da_at(x_[bad], bad)
    memo[key] = out = (pcs, sheet, a_in, b_in, fa, fb)
    return out


def _spans(curve: SolutionCurve, lo: float, hi: float, R: float) -> list:
    """[(piece, (p_a, p_b))]: the part of each piece where lo <= da <= hi (vectorised).

    A monotone piece meets the range in one interval; its ends are the piece's ends or where da
    equals lo or hi (Illinois on da(p) - target, to 1e-15).
    """
    E = _span_ends(curve, R)
    if E is None:
        return []
    pcs, sheet, a_in, b_in, fa, fb = E

    def da_at(x, idx):
        return curve.da_of_p(x, 0 if curve.affine else sheet[idx])

    ok = (a_in < b_in) & np.isfinite(fa) & np.isfinite(fb)
    vmin, vmax = np.minimum(fa, fb), np.maximum(fa, fb)
    ok &= ~((vmax < lo) | (vmin > hi))
    inc = fb >= fa
    # p at the low-da and the high-da end of the in-range part
    p_lo = np.where(inc, a_in, b_in)
    p_hi = np.where(inc, b_in, a_in)
    jobs = []  # (piece k, target, which end)
    for k in np.flatnonzero(ok):
        if vmin[k] < lo:
            jobs.append((k, lo, 0))
        if vmax[k] > hi:
            jobs.append((k, hi, 1))
    if jobs:
        kk = np.array([j[0] for j in jobs])
        tt = np.array([j[1] for j in jobs])
        x = _crossings(curve, kk, tt, sheet, a_in, b_in)
        left = np.flatnonzero(~np.isfinite(x))
        if len(left):  # no polynomial root on the piece (rounding at a near-double root): bracket
            g = lambda x_, idx: da_at(x_, kk[left[idx]]) - tt[left[idx]]  # noqa: E731
            x[left] = illinois(g, a_in[kk[left]], b_in[kk[left]], fa[kk[left]] - tt[left],
                               fb[kk[left]] - tt[left], xtol=1e-15)
        with np.errstate(all="ignore"):
            fin = np.isfinite(da_at(x, kk))  # elementwise: the values one call per job gave
        for (k, t, end), xj, fj in zip(jobs, x, fin):
            if not fj:  # NaN inside: scalar path
                xj = _solve_on_piece(curve, pcs[k], t, a_in[k], b_in[k])
            if end == 0:
                p_lo[k] = xj
            else:
                p_hi[k] = xj
    return [(pcs[k], (float(min(p_lo[k], p_hi[k])), float(max(p_lo[k], p_hi[k])))) for k in np.flatnonzero(ok)]


def _crossings(curve: SolutionCurve, kk: np.ndarray, tt: np.ndarray, sheet: np.ndarray, a_in: np.ndarray,
               b_in: np.ndarray) -> np.ndarray:
    """p where piece kk[j] (sheet, open interval (a_in, b_in)) reaches da = tt[j]; NaN if not found.

    For a fixed da the curve's points are the real roots of N(p, da) = N0 + da N1 + da^2 N2 (one
    polynomial per target, :func:`real_roots`, Newton-polished), so every crossing of every piece
    comes from one companion-matrix eigenvalue problem per target. A root belongs to the piece whose
    interval holds it and whose sheet gives da = target there (to 1e-9 of |da|).
    """
    x = np.full(len(kk), np.nan)
    targets = np.unique(tt)
    # every target's polynomial in one call (their roots as real_roots gives them, one by one)
    all_roots = real_roots_many([_polyadd(_polyadd(curve.N0, t * curve.N1), t * t * curve.N2) for t in targets])
    for t, roots in zip(targets, all_roots):
        if not len(roots):
            continue
        j = np.flatnonzero(tt == t)
        k = kk[j]
        inside = (roots[None, :] > a_in[k][:, None]) & (roots[None, :] < b_in[k][:, None])
        with np.errstate(all="ignore"):
            err = np.abs(curve.da_of_p(np.broadcast_to(roots, inside.shape),
                                       0 if curve.affine else sheet[k][:, None]) - t)
        err = np.where(inside & np.isfinite(err), err, np.inf)
        m = np.argmin(err, axis=1)
        hit = err[np.arange(len(j)), m] <= 1e-9 * (1 + abs(t))
        x[j[hit]] = roots[m[hit]]
    return x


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

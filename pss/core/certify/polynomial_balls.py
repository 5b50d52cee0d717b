"""Ball-arithmetic enclosures of the PSS rolling polynomial over boxes of controls (for certify).

The rolling polynomial F(p; u), u = (da, de, dr) in rad, is V of Eq. (16) (degree 5, affine in u)
or N of Eq. (15) (degree 9, quadratic in u). It is written exactly as a polynomial in u whose
coefficients are polynomials in p:  F = sum_alpha u^alpha P_alpha(p),  with the P_alpha built from
the coefficient arrays of :mod:`pss.core.model.pss_equations` in arb ball arithmetic (python-flint). The
binary64 coefficients computed there are taken as exact: every statement proved here is about that
polynomial, with every later rounding error enclosed.

Over a cell P x U (an interval of p times a box of controls) the module encloses F and dF/dp by the
mean-value form (centred at the cell's midpoint, slopes from naive ball evaluation over the cell),
intersected with the naive enclosure. A cell is then *excluded* (F has a fixed sign: no solution),
*monotone* (dF/dp has a fixed sign: at most one solution of each u, a simple one, no fold), or open.

:func:`fujiwara_bound` is the rigorous Fujiwara root bound over a box (ball coefficients).
"""

from __future__ import annotations

import numpy as np
from flint import arb, arb_poly

from ..model.airplane import Airplane
from ..model.pss_equations import polynomials

#: Monomials u^alpha of F: exponents of (da, de, dr).
_ZERO = (0, 0, 0)


def ball(lo: float, hi: float) -> arb:
    """A ball that contains the closed interval [lo, hi] (rigorous, whatever the rounding)."""
    return arb(lo).union(arb(hi)) if hi != lo else arb(lo)


def _unit(i: int) -> tuple[int, int, int]:
    e = [0, 0, 0]
    e[i] = 1
    return tuple(e)


def _plus(a, b):
    return tuple(x + y for x, y in zip(a, b))


def _arb_poly(coefs) -> arb_poly:
    return arb_poly([c if isinstance(c, arb) else arb(float(c)) for c in coefs])


class BoxPolynomial:
    """The rolling polynomial of Eq. (16) (``degree=5``) or Eq. (15) (``degree=9``) as
    sum_alpha u^alpha P_alpha(p), exactly, with arb coefficients."""

    def __init__(self, ap: Airplane, degree: int):
        if degree not in (5, 9):
            raise ValueError(f"degree must be 5 (Eq. 16) or 9 (Eq. 15), got {degree!r}")
        P = polynomials(ap)
        self.degree = degree
        L = 6 if degree == 5 else 10
        terms: dict[tuple, list] = {}

        def add(alpha, coefs, sign=1.0):
            row = terms.setdefault(alpha, [arb(0)] * L)
            for k, c in enumerate(np.asarray(coefs, dtype=float)[:L]):
                if c != 0.0:
                    row[k] = row[k] + arb(float(c)) * sign  # exact sums of binary64 terms, in balls

        src = [_ZERO, _unit(0), _unit(1), _unit(2)]  # sources (1, da, de, dr) of pss_equations
        if degree == 5:
            for k in range(4):  # Eq. (16): V = sum_k u_k V[k]
                add(src[k], P.V[k])
        else:  # Eq. (15): N = sum_k u_k N_lin[k] - sum_kl u_k u_l N_quad[k, l]
            for k in range(4):
                add(src[k], P.N_lin[k])
            for k in range(4):
                for m in range(4):
                    add(_plus(src[k], src[m]), P.N_quad[k, m], -1.0)
        self.terms = {a: c for a, c in terms.items() if any(not x.is_zero() for x in c)}
        self.polys = {a: _arb_poly(c) for a, c in self.terms.items()}
        n = max(len(c) for c in self.terms.values())
        self.n = n - 1

    def coefficients(self, U) -> list[arb]:
        """Ball enclosures of the p-coefficients (low to high) of F over the control box U."""
        poly = self.at(U)
        return [poly.coeffs()[k] if k < len(poly.coeffs()) else arb(0) for k in range(self.n + 1)]

    def at(self, U, deriv: tuple[int, int, int] = _ZERO) -> arb_poly:
        """d^deriv F / du^deriv, as a polynomial in p with ball coefficients, over U (3 arbs)."""
        out = arb_poly([0])
        for alpha, poly in self.polys.items():
            if any(a < d for a, d in zip(alpha, deriv)):
                continue
            w = arb(1)
            for i in range(3):
                a, d = alpha[i], deriv[i]
                for j in range(d):  # falling factorial from differentiating
                    w *= (a - j)
                for _ in range(a - d):
                    w *= U[i]
            out += poly * w
        return out

    def cell(self, box) -> "CellPolynomial":
        return CellPolynomial(self, box)

    def value(self, p: float, da: float, de: float, dr: float) -> arb:
        """F at one point, in ball arithmetic (a check against the float polynomial)."""
        return self.at([arb(da), arb(de), arb(dr)])(arb(p))


class CellPolynomial:
    """F over one control box ``box`` = ((lo, hi) x 3, rad): enclosures on p-intervals."""

    def __init__(self, fam: BoxPolynomial, box):
        self.box = tuple((float(lo), float(hi)) for lo, hi in box)
        U = [ball(lo, hi) for lo, hi in self.box]
        mid = [0.5 * (lo + hi) for lo, hi in self.box]
        um = [arb(m) for m in mid]
        self.delta = [U[i] - um[i] for i in range(3)]
        self.active = [i for i in range(3) if self.box[i][1] > self.box[i][0]]
        self.U = U
        self.Fc = fam.at(um)  # F at the box centre (point coefficients)
        self.Fc_p = self.Fc.derivative()
        self.FU = fam.at(U)
        self.FU_p = self.FU.derivative()
        self.FU_pp = self.FU_p.derivative()
        self.FU_u = {i: fam.at(U, _unit(i)) for i in self.active}
        self.FU_pu = {i: self.FU_u[i].derivative() for i in self.active}

    def enclose(self, a: float, b: float):
        """Enclosures of F and dF/dp over [a, b] x box, and the p- and u-parts of the width of F."""
        P = ball(a, b)
        m = 0.5 * (a + b)
        t = P - arb(m)
        fp_naive = self.FU_p(P)
        du = [(self.FU_u[i](P), self.FU_pu[i](P)) for i in self.active]
        f_pt = fp_naive * t
        f_ut = [g * self.delta[i] for (g, _), i in zip(du, self.active)]
        F = self.Fc(arb(m)) + f_pt
        for v in f_ut:
            F += v
        F = _meet(F, self.FU(P))
        Fp = self.Fc_p(arb(m)) + self.FU_pp(P) * t
        for (_, h), i in zip(du, self.active):
            Fp += h * self.delta[i]
        Fp = _meet(Fp, fp_naive)
        p_part = float(f_pt.abs_upper())
        u_part = sum(float(v.abs_upper()) for v in f_ut)
        sens = {i: float(v.abs_upper()) for v, i in zip(f_ut, self.active)}
        return F, Fp, p_part, u_part, sens


def _meet(x: arb, y: arb) -> arb:
    """Intersection of two enclosures of the same quantity (both valid, so they overlap)."""
    try:
        return x.intersection(y)
    except Exception:  # pragma: no cover - they always overlap; keep the first if arb disagrees
        return x


def sign_of(x: arb) -> int:
    """+1 / -1 when the ball is certainly positive / negative, 0 when it contains 0."""
    return 1 if x > 0 else (-1 if x < 0 else 0)


def fujiwara_bound(coefs: list[arb]) -> float:
    """Rigorous Fujiwara bound on |p| for every root of every polynomial with coefficients in the
    balls ``coefs`` (low to high): 2 max_k |c_{n-k}/c_n|^(1/k), the last term (k = n) halved inside.

    Requires the leading ball to exclude 0 (raises ValueError otherwise). Returns a float upper
    bound (rounded outwards).
    """
    n = len(coefs) - 1
    lead = coefs[n]
    if lead.contains(0):
        raise ValueError("the leading coefficient may vanish in the box: no root bound")
    lead_lo = arb(lead.abs_lower())
    best = arb(0)
    for k in range(1, n + 1):
        c = arb(coefs[n - k].abs_upper()) / lead_lo
        if k == n:
            c = c / 2
        term = c.root(k) if not c.is_zero() else arb(0)
        best = best.max(term)
    R = 2 * best
    return float(np.nextafter(float(R.upper()), np.inf)) * (1 + 1e-12) + 1e-300


def end_signs(coefs: list[arb]) -> tuple[int, int]:
    """Signs of F for p below and above every real root (from the leading coefficient)."""
    n = len(coefs) - 1
    s = sign_of(coefs[n])
    return (s if n % 2 == 0 else -s), s

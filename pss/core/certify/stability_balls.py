"""Ball-arithmetic attractor test of a PSS solution over a cell P x U (for certify).

On the cell the states are x_i = N_i(p, u) / Q(p) (Eq. 10, exact numerator polynomials of
:mod:`pss.core.model.pss_equations`), the stability matrix is the exact Jacobian of the gravity-free
equations (:func:`pss.core.model.pss_equations.jacobian_entries`, the predictor's entries, in balls; no
q r term for degree 5 and factor 1 for degree 9, as the predictor uses), and its characteristic
polynomial is the sum of principal minors (not the predictor's Faddeev-LeVerrier, whose ball
enclosures are wider: see :func:`_charpoly`). Each quantity tested is enclosed by the mean-value form: its value at the
cell's centre (balls) plus its gradient over the cell (forward derivatives in balls) times the
half-widths, intersected with the plain ball evaluation; naive ball evaluation alone overestimates
far too much (the matrix entries repeat in the minors). The project's attractor rule
(predictor.classify) is certified through sufficient conditions, all in ball arithmetic:

- stable: the Lienard-Chipart conditions for degree 5 (every coefficient > 0, Delta_2 > 0,
  Delta_4 > 0), i.e. every eigenvalue has Re < 0;
- otherwise attractor: the polynomial shifted by ``growth`` is Hurwitz (every Re < growth) and the
  characteristic polynomial has no real root in [0, growth] (so each eigenvalue with Re >= 0 is one
  of a complex pair growing slower than ``growth``).
"""

from __future__ import annotations

import itertools
import math

from flint import arb, arb_poly

from ..model.airplane import Airplane
from .polynomial_balls import ball
from ..model.pss_equations import jacobian_coefficients, jacobian_entries, polynomials
from ..polynomial.roots import _hval
from ..model.stability import qr_factor


class _Dual:
    """Forward-mode derivative over a cell: value ball and gradient balls in (p, da, de, dr)."""

    __slots__ = ("v", "g")

    def __init__(self, v, g):
        self.v, self.g = v, g

    def __add__(self, o):
        if isinstance(o, _Dual):
            return _Dual(self.v + o.v, [a + b for a, b in zip(self.g, o.g)])
        return _Dual(self.v + o, self.g)

    __radd__ = __add__

    def __neg__(self):
        return _Dual(-self.v, [-a for a in self.g])

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if isinstance(o, _Dual):
            return _Dual(self.v * o.v, [a * o.v + self.v * b for a, b in zip(self.g, o.g)])
        return _Dual(self.v * o, [a * o for a in self.g])

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, _Dual):
            inv = 1 / o.v
            val = self.v * inv
            return _Dual(val, [(a - val * b) * inv for a, b in zip(self.g, o.g)])
        return _Dual(self.v / o, [a / o for a in self.g])


def _charpoly(ent):
    """Characteristic polynomial coefficients (low to high, monic) of a 5x5 matrix of generic
    scalars (None = structural zero), by sums of principal minors.

    In balls this is tighter than Faddeev-LeVerrier (:func:`pss.core.model.stability.charpoly`, whose
    c_k re-enter every later product, so the forward derivatives over a cell repeat each entry
    more often): with Faddeev-LeVerrier on the same entries, ``pss certify D --da=-50:50 --de=-3:3
    --level unique`` still certifies but needs 195 pieces instead of 39 (1.9x the CPU time).
    """
    n = len(ent)
    memo = {}

    def det(rows, cols):
        key = (rows, cols)
        if key in memo:
            return memo[key]
        if len(rows) == 1:
            val = ent[rows[0]][cols[0]]
        else:
            val = None
            for jj, cj in enumerate(cols):
                e = ent[rows[0]][cj]
                if e is None:
                    continue
                sub = det(rows[1:], cols[:jj] + cols[jj + 1:])
                if sub is None:
                    continue
                term = e * sub
                val = (term if jj % 2 == 0 else -term) if val is None else (val + term if jj % 2 == 0 else val - term)
        memo[key] = val
        return val

    high = [arb(1)]
    for k in range(1, n + 1):
        e_k = None
        for idx in itertools.combinations(range(n), k):
            d = det(idx, idx)
            if d is not None:
                e_k = d if e_k is None else e_k + d
        e_k = arb(0) if e_k is None else e_k
        high.append(e_k if k % 2 == 0 else -e_k)
    return high[::-1]  # low to high


def _lc5(c_low):
    """Lienard-Chipart quantities of a monic quintic given low-to-high coefficients."""
    a5, a4, a3, a2, a1 = c_low[:5]
    d2 = a1 * a2 - a3
    d4 = d2 * (a3 * a4 - a2 * a5) - (a1 * a4 - a5) * (a1 * a4 - a5)
    return [a1, a2, a3, a4, a5, d2, d4]


def _shift(c_low, g):
    """Coefficients (low to high) of c(s + g)."""
    n = len(c_low) - 1
    out = []
    for j in range(n + 1):
        acc = None
        for k in range(j, n + 1):
            term = c_low[k] * (arb(math.comb(k, j)) * g ** (k - j)) if k > j else c_low[k]
            acc = term if acc is None else acc + term
        out.append(acc)
    return out


def _margin(qs):
    return min(float(q.lower()) / max(float(q.abs_upper()), 1e-300) for q in qs)


class StabilityBalls:
    """Everything needed to certify the attractor rule on cells, for one airplane and degree."""

    def __init__(self, ap: Airplane, degree: int, growth: float):
        P = polynomials(ap)
        self.Q = arb_poly([arb(float(c)) for c in P.Q])
        self.Qc = [arb(float(c)) for c in P.Q]
        self.numc = [[[arb(float(c)) for c in P.numer[k, i]] for i in range(4)] for k in range(4)]
        # the q r term of (A1): none for degree 5 (no arithmetic on it), factor 1 for degree 9
        self.qr = None if degree == 5 else qr_factor(degree)
        self.growth = arb(float(growth))
        self.c = jacobian_coefficients(ap, arb)

    def q_excludes_zero(self, a: float, b: float) -> bool:
        return not self.Q(ball(a, b)).contains(0)

    def _quantities(self, p, u):
        """Charpoly coefficients (low to high), LC quantities, shifted LC quantities, at (p, u):
        generic scalars (arb at a point, or _Dual over a cell)."""
        Qp = _hval(self.Qc, p)
        w = [None, u[0], u[1], u[2]]
        x = []
        for i in range(4):
            acc = _hval(self.numc[0][i], p)
            for k in range(1, 4):
                acc = acc + w[k] * _hval(self.numc[k][i], p)
            x.append(acc / Qp)
        q, r, beta, dalpha = x
        ent = jacobian_entries(self.c, p, q, r, dalpha, beta, qr=self.qr, zero=None)
        ch = _charpoly(ent)
        return ch, _lc5(ch), _lc5(_shift(ch, self.growth)), Qp

    def enclose(self, a: float, b: float, U):
        """Mean-value enclosures over [a, b] x U of (charpoly coefficients, LC, shifted LC), or None
        where Q may vanish."""
        P = ball(a, b)
        box = [P] + list(U)
        mid = [0.5 * (a + b)] + [float(x.mid()) for x in U]
        delta = [X - arb(m) for X, m in zip(box, mid)]
        if self.Q(P).contains(0):
            return None
        duals = [_Dual(box[k], [arb(1) if j == k else arb(0) for j in range(4)]) for k in range(4)]
        cD = self._quantities(duals[0], duals[1:])
        cP = self._quantities(arb(mid[0]), [arb(m) for m in mid[1:]])
        out = []
        for gD, gP in zip(cD[:3], cP[:3]):
            enc = []
            for d, v in zip(gD, gP):
                if not isinstance(d, _Dual):  # a constant
                    enc.append(v)
                    continue
                e = v
                for gk, dk in zip(d.g, delta):
                    e = e + gk * dk
                try:
                    e = e.intersection(d.v)
                except Exception:  # pragma: no cover
                    pass
                enc.append(e)
            out.append(enc)
        return out

    def check(self, a: float, b: float, U) -> tuple[str, float]:
        """Attractor verdict on [a, b] x U: ("stable" | "attractor" | "open", margin)."""
        enc = self.enclose(a, b, U)
        if enc is None:
            return "open", float("nan")
        ch, lc, lc_s = enc
        if all(q > 0 for q in lc):
            return "stable", _margin(lc)
        if not all(q > 0 for q in lc_s):
            return "open", _margin(lc)
        poly = arb_poly(ch)
        n = 8  # no real eigenvalue in [0, growth]: ch > 0 there (monic, so ch > 0 far right)
        gf = float(self.growth)
        for j in range(n):
            if not poly(ball(gf * j / n, gf * (j + 1) / n)) > 0:
                return "open", _margin(lc)
        return "attractor", _margin(lc_s)

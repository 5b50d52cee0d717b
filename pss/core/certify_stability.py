"""Ball-arithmetic attractor test of a PSS solution over a cell P x U (for certify).

On the cell the states are x_i = N_i(p, u) / Q(p) (Eq. 10, exact numerator polynomials of
:mod:`pss.core.pss_equations`), the stability matrix is the exact Jacobian of the gravity-free
equations (the same entries as :func:`pss.core.pss_equations.jacobian_exact_entries`, ``qr = 0``
for degree 5 and 1 for degree 9, as the predictor uses), and its characteristic polynomial is the
sum of principal minors. Each quantity tested is enclosed by the mean-value form: its value at the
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

from .airplane import Airplane
from .certify_poly import ball
from .pss_equations import polynomials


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


def _horner(coefs, x):
    out = coefs[-1]
    for c in coefs[-2::-1]:
        out = out * x + c
    return out


def _charpoly(ent):
    """Characteristic polynomial coefficients (low to high, monic) of a 5x5 matrix of generic
    scalars (None = structural zero), by sums of principal minors."""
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
        self.qr = 0.0 if degree == 5 else 1.0
        self.growth = arb(float(growth))
        d = ap.derivatives
        self.c = {k: arb(float(v)) for k, v in dict(
            y_beta=d.y_beta, z_alpha=d.z_alpha, L_beta=d.L_beta, L_p=d.L_p, L_q=d.L_q, L_r=d.L_r,
            M_alpha=d.M_alpha, M_q=d.M_q, M_ad=d.M_alphadot, N_beta=d.N_beta, N_p=d.N_p, N_q=d.N_q,
            N_r=d.N_r, Jx=ap.Jx, Jy=ap.Jy, Jz=ap.Jz, sa=math.sin(ap.alpha0), ca=math.cos(ap.alpha0),
            y_p=d.y_p, y_r=d.y_r, z_q=d.z_q, z_ad=d.z_alphadot).items()}
        # (A4): alpha-dot (1 - z_alphadot) = (1 + z_q) q - p beta + ...: the factor k = 1/(1 - z_ad),
        # enclosed in balls (1 exactly when z_alphadot = 0)
        self.c["k"] = 1 / (1 - self.c["z_ad"])

    def q_excludes_zero(self, a: float, b: float) -> bool:
        return not self.Q(ball(a, b)).contains(0)

    def _quantities(self, p, u):
        """Charpoly coefficients (low to high), LC quantities, shifted LC quantities, at (p, u):
        generic scalars (arb at a point, or _Dual over a cell)."""
        Qp = _horner(self.Qc, p)
        w = [None, u[0], u[1], u[2]]
        x = []
        for i in range(4):
            acc = _horner(self.numc[0][i], p)
            for k in range(1, 4):
                acc = acc + w[k] * _horner(self.numc[k][i], p)
            x.append(acc / Qp)
        q, r, beta, dalpha = x
        c, qr = self.c, self.qr
        mad, k = c["M_ad"], c["k"]
        # (A4) alpha-dot row, with z_q and z_alphadot
        ad = [p * (-k), c["z_alpha"] * k, beta * (-k), (1 + c["z_q"]) * k, None]
        ent = [  # jacobian_exact_entries, states ordered (beta, alpha, p, q, r)
            [c["y_beta"], p, dalpha + (c["sa"] + c["y_p"]), None, c["y_r"] - c["ca"]],  # (A5), y_p, y_r
            ad,
            [c["L_beta"], None, c["L_p"], (r * (-qr * c["Jx"]) + c["L_q"]) if qr else c["L_q"],
             (q * (-qr * c["Jx"]) + c["L_r"]) if qr else c["L_r"]],
            [ad[0] * mad, c["M_alpha"] + mad * ad[1], r * c["Jy"] + ad[2] * mad, c["M_q"] + mad * ad[3],
             p * c["Jy"]],  # (A2): M_alphadot times the alpha-dot row
            [c["N_beta"], None, q * (-c["Jz"]) + c["N_p"], p * (-c["Jz"]) + c["N_q"], c["N_r"]],
        ]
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

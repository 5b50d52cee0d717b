"""A high-precision referee for fold and Hopf points: Newton at 300 bits (about 90 digits).

Both pss and AUTO-07p solve the same model, whose coefficients are the airplane's doubles. The
referee evaluates pss.core.model.appendix_a.rates5 itself on python-flint ``arb`` numbers (the
equations as pss defines them; the double coefficients enter exactly), so the point it converges
to is the exact point of that model, to far beyond double precision:

- fold: Newton on (F(u, da) = 0, det J(u, da) = 0), 6 equations in (p, q, r, dalpha, beta, da);
- Hopf: Newton on (F(u, da) = 0, Delta_4(u, da) = 0), Delta_4 the fourth Hurwitz determinant of
  the characteristic polynomial of J (zero where a pair of eigenvalues is +/- i omega).

J is the central difference of rates5 with step 1e-45 (error ~ 1e-90: the equations are
polynomials of low degree), Newton's matrix a forward difference of the 6 equations (step 1e-30;
an approximate Newton matrix only slows convergence, the residual is exact to the working
precision). Tables (AlphaTable) are evaluated on the interval of the point's double alpha with
the same double slope as pss and the generated Fortran. Returns None if Newton does not converge
(the start is not near a regular fold or Hopf point).
"""

from __future__ import annotations

import dataclasses

import numpy as np

try:
    import flint
    from flint import arb, ctx
except ImportError:  # pragma: no cover - python-flint is a pss dependency
    flint = None

from pss.core.model.airplane import AlphaTable

PREC_BITS = 300


if flint is not None:
    @dataclasses.dataclass(frozen=True)
    class _ArbTable(AlphaTable):
        """An AlphaTable that also takes an arb alpha (interval chosen by its midpoint)."""

        def __call__(self, alpha):
            if not isinstance(alpha, arb):
                return AlphaTable.__call__(self, alpha)
            a, v = self.alpha, self.values
            x = float(alpha.mid())
            if x < a[0]:
                return arb(v[0])
            if x > a[-1]:
                return arb(v[-1])
            i = min(max(int(np.searchsorted(a, x, side="right")) - 1, 0), len(a) - 2)
            slope = (v[i + 1] - v[i]) / (a[i + 1] - a[i])  # the double slope, as pss and the model
            return v[i] + slope * (alpha - a[i])


def _arb_airplane(ap):
    d = ap.derivatives.as_dict()
    tabs = {k: _ArbTable(v.alpha, v.values) for k, v in d.items() if isinstance(v, AlphaTable)}
    return ap.with_derivatives(**tabs) if tabs else ap


def _mid(x):
    return arb(x.mid())


def _F(ap, z, de, dr, qr):
    from pss.core.model.appendix_a import rates5

    p, q, r, dal, beta, da = z
    return list(rates5(ap, p, q, r, dal, beta, da, de, dr, qr))


def _J(ap, z, de, dr, qr):
    h = arb(10) ** -45
    cols = []
    for j in range(5):
        zp = list(z)
        zm = list(z)
        zp[j] = z[j] + h
        zm[j] = z[j] - h
        fp, fm = _F(ap, zp, de, dr, qr), _F(ap, zm, de, dr, qr)
        cols.append([(a - b) / (2 * h) for a, b in zip(fp, fm)])
    return flint.arb_mat([[cols[j][i] for j in range(5)] for i in range(5)])


def _delta4(J):
    c = J.charpoly().coeffs()  # c0 + c1 x + ... + x^5
    a1, a2, a3, a4, a5 = c[4], c[3], c[2], c[1], c[0]
    H = flint.arb_mat([[a1, a3, a5, 0], [1, a2, a4, 0], [0, a1, a3, a5], [0, 1, a2, a4]])
    return H.det()


def _G(ap, z, de, dr, qr, kind):
    J = _J(ap, z, de, dr, qr)
    g = J.det() if kind == "LP" else _delta4(J)
    return _F(ap, z, de, dr, qr) + [g]


def refine(ap, degree: int, de: float, dr: float, kind: str, da: float, u, iters: int = 40):
    """The fold ("LP") or Hopf ("HB") point near (da, u) at 300 bits: (da, p) as arb numbers, or
    None if Newton does not converge. :func:`error` gives |x - reference| of a double."""
    if flint is None:
        return None
    old = ctx.prec
    ctx.prec = PREC_BITS
    try:
        apx = _arb_airplane(ap)
        qr = arb(1) if degree == 9 else arb(0)
        z = [arb(float(x)) for x in u] + [arb(float(da))]
        de_, dr_ = arb(float(de)), arb(float(dr))
        h = arb(10) ** -30
        tol = arb(10) ** -60
        for _ in range(iters):
            g = _G(apx, z, de_, dr_, qr, kind)
            cols = []
            for j in range(6):
                zj = list(z)
                zj[j] = z[j] + h
                gj = _G(apx, zj, de_, dr_, qr, kind)
                cols.append([(a - b) / h for a, b in zip(gj, g)])
            M = flint.arb_mat([[_mid(cols[j][i]) for j in range(6)] for i in range(6)])
            step = M.solve(flint.arb_mat([[-_mid(x)] for x in g]))
            dz = [_mid(step[i, 0]) for i in range(6)]
            z = [_mid(a + b) for a, b in zip(z, dz)]
            if max(abs(float(x.mid())) for x in dz) < float(tol.mid()):
                return z[5], z[0]
            if max(abs(float(x.mid())) for x in z) > 1e6:
                return None
        return None
    finally:
        ctx.prec = old


def error(ref, x: float) -> float:
    """|x - ref| for a double x and an arb reference (computed at the referee's precision)."""
    old = ctx.prec
    ctx.prec = PREC_BITS
    try:
        return float(abs(arb(float(x)) - ref).mid())
    finally:
        ctx.prec = old

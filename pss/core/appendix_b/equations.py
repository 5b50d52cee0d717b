"""Eqs. (B1)-(B5) of Schy & Hannah (1977), Appendix B: the pseudosteady equations with derivatives
that depend on the angle of attack, as residuals, and their coefficients in the unknowns.

Both the tracer (:mod:`pss.core.appendix_b.rows`) and the predictor (:mod:`pss.core.appendix_b.predictor`) use
them; each equation is (A1)-(A5) of :func:`pss.core.model.appendix_a.rates5` with the derivatives taken at
alpha, so the residuals are evaluated there, once.

The coefficients are exact: (B1)-(B5) without the q r term are affine in (q, r, beta, da) at fixed
(p, dalpha), so one complex evaluation with a unit imaginary part on each unknown gives its column.
"""

from __future__ import annotations

import numpy as np

from ..model.airplane import Airplane
from ..model.appendix_a import rates5


def pss_residuals(ap: Airplane, p, q, r, dalpha, beta, da, de, dr, qr: float = 1.0):
    """(B1)-(B5) as residuals, in the paper's order (yaw, pitch, alpha, beta, roll).

    (B1) is (A3), (B2) is (A2), (B3) is (A4), (B4) is (A5), (B5) is (A1), with derivatives at alpha.
    """
    pd_, qd, rd, ad, bd = rates5(ap, p, q, r, dalpha, beta, da, de, dr, qr)
    return rd, qd, ad, bd, pd_


def B1(ap, p, q, r, dalpha, beta, da, de, dr):
    """(B1) yawing equation: pq - r n_r - beta n_beta = n(alpha, da, dr) + p n_p (as a residual)."""
    return pss_residuals(ap, p, q, r, dalpha, beta, da, de, dr)[0]


def B2(ap, p, q, r, dalpha, beta, da, de, dr):
    """(B2) pitching equation: q m_q + pr = -m(alpha, de) (as a residual)."""
    return pss_residuals(ap, p, q, r, dalpha, beta, da, de, dr)[1]


def B3(ap, p, q, r, dalpha, beta, da, de, dr):
    """(B3) angle-of-attack equation: -q + p beta = z(alpha, de) (as a residual), with the issue-13
    z_q(alpha) q term on the left's q ((1 + z_q) q); the residual is (A4)'s alpha-dot, i.e. divided
    by 1 - z_alphadot(alpha), which does not move its zeros."""
    return pss_residuals(ap, p, q, r, dalpha, beta, da, de, dr)[2]


def B4(ap, p, q, r, dalpha, beta, da, de, dr):
    """(B4) sideslip equation, with the (A5) kinematics -r cos alpha0 + p (sin alpha0 + dalpha) and
    the issue-13 side force rate terms y_p(alpha) p + y_r(alpha) r."""
    return pss_residuals(ap, p, q, r, dalpha, beta, da, de, dr)[3]


def B5(ap, p, q, r, dalpha, beta, da, de, dr, qr: float = 1.0):
    """(B5) rolling equation, with the -Jx q r term scaled by ``qr`` (the paper drops it)."""
    return pss_residuals(ap, p, q, r, dalpha, beta, da, de, dr, qr)[4]


_UNKNOWNS = ("q", "r", "beta", "da")


def _affine_system(ap: Airplane, p, dalpha, de, dr, unknowns, da=0.0, with_qr=False):
    """Coefficients of (B1)-(B5) (q r term dropped) in ``unknowns``, for fixed (p, dalpha).

    Returns (A, b) with A (..., 5, k) and b (..., 5): residual = A @ x + b. Exact: complex
    evaluation of affine functions (module docstring). ``with_qr``: also the coefficient c (...)
    of q r in (B5) (residual of (B5) = A[..., 4, :] @ x + b[..., 4] + qr c q r), by the mixed
    difference f(1, 1) - f(1, 0) - f(0, 1) + f(0, 0) in (q, r), in the same evaluation.
    """
    p, dalpha = np.broadcast_arrays(np.asarray(p, float), np.asarray(dalpha, float))
    k = len(unknowns)
    nd = p.ndim
    m = k + 1 + (3 if with_qr else 0)
    vals = {}
    for n in _UNKNOWNS:
        v = np.zeros((m,) + (1,) * nd, complex) + (da if n == "da" else 0.0)
        if n in unknowns:
            v[unknowns.index(n) + 1] += 1j
        vals[n] = v
    if with_qr:  # (q, r) = (1, 1), (1, 0), (0, 1) after the k + 1 entries; (0, 0) is entry 0
        vals["q"][k + 1 : k + 3] += 1.0
        vals["r"][[k + 1, k + 3]] += 1.0
    res = pss_residuals(ap, p[None], vals["q"], vals["r"], dalpha[None], vals["beta"], vals["da"],
                        de, dr, 1.0 if with_qr else 0.0)
    A = np.empty(p.shape + (5, k))
    b = np.empty(p.shape + (5,))
    for i, x in enumerate(res):  # filled in place (np.stack of views was a third of the time)
        x = np.broadcast_to(np.asarray(x), (m,) + p.shape)
        b[..., i] = x[0].real
        for j in range(k):
            A[..., i, j] = x[j + 1].imag
    if not with_qr:
        return A, b
    f = np.broadcast_to(np.asarray(res[4]), (m,) + p.shape).real
    return A, b, f[k + 1] - f[k + 2] - f[k + 3] + f[0]

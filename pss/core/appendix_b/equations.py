"""Eqs. (B1)-(B5) of Schy & Hannah (1977), Appendix B: the pseudosteady equations with derivatives
that depend on the angle of attack, as residuals, and their coefficients in the unknowns.

Both the tracer (:mod:`pss.core.appendix_b.rows`) and the predictor (:mod:`pss.core.appendix_b.predictor`) use
them; each equation is (A1)-(A5) of :func:`pss.core.model.appendix_a.rates5` with the derivatives taken at
alpha, so the residuals are evaluated there, once.

The coefficients are exact: (B1)-(B5) without the q r term are affine in (q, r, beta, da) at fixed
(p, dalpha), so one complex evaluation with a unit imaginary part on each unknown gives its column.
"""

from __future__ import annotations

import functools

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


@functools.lru_cache(maxsize=256)
def _unit_inputs(unknowns: tuple, with_qr: bool, nd: int, da: float) -> tuple:
    """The (q, r, beta, da) inputs of :func:`_affine_system`'s one evaluation, (m,) + (1,) * nd
    complex each (read-only, shared): entry 0 the base point (da = ``da``, the others 0), entry
    j + 1 a unit imaginary step in ``unknowns[j]``, and with ``with_qr`` three more entries with
    (q, r) = (1, 1), (1, 0), (0, 1)."""
    k = len(unknowns)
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
    for v in vals.values():
        v.flags.writeable = False
    return vals["q"], vals["r"], vals["beta"], vals["da"]


def _affine_system(ap: Airplane, p, dalpha, de, dr, unknowns, da=0.0, with_qr=False):
    """Coefficients of (B1)-(B5) (q r term dropped) in ``unknowns``, for fixed (p, dalpha).

    Parameters
    ----------
    ap : Airplane
    p, dalpha : float or array
        Roll rate (rad/s) and alpha - alpha0 (rad); broadcast together to the batch shape S.
    de, dr : float
        Elevator and rudder, rad.
    unknowns : tuple of str
        k names out of ``("q", "r", "beta", "da")``, the columns of A in this order.
    da : float or array
        The aileron (rad) where it is not an unknown.
    with_qr : bool
        Also return the coefficient of q r in (B5).

    Returns
    -------
    A : ndarray, S + (5, k)
    b : ndarray, S + (5,)
        residual = A @ x + b, rows (B1)-(B5). Exact: complex evaluation of affine functions
        (module docstring).
    c : ndarray, S
        Only with ``with_qr``: the coefficient of q r in (B5) (residual of (B5) = A[..., 4, :] @ x
        + b[..., 4] + qr c q r), by the mixed difference f(1, 1) - f(1, 0) - f(0, 1) + f(0, 0) in
        (q, r), in the same evaluation.
    """
    p, dalpha = np.asarray(p, float), np.asarray(dalpha, float)
    shape = np.broadcast_shapes(p.shape, dalpha.shape)
    k = len(unknowns)
    nd = len(shape)
    m = k + 1 + (3 if with_qr else 0)
    if isinstance(da, (float, int)):
        q, r, beta, da_ = _unit_inputs(tuple(unknowns), bool(with_qr), nd, float(da))
    else:
        q, r, beta, da_ = _unit_inputs.__wrapped__(tuple(unknowns), bool(with_qr), nd, da)
    # p and dalpha keep their own shapes (with a leading axis for the entries): the derivatives
    # at alpha are evaluated once per alpha, not once per (p, alpha) (rows of constant alpha)
    p_, a_ = (v.reshape((1,) * (nd - v.ndim + 1) + v.shape) for v in (p, dalpha))
    res = pss_residuals(ap, p_, q, r, a_, beta, da_, de, dr, 1.0 if with_qr else 0.0)
    # A and b filled in place, one assignment per residual and part (the transposed imaginary
    # parts of the k unit steps at once; one assignment per coefficient was most of the time)
    A = np.empty(shape + (5, k))
    b = np.empty(shape + (5,))
    tr = tuple(range(1, nd + 1)) + (0,)
    for i, x in enumerate(res):
        b[..., i] = x[0].real
        A[..., i, :] = x[1 : k + 1].imag.transpose(tr)
    if not with_qr:
        return A, b
    f = res[4].real
    c = f[k + 1] - f[k + 2] - f[k + 3] + f[0]
    return A, b, (c if c.shape == shape else np.broadcast_to(c, shape).copy())

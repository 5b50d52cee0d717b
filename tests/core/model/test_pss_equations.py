"""Eqs. (5)-(17): the polynomials are checked against independent computations.

Independent references used here:
- numpy.poly(M): characteristic polynomial from the eigenvalues of M (not from our Laplace expansion);
- numpy.linalg.solve of the 4x4 system of Eq. (5) at a given p (not from our Cramer numerators);
- central finite differences of the gravity-free right-hand side (A1)-(A5) for the Jacobian.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import polynomial as npoly

from pss.core.model import appendix_a as eom
from pss.core.model import pss_equations as pe
from tests.conftest import airplanes

SETTINGS = settings(max_examples=60, deadline=None)


def rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / (1e-300 + np.max(np.abs(b)))


@SETTINGS
@given(airplanes())
def test_eq11_Q_equals_characteristic_polynomial_of_M(ap):
    """Q(p) = det(pI - M) (Eq. 11); reference: numpy.poly from eigenvalues, good to ~1e-12 relative."""
    Q = pe.polynomials(ap).Q
    ref = np.poly(pe.system_matrix(ap))[::-1]
    assert rel(Q, ref) < 1e-9


@SETTINGS
@given(airplanes(cross=False))
def test_eq11_printed_form_holds_without_cross_derivatives(ap):
    """With nhat_q = 0, our exact Q equals Eq. (11) as printed (reading notes: exact for Eq. 6)."""
    assert rel(pe.polynomials(ap).Q, pe.Q_eq11(ap)) < 1e-12


@SETTINGS
@given(airplanes(), st.floats(-6, 6), st.floats(-0.4, 0.4), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_eq15_eq16_equal_the_rolling_equation_times_Q(ap, p, da, de, dr):
    """V(p) = Q * (Eq. 12 without qr) and N(p) = Q^2 * (Eq. 12), with x(p) from a direct linear solve.

    Tolerance 1e-8 relative to the size of the terms: the linear solve and the polynomial
    evaluation each lose a few digits when Q(p) is small.
    """
    P = pe.polynomials(ap)
    Qp = npoly.polyval(p, P.Q)
    x = pe.pss_state(ap, p, da, de, dr)
    roll5 = pe.roll_residual(ap, p, x, da, dr, qr=0.0)
    roll9 = pe.roll_residual(ap, p, x, da, dr, qr=1.0)
    V = npoly.polyval(p, P.V5(da, de, dr))
    N = npoly.polyval(p, P.N9(da, de, dr))
    scaleV = npoly.polyval(abs(p), np.abs(P.V5(da, de, dr))) + 1e-12
    scaleN = npoly.polyval(abs(p), np.abs(P.N9(da, de, dr))) + 1e-12
    assert abs(V - roll5 * Qp) <= 1e-8 * scaleV
    assert abs(N - roll9 * Qp ** 2) <= 1e-8 * scaleN


@SETTINGS
@given(airplanes(), st.floats(-0.4, 0.4), st.floats(-0.1, 0.1))
def test_eq15_without_qr_is_exactly_Q_times_eq16(ap, da, de):
    """An exact identity: dropping the f2 term of Eq. (15) leaves (lhat_c + lhat_p p) Q^2 + f1 Q = Q V."""
    P = pe.polynomials(ap)
    lhs = P.N9(da, de, 0.0, qr=0.0)
    rhs = npoly.polymul(P.Q, P.V5(da, de, 0.0))
    assert rel(lhs, rhs[: len(lhs)]) < 1e-12


@SETTINGS
@given(airplanes(), st.floats(-0.3, 0.3), st.floats(-0.1, 0.1))
def test_V_is_affine_and_N_quadratic_in_aileron(ap, da, de):
    """Reading notes: V affine in da, N quadratic in da (for fixed de, dr); checked coefficient-wise."""
    P = pe.polynomials(ap)
    A, B = P.V5_affine(de, 0.0)
    assert rel(A + da * B, P.V5(da, de, 0.0)) < 1e-12
    N0, N1, N2 = P.N9_quadratic(de, 0.0)
    assert rel(N0 + da * N1 + da * da * N2, P.N9(da, de, 0.0)) < 1e-11


@SETTINGS
@given(airplanes(), st.floats(-0.2, 0.2))
def test_eq9_state_solves_the_four_linear_pss_equations(ap, da):
    """x(p) from Eq. (9) makes (A2)-(A5) vanish (gravity-free, steady) at any p."""
    p, de, dr = 1.3, 0.02, 0.01
    q, r, beta, dalpha = pe.pss_state(ap, p, da, de, dr)
    rates = eom.rates5(ap, p, q, r, dalpha, beta, da, de, dr)
    scale = eom.residual_scale5(ap, p, q, r, dalpha, beta, da, de, dr)
    assert max(abs(rates[i]) / scale[i] for i in (1, 2, 3, 4)) < 1e-12


def _fd_jacobian(ap, s, da, de, dr, qr):
    """Central differences of rates5, states ordered (beta, alpha, p, q, r) as Eq. (17)."""
    def f(v):
        beta, dalpha, p, q, r = v
        pd, qd, rd, ad, bd = eom.rates5(ap, p, q, r, dalpha, beta, da, de, dr, qr)
        return np.array([bd, ad, pd, qd, rd])
    J = np.zeros((5, 5))
    for j in range(5):
        h = 1e-6 * max(1.0, abs(s[j]))
        e = np.zeros(5)
        e[j] = h
        J[:, j] = (f(s + e) - f(s - e)) / (2 * h)
    return J


@SETTINGS
@given(airplanes(), st.floats(-2.0, 2.0), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3))
def test_exact_jacobian_matches_finite_differences(ap, p, beta, dalpha):
    """Exact Jacobian (M_alphadot, L_q, N_q honoured) vs central differences: O(h^2) ~ 1e-9 relative."""
    q, r = 0.3, -0.4
    s = np.array([beta, dalpha, p, q, r])
    for qr in (0.0, 1.0):
        J = pe.jacobian_exact(ap, p, q, r, dalpha, beta, qr=qr)
        ref = _fd_jacobian(ap, s, 0.05, 0.01, 0.0, qr)
        assert np.max(np.abs(J - ref)) <= 1e-6 * (1 + np.max(np.abs(ref)))


@SETTINGS
@given(airplanes(cross=False), st.floats(-2.0, 2.0), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3))
def test_eq17_equals_exact_jacobian_up_to_the_small_angle_terms(ap, p, beta, dalpha):
    """Where the paper's assumptions hold (m_alphadot = L_q = N_q = 0), Eq. (17) and the exact Jacobian
    are identical except the beta-row entries sin(alpha) vs sin(alpha0) + dalpha and -cos(alpha) vs
    -cos(alpha0) (reading notes); those two differences are checked to equal their closed forms.
    """
    ap = ap.with_derivatives(M_alphadot=0.0)
    q, r = 0.2, 0.5
    E = pe.jacobian_eq17(ap, p, q, r, dalpha, beta)
    X = pe.jacobian_exact(ap, p, q, r, dalpha, beta, qr=1.0)
    D = E - X
    a0 = ap.alpha0
    assert D[0, 2] == pytest.approx(math.sin(a0 + dalpha) - math.sin(a0) - dalpha, abs=1e-15)
    assert D[0, 4] == pytest.approx(-math.cos(a0 + dalpha) + math.cos(a0), abs=1e-15)
    D[0, 2] = D[0, 4] = 0.0
    assert np.max(np.abs(D)) == 0.0


def test_phillips_rates_are_roots_of_Q_and_classical_estimate_is_single_dof_roll(t1):
    """Phillips' rates make Q vanish; p/da of the classical estimate is the steady single-DOF roll
    p = -L_da da / L_p (from (A1) with beta = r = 0), an exact identity."""
    P = pe.polynomials(t1)
    rates = pe.phillips_critical_rates(t1)
    assert len(rates) == 2
    for p in rates:
        assert abs(npoly.polyval(p, P.Q)) < 1e-10 * npoly.polyval(p, np.abs(P.Q))
    d = t1.derivatives
    da = pe.classical_critical_aileron(t1)
    assert -d.L_da * da / d.L_p == pytest.approx(rates[0], rel=1e-14)


def test_polynomial_determinants_match_numpy_polynomial_arithmetic():
    """Polynomials builds its determinants with np.convolve and padded sums; numpy.polynomial's
    polymul/polyadd (an independent implementation, with trimming) give the same coefficients. 1e-13
    relative: only the summation order inside a convolution of different-length operands can differ."""
    import glob

    from numpy.polynomial import polynomial as npoly

    import pss.core.model.pss_equations as pe
    from pss.airplane_file import load_airplane

    for f in sorted(glob.glob("pss/airplanes/[A-D].yaml")):
        ap = load_airplane(f)
        new = pe.Polynomials(ap)
        saved = pe._pmul, pe._add2
        try:
            pe._pmul, pe._add2 = npoly.polymul, npoly.polyadd
            old = pe.Polynomials(ap)
        finally:
            pe._pmul, pe._add2 = saved
        for k in ("Q", "numer", "V", "N_lin", "N_quad"):
            a, b = getattr(old, k), getattr(new, k)
            assert np.allclose(a, b, rtol=1e-13, atol=1e-13 * np.max(np.abs(a))), (f, k)


@SETTINGS
@given(airplanes())
def test_ball_jacobian_encloses_the_float_jacobian(ap):
    """The certificate's Jacobian (jacobian_entries in arb balls at a point) encloses the
    predictor's (the same function in floats) at random states, with and without the q r term.

    One statement of the entries serves both number types; a ball evaluated from the same
    binary64 inputs holds the exact value, which the float result rounds: they agree to a few ulps
    (1e-14 relative), and the ball's own radius is added.
    """
    flint = pytest.importorskip("flint")
    arb = flint.arb
    rng = np.random.default_rng(7)
    cb = pe.jacobian_coefficients(ap, arb)
    for _ in range(5):
        p, q, r, dalpha, beta = rng.normal(size=5) * (2.0, 0.3, 0.3, 0.1, 0.1)
        for qr_f, qr_b in ((0.0, None), (1.0, 1.0)):
            Jf = pe.jacobian_exact(ap, p, q, r, dalpha, beta, qr=qr_f)
            Jb = pe.jacobian_entries(cb, *(arb(float(v)) for v in (p, q, r, dalpha, beta)),
                                     qr=qr_b, zero=None)
            for i in range(5):
                for j in range(5):
                    if Jb[i][j] is None:
                        assert Jf[i, j] == 0.0
                        continue
                    e = Jb[i][j]
                    err = abs(float(e.mid()) - Jf[i, j])
                    assert err <= 1e-14 * abs(Jf[i, j]) + float(e.rad()) + 1e-300, (i, j)

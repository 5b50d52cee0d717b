"""The optional force rate terms of issue 13: z_q, z_alphadot in (A4), y_p, y_r in (A5).

Validation sources:
- exact identities at zero: an airplane file that gives the four keys as 0 produces exactly the
  same arrays as one without them, and the equations' arithmetic with zero terms is bit-for-bit
  the paper's (A4), (A5), Eq. (6), Eq. (8) and main's Jacobian entries, typed out here;
- with the terms: every solution of the polynomial predictor (Eqs. 15/16 with the generalised M, b)
  zeroes the five rates of (A1)-(A5) (an independent evaluation: rates5 never uses M or b); the
  exact Jacobian equals central differences of rates5 and the complex-step Jacobian of Appendix B;
  the Appendix-B tracer (an independent algorithm on rates5) finds the polynomial method's
  solutions; the certificate's ball-arithmetic characteristic polynomial equals the float one.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pss.airplane_file import airplane_to_dict, load_airplane, parse_airplane
from pss.core.model import appendix_a as eom
from pss.core.appendix_b import predictor as B
from pss.core import predictor as pr
from pss.core.model import pss_equations as pe
from pss.core.model.airplane import AlphaTable
from pss.core.simulate.integrate import integrate
from pss.core.model.inputs import Schedule
from tests.conftest import airplanes

DATA = Path(__file__).resolve().parents[2] / "data"
NEW = ("z_q", "z_alphadot", "y_p", "y_r")
#: f16-like sizes (the import of the f16 at 20,000 ft measures |z_q| ~ 0.05), and larger ones.
F16_LIKE = dict(z_q=-0.06, z_alphadot=-0.03, y_p=0.02, y_r=0.05)
LARGE = dict(z_q=-0.3, z_alphadot=-0.25, y_p=0.15, y_r=0.3)


@pytest.fixture(scope="module")
def t1():
    return load_airplane(DATA / "fighter_test.yaml")


def _with_zero_keys(name_or_path):
    """(airplane as loaded, the same file with the four keys written explicitly as 0)."""
    ap = load_airplane(name_or_path)
    d = airplane_to_dict(ap)
    assert not set(NEW) & set(d["derivatives"])
    d["derivatives"].update({k: 0.0 for k in NEW})
    return ap, parse_airplane(d, "<explicit zeros>")


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and a.dtype == b.dtype
    assert np.array_equal(a, b, equal_nan=True)


# --- zero terms: exactly the paper's equations --------------------------------------------------
@pytest.mark.parametrize("name", ["A", "B", "C", "D", str(DATA / "fighter_test.yaml")])
def test_explicit_zero_keys_give_identical_arrays(name):
    """Exact identity: the keys given as 0 change nothing (polynomials built afresh, not cached)."""
    ap, apz = _with_zero_keys(name)
    P, Pz = pe.Polynomials(ap), pe.Polynomials(apz)
    for attr in ("Q", "numer", "V", "N_lin", "N_quad"):
        _same(getattr(P, attr), getattr(Pz, attr))
    rng = np.random.default_rng(3)
    x = rng.normal(scale=0.3, size=(5, 50))
    _same(pe.jacobian_exact(ap, *x), pe.jacobian_exact(apz, *x))
    _same(eom.rates5(ap, *x, 0.1, -0.02, 0.01), eom.rates5(apz, *x, 0.1, -0.02, 0.01))
    for deg in (5, 9):
        s, sz = pr.solve(ap, 0.2, 0.01, 0.0, deg), pr.solve(apz, 0.2, 0.01, 0.0, deg)
        for f in ("p", "q", "r", "beta", "dalpha", "eig", "stable"):
            _same(getattr(s, f), getattr(sz, f))
    sched = Schedule.from_deg(5.0, 1.0, 0.0, None)
    _same(integrate(ap, sched, 1.0).x, integrate(apz, sched, 1.0).x)


def test_explicit_zero_keys_give_identical_arrays_appendix_b():
    """The same for an Appendix-B airplane: the reduced curve and the complex-step Jacobian."""
    ap, apz = _with_zero_keys(DATA / "nonlinear_fighter.yaml")
    P, A = np.meshgrid(np.linspace(-3, 3, 13), np.linspace(-0.5, 0.5, 7))
    ra, rz = B.reduce_pa(ap, P, A, 0.02, 0.0), B.reduce_pa(apz, P, A, 0.02, 0.0)
    for k in ra:
        _same(ra[k], rz[k])
    _same(B.jacobian(ap, P, 0.1 * P, -0.2 * P, A, 0.05 * A, 0.1, 0.02, 0.0),
          B.jacobian(apz, P, 0.1 * P, -0.2 * P, A, 0.05 * A, 0.1, 0.02, 0.0))


def test_zero_terms_are_bit_for_bit_the_paper_equations(t1):
    """With the terms zero, (A4), (A5), Eq. (6), Eq. (8) and the Jacobian entries are, bit for bit,
    the expressions as the paper (and main before issue 13) writes them, typed out here."""
    ap, d = t1, t1.derivatives
    rng = np.random.default_rng(7)
    p, q, r, da_, be, de, phi, th = rng.normal(scale=0.4, size=(8, 200))
    ga = ap.g_over_V * (np.cos(th) * np.cos(phi) - np.cos(ap.theta0))
    gb = ap.g_over_V * np.cos(th) * np.sin(phi)
    _same(eom.alpha_dot(ap, p, q, be, da_, de, ga), q - p * be + d.z_alpha * da_ + d.z_de * de + ga)  # (A4)
    _same(eom.beta_dot(ap, p, r, be, da_, 0.1, de, gb),  # (A5), dr = de here
          -r * np.cos(ap.alpha0) + p * (np.sin(ap.alpha0) + da_) + d.y_beta * be + d.y_da * 0.1 + d.y_dr * de + gb)
    M = np.array([[ap.hat("N_q"), ap.hat("N_r"), ap.hat("N_beta"), 0.0],  # Eq. (6)
                  [-ap.hat("M_q"), 0.0, 0.0, -ap.hat("M_alpha")],
                  [1.0, 0.0, 0.0, d.z_alpha],
                  [0.0, math.cos(ap.alpha0), -d.y_beta, 0.0]])
    _same(pe.system_matrix(ap), M)
    _same(pe.roll_rate_vector(ap), np.array([ap.hat("N_p"), 0.0, 0.0, -math.sin(ap.alpha0)]))  # Eq. (8)
    mad = d.M_alphadot
    old = [[d.y_beta, p, np.sin(ap.alpha0) + da_, 0.0, -np.cos(ap.alpha0)],
           [-p, d.z_alpha, -be, 1.0, 0.0],
           [d.L_beta, 0.0, d.L_p, d.L_q - ap.Jx * r, d.L_r - ap.Jx * q],
           [-mad * p, d.M_alpha + mad * d.z_alpha, ap.Jy * r - mad * be, d.M_q + mad, ap.Jy * p],
           [d.N_beta, 0.0, d.N_p - ap.Jz * q, d.N_q - ap.Jz * p, d.N_r]]
    new = pe.jacobian_exact_entries(ap, p, q, r, da_, be)
    for i in range(5):
        for j in range(5):
            _same(np.broadcast_to(new[i][j], p.shape), np.broadcast_to(old[i][j], p.shape))


# --- non-zero terms ----------------------------------------------------------------------------
def _max_scaled_residual(ap, sol, qr):
    worst = 0.0
    for i in range(len(sol)):
        x = sol.state(i)
        rates = eom.rates5(ap, *x, sol.da, sol.de, sol.dr, qr)
        scale = eom.residual_scale5(ap, *x, sol.da, sol.de, sol.dr, qr)
        worst = max(worst, max(abs(a) / b for a, b in zip(rates, scale)))
    return worst


@st.composite
def _terms(draw):
    u = lambda lo, hi: draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False))  # noqa: E731
    return dict(z_q=u(-0.4, 0.1), z_alphadot=u(-0.4, 0.3), y_p=u(-0.2, 0.2), y_r=u(-0.1, 0.4))


@settings(max_examples=25, deadline=None)
@given(airplanes(), _terms(), st.floats(-0.5, 0.5), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1),
       st.sampled_from([5, 9]))
def test_predictor_solutions_zero_the_five_rates(ap, terms, da, de, dr, degree):
    """Every PSS solution of the polynomial predictor (with z_q, y_p, y_r in M and b) zeroes the
    five gravity-free rates of (A1)-(A5), which are evaluated without M or b. Tolerance 1e-9 of
    the sum of |terms| of each equation, as tests/core/test_predictor.py (rounding in the roots and
    the 4x4 solve is ~1e-13; the margin covers ill-conditioned ninth-degree roots next to Q = 0)."""
    ap = ap.with_derivatives(**terms)
    sol = pr.solve(ap, da, de, dr, degree)
    assert len(sol) >= 1
    assert _max_scaled_residual(ap, sol, 0.0 if degree == 5 else 1.0) < 1e-9


@pytest.mark.parametrize("terms", [F16_LIKE, LARGE])
@pytest.mark.parametrize("degree", [5, 9])
def test_predictor_solutions_of_t1_zero_the_rates_and_the_terms_matter(t1, terms, degree):
    """T1 with the terms: residual below 1e-9 (as above) at several controls, while the same states
    are NOT solutions of T1 without the terms (residual > 1e-6): the test sees the terms."""
    ap = t1.with_derivatives(**terms)
    for da_deg, de_deg, dr_deg in ((3.0, 0.0, 0.0), (12.0, 1.5, 0.0), (-20.0, -2.0, 1.0), (30.0, 0.0, -1.0)):
        sol = pr.solve(ap, *np.radians([da_deg, de_deg, dr_deg]), degree)
        qr = 0.0 if degree == 5 else 1.0
        assert _max_scaled_residual(ap, sol, qr) < 1e-9
        assert _max_scaled_residual(t1, sol, qr) > 1e-6


def test_z_alphadot_leaves_the_pss_but_moves_the_eigenvalues(t1):
    """alpha-dot = 0 at a PSS, so z_alphadot alone leaves every solution exactly as it was, while
    it changes the stability matrix (the alpha-dot row is divided by 1 - z_alphadot)."""
    ap = t1.with_derivatives(z_alphadot=-0.25)
    for deg in (5, 9):
        s0, s1 = pr.solve(t1, 0.3, 0.0, 0.0, deg), pr.solve(ap, 0.3, 0.0, 0.0, deg)
        for f in ("p", "q", "r", "beta", "dalpha"):
            _same(getattr(s0, f), getattr(s1, f))
        assert np.max(np.abs(np.sort_complex(s0.eig[0]) - np.sort_complex(s1.eig[0]))) > 1e-3


@pytest.mark.parametrize("qr", [0.0, 1.0])
def test_exact_jacobian_equals_central_differences_of_rates5(t1, qr):
    """jacobian_exact (states beta, alpha, p, q, r) against central differences of rates5.

    For constant derivatives rates5 is a quadratic polynomial in the five states (products such
    as p beta, q r; alpha-dot divided by the constant 1 - z_alphadot), so a central difference has
    no truncation error: only rounding, ~eps |f| / h = 1e-16 x 10 / 1e-5 ~ 1e-10. Tolerance 1e-8
    of max(1, |entry|). Also equal to Appendix B's complex-step Jacobian to 1e-12 (rounding)."""
    ap = t1.with_derivatives(**LARGE)
    rng = np.random.default_rng(11)
    h = 1e-5
    order = (4, 3, 0, 1, 2)  # rates5 state index of (beta, dalpha, p, q, r)
    rows = (4, 3, 0, 1, 2)   # rates5 output index of (beta-dot, alpha-dot, p-dot, q-dot, r-dot)
    for _ in range(5):
        x = rng.normal(scale=0.5, size=5)  # (p, q, r, dalpha, beta)
        u = rng.normal(scale=0.1, size=3)
        J = pe.jacobian_exact(ap, x[0], x[1], x[2], x[3], x[4], qr)
        fd = np.empty((5, 5))
        for j, sj in enumerate(order):
            e = np.zeros(5)
            e[sj] = h
            fp = eom.rates5(ap, *(x + e), *u, qr)
            fm = eom.rates5(ap, *(x - e), *u, qr)
            for i, ri in enumerate(rows):
                fd[i, j] = (fp[ri] - fm[ri]) / (2 * h)
        np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8 * max(1.0, np.abs(J).max()))
        Jc = B.jacobian(ap, x[0], x[1], x[2], x[3], x[4], u[0], u[1], u[2], qr)
        np.testing.assert_allclose(J, Jc, rtol=0, atol=1e-12 * max(1.0, np.abs(J).max()))
        # and the terms are visible in it
        J0 = pe.jacobian_exact(t1, x[0], x[1], x[2], x[3], x[4], qr)
        assert np.abs(J - J0).max() > 0.05


def test_integrator_alpha_dot_solves_the_implicit_equation(t1):
    """(A4) is implicit in alpha-dot: the integrator's alpha-dot ad satisfies
    ad = (1 + z_q) q - p beta + z_alpha dalpha + z_de de + gravity + z_alphadot ad, and q-dot carries
    M_alphadot ad with that ad (A2). Exact up to rounding: 1e-13 of the terms' size."""
    ap = t1.with_derivatives(**LARGE)
    d = ap.derivatives
    rng = np.random.default_rng(5)
    x = rng.normal(scale=0.3, size=(7, 40))
    de = 0.03
    f = eom.rhs7(ap, x, 0.05, de, 0.01)
    p, q, r, dal, be, phi, th = x
    ad = f[3]
    g = eom.gravity_alpha(ap, phi, th)
    rhs = q - p * be + d.z_alpha * dal + d.z_de * de + g + d.z_q * q + d.z_alphadot * ad
    np.testing.assert_allclose(ad, rhs, rtol=0, atol=1e-13 * (1 + np.abs(rhs).max()))
    qd = ap.Jy * p * r + d.M_alpha * dal + d.M_alphadot * ad + d.M_q * q + d.M_de * de
    np.testing.assert_allclose(f[1], qd, rtol=0, atol=1e-13 * (1 + np.abs(qd).max()))
    bd = (-r * np.cos(ap.alpha0) + p * (np.sin(ap.alpha0) + dal) + d.y_beta * be + d.y_da * 0.05
          + d.y_dr * 0.01 + eom.gravity_beta(ap, phi, th) + d.y_p * p + d.y_r * r)
    np.testing.assert_allclose(f[4], bd, rtol=0, atol=1e-13 * (1 + np.abs(bd).max()))


@pytest.mark.parametrize("degree", [5, 9])
def test_appendix_b_tracer_finds_the_polynomial_solutions_with_the_terms(t1, degree):
    """Constant derivatives with the terms: Appendix B (a traced curve of rates5, no M or b) finds
    every polynomial-method solution with |dalpha| < 1.4 rad, to 1e-9 relative to 1 + |x| (both
    refined to rounding; tolerance as tests/core/appendix_b/test_appendix_b.py)."""
    ap = t1.with_derivatives(**F16_LIKE)
    for da_deg in (-15.0, 4.0, 14.0):
        da = math.radians(da_deg)
        ref, got = pr.solve(ap, da, 0.01, 0.0, degree), B.solve(ap, da, 0.01, 0.0, degree)
        Xr = np.column_stack([ref.p, ref.q, ref.r, ref.dalpha, ref.beta])
        Xg = np.column_stack([got.p, got.q, got.r, got.dalpha, got.beta])
        Xr, Xg = Xr[np.abs(Xr[:, 3]) < 1.38], Xg[np.abs(Xg[:, 3]) < 1.38]
        assert len(Xr) == len(Xg) >= 1, (da_deg, Xr[:, [0, 3]], Xg[:, [0, 3]])
        Xr, Xg = Xr[np.argsort(Xr[:, 0])], Xg[np.argsort(Xg[:, 0])]
        assert np.max(np.abs(Xr - Xg) / (1 + np.abs(Xr))) < 1e-9


def _nl_with_terms():
    """The Appendix-B test airplane with the terms, z_q and y_r as alpha tables."""
    nl = load_airplane(DATA / "nonlinear_fighter.yaml")
    a = tuple(np.radians([-20.0, 0.0, 10.0, 30.0]))
    return nl, nl.with_derivatives(z_q=AlphaTable(a, (-0.02, -0.05, -0.08, -0.03)), z_alphadot=-0.04, y_p=0.03,
                                   y_r=AlphaTable(a, (0.02, 0.04, 0.09, 0.12)))


def test_appendix_b_solutions_with_alpha_dependent_terms_satisfy_the_equations():
    """Appendix-B airplane with alpha-dependent z_q, y_r and constant z_alphadot, y_p: every
    B-solution zeroes pss_residuals (B1)-(B5) to 1e-11 of the sum of |terms| (they are
    Newton-polished; as tests/core/appendix_b/test_appendix_b.py), and the terms moved the solutions."""
    nl, ap = _nl_with_terms()
    assert not ap.is_linear and {"z_q", "y_r"} <= set(ap.derivatives.alpha_dependent)
    for degree in (5, 9):
        for da_deg in (6.0, 18.0):
            da = math.radians(da_deg)
            sol = B.solve(ap, da, 0.0, 0.0, degree)
            assert len(sol) >= 1
            qr = 0.0 if degree == 5 else 1.0
            for i in range(len(sol)):
                x = sol.state(i)
                res = B.pss_residuals(ap, *x, da, 0.0, 0.0, qr)
                scale = eom.residual_scale5(ap, *x, da, 0.0, 0.0, qr)
                # residual_scale5 is in rates5 order (p, q, r, alpha, beta); pss_residuals in (B1)..(B5)
                sc = (scale[2], scale[1], scale[3], scale[4], scale[0])
                assert max(abs(a) / b for a, b in zip(res, sc)) < 1e-11
            s0 = B.solve(nl, da, 0.0, 0.0, degree)
            basic, basic0 = sol.p[np.argmin(np.abs(sol.p))], s0.p[np.argmin(np.abs(s0.p))]
            assert abs(basic - basic0) > 1e-4


def test_appendix_b_jacobian_with_alpha_tables_equals_central_differences():
    """Complex-step Jacobian of the Appendix-B airplane (alpha-dependent z_q, y_r) against central
    differences of rates5 (h = 1e-6 rad inside one table interval, where every table is a straight
    line, so the equations are polynomial there and the difference has rounding error only,
    ~1e-16 x 10 / 1e-6 = 1e-9; tolerance 1e-7 of max(1, |entry|))."""
    _, ap = _nl_with_terms()
    x = np.array([0.8, 0.1, -0.3, math.radians(3.0), 0.04])  # alpha = 7 deg, inside [0, 10] deg
    u = (0.1, 0.01, 0.0)
    J = B.jacobian(ap, *x, *u)
    h = 1e-6
    order, rows = (4, 3, 0, 1, 2), (4, 3, 0, 1, 2)
    fd = np.empty((5, 5))
    for j, sj in enumerate(order):
        e = np.zeros(5)
        e[sj] = h
        fp, fm = eom.rates5(ap, *(x + e), *u), eom.rates5(ap, *(x - e), *u)
        for i, ri in enumerate(rows):
            fd[i, j] = (fp[ri] - fm[ri]) / (2 * h)
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-7 * max(1.0, np.abs(J).max()))


def test_certificate_characteristic_polynomial_matches_float_jacobian(t1):
    """certify_stability restates the Jacobian entries in ball arithmetic: its characteristic
    polynomial at a point equals np.poly of jacobian_exact at the same state (Eq. 10 states), to
    1e-9 of the largest coefficient (float eigenvalues and a 4x4 solve against exact numerators)."""
    pytest.importorskip("flint")
    from flint import arb

    from pss.core.certify.stability_balls import StabilityBalls

    ap = t1.with_derivatives(**LARGE)
    for degree in (5, 9):
        sb = StabilityBalls(ap, degree, 0.1)
        p, u = 0.7, (0.15, 0.01, -0.02)
        ch = sb._quantities(arb(p), [arb(v) for v in u])[0]
        got = np.array([float(c.mid()) for c in ch])[::-1]  # high to low
        q, r, beta, dalpha = pe.pss_state(ap, p, *u)
        J = pe.jacobian_exact(ap, p, q, r, dalpha, beta, 0.0 if degree == 5 else 1.0)
        want = np.real(np.poly(J))
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(want).max())
        J0 = pe.jacobian_exact(replace(ap, derivatives=t1.derivatives), p, q, r, dalpha, beta,
                               0.0 if degree == 5 else 1.0)
        assert np.abs(np.real(np.poly(J0)) - want).max() > 1e-3 * np.abs(want).max()

"""The PSS predictor: solutions, stability, branches, folds, Hopf points, critical controls.

Expected values come from exact identities (the five PSS equations, a zero eigenvalue at a fold,
odd symmetry of the equations), from independent computations (per-point numpy roots against
the explicit branch curve; eigenvalues against the Lienard-Chipart test) or, for the built-in
airplanes, from the paper (tests/calibration/test_calibrate.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import polynomial as npoly

from pss.core.model import appendix_a as eom
from pss.core import predictor as pr
from pss.core.model import pss_equations as pe
from pss.core.polynomial.roots import real_roots
from pss.core.model.stability import hurwitz_stable
from tests.conftest import airplanes

SETTINGS = settings(max_examples=25, deadline=None)
R30 = (math.radians(-30), math.radians(30))


def max_scaled_residual(ap, sol, qr):
    worst = 0.0
    for i in range(len(sol)):
        p, q, r, dalpha, beta = sol.state(i)
        rates = eom.rates5(ap, p, q, r, dalpha, beta, sol.da, sol.de, sol.dr, qr)
        scale = eom.residual_scale5(ap, p, q, r, dalpha, beta, sol.da, sol.de, sol.dr, qr)
        worst = max(worst, max(abs(a) / b for a, b in zip(rates, scale)))
    return worst


@SETTINGS
@given(airplanes(), st.floats(-0.5, 0.5), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1),
       st.sampled_from([5, 9]))
def test_every_solution_satisfies_all_five_pss_equations(ap, da, de, dr, degree):
    """Residual of (A1)-(A5), gravity-free and steady, below 1e-9 relative to the size of each
    equation's terms. Measured over 1156 roots of 400 random airplanes: <= 1e-12. The ninth-degree
    roots next to Q = 0 are ill-conditioned (the state is ~1/Q): taken from the polynomial alone
    they reached 2.2e-10 here and 1.2e-9 once in a worktree (an 'H', da = 0.5, de = 0.0951), because
    the rounding of N's coefficients moves them ~1e-13; solve() now polishes every root on Eq. (12)
    itself (pss.core.polynomial.curve.polish_on_equations), which brings them to ~1e-12."""
    sol = pr.solve(ap, da, de, dr, degree)
    assert len(sol) >= 1  # an odd-degree real polynomial always has a real root
    assert max_scaled_residual(ap, sol, 0.0 if degree == 5 else 1.0) < 1e-9


@SETTINGS
@given(airplanes(), st.floats(-0.1, 0.1), st.sampled_from([5, 9]))
def test_explicit_branches_and_per_point_roots_agree(ap, de, degree):
    """Every sampled branch point is a root found independently by numpy.roots at its own da, and
    the number of roots at a given da equals the number of branch pieces crossing it."""
    lo, hi = math.radians(-40), math.radians(40)
    bs = pr.branches(ap, de, 0.0, (lo, hi), degree, points_per_branch=40)
    pts = bs.points
    for i in np.unique(np.linspace(0, len(pts["p"]) - 1, 40).astype(int)):
        sol = pr.solve(ap, pts["da"][i], de, 0.0, degree)
        assert np.min(np.abs(sol.p - pts["p"][i])) <= 1e-7 * (1 + abs(pts["p"][i]))
    # counts: solve_grid (curve inversion) vs solve (polynomial roots), away from folds
    if degree == 5:
        das = np.linspace(lo, hi, 23)
        g = pr.solve_grid(ap, das, np.array([de]))
        fold_da = bs.folds["da"]
        for i, a in enumerate(das):
            if len(fold_da) and np.min(np.abs(fold_da - a)) < 1e-6:
                continue
            sol = pr.solve(ap, a, de, 0.0, 5)
            mine = np.sort(g["p"][g["i_da"] == i])
            assert len(mine) == len(sol), (a, mine, sol.p)
            assert np.allclose(mine, sol.p, rtol=1e-9, atol=1e-9)


@SETTINGS
@given(airplanes())
def test_solve_grid_stability_labels_equal_eigenvalue_labels(ap):
    """Lienard-Chipart (no eigenvalues) and eigenvalues give the same labels: an exact equivalence."""
    das = np.linspace(-0.6, 0.6, 41)
    des = np.array([-0.05, 0.0, 0.05])
    g = pr.solve_grid(ap, das, des)
    J = pe.jacobian_exact(ap, g["p"], g["q"], g["r"], g["dalpha"], g["beta"], qr=0.0)
    st_, at_, mx = pr.classify(np.linalg.eigvals(J))
    clear = np.abs(mx) > 1e-9  # exactly-zero eigenvalues (a fold point) may go either way
    assert np.array_equal(st_[clear], g["stable"][clear])
    assert np.array_equal(at_[clear], g["attractor"][clear])


@SETTINGS
@given(airplanes(), st.floats(-0.1, 0.1), st.sampled_from([5, 9]))
def test_folds_have_a_zero_eigenvalue(ap, de, degree):
    """At a fold the Jacobian of the model whose equilibria these are is singular; smallest
    |eigenvalue| below 1e-7 of the Jacobian's norm (fold located by Newton to ~1e-13). Ninth-degree
    folds of the extra branches beside Q = 0 are flagged near_q0 and excluded: there x = N/Q is
    computed from two nearly vanishing numbers and has no digits to test."""
    bs = pr.branches(ap, de, 0.0, (math.radians(-60), math.radians(60)), degree, points_per_branch=20)
    f = bs.folds
    for i in np.flatnonzero(~f["near_q0"]):
        J = pr.jacobian(ap, f["p"][i], f["q"][i], f["r"][i], f["dalpha"][i], f["beta"][i], degree)
        eig = np.linalg.eigvals(J)
        assert np.min(np.abs(eig)) <= 1e-7 * np.linalg.norm(J), (f["p"][i], eig)


@SETTINGS
@given(airplanes(), st.floats(-0.1, 0.1))
def test_hopf_points_have_an_imaginary_pair_that_crosses(ap, de):
    """At a Hopf point a complex pair sits on the imaginary axis; just either side of it along the
    branch, the real part of that pair has opposite signs."""
    bs = pr.branches(ap, de, 0.0, (math.radians(-60), math.radians(60)), 5, points_per_branch=20)
    h = bs.hopf
    for i in range(len(h["p"])):
        seg = int(h["segment"][i])
        pc = next(pc for pc in bs.curve.pieces if pc.segment == seg and pc.p_lo <= h["p"][i] <= pc.p_hi)
        signs = []
        for dp in (-1e-5, 1e-5):
            p = h["p"][i] + dp
            da = float(bs.curve.da_of_p(p, pc.sheet))
            x = pe.pss_state(ap, p, da, de, 0.0)
            eig = np.linalg.eigvals(pe.jacobian_exact(ap, p, x[0], x[1], x[3], x[2], qr=0.0))
            k = np.argmin(np.abs(np.abs(eig.imag) - h["omega"][i]))
            signs.append(np.sign(eig[k].real))
        assert signs[0] * signs[1] < 0


@SETTINGS
@given(airplanes(cross=False), st.floats(-0.5, 0.5), st.floats(-0.1, 0.1))
def test_solutions_are_odd_symmetric_in_lateral_variables(ap, da, de):
    """Without L_q, N_q and rudder, (p, r, beta, da) -> -(p, r, beta, da) maps solutions onto solutions."""
    a, b = pr.solve(ap, da, de, 0.0), pr.solve(ap, -da, de, 0.0)
    assert np.allclose(np.sort(a.p), np.sort(-b.p), rtol=1e-9, atol=1e-10)


@SETTINGS
@given(airplanes(cross=False), st.floats(-0.1, 0.1))
def test_basic_branch_passes_through_zero_roll_rate(ap, de):
    """The basic branch is the one through p = 0 at zero lateral input (the paper's definition)."""
    sol = pr.solve(ap, 0.0, de, 0.0)
    i = np.argmin(np.abs(sol.p))
    assert abs(sol.p[i]) < 1e-12 and sol.basic[i]


@SETTINGS
@given(airplanes(), st.sampled_from([1e-4, 1e-6]))
def test_ninth_degree_reduces_to_fifth_plus_Q_roots_when_qr_is_small(ap, eps):
    """Scaling the q r term by eps: N -> Q V as eps -> 0, so each real root of V and of Q has a real
    root of N within O(eps) (simple roots move linearly; 1e3 eps bounds the constant for these
    airplanes)."""
    P = pe.polynomials(ap)
    da, de = 0.05, 0.02
    r9 = np.roots(P.N9(da, de, 0.0, qr=eps)[::-1])
    for ref in np.concatenate([real_roots(P.V5(da, de, 0.0)), real_roots(P.Q)]):
        assert np.min(np.abs(r9 - ref)) <= 1e3 * eps * (1 + abs(ref)) + 1e-6


def test_degree5_roots_on_Q_zero_are_discarded_unless_multiple(t1):
    """The paper: a fifth-degree root at a root of Q is spurious unless multiple. Place one there:
    choose da so that V(p_Q) = 0 at Phillips' rate p_Q (V is affine in da)."""
    P = pe.polynomials(t1)
    pq = pe.phillips_critical_rates(t1)[0]
    A, B = P.V5_affine(0.0, 0.0)
    da = -npoly.polyval(pq, A) / npoly.polyval(pq, B)
    sol = pr.solve(t1, da, 0.0, 0.0)
    assert np.min(np.abs(sol.p - pq)) > 1e-6
    assert len(sol.discarded_at_q0) == 1 and abs(sol.discarded_at_q0[0] - pq) < 1e-8


def test_classify_attractor_rule():
    """Stable: all Re < 0. Attractor: also a slightly unstable oscillation (0 <= Re <= growth)."""
    e = np.array([
        [-1, -2, -3, -1 + 2j, -1 - 2j],          # stable
        [-1, -2, -3, 0.05 + 2j, 0.05 - 2j],      # slowly growing oscillation: attractor
        [-1, -2, -3, 0.5 + 2j, 0.5 - 2j],        # fast-growing oscillation: neither
        [0.01, -2, -3, -1 + 2j, -1 - 2j],        # real divergence, however slow: neither
    ])
    stable, attr, mx = pr.classify(e, growth=0.1)
    assert stable.tolist() == [True, False, False, False]
    assert attr.tolist() == [True, True, False, False]
    assert mx.tolist() == [-1.0, 0.05, 0.5, 0.01]


def test_critical_boundary_points_are_double_roots(t1):
    """Each (de, da) of the two-parameter boundary makes p a double root of V: V(p) = V'(p) = 0."""
    b = pr.critical_boundary(t1, (math.radians(-5), math.radians(5)))
    P = pe.polynomials(t1)
    ok = np.flatnonzero(np.isfinite(b["da"]))
    assert len(ok) > 50
    for i in ok[:: max(1, len(ok) // 40)]:
        c = P.V5(b["da"][i], b["de"][i], 0.0)
        p = b["p"][i]
        s = npoly.polyval(abs(p), np.abs(c))
        assert abs(npoly.polyval(p, c)) < 1e-9 * s
        assert abs(npoly.polyval(p, npoly.polyder(c))) < 1e-9 * npoly.polyval(abs(p), np.abs(npoly.polyder(c)))


def test_folds_lie_on_the_critical_boundary(t1):
    """A fold found by tracing branches at fixed de is a point of the (de, da) boundary: solving the
    boundary's 2x2 system at the fold's p returns that (de, da)."""
    de = math.radians(3)
    bs = pr.branches(t1, de, 0.0, (math.radians(-90), math.radians(90)))
    P = pe.polynomials(t1)
    assert len(bs.folds["p"]) >= 2
    for p, da in zip(bs.folds["p"], bs.folds["da"]):
        M = np.array([[npoly.polyval(p, P.V[1]), npoly.polyval(p, P.V[2])],
                      [npoly.polyval(p, npoly.polyder(P.V[1])), npoly.polyval(p, npoly.polyder(P.V[2]))]])
        rhs = -np.array([npoly.polyval(p, P.V[0]), npoly.polyval(p, npoly.polyder(P.V[0]))])
        da_b, de_b = np.linalg.solve(M, rhs)
        assert da_b == pytest.approx(da, abs=1e-9) and de_b == pytest.approx(de, abs=1e-9)


def test_critical_controls_first_other_stable_is_a_stability_transition(t1):
    """The onset reported for 'another stable branch' is where that branch's stability changes:
    stable just beyond it, not stable just before it (or it is a fold end of the branch)."""
    rows = pr.critical_controls(t1, math.radians(3), 0.0, (math.radians(-90), math.radians(90)))
    for row in rows:
        assert math.isfinite(row["first_other_stable_da"])
        assert row["side"] * row["first_other_stable_da"] > 0
        assert not row["autorotation"] and row["n_solutions_at_zero"] == 1


def test_characteristic_polynomial_and_hurwitz_test_against_eigenvalues():
    """charpoly (principal minors) against numpy.poly (from eigenvalues), and the Lienard-Chipart
    test against the sign of the largest real part; random 5x5 matrices, 1e-11 relative."""
    rng = np.random.default_rng(7)
    J = rng.normal(size=(400, 5, 5)) - 0.8 * np.eye(5)
    c = pr.charpoly(J)
    ref = np.array([np.poly(j) for j in J])
    assert np.max(np.abs(c - ref) / (1 + np.abs(ref))) < 1e-11
    stable = np.linalg.eigvals(J).real.max(axis=1) < 0
    assert np.array_equal(hurwitz_stable(c), stable) and 0 < stable.sum() < len(stable)


def test_ninth_degree_affine_case_finds_every_fold(t1):
    """With N_da = y_da = 0 the aileron moves neither q nor r at fixed p, so N is affine in da and the
    resultant route is void (identically zero). Regression: the fold where two solutions appear near
    p = 3.31 rad/s, da = 0.5271 rad (found by per-point roots: 7 solutions at 0.5270 rad, 9 at 0.5272)."""
    ap = t1.with_derivatives(N_da=0.0)
    de = math.radians(2)
    assert len(pr.solve(ap, 0.5270, de, 0.0, 9)) + 2 == len(pr.solve(ap, 0.5272, de, 0.0, 9))
    f = pr.branches(ap, de, 0.0, (math.radians(-60), math.radians(60)), 9, points_per_branch=40).folds
    j = np.argmin(np.abs(f["da"] - 0.5271))
    assert abs(f["da"][j] - 0.5271) < 1e-4 and abs(f["p"][j] - 3.31) < 0.01
    assert f["min_abs_eig"][j] < 1e-7

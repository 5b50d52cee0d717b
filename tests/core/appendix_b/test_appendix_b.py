"""Appendix B predictor (pss.core.appendix_b.predictor): aerodynamics nonlinear in alpha, with the q r term.

Validation sources:
- the constant-derivative case must reduce to the polynomial method (pss.core.predictor, Eqs. 15/16),
  an independent algorithm (companion-matrix roots of exact polynomials vs. a traced implicit curve);
- exact identities: solutions satisfy all five equations (B1)-(B5); a fold has a zero eigenvalue;
  (B6) equals the paper's closed form C = p^3 - p (n_beta - m_q n_r) (times Jy Jz, un-hatted units);
  the complex-step Jacobian equals the core's analytic Jacobian (constant derivatives) and central
  differences (alpha-dependent derivatives).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import pss
from pss.airplane_file import load_airplane
from pss.core.model import appendix_a as eom
from pss.core.appendix_b import predictor as B
from pss.core import predictor as pr
from pss.core.model.pss_equations import jacobian_exact

DATA = Path(__file__).resolve().parents[2] / "data"
NL = DATA / "nonlinear_fighter.yaml"
TABLE = DATA / "table_fighter.yaml"


@pytest.fixture(scope="module")
def nl():
    return load_airplane(NL)


def _states(sol):
    return np.column_stack([sol.p, sol.q, sol.r, sol.dalpha, sol.beta])


def _in_box(X, margin=0.02, box=(np.inf, -1.4, 1.4)):
    """Inside |dalpha| < 1.4 rad: well within the searched physical alpha range (+-90 deg) for
    every alpha0 here; |p| is not limited (the derived region bounds every root)."""
    PMAX, ALO, AHI = box
    return (np.abs(X[:, 0]) < PMAX - margin) & (X[:, 3] > ALO + margin) & (X[:, 3] < AHI - margin)


def _airplane(name):
    if name == "T1, N_da = 0":  # aileron only in the rolling equation: the paper's 3x3 route
        ap = load_airplane(DATA / "fighter_test.yaml").with_derivatives(N_da=0.0)
        assert not B.aileron_in_b1_b4(ap)
        return ap
    return load_airplane(name)


@pytest.mark.parametrize("name", ["A", str(DATA / "fighter_test.yaml"), "T1, N_da = 0", "C"])
@pytest.mark.parametrize("degree", [5, 9])
@pytest.mark.parametrize("de_deg, dr_deg", [(0.0, 0.0), (2.0, 0.0), (1.7, 1.1)])
def test_constant_derivatives_reduce_to_polynomial_method_solutions(name, degree, de_deg, dr_deg):
    """Every polynomial-method solution inside the box is found, and no other, to 1e-9.

    Expected values: pss.core.predictor.solve (roots of Eq. 16 / Eq. 15 and Eq. 9), an independent
    method. Both are refined to rounding, so 1e-9 (relative to 1 + |x|) leaves ample margin
    (observed ~1e-13); the degree-9 case includes the q r term on both sides.
    """
    ap = _airplane(name)
    assert ap.is_linear
    de, dr = math.radians(de_deg), math.radians(dr_deg)
    for da_deg in (-20.0, -3.0, 1.0, 5.0, 12.0, 25.0):
        da = math.radians(da_deg)
        ref, got = pr.solve(ap, da, de, dr, degree), B.solve(ap, da, de, dr, degree)
        Xr, Xg = _states(ref), _states(got)
        Xr, Xg = Xr[_in_box(Xr)], Xg[_in_box(Xg)]
        assert len(Xg) == len(Xr), (da_deg, Xr[:, [0, 3]], Xg[:, [0, 3]])
        if len(Xr):
            assert np.max(np.abs(Xr - Xg) / (1 + np.abs(Xr))) < 1e-9
            keep = _in_box(_states(ref))
            # stability from the same exact Jacobian: the labels agree
            assert np.array_equal(ref.stable[keep], got.stable[_in_box(_states(got))])


@pytest.mark.parametrize("name", ["A", str(DATA / "fighter_test.yaml"), "T1, N_da = 0", "B", "C"])
@pytest.mark.parametrize("degree", [5, 9])
def test_constant_derivatives_reduce_to_polynomial_method_folds(name, degree):
    """Folds (extrema of da along the curve) equal the polynomial method's to 1e-9.

    Expected values: pss.core.predictor.branches folds (Newton on N = dN/dp = 0 of the exact
    polynomial). Only its folds with ``near_q0`` False are compared: those flagged near a root
    of Q are artefacts of the ill-conditioned extra branches (their smallest |eigenvalue| is ~1,
    not 0, so they are not folds of the equations).
    """
    ap = _airplane(name)
    de = math.radians(2.0)
    bs = pr.branches(ap, de, 0.0, (-0.6, 0.6), degree)
    f = bs.folds
    ref = np.column_stack([f["p"], f["dalpha"], f["da"]])[~f["near_q0"]]
    ref = ref[_in_box(np.column_stack([ref[:, 0], ref[:, 0], ref[:, 0], ref[:, 1], ref[:, 0]]))]
    curve = B.trace(ap, de, 0.0, degree)
    got = np.array([[g["p"], g["dalpha"], g["da"]] for g in curve.folds if abs(g["da"]) <= 0.6]).reshape(-1, 3)
    matched = np.zeros(len(got), bool)
    for f_ref in ref:  # every fold of the polynomial method, to 1e-9
        d = np.max(np.abs(got - f_ref), axis=1) if len(got) else np.array([np.inf])
        assert d.min() < 1e-9, f_ref
        matched[np.argmin(d)] = True
    # A fold found here but not by the polynomial method (it happens: T1 with N_da = 0, degree 9,
    # da = 0.527 rad) must be a true fold by the polynomial method's own per-point roots: two of its
    # solutions near the fold's p exist on one side of the fold's da and none on the other.
    for p_f, a_f, da_f in got[~matched]:
        near = []
        for side in (-1e-4, 1e-4):
            s = pr.solve(ap, da_f + side, de, 0.0, degree)
            near.append(int(np.sum(np.abs(s.p - p_f) < 0.05)))
        assert sorted(near) == [0, 2], (p_f, da_f, near)


def test_solutions_satisfy_all_five_equations(nl):
    """Exact identity: each reported solution zeroes (B1)-(B5) (q r included) to rounding.

    Tolerance 1e-11 of the sum of |terms| of each equation: the solutions are Newton-polished.
    """
    n = 0
    for de_deg in (0.0, 2.0):
        for da_deg in (0.0, 3.0, 6.05, 10.0, 27.0):
            sol = B.solve(nl, math.radians(da_deg), math.radians(de_deg), 0.0, 9)
            for x in _states(sol):
                assert B.scaled_residual(nl, x, math.radians(da_deg), math.radians(de_deg), 0.0) < 1e-11
                n += 1
    assert n >= 10


def test_paper_route_b9_b10_vanish_at_solutions(nl):
    """The paper's route: solutions are crossings of (B9) = 0 and (B10) = 0 (q r dropped).

    The degree-5 solutions of the curve method, substituted into the paper's numerators (B9),
    (B10), must give zero relative to the size of those functions nearby (1e-8: the paper's
    functions are evaluated from a 3x3 solve, rounding ~1e-14 relative).
    """
    for da_deg in (2.0, 10.0, 27.0):
        da = math.radians(da_deg)
        sol = B.solve(nl, da, 0.0, 0.0, 5)
        assert len(sol)
        for p, a in zip(sol.p, sol.dalpha):
            for fn in (B.B9, B.B10):
                near = abs(fn(nl, p + 1e-3, a, da, 0.0, 0.0)) + abs(fn(nl, p, a + 1e-3, da, 0.0, 0.0))
                assert abs(fn(nl, p, a, da, 0.0, 0.0)) < 1e-8 * near


def test_b6_is_the_papers_cubic(nl):
    """(B6): det of (B1)-(B3) in (q, r, beta) = Jy Jz [p^3 - p (n_beta - m_q n_r)] at each alpha.

    Exact identity (hand expansion of the 3x3 determinant; the M_alphadot row operation leaves the
    determinant unchanged); hatted derivatives at alpha from the airplane's functions.
    """
    p = np.linspace(-3, 3, 7)[:, None]
    dalpha = np.linspace(-0.5, 0.5, 5)[None, :]
    d = nl.derivatives_at(dalpha)
    nb, nr, mq = d.N_beta / nl.Jz, d.N_r / nl.Jz, d.M_q / nl.Jy
    expect = nl.Jy * nl.Jz * (p ** 3 - p * (nb - mq * nr))
    got = B.B6(nl, p, dalpha)
    assert np.allclose(got, expect, rtol=1e-12, atol=1e-12 * np.max(np.abs(expect)))


def test_folds_have_a_zero_eigenvalue(nl):
    """At every fold of the nonlinear airplane the exact Jacobian has an eigenvalue 0.

    Tolerance 1e-8 of the largest |eigenvalue|: the fold is Newton-refined on det J = 0.
    """
    for de_deg in (0.0, 2.0):
        bs = B.branches(nl, math.radians(de_deg), 0.0, (-0.6, 0.6), 9)
        assert len(bs.folds["p"]) >= 2
        for i in range(len(bs.folds["p"])):
            assert bs.folds["refined"][i]
            J = B.jacobian(nl, bs.folds["p"][i], bs.folds["q"][i], bs.folds["r"][i], bs.folds["dalpha"][i],
                           bs.folds["beta"][i], bs.folds["da"][i], math.radians(de_deg), 0.0)
            ev = np.abs(np.linalg.eigvals(J))
            assert ev.min() < 1e-8 * ev.max()


def test_complex_step_jacobian_equals_the_cores_exact_jacobian():
    """Constant derivatives: B.jacobian equals pss_equations.jacobian_exact (analytic) to rounding."""
    ap = load_airplane("A")
    rng = np.random.default_rng(1)
    x = rng.normal(size=(5, 20)) * np.array([[2.0], [0.5], [0.5], [0.3], [0.3]])
    for qr in (0.0, 1.0):
        J1 = jacobian_exact(ap, x[0], x[1], x[2], x[3], x[4], qr=qr)
        J2 = B.jacobian(ap, x[0], x[1], x[2], x[3], x[4], 0.1, 0.02, 0.0, qr)
        assert np.max(np.abs(J1 - J2)) < 1e-12 * np.max(np.abs(J1))


def test_complex_step_jacobian_includes_alpha_derivative_terms(nl):
    """Alpha-dependent derivatives: the Jacobian equals central differences of rates5.

    Central differences with step 1e-6 are accurate to ~1e-9 here (smooth polynomials; the table
    is linear inside an interval, and the points avoid its breakpoints). The alpha column must
    differ from the frozen-coefficient (trim-value) Jacobian, i.e. the dL_beta/dalpha beta terms count.
    """
    x = np.array([1.5, 0.3, -0.1, -0.12, 0.2])  # p, q, r, dalpha, beta
    da, de, dr = 0.15, 0.01, 0.0
    J = B.jacobian(nl, *x, da, de, dr)
    order = [4, 3, 0, 1, 2]  # Eq. (17) state order (beta, alpha, p, q, r) in x
    h = 1e-6
    for j, k in enumerate(order):
        xp, xm = x.copy(), x.copy()
        xp[k] += h
        xm[k] -= h
        fp = np.array(eom.rates5(nl, *xp, da, de, dr))
        fm = np.array(eom.rates5(nl, *xm, da, de, dr))
        col = ((fp - fm) / (2 * h))[[4, 3, 0, 1, 2]]
        assert np.allclose(J[:, j], col, rtol=1e-7, atol=1e-7)
    frozen = jacobian_exact(nl.with_derivatives(**{k: getattr(nl.derivatives_at(x[3]), k)
                                                    for k in nl.derivatives.alpha_dependent}),
                            x[0], x[1], x[2], x[3], x[4])
    assert abs(J[2, 1] - frozen[2, 1]) > 1e-3  # p-dot row, alpha column: L_beta'(alpha) beta + L_da' da


def test_trim_is_an_equilibrium_of_the_nonlinear_airplane(nl):
    """Appendix B mapping (secant derivatives about trim): zero inputs leave alpha0 an equilibrium."""
    f = eom.rates5(nl, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert all(v == 0.0 for v in f)
    sol = B.solve(nl, 0.0, 0.0, 0.0, 9)
    assert np.any(sol.basic & (np.abs(sol.p) < 1e-12) & (np.abs(sol.dalpha) < 1e-12))


def test_public_api_dispatches_on_is_linear(nl):
    """pss.solve / pss.branches / pss.folds accept the nonlinear airplane with the same columns."""
    lin = load_airplane("A")
    a, b = pss.solve(lin, 3.0), pss.solve(nl, 3.0, degree=9)
    assert list(a.columns) == list(b.columns)
    ba, bb = pss.branches(lin, da_deg=(0, 30), degree=9), pss.branches(nl, da_deg=(0, 30), degree=9)
    assert list(ba.columns) == list(bb.columns)
    assert (bb["branch"] == "I").any() and bb.loc[bb["branch"] == "I", "basic"].all()
    fa, fb = pss.folds(lin, da_deg=(0, 30), degree=9), pss.folds(nl, da_deg=(0, 30), degree=9)
    assert list(fa.columns) == list(fb.columns)
    assert len(fb) >= 1 and (fb["min_abs_eig"] < 1e-8).all()
    # the basic state of the API row agrees with the core solution (units at the edge only)
    core = B.solve(nl, math.radians(3.0), 0.0, 0.0, 9)
    assert np.allclose(np.sort(b["p"].to_numpy()), np.sort(core.p), rtol=0, atol=1e-14)
    ca, cb = pss.critical_controls(lin, degree=9), pss.critical_controls(nl, degree=9)
    assert list(ca.columns) == list(cb.columns)
    assert list(pss.hopf(lin, degree=9).columns) == list(pss.hopf(nl, degree=9).columns)
    with pytest.raises(NotImplementedError, match="alpha-dependent"):
        pss.critical_boundary(nl)


def test_nonlinear_diagram_differs_from_its_trim_linearisation(nl):
    """The alpha dependence matters: at da = 10 deg the trim-linearised airplane's solutions differ.

    Expected: any difference larger than the solver accuracy (1e-6 in p); this guards against the
    nonlinear path silently using trim values.
    """
    da = math.radians(10.0)
    s_nl = B.solve(nl, da, 0.0, 0.0, 9)
    s_lin = pr.solve(nl.linearised(), da, 0.0, 0.0, 9)
    p_lin = s_lin.p[_in_box(_states(s_lin))]
    assert len(s_nl.p) != len(p_lin) or np.max(np.abs(np.sort(s_nl.p) - np.sort(p_lin))) > 1e-6


@pytest.mark.parametrize("name", [str(DATA / "fighter_test.yaml"), "B"])
@pytest.mark.parametrize("degree", [5, 9])
def test_constant_derivatives_reduce_to_polynomial_method_hopf_points(name, degree):
    """Hopf points (Delta_4 = 0 on a branch, a complex pair on the imaginary axis) equal the core's.

    Expected: pss.core.predictor.branches hopf (brentq on Delta_4 along the explicit curve), an
    independent location. Tolerance 1e-7: Delta_4 is a sum of products of Jacobian-polynomial
    coefficients, rounding ~1e-9 relative on both sides (observed up to 6e-9 in p).
    """
    ap = load_airplane(name)
    de = math.radians(2.0)
    h1 = pr.branches(ap, de, 0.0, (-0.6, 0.6), degree).hopf
    h2 = B.branches(ap, de, 0.0, (-0.6, 0.6), degree).hopf
    ref = np.column_stack([h1["p"], h1["dalpha"], h1["da"], h1["omega"]])
    ref = ref[_in_box(np.column_stack([ref[:, 0], ref[:, 0], ref[:, 0], ref[:, 1], ref[:, 0]]))]
    got = np.column_stack([h2["p"], h2["dalpha"], h2["da"], h2["omega"]])
    got = got[_in_box(np.column_stack([got[:, 0], got[:, 0], got[:, 0], got[:, 1], got[:, 0]]))]
    assert len(ref) == len(got) >= 2
    ref, got = ref[np.argsort(ref[:, 0])], got[np.argsort(got[:, 0])]
    assert np.max(np.abs(ref - got) / (1 + np.abs(ref))) < 1e-7


@pytest.mark.parametrize("name", ["A", str(DATA / "fighter_test.yaml"), "C"])
@pytest.mark.parametrize("degree", [5, 9])
def test_solutions_just_inside_a_fold_are_found(name, degree):
    """Within 1e-7 rad of a fold (on the side where its two solutions exist) both are found.

    The traced curve's vertices are a grid apart; the fold itself replaces its extremal vertex,
    so every da up to the fold's is bracketed. Expected values: pss.core.predictor.solve (independent
    polynomial roots), to 1e-6 relative (two roots 1e-7 rad of aileron from a fold are ~1e-3.5 apart
    in p and conditioned like sqrt(eps), so 1e-6 is the honest precision of the comparison).
    """
    ap = load_airplane(name)
    de = math.radians(2.0)
    curve = B.trace(ap, de, 0.0, degree)
    n = 0
    for f in curve.folds:
        if abs(f["da"]) > 0.6:
            continue
        for side in (-1e-7, 1e-7):
            da = f["da"] + side
            ref, got = pr.solve(ap, da, de, 0.0, degree), B.solve(ap, da, de, 0.0, degree)
            Xr, Xg = _states(ref), _states(got)
            Xr, Xg = Xr[_in_box(Xr)], Xg[_in_box(Xg)]
            assert len(Xr) == len(Xg), (f, side)
            if len(Xr):
                assert np.max(np.abs(Xr - Xg) / (1 + np.abs(Xr))) < 1e-6
            n += 1
    assert n >= 4


@pytest.mark.parametrize("name", ["A", str(DATA / "fighter_test.yaml"), "B", "C", str(NL)])
@pytest.mark.parametrize("degree", [5, 9])
def test_critical_controls_onsets_are_consistent_with_per_point_solutions(name, degree):
    """critical_controls for fixed (de, dr): the basic fold is the core's (constant derivatives,
    to 1e-9), and the first other stable (attractor) onset is a true transition: just beyond it
    (1e-6 rad) another branch has an attractor solution, just before it none (unless it is 0).

    The check uses per-point solutions: pss.core.predictor.solve (independent) for constant
    derivatives, appendix_b.solve for the nonlinear airplane.
    """
    ap = load_airplane(name)
    de = math.radians(2.0)
    rows = B.critical_controls(ap, de, 0.0, (-0.6, 0.6), degree)
    point = pr.solve if ap.is_linear else B.solve
    if ap.is_linear:
        ref = pr.critical_controls(ap, de, 0.0, (-0.6, 0.6), degree)
        for a, b in zip(ref, rows):
            assert (np.isnan(a["basic_fold_da"]) and np.isnan(b["basic_fold_da"])) or \
                abs(a["basic_fold_da"] - b["basic_fold_da"]) < 1e-9
    for r in rows:
        onset, side = r["first_other_stable_da"], r["side"]
        if np.isnan(onset):
            continue

        def other_attractor(da):
            s = point(ap, da, de, 0.0, degree)
            keep = _in_box(_states(s))
            return bool(np.any(s.attractor[keep] & ~s.basic[keep]))

        assert other_attractor(onset + side * 1e-6)
        if onset != 0.0:
            assert not other_attractor(onset - side * 1e-6)


def test_closed_branch_loop_is_cut_into_monotone_segments_at_its_folds():
    """An isola (closed curve in the (p, alpha) plane, as contourpy returns it: last point = first)
    is cut at its two da extrema into two segments on which da is monotone, the second wrapping
    round the closing point; each fold joins the two. Synthetic curve da = cos(theta) (exact
    extrema at theta = 0 and pi), since none of the test airplanes has an isola in its box."""
    n = 41
    th = np.linspace(0.0, 2 * np.pi, n)
    line = dict(p=2.0 + 0.5 * np.cos(th), dalpha=0.1 * np.sin(th), q=np.zeros(n), r=np.zeros(n),
                beta=np.zeros(n), da=np.cos(th), closed=True)
    line["da"][-1] = line["da"][0]
    curve = B.Curve(load_airplane("A"), 0.0, 0.0, 9, (6.0, -0.8, 0.8), B.DEFAULT_GRID, lines=[line])
    curve.folds = [dict(p=2.5, dalpha=0.0, da=1.0, line=0, index=0, refined=True),
                   dict(p=1.5, dalpha=0.0, da=-1.0, line=0, index=20, refined=True)]
    B._segment(curve)
    assert len(curve.segments) == 2
    covered = set()
    for s in range(2):
        _, idx = B._seg_indices(curve, s)
        d = np.diff(line["da"][idx])
        assert np.all(d < 0) or np.all(d > 0)  # monotone
        covered |= set(idx.tolist())
    assert covered == set(range(n - 1))
    for f in curve.folds:
        assert {f["seg_a"], f["seg_b"]} == {0, 1}


def test_finer_grid_finds_the_same_solutions(nl):
    """Completeness at the default resolution: a grid twice as fine in each direction finds the same
    solutions (count, and states to 1e-10: both are Newton-polished) for the nonlinear airplane."""
    fine = (2 * B.DEFAULT_GRID[0], 2 * B.DEFAULT_GRID[1] - 1)
    for da_deg in (0.0, 4.0, 6.05, 10.0, 27.0):
        da = math.radians(da_deg)
        a, b = _states(B.solve(nl, da, 0.0, 0.0, 9)), _states(B.solve(nl, da, 0.0, 0.0, 9, grid=fine))
        assert len(a) == len(b) and np.max(np.abs(a - b), initial=0.0) < 1e-10


def _table_reference(alpha_deg_side):
    """Linear airplane equal to tests/data/table_fighter.yaml where its tables are constant:
    alpha <= 2 deg (A with L_da x 4) or alpha >= 20 deg (the tables' end values)."""
    A = load_airplane("A")
    lin = A.with_derivatives(L_da=4 * A.derivatives.L_da)
    return lin if alpha_deg_side == "low" else lin.with_derivatives(L_beta=4.0, N_beta=0.5)


@pytest.mark.parametrize("degree", [5, 9])
def test_solutions_beyond_the_old_box_are_found(degree):
    """Search region derived, not assumed: the table airplane's solutions at |p| ~ 10-15 rad/s
    (beyond the former fixed box |p| <= 6) are found.

    Expected values: the polynomial method (pss.core.predictor.solve, independent) on the linear
    airplane that equals the table airplane where its tables are constant (alpha <= 2 deg, or
    >= 20 deg); each of its solutions lying in that alpha range (0.05 deg margin from the
    breakpoint) must be found to 1e-9 relative (both sides are refined to rounding).
    """
    ap = load_airplane(TABLE)
    pmax, alo, ahi = B.search_region(ap, 0.0, 0.0, degree)
    n_far = 0
    for da_deg in (-30.0, -20.0, 5.0, 20.0, 30.0):
        da = math.radians(da_deg)
        got = _states(B.solve(ap, da, 0.0, 0.0, degree))
        for side, inside in (("low", lambda al: al < 2.0 - 0.05), ("high", lambda al: al > 20.0 + 0.05)):
            ref = _states(pr.solve(_table_reference(side), da, 0.0, 0.0, degree))
            al = np.degrees(ap.alpha0 + ref[:, 3])
            ref = ref[inside(al) & (np.abs(al) < 89.0)]
            assert np.all(np.abs(ref[:, 0]) <= pmax)  # the derived bound holds for them
            for x in ref:
                d = np.max(np.abs(got - x) / (1 + np.abs(x)), axis=1) if len(got) else np.array([np.inf])
                assert d.min() < 1e-9, (da_deg, side, x)
                n_far += abs(x[0]) > 6.0
    assert n_far >= 4  # the test does exercise |p| > 6


def test_table_breakpoints_give_corners_not_folds():
    """Piecewise-linear tables: where the curve turns at a breakpoint (det J jumps, no zero
    eigenvalue) it is a corner, never a fold; every reported fold has a zero eigenvalue of the
    exact Jacobian (|lambda| <= FOLD_EIG_TOL max(1, max|lambda|), the linear predictor's criterion).

    The table airplane turns at its 20 deg breakpoint (da = +-4.46 deg): corners are expected
    there (checked: the smallest |eigenvalue| of the exact Jacobian on either side is > 1e-3).
    """
    ap = load_airplane(TABLE)
    bs = B.branches(ap, 0.0, 0.0, (-0.7, 0.7), 9)
    f = bs.folds
    assert len(f["da"]) >= 2
    red = B.reduce_pa(ap, f["p"], f["dalpha"], 0.0, 0.0, 1.0)
    J = B.jacobian(ap, f["p"], red["q"], red["r"], f["dalpha"], red["beta"], f["da"], 0.0, 0.0)
    lam = np.abs(np.linalg.eigvals(J))
    assert np.all(lam.min(axis=1) <= B.FOLD_EIG_TOL * np.maximum(1.0, lam.max(axis=1)))
    bps = np.radians([2.0, 10.0, 20.0])
    al = ap.alpha0 + f["dalpha"]
    assert np.all(np.min(np.abs(al[:, None] - bps[None, :]), axis=1) > 1e-6)  # no fold on a breakpoint
    corners = [c for c in bs.curve.corners if c["kind"] == "corner"]
    assert len(corners) >= 2
    for c in corners:
        assert np.min(np.abs(ap.alpha0 + c["dalpha"] - bps)) < np.radians(0.5)
        # either side of the corner the exact Jacobian is regular: it is no fold
        # just inside the corner's da the two solutions next to it have a regular exact Jacobian
        s = B.solve(ap, c["da"] - np.sign(c["da"]) * 1e-4, 0.0, 0.0, 9)
        near = np.argsort(np.abs(s.p - c["p"]) + np.abs(s.dalpha - c["dalpha"]))[:2]
        assert np.all(np.min(np.abs(s.eig[near]), axis=1) > 1e-3)


def test_search_region_of_a_linear_airplane_is_the_polynomial_methods_bound():
    """For constant derivatives the frozen airplane is the airplane itself, so the region's p_max is
    exactly the polynomial curve's Fujiwara bound over |da| <= 90 deg (one root bound), and the
    alpha range is the stated physical one (ALPHA_RANGE_DEG) minus alpha0."""
    from pss.core.polynomial.curve import SolutionCurve

    ap = load_airplane("B")
    for degree in (5, 9):
        pmax, alo, ahi = B.search_region(ap, 0.03, 0.01, degree)
        assert pmax == SolutionCurve(ap, 0.03, 0.01, degree).root_bound(B.DA_REGION)
        assert (alo, ahi) == tuple(math.radians(a) - ap.alpha0 for a in B.ALPHA_RANGE_DEG)

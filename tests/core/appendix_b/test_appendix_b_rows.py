"""Appendix B tracing by rows of constant alpha (pss.core.appendix_b.rows) and what it feeds:
folds, Hopf points, solve_grid.

Validation sources (independent of the tracer):
- reduce_pa's H (the 4x4 solve at each point) for the row polynomials;
- scipy fsolve on the five equations (A1)-(A5) from fixed starts, for solutions beyond |p| = 6;
- exact identities: the diagram's odd symmetry for dr = 0 ((p, r, beta, da) -> -(p, r, beta, da));
  a fold has a zero eigenvalue of the exact Jacobian; Orlando's formula for Delta_4;
- appendix_b.solve at each control setting for solve_grid (a separate code path: one crossing
  search per setting against one batched pass), and the five equations themselves.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.appendix_b import rows as R
from pss.core.model.appendix_a import rates5

DATA = Path(__file__).resolve().parents[2] / "data"
NL = DATA / "nonlinear_fighter.yaml"
TABLE = DATA / "table_fighter.yaml"


@pytest.fixture(scope="module")
def nl():
    return load_airplane(NL)


@pytest.fixture(scope="module")
def fast(nl):
    """The nonlinear test airplane with four times its aileron power (a polynomial in alpha): its
    basic branch reaches |p| ~ 10-15 rad/s at da = 20-30 deg, beyond the former box |p| <= 6."""
    return replace(nl, derivatives=replace(nl.derivatives, L_da=nl.derivatives.L_da * 4.0), name="NL1x4")


@pytest.mark.parametrize("name,qr", [(str(NL), 1.0), (str(NL), 0.0), (str(TABLE), 1.0), ("A", 1.0)])
def test_row_polynomial_is_reduce_pa_H_up_to_a_factor_per_row(name, qr):
    """On each row alpha = const the coefficients give H(p) of reduce_pa (an independent 4x4 solve
    per point) times one factor per row: the ratio is the same at every p of the row to 1e-9
    (both are rounding-accurate; the ratio of two ~1e-15-accurate values with |H| well away from
    0 at the sampled p)."""
    ap = load_airplane(name)
    als = np.linspace(-0.6, 0.9, 7)
    coef = R.row_coefficients(ap, als, 0.01, 0.0, qr)
    ps = np.array([-3.3, -1.7, 0.45, 1.3, 2.9, 5.1])
    u = ps / R.P_SCALE
    poly = np.array([np.polynomial.polynomial.polyval(u, c) for c in coef])
    P, A = np.meshgrid(ps, als)
    H = B.reduce_pa(ap, P, A, 0.01, 0.0, qr)["H"]
    ratio = H / poly
    assert np.all(np.abs(ratio / ratio[:, :1] - 1) < 1e-9)


def test_delta4_scan_equals_orlandos_formula():
    """The Hopf scan's Delta_4 (Faddeev-LeVerrier coefficients, Hurwitz determinant) equals Orlando's
    formula from the eigenvalues, Delta_4 = prod_{i<j} (l_i + l_j) for n = 5 (an exact identity;
    1e-9 relative: both are sums/products of ~1e-15-accurate numbers of modest range); NaN where
    J is not finite."""
    J = np.random.default_rng(3).normal(size=(300, 5, 5))
    lam = np.linalg.eigvals(J)
    i, j = np.triu_indices(5, 1)
    a, b = np.prod(lam[:, i] + lam[:, j], axis=1).real, B._delta4(J)
    assert np.all(np.sign(a) == np.sign(b))
    assert np.max(np.abs(a - b) / (np.abs(a) + 1e-12)) < 1e-9
    J[7, 2, 3] = np.nan
    assert np.isnan(B._delta4(J)[7]) and np.all(np.isfinite(np.delete(B._delta4(J), 7)))


def test_solutions_beyond_six_rad_s_of_a_polynomial_airplane_are_found(fast):
    """Every solution that fsolve (an independent solver on the five equations) reaches from fixed
    starts at |p| = 7..14 is among appendix_b.solve's, to 1e-9 relative (both are refined to
    rounding; fsolve's xtol is 1e-13). At least three of them have |p| > 6."""
    far = 0
    for da_deg in (15.0, 20.0, 30.0):
        da = math.radians(da_deg)
        got = np.column_stack([(s := B.solve(fast, da, 0.0, 0.0, 9)).p, s.q, s.r, s.dalpha, s.beta])
        for p0 in (-14.0, -10.0, -7.0, 7.0, 10.0, 14.0):
            for a0 in (-0.1, 0.0):
                x, _, ok, _ = fsolve(lambda x: rates5(fast, *x, da, 0.0, 0.0), [p0, 0.0, 0.0, a0, 0.0],
                                     full_output=True, xtol=1e-13)
                if ok != 1 or B.scaled_residual(fast, x, da, 0.0, 0.0) > 1e-10 or abs(x[3]) > 1.4:
                    continue
                d = np.max(np.abs(got - x) / (1 + np.abs(x)), axis=1)
                assert d.min() < 1e-9, (da_deg, x)
                far += abs(x[0]) > 6.0
    assert far >= 3


def _bif(ap, de, dr=0.0, rng=0.6):
    bs = B.branches(ap, de, dr, (-rng, rng), 9)
    f = np.column_stack([bs.folds["p"], bs.folds["dalpha"], bs.folds["da"]])
    h = np.column_stack([bs.hopf["p"], bs.hopf["dalpha"], bs.hopf["da"]])
    return f[np.lexsort(f.T[::-1])], h[np.lexsort(h.T[::-1])], bs


@pytest.mark.parametrize("name", [str(NL), str(TABLE)])
def test_folds_and_hopf_points_are_invariant_under_one_ulp_of_de(name):
    """Folds (and Hopf points) are refined on the exact system, so one ulp of de moves none of
    them by more than rounding (1e-9: a fold is a double root, conditioned like sqrt(eps) in p at
    worst) and changes their number not at all; each comes once (no two within 1e-6)."""
    ap = load_airplane(name)
    for de in (0.0, math.radians(2.0)):
        f1, h1, _ = _bif(ap, de)
        f2, h2, _ = _bif(ap, np.nextafter(de, 1.0))
        assert len(f1) == len(f2) >= 2 and len(h1) == len(h2)
        assert np.max(np.abs(f1 - f2)) < 1e-9
        if len(h1):
            assert np.max(np.abs(h1 - h2)) < 1e-9
        for x in (f1, h1):
            if len(x) > 1:
                d = np.max(np.abs(x[:, None] - x[None]), axis=2) + np.eye(len(x))
                assert d.min() > 1e-6


@pytest.mark.parametrize("name", [str(NL), str(TABLE)])
def test_folds_and_hopf_points_come_in_plus_minus_pairs(name):
    """dr = 0: (p, r, beta, da) -> -(p, r, beta, da) maps solutions to solutions (exact symmetry of
    (A1)-(A5)), so every fold and Hopf point (p, dalpha, da) has its mirror (-p, dalpha, -da) in the
    output, to 1e-10 (both refined to rounding from mirrored starts); each fold has a zero
    eigenvalue (FOLD_EIG_TOL of the largest, the linear predictor's criterion)."""
    ap = load_airplane(name)
    f, h, bs = _bif(ap, math.radians(2.0))
    for x in (f, h):
        m = x * np.array([-1.0, 1.0, -1.0])
        for row in m:
            assert np.min(np.max(np.abs(x - row), axis=1)) < 1e-10, row
    fo = bs.folds
    J = B.jacobian(ap, fo["p"], fo["q"], fo["r"], fo["dalpha"], fo["beta"], fo["da"], math.radians(2.0), 0.0)
    lam = np.abs(np.linalg.eigvals(J))
    assert np.all(lam.min(axis=1) <= B.FOLD_EIG_TOL * np.maximum(1.0, lam.max(axis=1)))


def test_solve_grid_equals_per_point_solve_and_satisfies_the_five_equations(nl):
    """solve_grid (one batched pass per de) gives, at every (da, de), exactly the solutions of
    appendix_b.solve (to 1e-10: both are Newton-polished on the five equations), with the same
    stability; every solution has a scaled residual of (A1)-(A5) <= 1e-11 (Newton converged: the
    residual is rounding, ~1e-15, relative to the sum of |terms|)."""
    da = np.radians(np.array([-27.0, -6.06, 0.0, 3.0, 6.05, 14.0]))
    de = np.radians(np.array([-1.0, 2.0]))
    g = B.solve_grid(nl, da, de, 0.0, 9)
    assert set(g) == {"i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic"}
    for c in range(len(g["p"])):
        x = np.array([g["p"][c], g["q"][c], g["r"][c], g["dalpha"][c], g["beta"][c]])
        assert B.scaled_residual(nl, x, g["da"][c], g["de"][c], 0.0) <= 1e-11
    for i in range(len(da)):
        for k in range(len(de)):
            s = B.solve(nl, da[i], de[k], 0.0, 9)
            m = (g["i_da"] == i) & (g["i_de"] == k)
            assert m.sum() == len(s) >= 1
            o = np.argsort(g["p"][m])
            assert np.max(np.abs(g["p"][m][o] - s.p)) < 1e-10  # solve returns them sorted by p
            assert np.array_equal(g["stable"][m][o], s.stable)
            assert np.array_equal(g["basic"][m][o], s.basic)
    assert g["basic"].sum() >= len(da) * len(de) - 4  # branch I exists at most settings


def test_a_component_between_initial_rows_is_found(nl):
    """Completeness between rows: with only 7 initial rows over +-90 deg (30 deg apart), the
    bisection driven by the root-matching test recovers the same solutions as the default 361
    rows (states to 1e-10)."""
    coarse = (7, B.DEFAULT_GRID[1])
    for da_deg in (0.0, 6.05, 27.0):
        da = math.radians(da_deg)
        a = B.solve(nl, da, 0.0, 0.0, 9)
        b = B.solve(nl, da, 0.0, 0.0, 9, grid=coarse)
        assert len(a) == len(b) and np.max(np.abs(a.p - b.p), initial=0.0) < 1e-10


@pytest.fixture(scope="module")
def f16(tmp_path_factory):
    """JSBSim's f16 at 20,000 ft, M 1.2, alpha tables -10..40 deg (import without the step checks)."""
    pytest.importorskip("jsbsim")
    from pss.jsbsim_bridge import importer as imp

    return imp.import_jsbsim("f16", 20000, 1.2, step_checks=False,
                             root_dir=tmp_path_factory.mktemp("f16root")).airplane


def test_f16_upper_stable_branch_near_7_rad_s_is_found(f16):
    """The f16's stable upper branch, which the old fixed box |p| <= 6 cut off. Expected
    independently: fsolve on the five equations from (p, alpha) = (7.2 rad/s, 12 deg) at da = 30 deg
    converges to a solution, which appendix_b.solve must list (1e-9 relative: both refined to
    rounding) and whose exact Jacobian has every eigenvalue in the left half-plane."""
    ap = f16
    da = math.radians(30.0)
    x0 = [7.2, 0.0, 0.0, math.radians(12.0) - ap.alpha0, 0.0]
    x, _, ok, _ = fsolve(lambda x: rates5(ap, *x, da, 0.0, 0.0), x0, full_output=True, xtol=1e-13)
    assert ok == 1 and B.scaled_residual(ap, x, da, 0.0, 0.0) < 1e-10 and 6.5 < x[0] < 8.0
    s = B.solve(ap, da, 0.0, 0.0, 9)
    got = np.column_stack([s.p, s.q, s.r, s.dalpha, s.beta])
    k = np.argmin(np.max(np.abs(got - x) / (1 + np.abs(x)), axis=1))
    assert np.max(np.abs(got[k] - x) / (1 + np.abs(x))) < 1e-9
    assert s.stable[k]
    J = B.jacobian(ap, *x, da, 0.0, 0.0)
    assert np.linalg.eigvals(J).real.max() < 0


def test_f16_hopf_points_pair_up_and_survive_one_ulp(f16):
    """The f16 (de = 0, da in +-30 deg) has Hopf points (the test airplanes have none): they come in
    mirror pairs (-p, dalpha, -da) to 1e-10 and move by < 1e-9 under one ulp of de (refined on the
    exact system (H, Delta_4) = 0); each has a complex pair on the imaginary axis (omega > 0)."""
    f1, h1, bs = _bif(f16, 0.0, rng=math.radians(30.0))
    f2, h2, _ = _bif(f16, np.nextafter(0.0, 1.0), rng=math.radians(30.0))
    assert len(h1) == len(h2) >= 2 and len(f1) == len(f2) >= 2
    assert np.max(np.abs(h1 - h2)) < 1e-9 and np.max(np.abs(f1 - f2)) < 1e-9
    for row in h1 * np.array([-1.0, 1.0, -1.0]):
        assert np.min(np.max(np.abs(h1 - row), axis=1)) < 1e-10
    assert np.all(bs.hopf["omega"] > 0)


def _exact_row_coefficients(sy, r, qr):
    """Coefficients (in u = p / P_SCALE) of row r's polynomial from its float systems, in exact
    rational arithmetic (python-flint fmpq): K(p) = G D (qr = 0) or G D^2 (then / p) at 11 integer
    p by exact determinants (Cramer's rule), interpolated exactly."""
    from fractions import Fraction

    import flint

    def Q(x):
        return flint.fmpq(*Fraction(float(x)).as_integer_ratio())

    A0, A1, b0, b1, c = (x[r] for x in sy)
    k = A0.shape[-1]
    xs, ys = list(range(-5, 6)), []
    for x in xs:
        A = [[Q(A0[i, j]) + x * Q(A1[i, j]) for j in range(k)] for i in range(5)]
        b = [Q(b0[i]) + x * Q(b1[i]) for i in range(5)]
        D = flint.fmpq_mat([row[:] for row in A[:k]]).det()
        N = [flint.fmpq_mat([[(-b[i] if j == col else A[i][j]) for j in range(k)] for i in range(k)]).det()
             for col in range(k)]
        GD = sum((A[k][j] * N[j] for j in range(k)), flint.fmpq(0)) + b[k] * D
        ys.append(GD * D + Q(c) * N[0] * N[1] if qr else GD)
    X, poly = flint.fmpq_poly([0, 1]), flint.fmpq_poly([0])
    for i, xi in enumerate(xs):
        L = flint.fmpq_poly([1])
        for j, xj in enumerate(xs):
            if j != i:
                L = L * (X - xj) / (xi - xj)
        poly += ys[i] * L
    co = [float(poly[i] * flint.fmpq(int(R.P_SCALE)) ** i) for i in range(R.N_NODES)]
    if qr:
        assert poly[0] == 0  # D has the factor p
        co = co[1:]
    return np.array(co)


@pytest.mark.parametrize("name,qr,y_da", [(str(NL), 1.0, 0.0), (str(NL), 0.0, 0.0), (str(NL), 1.0, -0.005),
                                          (str(TABLE), 1.0, 0.0)])
def test_row_coefficients_equal_exact_rational_arithmetic(name, qr, y_da):
    """The closed-form row polynomials (Laplace expansion of [A | b] in real arithmetic) against
    the same polynomials from the same float systems in exact rational arithmetic: within 2e-15 of
    the row's largest coefficient (measured: 2.4e-16 at most; the coefficients are sums of a few
    dozen products, each rounded once, and the row's largest bounds the terms of each sum). The
    rows include alpha = alpha0 (dalpha = 0), where D and the right-hand sides vanish together at
    de = 0, and y_da = -0.005 adds the node of issue 22 (a singular-but-consistent 4x4 system)."""
    ap = load_airplane(name)
    ap = replace(ap, derivatives=replace(ap.derivatives, y_da=y_da)) if y_da else ap
    als = np.array([-1.2, math.radians(-0.2806) - ap.alpha0, -0.05, 0.0, 0.1, 0.33, 0.7])
    for de in (0.0, 0.03):
        sy = R._systems(ap, als, de, 0.0, qr, True)
        coef = R.row_coefficients(ap, als, de, 0.0, qr)
        for r in range(len(als)):
            ex = _exact_row_coefficients(sy, r, qr)
            assert np.max(np.abs(coef[r] - ex)) <= 2e-15 * np.max(np.abs(ex)), (de, als[r])


def test_maximal_minors_are_determinants():
    """maximal_minors on polynomial entries (degree 0 and 1, some structurally zero) evaluated at
    sample points equals numpy's LU determinant of the evaluated matrices without one column
    (1e-13 relative to the product of the row norms, Hadamard's bound: both are rounding-accurate
    for these random, well-scaled matrices), and is exactly 0 for a matrix with two equal rows."""
    rng = np.random.default_rng(7)
    for k in (1, 2, 3, 4):
        n = 40
        C0, C1 = rng.normal(size=(k, k + 1, n)), rng.normal(size=(k, k + 1, n))
        C1[:, ::2] = 0.0  # every other column constant in p
        E = [[[C0[i, j], C1[i, j] if C1[i, j].any() else None] for j in range(k + 1)] for i in range(k)]
        m = R.maximal_minors(E)
        for p in (-1.7, 0.3, 2.0):
            M = np.moveaxis(C0 + p * C1, -1, 0)
            for j in range(k + 1):
                got = sum(c * p ** i for i, c in enumerate(m[j]) if c is not None)
                Mj = np.delete(M, j, axis=-1)
                ref = np.linalg.det(Mj)
                bound = np.prod(np.linalg.norm(Mj, axis=-1), axis=-1)
                assert np.all(np.abs(got - ref) <= 1e-13 * bound)
    S = rng.normal(size=(4, 5, 3))
    S[1] = S[0]  # the 2x2 minors of rows 0, 1 are x y - y x = 0 exactly, hence all
    m = R.maximal_minors([[[S[i, j]] for j in range(5)] for i in range(4)])
    assert all(np.all(x[0] == 0.0) for x in m)


@pytest.mark.parametrize("name,qr", [(str(NL), 1.0), (str(NL), 0.0), (str(TABLE), 1.0)])
def test_vertex_states_equal_reduce_pa(name, qr):
    """The vertex states from the rows' systems equal reduce_pa's (an independent evaluation of the
    equations at each point and an LU solve) at points on rows: (q, r, beta, da) to 1e-12 in
    |x| / (1 + |x|) (rounding, amplified by at most 1 / STATE_RCOND = 1e4 in Cramer's rule) and D
    to 1e-13 relative; where the square system is singular or nearly (p = 0: D has the factor p;
    p = 1e-9) the state is reduce_pa's own, bit for bit."""
    # every point where reduce_pa takes its least-squares state is handed to reduce_pa itself,
    # with a margin for the rounding between the two evaluations of the system
    assert R.STATE_RCOND >= 100 * B.SINGULAR_RCOND
    ap = load_airplane(name)
    als = np.array([-0.7, -0.1, 0.0, 0.05, 0.4])
    de = 0.02 if qr else 0.0
    sy = R._bordered(R._systems(ap, als, de, 0.0, qr, True))
    idx = np.repeat(np.arange(len(als)), 6)
    p = np.tile([-4.0, -0.8, 0.0, 1e-9, 0.6, 3.0], len(als))
    a = als[idx]

    asked = []

    def reduce(pp, aa):
        asked.append(len(pp))
        return B.reduce_pa(ap, pp, aa, de, 0.0, qr)

    got = R._vertex_states(sy, idx, p, a, qr, True, reduce)
    assert 2 * len(als) <= sum(asked) < len(p) / 2  # p = 0 and 1e-9 of every row, few others
    ref = reduce(p, a)
    assert set(got) == set(ref)
    for key in ("q", "r", "beta", "da"):
        assert np.all(np.abs(got[key] - ref[key]) <= 1e-12 * (1 + np.abs(ref[key]))), key
    assert np.all(np.abs(got["D"] - ref["D"]) <= 1e-13 * np.abs(ref["D"]) + 1e-300)
    small = np.abs(p) < 1e-6
    for key in ref:
        assert np.array_equal(got[key][small], ref[key][small], equal_nan=True), key


def test_join_walks_a_loop_and_a_line():
    """_join on synthetic rows with a known answer: the circle p^2 + a^2 = 1 (two real roots per
    row inside, a conjugate pair outside, a double root at the rows a = +-1) and the line p = 3.
    Expected: one closed line through every real root of the circle exactly once, with neighbours
    on the same or adjacent rows, and one open line p = 3 over every row in alpha order."""
    al = np.concatenate([np.linspace(-1.5, 1.5, 61), [-1.0 + 1e-7, 1.0 - 1e-7]])
    al = np.sort(al)
    c = np.sqrt((1.0 - al**2).astype(complex))
    z = np.column_stack([c, -c, np.full(len(al), 3.0 + 0j)])
    real = R._is_real(z)
    z = np.where(real, z.real + 0j, z)
    w = R._chart(z)
    rows = type("Rows", (), dict(al=al, z=z, real=real, w=w, sep=R._nearest_other(w)))()
    lines = R._join(rows)
    assert len(lines) == 2
    loop = [ln for ln in lines if ln[2]]
    line = [ln for ln in lines if not ln[2]]
    assert len(loop) == 1 and len(line) == 1
    p, a, _, k = loop[0]
    inside = np.abs(al) <= 1.0
    assert len(p) - 1 == real[:, :2].sum() == 2 * inside.sum()  # every circle root once (+ closing)
    assert np.allclose(p**2 + a**2, 1.0, atol=1e-12)
    assert np.all(np.abs(np.diff(k)) <= 1)
    assert np.array_equal(np.bincount(k[:-1], minlength=len(al)), 2 * inside)  # both roots of each row
    assert np.all(np.abs(np.diff(a)) <= np.max(np.diff(al)) + 1e-15)
    p, a, _, k = line[0]
    assert np.all(p == 3.0) and np.array_equal(k, np.arange(len(al)))


def test_quadratic_roots_equal_exact_roots_where_apart_and_defer_near_double_roots():
    """The quadratic formula of row_roots against python-flint's certified roots of the same
    float coefficients (as exact rationals): where it applies (the roots apart), each root within
    4 ulps relative of the exact one (its cancellation-free form rounds a handful of times;
    measured over 2,000 such: 1.3 ulps), in the companion's eigenvalue order; near a double root (and for a row through one, c1^2 = 4 c0 c2 exactly) it defers to the
    companion matrix."""
    from fractions import Fraction

    import flint

    rng = np.random.default_rng(5)
    c = rng.normal(size=(400, 3)) * 10.0 ** rng.uniform(-6, 6, size=(400, 3))
    c[:5] = [[1.0, -2.0, 1.0], [4.0, 4.0, 1.0], [1e-300, 1.0, 1.0], [1.0, 1e-8, 1.0], [2.0, -3.0, 1.0]]
    w, apart = R._quadratic_roots(c[:, 0], c[:, 1], c[:, 2])
    assert not apart[0] and not apart[1] and apart[4] and apart.sum() > 350
    # in the order of LAPACK's eigenvalues of the companion matrix (the tracer's rows keep theirs)
    C = np.zeros((len(c), 2, 2))
    C[:, 1, 0] = 1.0
    C[:, :, 1] = -c[:, :2] / c[:, 2:]
    ev = np.linalg.eigvals(C)
    nearest = np.argmin(np.abs(w[:, :, None] - ev[:, None, :]), axis=2)  # (the companion's small
    assert np.all(nearest[apart] == [0, 1])  # roots can be far less accurate: order only)
    for (c0, c1, c2), ws, ok in zip(c, w, apart):
        if not ok:
            continue
        poly = flint.fmpq_poly([flint.fmpq(*Fraction(float(x)).as_integer_ratio()) for x in (c0, c1, c2)])
        exact = [complex(float(r.real.mid()), float(r.imag.mid())) for r, _ in poly.complex_roots()]
        for x in ws:
            e = min(exact, key=lambda y: abs(y - x))
            assert abs(x - e) <= 4 * np.finfo(float).eps * abs(e), (c0, c1, c2, x, e)


def test_initial_rows_hold_every_table_breakpoint_exactly():
    """Breakpoints at whole degrees (as JSBSim's tables have them) fall on the even 0.5-deg grid to
    within an ulp; each must be a row itself (the one-sided det J and Delta_4 at a kink find the
    vertices on a breakpoint by equality), one row per alpha. Exact identities."""
    alpha0 = math.radians(3.7)
    lo, hi = np.radians(B.ALPHA_RANGE_DEG) - alpha0
    breaks = np.radians(np.arange(-10.0, 41.0, 1.0)) - alpha0
    grid = np.linspace(lo, hi, B.DEFAULT_GRID[0])
    near = np.abs(grid[:, None] - breaks[None, :]).min(axis=0)
    assert np.any((near > 0) & (near < 1e-12))  # the collision this guards against does occur here
    rows = R.initial_rows(lo, hi, B.DEFAULT_GRID[0], breaks)
    assert np.all(np.isin(breaks, rows))
    assert np.all(np.diff(rows) > 1e-9)
    assert rows[0] == lo and rows[-1] == hi and 0.0 in rows


def test_f16_lines_cross_each_breakpoint_at_a_vertex(f16, tmp_path):
    """A line is a chain of row roots between consecutive rows, so where it crosses a table
    breakpoint (a row) it has a vertex exactly on it; an edge straddling a breakpoint means the
    breakpoint was not a row (before: the 0.5-deg grid row an ulp away took its place). The
    airplane goes through its file (breakpoints in whole degrees, as a user's import reads them)."""
    from pss.airplane_file import airplane_to_dict, write_airplane_file

    f16 = load_airplane(write_airplane_file(airplane_to_dict(f16), tmp_path / "f16.yaml"))
    bps = B._breakpoints(f16) - f16.alpha0
    grid = R.initial_rows(*(np.radians(B.ALPHA_RANGE_DEG) - f16.alpha0), B.DEFAULT_GRID[0], [])
    near = np.abs(grid[:, None] - bps[None, :]).min(axis=0)
    assert np.any((near > 0) & (near < 1e-12))  # the 0.5-deg grid falls an ulp off a breakpoint
    for de_deg in (-3.0, 0.0):
        curve = B.trace(f16, math.radians(de_deg), 0.0, 9)
        for ln in curve.lines:
            a = ln["dalpha"]
            lo, hi = np.minimum(a[:-1], a[1:]), np.maximum(a[:-1], a[1:])
            straddle = (lo[:, None] < bps[None, :]) & (bps[None, :] < hi[:, None])
            assert not np.any(straddle), (de_deg, bps[np.any(straddle, axis=0)])


@pytest.mark.parametrize("kind, key, value, degree", [
    ("linear", "L_q", -0.05, 5), ("linear", "L_q", 0.1, 9), ("linear", "N_q", 0.05, 5),
    ("linear", "N_q", -0.1, 9), ("poly", "L_q", 0.2, 9), ("poly", "N_q", 0.2, 5)])
def test_the_trim_state_is_branch_one_with_a_roll_or_yaw_moment_due_to_pitch_rate(kind, key, value, degree):
    """With L_q or N_q not zero the diagram is not odd, and at de = 0 the basic branch touches the
    row through the trim alpha at the trim point, a double root of that row that splits into two
    roots on the row above. Both copies must continue (one each way), or the line is cut there:
    the trim state went missing at da = 0 and with it branch I (20 of the sweep's 144 L_q / N_q
    calls), and the basic solution for da in about (-3e-4, 0) rad.
    Expected values: the trim point is an exact equilibrium at zero controls (every term vanishes);
    for the linear airplane, the polynomial method (pss.core.predictor.solve, independent) at
    da = +-1e-4 rad, to 1e-9 relative (both are refined to rounding)."""
    from pss.core import predictor as pr

    ap = load_airplane(DATA / ("fighter_test.yaml" if kind == "linear" else "nonlinear_fighter.yaml"))
    ap = ap.with_derivatives(**{key: value})
    sol = B.solve(ap, 0.0, 0.0, 0.0, degree)
    X = np.column_stack([sol.p, sol.q, sol.r, sol.dalpha, sol.beta])
    trim = np.flatnonzero(np.all(np.abs(X) < 1e-12, axis=1))
    assert len(trim) == 1 and sol.basic[trim[0]], X
    for da in (-1e-4, 1e-4):
        got = B.solve(ap, da, 0.0, 0.0, degree)
        near = np.abs(got.p) < 0.05
        assert np.count_nonzero(near & got.basic) == 1, (da, got.p, got.basic)
        if kind == "linear":
            ref = pr.solve(ap, da, 0.0, 0.0, degree)
            Xr = np.column_stack([ref.p, ref.q, ref.r, ref.dalpha, ref.beta])
            Xg = np.column_stack([got.p, got.q, got.r, got.dalpha, got.beta])
            Xr, Xg = Xr[np.abs(Xr[:, 3]) < 1.38], Xg[np.abs(Xg[:, 3]) < 1.38]
            assert len(Xr) == len(Xg)
            assert np.max(np.abs(Xr - Xg) / (1 + np.abs(Xr))) < 1e-9

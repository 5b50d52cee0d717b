"""solve_grid (pss.core.polynomial.grid): the ninth-degree grid against independent computations.

- every grid solution satisfies the five PSS equations (A1)-(A5) with the q r term, evaluated by
  pss.core.model.appendix_a.rates5 (written from the equations of motion, not from the polynomials);
- the number of solutions at each grid point equals the number of real roots of Eq. (15) counted by
  python-flint's rigorous root isolation (exact rational coefficients, arbitrary precision): a
  different algorithm from the explicit curve the grid uses. (Like solve, the grid drops a root
  within ~1e-6 of a root of Q where the state of Eq. 9 is undefined; on a 2,001 x 11 grid of B
  there are 14 such, e.g. p = 2.6061824 at da = 25.47 deg, de = 0; none on this test's grid.);
- the grid's solutions and stability labels are those of pss.core.polynomial.solutions.solve point by point.
"""

from __future__ import annotations

from fractions import Fraction

import flint
import numpy as np
import pytest

import pss
from pss.core.model import appendix_a as eom
from pss.core.appendix_b import predictor as appendix_b
from pss.core.polynomial import grid
from pss.core.interface import predictor_for
from pss.core.polynomial import solutions
from pss.core.model.pss_equations import polynomials

DA = np.radians(np.linspace(-40.0, 40.0, 9))
DE = np.radians(np.array([-3.0, 2.0]))


@pytest.fixture(scope="module", params=["A", "B", "C", "D"])
def grid9(request):
    ap = pss.load_airplane(request.param)
    return ap, grid.solve_grid(ap, DA, DE, 0.0, degree=9)


def test_every_degree9_grid_solution_satisfies_all_five_pss_equations(grid9):
    """Residual of (A1)-(A5) (qr = 1) relative to the sum of each equation's term magnitudes.

    1e-10: the roots away from Q = 0 are at 1e-14; the ill-conditioned ones next to a root of Q
    (B, p = +-3.6968, where the state is ~1/Q) are at <= 4e-12 after the polish on Eq. (12) (they
    were at 7.5e-9 from the polynomial's roots alone: its rounded coefficients move them ~1e-13)."""
    ap, g = grid9
    assert len(g["p"]) >= len(DA) * len(DE)  # an odd-degree polynomial has a real root at every point
    args = (g["p"], g["q"], g["r"], g["dalpha"], g["beta"], g["da"], g["de"], 0.0, 1.0)
    res = np.abs(np.array(eom.rates5(ap, *args))) / np.array(eom.residual_scale5(ap, *args))
    assert res.max() < 1e-10, res.max()


def _count_real_roots_flint(coef: np.ndarray) -> int:
    """Real roots of the polynomial with exactly these (double) coefficients, rigorously isolated."""
    exact = [flint.fmpq(*Fraction(float(c)).as_integer_ratio()) for c in coef]
    roots = flint.fmpq_poly(exact).complex_roots()  # real roots come with an exact-zero imaginary part
    return sum(m for r, m in roots if r.imag == 0)


def test_degree9_grid_counts_equal_rigorous_real_root_counts(grid9):
    ap, g = grid9
    P = polynomials(ap)
    for i, da in enumerate(DA):
        for k, de in enumerate(DE):
            n = int(np.sum((g["i_da"] == i) & (g["i_de"] == k)))
            assert n == _count_real_roots_flint(P.N9(da, de, 0.0)), (ap.name, np.degrees(da), np.degrees(de))


def test_degree9_grid_equals_per_point_solve(grid9):
    """Same roots (1e-10 rad/s: both are polished on Eq. 12) and the same stability labels as solve."""
    ap, g = grid9
    for i, da in enumerate(DA):
        for k, de in enumerate(DE):
            m = (g["i_da"] == i) & (g["i_de"] == k)
            sol = solutions.solve(ap, da, de, 0.0, 9)
            o = np.argsort(g["p"][m])
            np.testing.assert_allclose(g["p"][m][o], sol.p, rtol=0, atol=1e-10)
            np.testing.assert_array_equal(g["stable"][m][o], sol.stable)
            np.testing.assert_array_equal(g["basic"][m][o], sol.basic)


def test_solve_grid_rejects_a_bad_degree():
    with pytest.raises(ValueError, match="degree"):
        grid.solve_grid(pss.load_airplane("A"), DA, DE, 0.0, degree=7)


def test_solve_grid_dispatches_appendix_b_airplanes():
    """The grid of an Appendix-B airplane is its predictor's (pss.core.interface.predictor_for:
    pss.core.appendix_b.predictor.solve_grid), with the keys of pss.core.polynomial.grid.solve_grid."""
    ap = pss.load_airplane("tests/data/nonlinear_fighter.yaml")
    assert not ap.is_linear
    pred = predictor_for(ap)
    assert isinstance(pred, appendix_b.AppendixBPredictor)
    g = pred.grid(DA[:2], DE[:1], 0.0, degree=9)
    assert {"i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor",
            "basic"} <= set(g)

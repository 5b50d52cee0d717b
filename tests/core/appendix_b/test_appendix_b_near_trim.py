"""The Appendix B tracer on linear airplanes near the trim point (p = 0), against the polynomial
predictor, which is exact for constant derivatives (an independent computation: Eqs. 15-16).

Two defects, each with its airplane:
- a row through a double root: fighter_test with N_p x 4 has the basic branch's p^2 coefficient
  nearly zero at the trim alpha, so the branch near p = 0 lives within 5e-8 rad of alpha0, on the
  row alpha = alpha0 itself and the next; the rounding of that row's constant term (a few ulps of
  its largest coefficient) turned the double root p = 0 into +-2.7e-6 i, and the basic solution at
  da = 0.123 deg was missing;
- vertices near p = 0 away from the trim row (de != 0: the trim alpha is no row): D has the factor
  p, so a row root at |p| ~ 3e-4 solves the five equations only to ~5e-6 (scaled), the vertices
  were dropped and branch I was cut at p = 0 (A_xv and C at de = -5 deg: the basic solution at
  da = 0 missing or credited to another branch).
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import replace

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.interface import predictor_for

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
FIGHTER = os.path.join(ROOT, "tests", "data", "fighter_test.yaml")


def _np_times_4():
    ap = load_airplane(FIGHTER)
    d = ap.derivatives
    return replace(ap, derivatives=replace(d, N_p=4.0 * d.N_p), name="fighter_test:N_p x4")


def _same(poly, sol, ap):
    """Every solution of the polynomial predictor with |alpha| < 85 deg is one of the tracer's,
    with the same basic flag; 1e-7 relative: both are Newton-polished to ~1e-12, and the worst
    conditioned here (the p^2 coefficient ~0.1 of its size) loses ~4 digits in alpha."""
    inr = np.abs(poly.dalpha + ap.alpha0) < math.radians(85)
    assert len(sol) == int(inr.sum())
    for i in np.flatnonzero(inr):
        x = np.array([poly.p[i], poly.dalpha[i]])
        d = [np.max(np.abs(x - (sol.p[j], sol.dalpha[j])) / (1 + np.abs(x))) for j in range(len(sol))]
        j = int(np.argmin(d))
        assert d[j] < 1e-7, (poly.p[i], d[j])
        assert bool(sol.basic[j]) == bool(poly.basic[i])


@pytest.mark.parametrize("degree", [5, 9])
def test_basic_branch_through_a_double_root_on_the_trim_row(degree):
    ap = _np_times_4()
    da = math.radians(0.123)
    sol = B.solve(ap, da, 0.0, 0.0, degree)
    poly = predictor_for(ap).solve(da, 0.0, 0.0, degree=degree)
    assert np.count_nonzero(poly.basic) == 1
    _same(poly, sol, ap)


@pytest.mark.parametrize("name", ["A_xv", "C"])
@pytest.mark.parametrize("da_deg", [0.0, 1e-4, -0.3])
def test_branch_one_is_not_cut_at_p_zero_off_the_trim_row(name, da_deg):
    ap = load_airplane(name)
    de = math.radians(-5.0)
    sol = B.solve(ap, math.radians(da_deg), de, 0.0, 5)
    poly = predictor_for(ap).solve(math.radians(da_deg), de, 0.0, degree=5)
    _same(poly, sol, ap)
    assert np.count_nonzero(sol.basic) == 1

"""The Appendix B reduction where a branch crosses the trim angle of attack (small hand-made table
airplane tests/data/trim_crossing_table.yaml, the mechanism of JSBSim's F4N imports without JSBSim).

At de = 0, with N_p = 0 and the aileron only in (B5), the right-hand sides of (B1)-(B3) vanish on
the row alpha = alpha0: the curve crosses that row only where the 3x3 determinant (B6) vanishes
too, a singular-but-consistent point where Cramer's rule gave q = r = beta = 0 and the wrong
aileron (scaled residual 1.0), so the vertex was dropped and the branch cut in two. The basic
branch touches the same row at the trim point, a double root p = 0 that the join used to lose,
so the trim state was missing or not depending on the last bit of alpha0.

Independent references: the root of (B6) C(p, 0) = 0 by brentq (the paper's determinant, a 3x3
det per point), the five equations (A1)-(A5) themselves, and scipy fsolve on them.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.appendix_a import rates5

DATA = Path(__file__).resolve().parents[2] / "data"
TRIM = DATA / "trim_crossing_table.yaml"


@pytest.fixture(scope="module")
def ap():
    a = load_airplane(TRIM)
    assert not B.aileron_in_b1_b4(a)  # the 3x3 route, as every JSBSim import so far
    return a


def _crossing_p(ap):
    f = lambda p: float(B.B6(ap, np.array([p]), np.array([0.0]))[0])
    ps = np.linspace(0.05, 10.0, 400)
    v = [f(p) for p in ps]
    roots = [brentq(f, ps[i], ps[i + 1], xtol=1e-15) for i in range(len(ps) - 1) if v[i] * v[i + 1] < 0]
    assert len(roots) == 1
    return roots[0]


def test_vertex_where_the_branch_crosses_the_trim_alpha_solves_all_five_equations(ap):
    curve = B.trace(ap, 0.0, 0.0, 9)
    pstar = _crossing_p(ap)
    hits = []
    for ln in curve.lines:
        for i in np.flatnonzero((ln["dalpha"] == 0.0) & (np.abs(ln["p"]) > 1e-3)):
            x = (ln["p"][i], ln["q"][i], ln["r"][i], 0.0, ln["beta"][i])
            # interior vertex: the line runs on through the crossing (it was cut there)
            assert 0 < i < len(ln["p"]) - 1
            assert B.scaled_residual(ap, x, ln["da"][i], 0.0, 0.0, 1.0) <= 1e-9
            assert abs(ln["q"][i]) > 1e-4  # q = r = beta = 0 was the 0/0 answer
            hits.append(ln["p"][i])
    # the row's root is the root of (B6) at dalpha = 0 (to 1e-9 rad/s: both rounding-accurate)
    assert sorted(hits) == pytest.approx([-pstar, pstar], abs=1e-9)
    # no unverified turns (the cut branch showed 18 spurious extrema of da at the cut)
    assert [c["kind"] for c in curve.corners if c["kind"] == "turn"] == []


def test_solutions_on_both_sides_of_the_crossing_are_one_branch(ap):
    curve = B.trace(ap, 0.0, 0.0, 9)
    ln = next(l for l in curve.lines if np.any((l["dalpha"] == 0.0) & (l["p"] > 1e-3)))
    dac = float(ln["da"][np.flatnonzero((ln["dalpha"] == 0.0) & (ln["p"] > 1e-3))[0]])
    # +-1e-4 rad: inside 0.018 deg of the crossing no other branch ends (the next end, at the alpha
    # range limit, is at 3.585 deg against the crossing at 3.567 deg)
    lo, hi = B.solve(ap, dac - 1e-4, 0.0), B.solve(ap, dac + 1e-4, 0.0)
    assert len(lo.p) == len(hi.p)
    # the solution of the crossing branch below, continued by fsolve on (A1)-(A5) to above: it
    # lands on a solution that solve reports there, on the same segment
    j = int(np.argmin(np.abs(lo.dalpha)))  # the crossing branch: nearest the trim alpha there
    x0 = np.array([lo.p[j], lo.q[j], lo.r[j], lo.dalpha[j], lo.beta[j]])
    xs = x0
    for da in np.linspace(dac - 1e-4, dac + 1e-4, 11)[1:]:
        xs = fsolve(lambda x: np.array(rates5(ap, *x, da, 0.0, 0.0, 1.0), float), xs, xtol=1e-13)
    k = int(np.argmin(np.abs(hi.p - xs[0])))
    assert np.allclose([hi.p[k], hi.q[k], hi.r[k], hi.dalpha[k], hi.beta[k]], xs, atol=1e-8)
    assert hi.segment[k] == lo.segment[j]


@pytest.mark.parametrize("ulps", [-1, 0, 1])
def test_trim_state_is_found_whatever_the_last_bit_of_alpha0(ap, ulps):
    """At da = 0 the trim state (p = q = r = beta = dalpha = 0) solves (A1)-(A5) exactly; it must be
    found at alpha0 and one ulp either side (on the old join: found at -1 and +1 ulp, not at 0)."""
    a0 = ap.alpha0 if ulps == 0 else float(np.nextafter(ap.alpha0, ulps * np.inf))
    apu = replace(ap, alpha0=a0, theta0=a0, name=f"{ap.name}{ulps:+d}ulp")
    sol = B.solve(apu, 0.0, 0.0)
    trim = np.flatnonzero((np.abs(sol.p) < 1e-9) & (np.abs(sol.dalpha) < 1e-9))
    assert len(trim) == 1
    assert sol.basic[trim[0]]


def test_a_row_wholly_on_the_solution_set_is_reported_not_hidden(ap):
    """With alpha0 = 0 (and de = 0, N_p = 0) pure rolling at zero alpha and sideslip solves
    (B1)-(B4) for every p: the row alpha = alpha0 lies wholly on the curve, which the row tracer
    does not trace. The trace must say so (complete False, a RuntimeWarning naming the row) rather
    than return an empty answer as if complete."""
    ap0 = replace(ap, alpha0=0.0, theta0=0.0, name=f"{ap.name}-alpha0-0")
    B._trace.cache_clear()
    with pytest.warns(RuntimeWarning, match="lies wholly on the solution set"):
        curve = B.trace(ap0, 0.0, 0.0, 9)
    assert not curve.complete
    # the same airplane one degree of elevator away has no such row: complete
    assert B.trace(ap0, math.radians(1.0), 0.0, 9).complete


@pytest.mark.parametrize("name", ["nonlinear_fighter.yaml", "table_fighter.yaml", "trim_crossing_table.yaml",
                                  "corner_table.yaml"])
def test_folds_and_solution_counts_do_not_depend_on_the_last_bit_of_alpha0(name):
    """One ulp of the trim alpha moves every fold by rounding only (1e-12 rad: folds are
    Newton-refined to ~1e-15 here) and changes no solution count on a da grid away from the folds
    (the grid's nearest approach to a fold or corner of these airplanes is 0.16 deg)."""
    ap = load_airplane(DATA / name)
    grid = np.radians(np.linspace(-37.0, 37.0, 13) + 0.373)
    out = []
    for k in (-1, 0, 1):
        a0 = ap.alpha0 if k == 0 else float(np.nextafter(ap.alpha0, k * np.inf))
        a = replace(ap, alpha0=a0, name=f"{ap.name}{k:+d}ulp")
        c = B.trace(a, 0.0, 0.0, 9)
        g = B.solve_grid(a, grid, np.zeros(1), 0.0, 9)
        out.append((np.sort([f["da"] for f in c.folds if abs(f["da"]) < math.radians(40)]),
                    np.bincount(g["i_da"], minlength=len(grid))))
    for folds, counts in out:
        assert len(folds) == len(out[1][0])
        assert np.allclose(folds, out[1][0], atol=1e-12, rtol=0)
        assert np.array_equal(counts, out[1][1])

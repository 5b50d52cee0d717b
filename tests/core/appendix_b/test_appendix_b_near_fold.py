"""Solutions just beyond a fold: none lost where the two branches of the fold are close.

Between a fold and the next bifurcation (fold, corner or range end) the number of solutions is
constant (an exact property: solutions appear or vanish only at a bifurcation); more than 1e-6
rad in da from the fold the tracer must find every one of them, whatever the rows' placement.
The start of the Newton refinement on an edge that ends at a fold is interpolated in
sqrt(|da - da_fold|) (linear in da it lies too near the fold, and Newton jumps to the other
branch: a solution was lost at 1e-6..1e-5 rad from a fold of tests/data/corner_table.yaml).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pss
import pytest

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B

DATA = Path(__file__).resolve().parents[2] / "data"


def _bifurcations(curve):
    """da of every fold, corner and open-line end of the curve (where a count may change)."""
    ends = [ln["da"][k] for ln in curve.lines if not ln["closed"] for k in (0, -1)]
    return np.array([x["da"] for x in curve.folds + curve.corners] + ends)


@pytest.mark.parametrize("grid", [None, (181, 10)])
def test_the_count_is_constant_between_a_fold_and_the_next_bifurcation(grid):
    ap = load_airplane(DATA / "corner_table.yaml")
    curve = B.trace(ap, math.radians(-3.0), 0.0, 9, **({} if grid is None else dict(grid=grid)))
    marks = _bifurcations(curve)
    checked = 0
    for f in curve.folds:
        if abs(f["da"]) > math.radians(40):
            continue
        for side in (+1, -1):
            beyond = side * (marks - f["da"])
            nxt = beyond[beyond > 1e-12].min(initial=math.radians(0.3))
            if nxt < 3e-6:  # nothing to check between 1e-6 rad and the next bifurcation
                continue
            # offsets from 1e-6 rad (the "away from a bifurcation") up to 99 % of the way
            offs = np.geomspace(1e-6, 0.99 * min(nxt, math.radians(0.3)), 25)
            counts = [len(s) for s in B._crossings_many(curve, f["da"] + side * offs)]
            assert len(set(counts)) == 1, (math.degrees(f["da"]), side, counts)
            checked += 1
    assert checked >= 8  # every fold of this airplane in |da| <= 40 deg has such a side


def test_two_solutions_4e_13_rad_beyond_a_fold_of_a_linear_airplane_are_both_found():
    """Airplane A (linear): at da = -6 deg, 3.7e-13 rad beyond its fold, the exact polynomial method
    (an independent computation: the roots of Eq. 16) has 3 solutions, two of them 3e-6 rad/s
    apart; the tracer finds the same three (each state to 1e-6: the pair is that ill-conditioned)."""
    ref = pss.solve("A", -6.0, 0.0, 0.0, 5)
    got = B.solve(load_airplane("A"), math.radians(-6.0), 0.0, 0.0, 5)
    assert len(ref) == 3 and len(got) == 3
    assert np.allclose(np.sort(got.p), np.sort(np.asarray(ref.p)), atol=1e-6)

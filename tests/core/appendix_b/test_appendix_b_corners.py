"""A basic branch that ends at a table breakpoint (tests/data/corner_table.yaml): its end is a
corner, reported as the basic branch's critical aileron and labelled a corner, never a fold.

Independent reference: the state on the breakpoint row itself, by scipy fsolve on the five
equations (A1)-(A5) with alpha held at the breakpoint and (p, q, r, beta, da) free.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve

import pss
from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.appendix_a import rates5

DATA = Path(__file__).resolve().parents[2] / "data"


@pytest.fixture(scope="module")
def ap():
    return load_airplane(DATA / "corner_table.yaml")


def test_basic_branch_ending_at_a_breakpoint_is_a_corner_and_its_critical_aileron(ap):
    rows = B.critical_controls(ap, 0.0, 0.0, (-math.radians(30), math.radians(30)), 9)
    bp = math.radians(4.5) - ap.alpha0  # the breakpoint, as dalpha
    curve = B.trace(ap, 0.0, 0.0, 9)
    for row in rows:
        assert row["basic_end"] == "corner"
        c = next(c for c in curve.corners if c["kind"] == "corner" and c["da"] == row["basic_fold_da"])
        assert c["dalpha"] == pytest.approx(bp, abs=1e-15)  # the breakpoint row itself
        # fsolve at alpha = the breakpoint from the corner's state: the same da (to 1e-9 rad; both
        # solve the same five equations to rounding, the corner as a root of that row's polynomial)
        x0 = [c["p"], curve.lines[c["line"]]["q"][c["index"]], curve.lines[c["line"]]["r"][c["index"]],
              curve.lines[c["line"]]["beta"][c["index"]], c["da"]]
        with warnings.catch_warnings():  # fsolve says so when it reaches rounding before xtol
            warnings.filterwarnings("ignore", "xtol=", RuntimeWarning)
            x = fsolve(lambda v: np.array(rates5(ap, v[0], v[1], v[2], bp, v[3], v[4], 0.0, 0.0, 1.0), float),
                       np.array(x0) * (1 + 1e-6), xtol=1e-14)
        assert x[4] == pytest.approx(row["basic_fold_da"], abs=1e-9)
        assert np.sign(row["basic_fold_da"]) == row["side"]
    # not a fold: no zero eigenvalue there, and the folds table does not hold it
    f = pss.folds(ap, de_deg=0, da_deg=(-30, 30), degree=9)
    for row in rows:
        assert np.all(np.abs(f["da_deg"] - math.degrees(row["basic_fold_da"])) > 1e-6)


def test_basic_solution_exists_just_inside_the_corner_and_not_beyond(ap):
    rows = B.critical_controls(ap, 0.0, 0.0, (-math.radians(30), math.radians(30)), 9)
    da_c = next(r["basic_fold_da"] for r in rows if r["side"] == 1)
    inside, beyond = B.solve(ap, da_c - 1e-6, 0.0), B.solve(ap, da_c + 1e-6, 0.0)
    assert np.any(inside.basic)
    assert not np.any(beyond.basic)


@pytest.mark.parametrize("degree", [5, 9])
def test_no_turn_made_of_rounding_where_two_roots_of_a_row_are_close(degree):
    """tests/data/table_fighter.yaml at de = -3 deg: near alpha = 0.0032 deg, p = 1.8309 rad/s two
    roots of the rows are close, the row roots there solved the five equations only to ~1e-7
    (scaled) and their da carried that error (3.5e-8 rad): a spurious extremum of da among the
    vertices, reported as two unverified turns per side and splitting a branch into three labels.
    The curve there is smooth and monotone in da (no fold: the verified folds are unchanged), so
    the expectation is no turn at all, and every vertex near that point solving the five equations
    to 1e-9 (the tolerance of a reported solution, :data:`pss.core.appendix_b.predictor.RESIDUAL_TOL`)."""
    ap = load_airplane(DATA / "table_fighter.yaml")
    de = math.radians(-3.0)
    curve = B.trace(ap, de, 0.0, degree)
    assert [c for c in curve.corners if c["kind"] == "turn"] == []
    n = 0
    for ln in curve.lines:
        sel = np.flatnonzero((np.abs(np.abs(ln["p"]) - 1.8309) < 1e-3) & (np.abs(ln["dalpha"] + ap.alpha0) < 1e-3))
        X = np.column_stack([ln[k][sel] for k in ("p", "q", "r", "dalpha", "beta")])
        assert np.all(B._scaled_residuals(ap, X, ln["da"][sel], de, 0.0, curve.qr) <= 1e-9)
        n += len(sel)
    assert n >= 4  # the point is on the curve on both sides (p -> -p)

"""Bounded work of the Appendix B tracer on any airplane, and the budget as the last line of defence.

The defect reproduced: with a side force from the aileron (y_da < 0) the 4x4 system in
(q, r, beta, da) of :func:`pss.core.appendix_b.predictor.reduce_pa` is singular but consistent at two points
(p = +-9.4744 rad/s, alpha = -0.2806 deg for the nonlinear test fighter), where at degree 9 two
arcs of the curve cross (a node; da is 0/0 there). The old join paired the loose arc ends of the
two symmetric nodes into one bogus line from p = +9.47 to -9.47, whose densification never met its
gap test and raised MemoryError after 2-3.7 GB.

Validation: the folds found must be verified zero eigenvalues of the exact Jacobian (an identity,
independent of the tracer), come in the exact +-(p, da) pairs of the dr = 0 symmetry, and the
work (vertices added, rows added) stays far below the caps.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import pss
from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.appendix_b import rows as R

DATA = Path(__file__).resolve().parents[2] / "data"


def _with(name, **kw):
    ap = load_airplane(DATA / name)
    return replace(ap, derivatives=replace(ap.derivatives, **kw), name=f"{ap.name}-{kw}")


@pytest.mark.parametrize("name", ["nonlinear_fighter.yaml", "table_fighter.yaml"])
def test_side_force_from_aileron_node_is_traced_with_bounded_work(name, monkeypatch):
    ap = _with(name, y_da=-0.005)
    used = []
    orig = R.Budget.charge

    def charge(self, n, what):
        used.append((what, n))
        return orig(self, n, what)

    monkeypatch.setattr(R.Budget, "charge", charge)
    B._trace.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # reaching the budget would warn: it must not be needed
        curve = B.trace(ap, 0.0, 0.0, 9)
    assert curve.complete and curve.reason == ""
    # the work: a few thousand vertices and rows, against caps of 2e5 and 1e5 (the failing run
    # added 3.6 million vertices in its third pass before it ran out of memory)
    assert sum(n for w, n in used if w == "vertices") < 20_000
    assert sum(n for w, n in used if w == "rows") < 20_000
    f = pss.folds(ap, de_deg=0, da_deg=(-40, 40), degree=9)
    assert len(f) >= 2
    assert np.all(f["min_abs_eig"] <= 1e-8)
    # dr = 0: the diagram is odd in (p, da); every fold has its mirror (to 1e-9 deg: both are
    # Newton-refined to rounding on the same equations)
    da = np.sort(f["da_deg"].to_numpy())
    assert np.allclose(da, -da[::-1], atol=1e-9)


def test_budget_reached_returns_what_it_has_and_says_so(monkeypatch):
    """With caps far too small for the curve, the trace returns (no exception, no MemoryError),
    ``complete`` is False with the reason, and a RuntimeWarning names the cap."""
    ap = load_airplane(DATA / "nonlinear_fighter.yaml")
    monkeypatch.setattr(R, "MAX_VERTICES", 10)
    monkeypatch.setattr(R, "MAX_ROWS", 10)
    B._trace.cache_clear()
    try:
        with pytest.warns(RuntimeWarning, match="budget of 10"):
            curve = B.trace(ap, 0.0, 0.0, 9)
    finally:
        B._trace.cache_clear()
    assert not curve.complete
    assert "budget of 10 rows" in curve.reason
    assert curve.lines  # what it has


def test_budget_counts_and_refuses():
    b = R.Budget(rows=5, vertices=7)
    assert b.charge(5, "rows") and b.complete
    assert not b.charge(1, "rows")
    assert not b.complete and "5 rows" in b.reason
    assert b.charge(7, "vertices")  # another cap is still open; the first reason stays
    assert "rows" in b.reason


def test_each_fold_once_where_a_fold_and_a_table_corner_are_close():
    """nonlinear_fighter with y_p = -0.005 at degree 9: near da = -6.2468 deg the basic branch
    folds (I/II) and, 2e-5 deg of aileron away, turns at the L_beta breakpoint alpha = alpha0 = 4
    deg (a corner: the table's kink, no zero eigenvalue). Newton from the corner's vertex used to
    converge to the fold, which was then reported twice (I/II and II/III, equal to 1e-14).
    Each fold must come once, lie in the bracket of its own extremal vertex, and the corner stays a
    corner at the breakpoint."""
    ap = _with("nonlinear_fighter.yaml", y_p=-0.005)
    curve = B.trace(ap, 0.0, 0.0, 9)
    X = np.array([[f["p"], f["dalpha"], f["da"]] for f in curve.folds])
    for i in range(len(X)):
        for j in range(i):
            assert np.max(np.abs(X[i] - X[j])) > 1e-6, (X[i], X[j])
    near = [f for f in curve.folds if abs(math.degrees(f["da"]) + 6.2468) < 1e-3]
    assert len(near) == 1
    corners = [c for c in curve.corners if abs(math.degrees(c["da"]) + 6.2468) < 1e-3]
    assert len(corners) == 1 and corners[0]["kind"] == "corner"
    # the corner's vertex is the breakpoint row itself (alpha = alpha0, an exact row)
    assert corners[0]["dalpha"] == 0.0
    f = pss.folds(ap, de_deg=0, da_deg=(-40, 40), degree=9)
    assert len(f) == len(f.drop_duplicates(subset=["da_deg", "p"]))
    assert np.all(f["min_abs_eig"] <= 1e-8)


def test_same_state_merge_rule():
    X = np.array([[1.0, 0.1, 0.2], [1.0 + 1e-12, 0.1, 0.2], [1.0, 0.1, 0.2 + 1e-6], [1.0, 0.1, 0.2]])
    assert B._first_of_same_state(X).tolist() == [True, False, True, False]
    # rows outside the mask neither survive nor suppress others
    assert B._first_of_same_state(X, [False, True, True, True]).tolist() == [False, True, True, False]

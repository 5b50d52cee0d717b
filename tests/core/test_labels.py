"""Branch numbering (pss.core.labels) on hand-made curves, and the same numbering for both predictors.

The hand-made curves state the paper's rule directly: I is the basic branch, II the branch I folds
into, then the others by fold distance, sign of p and |p|; mirror images share a numeral.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import pss
from pss.core import labels as lb
from pss.core.interface import predictor_for

DATA = Path(__file__).parents[1] / "data"


@dataclass
class Curve:
    basic_segment: int | None
    fold_links: list = field(default_factory=list)


def test_numerals_follow_fold_distance_then_sign_then_size():
    # segment 0: basic, p in [-0.5, 0.5]; 1: folds into 0 at da = 0.1, p in [0.5, 1.5];
    # 2: reached from 1 at da = 0.05, p in [1.5, 2.5]; 3: mirror of 1 (p in [-1.5, -0.5]) joined to 0;
    # 4: an isolated branch at p in [3, 4]; 5: a smaller isolated one at p in [2.8, 3.2]
    curve = Curve(0, [(0.1, 0, 1), (0.05, 1, 2), (-0.1, 0, 3)])
    ext = [(0, -0.5, 0.5), (1, 0.5, 1.5), (2, 1.5, 2.5), (3, -1.5, -0.5), (4, 3.0, 4.0), (5, 2.8, 3.2)]
    got = lb.label_extents(curve, ext, math.pi / 2)
    assert got == {0: "I", 1: "II", 3: "II", 2: "III", 5: "IV", 4: "V"}


def test_folds_outside_the_range_do_not_join_and_no_basic_means_no_one():
    curve = Curve(0, [(0.5, 0, 1)])
    ext = [(0, -0.5, 0.5), (1, 0.5, 1.5), (2, 0.6, 0.7)]
    # the fold at da = 0.5 lies beyond |da| <= 0.2: 1 is not reached from I, so 2 (smaller |p|) is II
    assert lb.label_extents(curve, ext, 0.2) == {0: "I", 2: "II", 1: "III"}
    assert lb.label_extents(Curve(None), ext, 0.2) == {0: "I", 2: "II", 1: "III"}  # by |p| alone


def test_label_points_orders_by_the_sign_the_range_gives():
    curve = Curve(None)
    seg = np.array([0, 0, 1, 1])
    p = np.array([-1.0, -1.2, 2.0, 2.2])
    assert lb.label_points(curve, seg, p, (-0.5, -0.1)) == {0: "I", 1: "II"}  # negative side first
    assert lb.label_points(curve, seg, p, (0.1, 0.5)) == {1: "I", 0: "II"}


def test_more_branches_than_numerals():
    assert lb.numeral(0) == "I" and lb.numeral(19) == "XX" and lb.numeral(20) == "B21"


def test_appendix_b_solutions_are_labelled_as_its_branches_over_90_degrees():
    """solve(label=True) of an Appendix-B airplane names each solution after the branch it lies on
    in the +-90 deg branch table (the nearest sampled point of the same state), and branch I is the
    solver's own basic solution."""
    ap = pss.load_airplane(DATA / "nonlinear_fighter.yaml")
    br = pss.branches(ap, de_deg=0.0, da_deg=(-90, 90)).to_frame()
    for da in (-20.0, 0.5, 6.0, 20.0):
        sol = pss.solve(ap, da_deg=da, label=True).to_frame()
        assert (sol["branch"] != "").all() and (sol["branch"] != "?").all()
        assert ((sol["branch"] == "I") == sol["basic"]).all()
        for _, row in sol.iterrows():
            d = np.hypot(br["p"] - row["p"], np.radians(br["da_deg"] - da) * 10)
            assert br.loc[d.idxmin(), "branch"] == row["branch"]
    pred = predictor_for(ap)
    assert pred.labels(0.0, 0.0) == pred.labels(0.0, 0.0, degree=5)

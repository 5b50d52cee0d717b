"""Result objects of the public API (pss.results): frozen, their tables, and the previous release's
DataFrame / dict access they keep for one release.

The expected tables are rebuilt here from the core's radian results with the unit conversion
written out, so that a column moved, renamed or converted twice shows.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

import pss
from pss.core.interface import predictor_for


@pytest.fixture(scope="module")
def A():
    return pss.load_airplane("A")


def test_solve_table_is_the_core_solutions_in_degrees(A):
    res = pss.solve(A, da_deg=6.0, de_deg=1.0, label=True)
    core = predictor_for(A).solve(math.radians(6.0), math.radians(1.0))
    df = res.to_frame()
    assert isinstance(res, pss.SolutionTable) and isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["branch", "p", "q", "r", "beta_deg", "alpha_deg", "dalpha_deg", "stable",
                                "attractor", "max_real_eig", "basic", "near_q0"]
    assert np.array_equal(df["p"], core.p)
    # np.degrees and * 180 / pi may differ in the last bits: a few ulps
    assert np.allclose(df["alpha_deg"], (A.alpha0 + core.dalpha) * 180 / math.pi, rtol=1e-15, atol=0)
    assert list(df["branch"][df["basic"]]) == ["I"]
    assert "branch" not in pss.solve(A, da_deg=6.0).to_frame()


def test_results_are_frozen_and_read_as_their_previous_dataframe(A):
    res = pss.folds(A, de_deg=0.0, da_deg=(-30, 30))
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.degree = 9
    df = res.to_frame()
    assert len(res) == len(df) == 4
    assert list(res) == list(df.columns)  # iteration: the column names, as a DataFrame's
    assert np.array_equal(res["da_deg"], df["da_deg"])
    assert res.iloc[0]["branch"] == df.iloc[0]["branch"]  # DataFrame methods, delegated
    assert "FoldTable(airplane='A'" in repr(res) and "4 folds" in repr(res)
    assert res._repr_html_().startswith("<p><b>FoldTable</b>") and "<table" in res._repr_html_()
    assert res.to_frame() is not res.to_frame()  # a new frame each time: editing one leaves the result


def test_bifurcations_has_tables_and_the_previous_dict(A):
    res = pss.bifurcations(A, de_deg=[0, 3], da_deg=(-40, 40))
    assert isinstance(res.folds, pss.FoldTable) and isinstance(res.hopf, pss.HopfTable)
    assert set(res) == {"folds", "hopf"} and len(res) == 2 and dict(res.items()).keys() == {"folds", "hopf"}
    assert isinstance(res["folds"], pd.DataFrame) and res["folds"].equals(res.folds.to_frame())
    assert list(res["hopf"].columns)[0] == "de_deg" and res.hopf.elevator_deg == (0, 3)
    one = pss.bifurcations(A, de_deg=3, da_deg=(-40, 40))
    assert one.folds.de_deg is None and "de_deg" not in one["folds"]


def test_branches_table_keeps_its_attrs_and_summary(A):
    res = pss.branches(A, de_deg=0.0, da_deg=(-30, 30), degree=9)
    df = res.to_frame()
    assert df.attrs == {"airplane": "A", "de_deg": 0.0, "dr_deg": 0.0, "degree": 9}
    assert "near_q0" in df and "near_q0" not in pss.branches(A, degree=5).to_frame()
    assert res.summary().equals(pss.branch_summary(df))


def test_critical_controls_rows_and_table(A):
    res = pss.critical_controls(A, de_deg=0.0, da_deg=(-30, 30))
    core = predictor_for(A).critical_controls(0.0, 0.0, (math.radians(-30), math.radians(30)))
    assert [r.side for r in res.rows] == [1, -1] and len(res) == 2
    pos = res.on_side(+1)
    assert isinstance(pos, pss.CriticalControl)
    assert pos.basic_fold_da_deg == math.degrees(core[0]["basic_fold_da"])
    df = res.to_frame()
    assert list(df.columns) == [f.name for f in dataclasses.fields(pss.CriticalControl)]
    assert df["first_other_stable_branch"].tolist() == [r["first_other_stable_branch"] for r in core]


def test_to_columns_holds_the_frame_columns_without_building_it(A):
    for res in (pss.solve(A, da_deg=6.0, label=True), pss.folds(A, da_deg=(-30, 30)),
                pss.critical_controls(A, da_deg=(-30, 30))):
        cols = res.to_columns()
        assert "_frame" not in vars(res)  # no DataFrame was built for it
        df = res.to_frame()
        assert list(cols) == list(df.columns) and all(len(v) == len(res) for v in cols.values())
        for name, values in cols.items():
            pd.testing.assert_series_equal(pd.Series(list(values), name=name), df[name], check_dtype=False)

"""Plumbing of ``python -m pss.validation.detector_sensitivity`` on one paper case (the full table
is a measurement for the report, not a test)."""

from __future__ import annotations

from pss.core.simulate import jump
from pss.validation import detector_sensitivity as ds
from pss.validation import paper_cases as pc


def test_variants_halve_and_double_every_number_of_the_rule():
    vs = dict(ds.variants())
    assert vs.pop("default") == {}
    assert len(vs) == 2 * len(ds.PARAMS)
    for k in ds.PARAMS:
        base = getattr(jump, {"average_s": "AVERAGE_S"}.get(k, k.upper()))
        assert vs[f"{k} x0.5"] == {k: 0.5 * base} and vs[f"{k} x2"] == {k: 2.0 * base}


def test_table_default_column_is_the_paper_case_verdict(monkeypatch):
    """B, Fig. 5, 5 deg, gravity-free: the default column equals the verdict that the paper-case
    replay (pss validate-paper) records for the same run, and the summary counts moves against it."""
    case = next(c for c in pc.CASES if c.case == "fig5_B_da5")
    monkeypatch.setattr(pc, "available", lambda cases=pc.CASES: [case])
    df, summ = ds.table(models=("gravity_free",))
    ref = pc.run_cases([case], models=("gravity_free",)).iloc[0]
    assert len(df) == 1 and df.iloc[0]["default"] == ref["verdict"]
    assert set(summ["variant"]) == {n for n, _ in ds.variants()}
    row = summ.set_index("variant").loc["default"]
    assert row["verdicts_moved"] == 0 and row["claims"] == 1
    moved = summ.set_index("variant")["verdicts_moved"]
    for name, _ in ds.variants():
        assert moved[name] == int(df.iloc[0][name] != df.iloc[0]["default"])

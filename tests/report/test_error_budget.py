"""The report's error-budget section reads only the run's tables: the per-airplane |native - prediction|
over the checked points, and each elevator's budget table."""

from __future__ import annotations

import math

import pandas as pd

from pss.report.error_budget import error_summary, section


def _agreement():
    # two airplanes; the second one never jumps (no checked point), the first has one row without an onset
    return pd.DataFrame({
        "study": ["s", "s", "s", "s", "t"], "airplane": ["f16", "f16", "f16", "f16", "f104"],
        "de_deg": [-2.0, 0.0, 2.0, 4.0, 0.0], "dr_deg": [0.0] * 5, "side": [1] * 5,
        "jsbsim_native_onset_da_deg": [30.1, 32.0, 34.0, math.nan, math.nan],
        "pss_full_critical_da_deg": [29.7, 32.5, 36.1, 38.0, math.nan],
        "pss_critical_da_deg": [27.4, 29.7, 32.7, 35.0, math.nan]})


def test_error_summary_counts_only_checked_points():
    s = error_summary(_agreement())
    assert list(s["airplane"]) == ["f16"]
    r = s.iloc[0]
    # |30.1-29.7|, |32.0-32.5|, |34.0-36.1| = 0.4, 0.5, 2.1: median 0.5, worst 2.1 (the NaN onset is no point)
    assert r["n_full"] == 3 and abs(r["median_abs_full_deg"] - 0.5) < 1e-9 and abs(r["worst_abs_full_deg"] - 2.1) < 1e-9
    # against the file: 2.7, 2.3, 1.3
    assert r["n_file"] == 3 and abs(r["median_abs_file_deg"] - 2.3) < 1e-9 and abs(r["worst_abs_file_deg"] - 2.7) < 1e-9


def test_section_shows_each_budget_and_nothing_without_tables(tmp_path):
    assert section(tmp_path, {}) == ""
    (tmp_path / "tables").mkdir()
    _agreement().to_parquet(tmp_path / "tables" / "agreement.parquet")
    eb = pd.DataFrame({"study": ["s", "s"], "airplane": ["f16", "f16"], "de_deg": [0.0, 0.0],
                       "row": ["full model", "native, rule-free departure"], "da_deg": [32.54, 31.98],
                       "change_deg": [2.82, 0.03], "what": ["fold: every ingredient together", "unexplained: <x>"]})
    eb.to_parquet(tmp_path / "tables" / "error_budget.parquet")
    page = section(tmp_path, {"error_budget": {"table": "tables/error_budget.parquet"}})
    assert "native-error-summary" in page and 'id="error-budget-s-de0"' in page
    assert "32.54" in page and "+2.82" in page and "(unexplained)" in page
    assert "&lt;x&gt;" in page  # text from the table is escaped

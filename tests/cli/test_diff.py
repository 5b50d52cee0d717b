"""``pss diff``: the paper campaign's tables (a real run of main, tests/cli/data/paper_run) against copies
with known edits. The expected rows are the edits themselves, so the test is independent of the code."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from pss.campaign.diff import ONSET_TOL, DiffError, diff_runs
from pss.cli import main

RUN = Path(__file__).parent / "data" / "paper_run"


def _copy(tmp_path: Path, name: str = "b") -> Path:
    dst = tmp_path / name
    shutil.copytree(RUN, dst)
    return dst


def _edit(run: Path, table: str, edit) -> None:
    path = run / "tables" / f"{table}.parquet"
    df = pd.read_parquet(path)
    new = edit(df)  # edits in place (None) or returns the edited table
    (df if new is None else new).to_parquet(path)


def test_a_run_against_itself_has_no_difference(capsys):
    assert diff_runs(RUN, RUN).empty
    assert main(["diff", str(RUN), str(RUN)]) == 0
    assert "no differences" in capsys.readouterr().out


def test_one_verdict_and_one_onset_edited(tmp_path, capsys):
    b = _copy(tmp_path)
    cases = pd.read_parquet(RUN / "tables" / "cases.parquet")
    i = int(cases.index[(cases["role"] == "case") & (cases["verdict"] == "no_jump")][0])
    j = int(cases.index[cases["onset_s"].notna()][0])

    def edit(df):
        df.loc[i, "verdict"] = "jump"
        df.loc[j, "onset_s"] = df.loc[j, "onset_s"] + 0.25

    _edit(b, "cases", edit)
    d = diff_runs(RUN, b)
    assert len(d) == 2 and set(d["table"]) == {"cases"}
    v = d[d["column"] == "verdict"].iloc[0]
    assert (v["a"], v["b"]) == ("no_jump", "jump") and cases.loc[i, "study"] in v["row"]
    o = d[d["column"] == "onset_s"].iloc[0]
    assert float(o["change"]) == pytest.approx(0.25) and cases.loc[j, "model"] in o["row"]
    # the command prints the same rows (exit 0: a difference is a result, not an error) and writes them
    out = tmp_path / "d.csv"
    assert main(["diff", str(RUN), str(b), "--csv", str(out)]) == 0
    assert len(pd.read_csv(out)) == 2
    assert main(["diff", str(RUN), str(b)]) == 0
    text = capsys.readouterr().out
    assert "no_jump" in text and "onset_s" in text


def test_onsets_within_the_tolerance_are_equal_and_beyond_it_differ(tmp_path):
    b = _copy(tmp_path)
    col = "appendix_a_onset_da_deg"
    _edit(b, "agreement", lambda df: df.__setitem__(col, df[col] + 0.5 * ONSET_TOL))
    assert diff_runs(RUN, b).empty
    _edit(b, "agreement", lambda df: df.__setitem__(col, df[col] + 10 * ONSET_TOL))
    d = diff_runs(RUN, b)
    n = int(pd.read_parquet(RUN / "tables" / "agreement.parquet")[col].notna().sum())
    assert list(d["column"]) == [col] * n


def test_grades_jump_sets_and_missing_rows(tmp_path):
    a, b = _copy(tmp_path, "a"), _copy(tmp_path, "b")
    # a grade column in both runs (another change adds it): compared exactly
    _edit(a, "agreement", lambda df: df.__setitem__("jsbsim_grade", "sharp"))
    _edit(b, "agreement", lambda df: df.__setitem__("jsbsim_grade", ["sharp"] * (len(df) - 1) + ["band"]))
    _edit(b, "jump_sets", lambda df: df.__setitem__("low_deg", df["low_deg"].where(df.index != 0, 6.0)))
    _edit(b, "cases", lambda df: df.iloc[:-1])
    d = diff_runs(a, b)
    assert sorted(d["table"]) == ["agreement", "cases", "jump_sets"]
    g = d[d["table"] == "agreement"].iloc[0]
    assert (g["column"], g["a"], g["b"]) == ("jsbsim_grade", "sharp", "band")
    js = d[d["table"] == "jump_sets"].iloc[0]
    assert js["a"].startswith("[6.1875,") and js["b"].startswith("[6,")
    assert d[d["table"] == "cases"].iloc[0]["change"] == "only in A"


def test_a_grade_column_only_one_run_has_is_one_row(tmp_path):
    b = _copy(tmp_path)
    _edit(b, "agreement", lambda df: df.__setitem__("appendix_a_grade", "sharp"))
    d = diff_runs(RUN, b)
    assert d[["table", "row", "column", "change"]].values.tolist() == [
        ["agreement", "(every row)", "appendix_a_grade", "column only in B"]]


def test_a_moved_critical_control_and_its_kind_are_differences(tmp_path):
    """The predicted critical control is compared like an onset (a new kind of candidate, a Hopf point,
    moves it without moving any verdict). The stored run predates the column: both copies get it."""
    a, b = _copy(tmp_path, "a"), _copy(tmp_path, "b")

    def add(df):
        df["pss_critical_da_deg"] = df["pss_fold_da_deg"]
        df["pss_critical_kind"] = "fold"

    _edit(a, "agreement", add)
    _edit(b, "agreement", add)
    agreement = pd.read_parquet(a / "tables" / "agreement.parquet")
    i = int(agreement.index[agreement["pss_critical_da_deg"].notna()][0])

    def edit(df):
        df.loc[i, "pss_critical_da_deg"] = df.loc[i, "pss_critical_da_deg"] + 1.0
        df.loc[i, "pss_critical_kind"] = "hopf_subcritical"

    _edit(b, "agreement", edit)
    d = diff_runs(a, b)
    assert sorted(d["column"]) == ["pss_critical_da_deg", "pss_critical_kind"]
    assert float(d[d["column"] == "pss_critical_da_deg"].iloc[0]["change"]) == pytest.approx(1.0)


def test_missing_or_garbled_folder_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(DiffError, match="not a folder"):
        diff_runs(tmp_path / "nowhere", RUN)
    b = _copy(tmp_path)
    (b / "tables" / "agreement.parquet").write_bytes(b"not parquet")
    with pytest.raises(DiffError, match="agreement.parquet: cannot be read"):
        diff_runs(RUN, b)
    assert main(["diff", str(RUN), str(b)]) == 2
    err = capsys.readouterr().err
    assert "agreement.parquet" in err and "Traceback" not in err
    (b / "tables" / "cases.parquet").unlink()
    assert main(["diff", str(b), str(RUN)]) == 2
    assert "cases.parquet: missing" in capsys.readouterr().err

"""Console tables (pss.console_table) never cut a value: at 80 columns (key/value blocks), at 200 (one
table), between (column groups), and piped into a file as in a CI log (no width limit). The reference
values come from the Python API, printed with the six significant digits the commands promise."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import pss
from pss.console_table import NARROW, cell, render

ROOT = Path(__file__).resolve().parents[2]


def _wide_frame() -> pd.DataFrame:
    return pd.DataFrame({"study": ["fig2_3_A", "fig6_7_C"],
                         "a_long_column_name_for_the_onset_da_deg": [6.1875, 24.395572123],
                         "gravity_reason": ["at |da| = 12 deg, below the PSS jump region (22.03 deg), the runs "
                                            "end apart: p 0.722 (gravity-free) vs 0.514 (Appendix A)", "-"],
                         "p_max": [0.645252, float("nan")], "jumped": [True, False]})


def _values(df: pd.DataFrame) -> list[str]:
    return [cell(v) for col in df.columns for v in df[col] if cell(v) != "-"]


def test_cell_prints_six_significant_digits_and_missing_as_dash():
    assert cell(24.395572123) == "24.3956" and cell(6.0) == "6" and cell(-2.95349e-06) == "-2.95349e-06"
    assert cell(float("nan")) == "-" and cell(None) == "-" and cell(pd.NA) == "-" and cell(True) == "True"


@pytest.mark.parametrize("width", [40, 80, NARROW - 1])
def test_narrow_console_gets_key_value_blocks_with_every_value_whole(width):
    df = _wide_frame()
    text = render(df, width=width)
    lines = text.splitlines()
    assert all(len(line) <= width for line in lines)
    flat = " ".join(line.split(" : ", 1)[-1].strip() for line in lines)  # wrapped values joined again
    assert sum(line.startswith("study") for line in lines) == len(df)  # one block per row
    for v in _values(df):
        assert v in flat, v


def test_wide_console_gets_one_table_and_between_gets_groups():
    df = _wide_frame()
    one = render(df, width=400).splitlines()
    assert len(one) == 1 + len(df)  # header + rows
    for v in _values(df):
        assert any(v in line for line in one)
    grouped = render(df, width=120).splitlines()
    assert sum(line.startswith("study") for line in grouped) >= 2  # groups, each led by the first column
    text = "\n".join(grouped)
    for v in _values(df):
        assert v in text
    assert all(len(line) <= 120 for line in grouped if "gravity-free" not in line)  # only a cell wider
    assert render(df, width=None) == "\n".join(one)  # no limit (piped): the one table


def test_long_table_says_how_many_rows_it_leaves_out():
    df = pd.DataFrame({"i": range(100)})
    text = render(df, width=200)
    assert "40 rows not shown" in text and "--csv" in text
    assert text.splitlines()[1].strip() == "0" and text.splitlines()[-1].strip() == "99"


def _cli(argv: list[str], columns: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    if columns:
        env["COLUMNS"] = columns
    env["PYTHONPATH"] = str(ROOT)
    r = subprocess.run([sys.executable, "-m", "pss.cli", *argv], cwd=ROOT, env=env, capture_output=True,
                       text=True, check=True)  # stdout piped, as in a CI log
    return r.stdout


@pytest.mark.parametrize("columns", ["80", "200", None])
def test_critical_prints_every_number_whole(columns):
    ref = pss.critical_controls("A", de_deg=0.0, da_deg=(-30, 30))
    out = _cli(["critical", "A", "--de", "0", "--da=-30:30"], columns)
    width = int(columns) if columns else None
    if width:
        assert all(len(line) <= width for line in out.splitlines() if "Phillips" not in line)
    tokens = set(out.replace(":", " ").split())
    for v in _values(ref):
        assert v in tokens, (v, columns)
    for name in ref.columns:
        assert name in out


def test_run_console_is_wide_when_piped_and_follows_columns(monkeypatch):
    from pss.cli.common import LOG_WIDTH, run_console

    monkeypatch.delenv("COLUMNS", raising=False)
    assert run_console().width == LOG_WIDTH  # pytest captures stdout: not a terminal
    monkeypatch.setenv("COLUMNS", "80")
    assert run_console().width == 80

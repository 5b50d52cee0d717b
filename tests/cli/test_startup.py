"""The predictor commands start without pandas: it is imported only where a frame is built (``--csv``,
``.to_frame()``, the DataFrame-style access of the result objects). Each check runs in a fresh
interpreter, since this test session has pandas loaded already."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import pss
from pss.console_table import columns_of, render

ROOT = Path(__file__).resolve().parents[2]


def _fresh(code: str, tmp_path: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("COLUMNS", None)
    return subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)


def test_importing_the_api_and_a_command_loads_no_pandas(tmp_path):
    r = _fresh("import pss.cli.critical, pss.cli.solve, pss.api, pss.results, pss.console_table; import sys; "
               "assert 'pandas' not in sys.modules, 'pandas imported'", tmp_path)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("argv", [["critical", "A", "--de", "0", "--da=-30:30"], ["solve", "A", "--da", "6"]])
def test_the_predictor_commands_print_without_pandas(argv, tmp_path):
    r = _fresh(f"import sys; from pss.cli import main; code = main({argv!r}); "
               "assert code == 0, code; assert 'pandas' not in sys.modules, 'pandas imported'", tmp_path)
    assert r.returncode == 0, r.stderr
    assert "basic" in r.stdout  # the table was printed (a column both commands have)


def test_csv_and_the_dataframe_access_do_load_pandas(tmp_path):
    # the check above would pass vacuously if sys.modules never listed pandas: here it must
    r = _fresh("import sys; from pss.cli import main; "
               f"main(['solve', 'A', '--da', '6', '--csv', {str(tmp_path / 's.csv')!r}]); "
               "assert 'pandas' in sys.modules; import pss.api as a; res = a.solve('A', da_deg=6.0); "
               "assert res['p'].shape == (len(res),)", tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "s.csv").read_text().startswith("branch,p,q,r")


@pytest.mark.parametrize("width", [None, 80, 120, 200])
def test_a_result_renders_as_its_dataframe_did(width):
    # the columns path (no pandas) against the DataFrame path, the renderer's input before
    for res in (pss.solve("A", da_deg=6.0, label=True), pss.critical_controls("A", da_deg=(-30, 30)),
                pss.folds("A", da_deg=(-30, 30))):
        assert render(res, width=width) == render(res.to_frame(), width=width)


def test_columns_of_reads_mappings_arrays_and_frames_alike():
    cols = {"x": np.array([1.5, np.nan]), "ok": np.array([True, False]), "name": ["I", None]}
    assert columns_of(cols)["ok"] == [True, False] and columns_of(cols)["name"] == ["I", None]
    assert render(cols, width=200) == render(pd.DataFrame(cols), width=200)
    with pytest.raises(ValueError, match="unequal length"):
        render({"a": [1, 2], "b": [1]})

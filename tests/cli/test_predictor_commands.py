"""The predictor's command line: tables printed or written, exit code 2 on bad input."""

from __future__ import annotations

import pandas as pd

import pss
from pss.cli import main
from tests.conftest import DATA

T1 = str(DATA / "fighter_test.yaml")


def test_branches_and_folds_csv_equal_the_python_api(tmp_path):
    out = tmp_path / "b.csv"
    assert main(["branches", T1, "--de", "3", "--da=-90:90", "--csv", str(out)]) == 0
    df = pd.read_csv(out)
    ref = pss.branches(T1, de_deg=3, da_deg=(-90, 90))
    assert list(df.columns) == list(ref.columns) and len(df) == len(ref)
    out = tmp_path / "f.csv"
    assert main(["folds", T1, "--de", "3", "--da=-90:90", "--csv", str(out)]) == 0
    assert len(pd.read_csv(out)) == len(pss.folds(T1, de_deg=3, da_deg=(-90, 90))) == 4


def test_printing_commands(capsys):
    for argv in (["branches", "A"], ["folds", "A", "--da=0:30"], ["critical", "C", "--de", "3"],
                 ["solve", "B", "--da", "5", "--de", "2", "--degree", "9"]):
        assert main(argv) == 0
    out = capsys.readouterr().out
    assert "branch" in out and "basic_fold_da_deg" in out and "near_q0" in out


def test_bad_input_exits_2_with_a_message(capsys, tmp_path):
    assert main(["branches", "no-such-airplane"]) == 2
    assert main(["branches", "A", "--da=5:1"]) == 2
    assert main(["folds", "A", "--da=abc"]) == 2
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: X\nflight_condition: {speed_fps: -1}\n")
    assert main(["solve", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "no-such-airplane" in err and "LOW must be below HIGH" in err and str(bad) in err
    assert not list(tmp_path.glob("*.csv"))

"""``pss error-budget``: bad input is one line and exit 2, with nothing written (the budget itself is
measured by the campaign and ``tests/jsbsim_bridge/test_full_model_budget.py``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pss.cli import main

AIRPLANES = Path(__file__).resolve().parents[2] / "pss" / "airplanes"


@pytest.fixture(autouse=True)
def _cwd(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("PSS_TRACEBACK", raising=False)
    monkeypatch.chdir(tmp_path)


@pytest.mark.parametrize("argv, words", [
    (["f16", "--mach", "1.2"], "give --altitude-ft and --mach"),
    (["f16", "--altitude-ft", "20000", "--mach", "1.2", "--de", "40"], "within +-30 deg"),
    (["f16", "--altitude-ft", "20000", "--mach", "1.2", "--de", "0,x"], "comma list of numbers"),
    (["f16", "--altitude-ft", "20000", "--mach", "1.2", "--da-max", "0"], "--da-max"),
    (["f16", "--altitude-ft", "20000", "--mach", "1.2", "--t-end", "0.1"], "--t-end"),
    (["missing.yaml"], "missing.yaml"),
])
def test_bad_options_are_refused_before_any_work(argv, words, capsys, tmp_path):
    assert main(["error-budget", *argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_an_airplane_not_imported_from_jsbsim_is_refused(capsys, tmp_path):
    assert main(["error-budget", str(AIRPLANES / "A.yaml"), "--no-native", "--out", str(tmp_path / "out")]) == 2
    assert "imported from JSBSim" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_an_aircraft_jsbsim_does_not_have_is_refused(capsys, tmp_path):
    pytest.importorskip("jsbsim")
    assert main(["error-budget", "nosuch", "--altitude-ft", "20000", "--mach", "1.2", "--out",
                 str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "nosuch" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()

"""An unknown key in an airplane file or a campaign names the near known key (difflib), from the schema."""

from __future__ import annotations

from pathlib import Path

import pytest

from pss.airplane_file import AirplaneFile
from pss.cli import main
from pss.suggest import did_you_mean, keys_at

ROOT = Path(__file__).resolve().parents[2]


def test_keys_at_walks_the_schema():
    assert "L_da" in keys_at(AirplaneFile, ("derivatives", "x")) and "speed_fps" not in keys_at(
        AirplaneFile, ("derivatives", "x"))
    assert "speed_fps" in keys_at(AirplaneFile, ("flight_condition", "x"))
    assert did_you_mean(AirplaneFile, ("derivatives", "L_dA")) == "; did you mean 'L_da'?"
    assert did_you_mean(AirplaneFile, ("derivatives", "wingspan")) == ""  # nothing near: no guess


def test_airplane_file_typo_suggests_the_key(tmp_path, capsys):
    text = (ROOT / "pss" / "airplanes" / "A.yaml").read_text()
    assert "  L_da:" in text
    bad = tmp_path / "a.yaml"
    bad.write_text(text.replace("  L_da:", "  L_dA:"))
    assert main(["solve", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "derivatives.L_dA': unknown key; did you mean 'L_da'?" in err


@pytest.mark.parametrize("old,new,expect", [("settings:", "setings:", "setings: unknown key; did you mean 'settings'?"),
                                            ("de_deg:", "de_dge:", "de_dge: unknown key; did you mean 'de_deg'?")])
def test_campaign_typo_suggests_the_key(tmp_path, capsys, old, new, expect):
    text = (ROOT / "campaigns" / "schy_hannah_1977.yaml").read_text()
    assert old in text
    camp = tmp_path / "c.yaml"
    camp.write_text(text.replace(old, new, 1))
    assert main(["run", str(camp), "--out", str(tmp_path / "out")]) == 2
    assert expect in capsys.readouterr().err
    assert not (tmp_path / "out").exists()

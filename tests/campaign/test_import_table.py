"""The import table of a campaign's ``import_table:`` block (pss.campaign.import_table).

The expected outcomes are not the table's own: each aircraft is imported again here by the command line
(``python -m pss.cli import-jsbsim``, the user's command) and its exit code decides what the row must
say (0: imported, with or without failed checks; 2: refused with the command's own one-line reason).
c172p imports at 5,000 ft, Mach 0.15; ball is a sphere whose aerodynamics define only drag, so the
import refuses it. About 10 s on 2 busy cores (five short subprocesses).
"""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest
import yaml

pytest.importorskip("jsbsim")

from pss.campaign import import_table  # noqa: E402
from pss.campaign.runner import run_campaign  # noqa: E402
from pss.campaign.schema import CampaignError, parse_campaign  # noqa: E402
from pss.cli import main  # noqa: E402

BLOCK = {"aircraft": ["c172p", "ball"], "conditions": {"c172p": {"altitude_ft": 5000, "mach": 0.15}},
         "step_check": False, "timeout_s": 60}


def _cli_exit(aircraft, h, m, out):
    p = subprocess.run([sys.executable, "-m", "pss.cli", "import-jsbsim", aircraft, "--altitude-ft", str(h),
                        "--mach", str(m), "--no-step-check", "--out", str(out / f"{aircraft}.yaml")],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr


def test_table_matches_the_command_and_a_rerun_reuses_rows(tmp_path, monkeypatch):
    camp = tmp_path / "wheel.yaml"
    camp.write_text(yaml.safe_dump({"name": "wheel_small", "import_table": BLOCK}))
    out = tmp_path / "out"
    man = run_campaign(camp, out, report=True, recordings=False)
    df = pd.read_parquet(out / "tables" / "import_table.parquet")
    assert list(df.columns) == list(import_table.COLUMNS)
    assert list(df["aircraft"]) == ["c172p", "ball"]
    assert (out / "tables" / "import_table.csv").is_file()
    for a, h, m in (("c172p", 5000, 0.15), ("ball", 1000, 0.1)):  # ball at the table's DEFAULT-class condition
        code, err = _cli_exit(a, h, m, tmp_path / "direct")
        row = df[df["aircraft"] == a].iloc[0]
        assert int(row["exit"]) == code
        if code == 0:
            assert row["outcome"] in ("imported", "imported, checks failed")
        else:
            assert code == 2 and row["outcome"] == "refused"
            assert row["reason"] == err.strip().splitlines()[-1].replace("pss import-jsbsim: ", "")
    assert df.set_index("aircraft").loc["c172p", "outcome"] == "imported"  # the first attempt passes every check
    assert df.set_index("aircraft").loc["ball", "outcome"] == "refused"
    s = man["import_table"]["summary"]
    assert s["counts"] == {"imported": 1, "refused": 1} and s["passed"] == ["c172p"] and s["reused"] == 0
    page = (out / "index.html").read_text()
    assert "id=import-table" in page and "its aerodynamics define no" in page

    def no_run(*a, **k):
        raise AssertionError("a finished row was run again")

    monkeypatch.setattr(import_table.subprocess, "run", no_run)
    man2 = run_campaign(camp, out, report=False, recordings=False)
    assert man2["import_table"]["summary"]["reused"] == 2
    pd.testing.assert_frame_equal(pd.read_parquet(out / "tables" / "import_table.parquet"), df)


def test_a_hung_import_is_killed_and_reported(tmp_path):
    # 0.01 s cannot even start the interpreter: the import is killed, the row says hung
    r = import_table.import_once("c172p", tmp_path / "c", 0.01, False, 5000, 0.15, ("--no-step-check",))
    assert r["outcome"] == "hung" and r["exit"] is None and "killed after 0.01 s" in r["reason"]


@pytest.mark.parametrize("change, key, value", [
    ({"timeout_s": -1}, "import_table.timeout_s", "-1"),
    ({"timeout_s": "60"}, "import_table.timeout_s", "'60'"),
    ({"aircraft": ["c172p", "nosuch"]}, "import_table.aircraft[1]", "nosuch"),
    ({"aircraft": "all"}, "import_table.aircraft", "all"),
    ({"conditions": {"c172p": {"altitude_ft": 5000, "mach": 0.15, "options": ["--out", "/tmp/x"]}}},
     "import_table.conditions.c172p.options", "--out"),
    ({"conditions": {"f16": {"altitude_ft": 5000, "mach": 0.5}}}, "import_table.conditions.f16", "f16"),
    ({"step_check": "no"}, "import_table.step_check", "no"),
])
def test_bad_block_values_name_file_key_and_value(tmp_path, capsys, change, key, value):
    camp = tmp_path / "bad.yaml"
    camp.write_text(yaml.safe_dump({"name": "bad", "import_table": {**BLOCK, **change}}))
    with pytest.raises(CampaignError) as e:
        parse_campaign(yaml.safe_load(camp.read_text()), source=str(camp))
    msg = str(e.value)
    assert str(camp) in msg and key in msg and value in msg, msg
    out = tmp_path / "out"
    assert main(["run", str(camp), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and value in err, err
    assert not out.exists()

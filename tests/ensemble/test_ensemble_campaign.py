"""A campaign's ``ensemble:`` block (issue 12): `pss run` runs the declared ensemble on the campaign's engine
into <out>/ensembles/<name>/, resumes it, shows it in the report; bad blocks fail with file, key and value
(exit 2) before anything is written. One tiny run: airplane D (the cheapest with accepted members), 2
samples, one Appendix-A case, inline worker."""

from __future__ import annotations

import copy
import json

import pandas as pd
import pytest

from pss.campaign.runner import run_campaign
from pss.campaign.schema import CampaignError, parse_campaign
from pss.cli import main
from pss.ensemble import campaign as _ensemble_block  # noqa: F401 (registers the ensemble: block)
from pss.ensemble.run import run_ensemble

CAMPAIGN = {
    "name": "ens_tiny",
    "settings": {"checks": ["appendix_a"], "t_end_s": 2.0},
    "studies": [{"name": "d", "airplane": "D", "de_deg": 0, "da_range_deg": [0, 20], "cases_da_deg": [10],
                 "critical": False}],
    "ensemble": [{"airplane": "D", "n": 2, "seed": 1, "chunk": 2, "name": "D_tiny"}],
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("ensc")
    f = base / "c.yaml"
    import yaml

    f.write_text(yaml.safe_dump(CAMPAIGN))
    man = run_campaign(f, base / "out", workers=1, recordings=False)
    return f, base / "out", man


def test_ensemble_runs_into_the_run_folder_as_run_ensemble_does(run, tmp_path):
    _, out, man = run
    d = out / "ensembles" / "D_tiny"
    got = pd.read_parquet(d / "members.parquet")
    # the same ensemble run directly: the campaign passed airplane, n, seed and chunk through unchanged
    ref = run_ensemble("D", 2, 1, tmp_path / "ref", workers=1, chunk=2, jsbsim=0, critical=0, report=False,
                       show_progress=False)["members"]
    drop = [c for c in got if c.startswith("t_")]  # timings
    pd.testing.assert_frame_equal(got.drop(columns=drop), ref.drop(columns=drop))
    e = man["ensembles"][0]
    assert (e["name"], e["airplane"], e["n"], e["n_accepted"]) == ("D_tiny", "D", 2, int(got["accepted"].sum()))
    acc_row = next(r for r in e["claims"] if r["model"] == "pss")
    assert (acc_row["n"], acc_row["k"]) == (2, int(got["accepted"].sum()))
    assert json.loads((out / "manifest.json").read_text())["ensembles"][0]["name"] == "D_tiny"


def test_report_shows_the_ensemble_and_links_its_page(run):
    _, out, _ = run
    page = (out / "index.html").read_text()
    assert "id=ensembles" in page and 'href="ensembles/D_tiny/report.html"' in page
    assert (out / "ensembles" / "D_tiny" / "report.html").is_file()


def test_rerun_resumes_the_ensemble(run):
    f, out, _ = run
    chunk = next(f for f in sorted((out / "ensembles" / "D_tiny" / "cases").glob("*.json"))
                 if json.loads(f.read_text())["spec"]["stage"] == "members")
    before = chunk.stat().st_mtime_ns
    run_campaign(f, out, workers=1, recordings=False, report=False)
    assert chunk.stat().st_mtime_ns == before


def test_another_ensemble_in_the_same_folder_is_refused_before_writing(run):
    f, out, _ = run
    data = copy.deepcopy(CAMPAIGN)
    data["ensemble"][0]["seed"] = 2  # same folder name, another ensemble
    lc = parse_campaign(data, str(f), f.parent)
    before = (out / "manifest.json").stat().st_mtime_ns
    with pytest.raises(CampaignError, match=r"ensemble\[0\] \(D_tiny\): .*different ensemble"):
        run_campaign(lc, out, workers=1)
    assert (out / "manifest.json").stat().st_mtime_ns == before


@pytest.mark.parametrize("entry, where", [
    ({"airplane": "E", "n": 2}, r"ensemble\[0\]\.airplane: ensembles exist for the calibrated airplanes"),
    ({"airplane": "D", "n": 0}, r"ensemble\[0\]\.n: .*greater than or equal to 1"),
    ({"airplane": "D", "n": 2.5}, r"ensemble\[0\]\.n: must be a whole number"),
    ({"airplane": "D", "n": 2, "samples": 3}, r"ensemble\[0\]\.samples: unknown key"),
    ({"airplane": "D", "n": 2, "prior": "nope.yaml"}, r"ensemble\[0\]\.prior: cannot load prior \(value: 'nope.yaml'\)"),
    ({"airplane": "D", "n": 2, "name": "a b"}, r"ensemble\[0\]\.name: must use only letters"),
])
def test_bad_ensemble_block_names_file_key_and_value(entry, where, tmp_path):
    data = {**CAMPAIGN, "ensemble": [entry]}
    with pytest.raises(CampaignError, match=r"c\.yaml: " + where):
        parse_campaign(data, "c.yaml", tmp_path)


def test_cli_exit_2_and_nothing_written(tmp_path, capsys):
    import yaml

    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump({**CAMPAIGN, "ensemble": [{"airplane": "D", "n": -1}]}))
    try:
        code = main(["run", str(f), "--out", str(tmp_path / "o")])
    except SystemExit as stop:  # `pss run` exits from its own handler
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert str(f) in err and "ensemble[0].n" in err and "-1" in err
    assert not (tmp_path / "o").exists()


def test_a_campaign_with_an_ensemble_block_is_refused_when_pss_ensemble_is_not_loaded(tmp_path, monkeypatch):
    """The runner stands below pss.ensemble: without the registered block it names the module to import,
    before anything is written."""
    from pss.campaign import blocks

    monkeypatch.delitem(blocks._BLOCKS, "ensemble")
    import yaml

    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump(CAMPAIGN))
    with pytest.raises(CampaignError, match=r"c\.yaml: ensemble: .*pss\.ensemble\.campaign"):
        run_campaign(f, tmp_path / "out", workers=1, recordings=False)
    assert not (tmp_path / "out").exists()

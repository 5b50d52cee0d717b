"""The campaign's certified no-jump envelope (issue 15): written once, cached, shown in the report, and a
bad key refused. One airplane (A), two elevator values, a coarse tolerance and a small proof budget."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import pss
from pss.campaign.runner import run_campaign
from pss.cli import main

ENV = {"de_deg": [0, 1], "tol_deg": 2.0, "max_pieces": 100}


def _campaign(path: Path, env: dict | None = None, summary: bool = True) -> Path:
    study = {"name": "envA", "airplane": "A", "de_deg": 0, "da_range_deg": [0, 10], "critical": False,
             "certified_envelope": dict(ENV if env is None else env)}
    if summary:
        study["elevator_summary_de_deg"] = [0, 1]
        study["boundary_de_deg"] = [-1, 2]
    data = {"name": "env15", "settings": {"checks": ["gravity_free"], "t_end_s": 2.0}, "studies": [study]}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("env15")
    camp = _campaign(d / "c.yaml")
    man = run_campaign(camp, d / "out", workers=1, recordings=False)
    return d, camp, man


def test_envelope_artefact_agrees_with_direct_certificates(run):
    """The table's numbers are checked against pss.certify called directly on the boxes they claim:
    |da| <= A is certified, and the box a bisection step beyond (within tol_deg) is not."""
    d, _, man = run
    assert man["stats"]["envelopes_computed"] == 1 and man["stats"]["envelopes_reused"] == 0
    env = pd.read_parquet(d / "out" / man["pss"]["envelope"]["envA"])
    assert list(env["de_deg"]) == [0.0, 1.0]
    assert set(env["level"]) == {"basic"}
    for _, r in env.iterrows():
        A = float(r["da_max_certified_deg"])
        assert math.isfinite(A) and 0 < A <= 10
        assert pss.certify("A", da_deg=(-A, A), de_deg=r["de_deg"], max_pieces=100).status == "certified"
        if r["status"] != "certified":
            beyond = pss.certify("A", da_deg=(-A - ENV["tol_deg"], A + ENV["tol_deg"]), de_deg=r["de_deg"],
                                 max_pieces=100).status
            assert beyond != "certified"
    meta = json.loads((d / "out" / "pss" / "envelope__envA.json").read_text())
    assert meta["settings"]["de_deg"] == [0.0, 1.0] and meta["settings"]["da_max_deg"] == 10.0


def test_rerun_reuses_the_envelope_and_a_changed_key_recomputes(run, monkeypatch):
    d, camp, _ = run
    calls = []
    real = pss.api.certified_envelope
    monkeypatch.setattr(pss.api, "certified_envelope", lambda *a, **k: calls.append(a) or real(*a, **k))
    man = run_campaign(camp, d / "out", workers=1, report=False, recordings=False)
    assert calls == [] and man["stats"]["envelopes_reused"] == 1 and man["stats"]["envelopes_computed"] == 0
    # a damaged parquet (checksum differs) is not reused
    pq = d / "out" / "pss" / "envelope__envA.parquet"
    df = pd.read_parquet(pq)
    df.loc[0, "da_max_certified_deg"] = 9.0
    df.to_parquet(pq, index=False)
    man = run_campaign(camp, d / "out", workers=1, report=False, recordings=False)
    assert len(calls) == 2 and man["stats"]["envelopes_computed"] == 1
    assert pd.read_parquet(pq)["da_max_certified_deg"].iloc[0] != 9.0
    # other settings: another key, computed again (one elevator value now)
    camp2 = _campaign(d / "c2.yaml", {**ENV, "de_deg": [0]})
    man = run_campaign(camp2, d / "out", workers=1, report=False, recordings=False)
    assert len(calls) == 3 and man["stats"]["envelopes_computed"] == 1
    assert list(pd.read_parquet(pq)["de_deg"]) == [0.0]
    run_campaign(camp, d / "out", workers=1, recordings=False)  # leave the folder as the module made it


def _green_fraction(png: Path) -> float:
    """Share of pixels of the shaded band's colour: CERT_COLOR at CERT_ALPHA over white (the axes face)."""
    import matplotlib.colors as mcolors
    import matplotlib.image as mpimg

    from pss.report.figures import CERT_ALPHA, CERT_COLOR

    img = mpimg.imread(png)[..., :3] * 255
    band = 255 * (1 - CERT_ALPHA + CERT_ALPHA * np.array(mcolors.to_rgb(CERT_COLOR)))
    return float((np.abs(img - band).max(axis=-1) < 12).mean())


def test_report_shows_band_caption_and_table(run):
    d, _, man = run
    page = (d / "out" / "index.html").read_text()
    assert 'id="envelope-envA"' in page and "certified no-jump" in page.lower()
    assert "ball arithmetic" in page and "binary64" in page
    env = pd.read_parquet(d / "out" / "pss" / "envelope__envA.parquet")
    table = page.split('id="envelope-envA"', 1)[1].split("</table>", 1)[0]
    assert table.count("<tr>") == 1 + len(env)  # header + one row per elevator value
    for _, r in env.iterrows():
        assert f"{r['da_max_certified_deg']:.2f}" in table
    assert _green_fraction(d / "out" / "figures" / "summary__envA.png") > 0.01
    assert _green_fraction(d / "out" / "figures" / "boundary__envA.png") > 0.01
    assert _green_fraction(d / "out" / "figures" / "branches__envA__de0_dr0.png") == 0  # drawn on the summary
    summ = page.split('id=summary-envelope', 1)[1].split("</table>", 1)[0]
    assert summ.count("<tr>") == 1 + len(env) and 'href="#study-envA"' in summ


def test_branch_diagram_of_a_study_without_summary_is_shaded(tmp_path):
    camp = _campaign(tmp_path / "c.yaml", {"tol_deg": 2.0, "max_pieces": 100}, summary=False)
    man = run_campaign(camp, tmp_path / "out", workers=1, recordings=False)
    env = pd.read_parquet(tmp_path / "out" / man["pss"]["envelope"]["envA"])
    assert list(env["de_deg"]) == [0.0]  # default: the study's de_deg
    page = (tmp_path / "out" / "index.html").read_text()
    assert 'id="envelope-envA"' in page and "envelope-caption" in page
    assert _green_fraction(tmp_path / "out" / "figures" / "branches__envA__de0_dr0.png") > 0.01


@pytest.mark.parametrize("env, key_path, value", [
    ({"level": "extreme"}, "studies[0].certified_envelope.level", "'extreme'"),
    ({"tol_deg": "0.5"}, "studies[0].certified_envelope.tol_deg", "'0.5'"),
    ({"max_piece": 10}, "studies[0].certified_envelope.max_piece", "10"),
    ({"de_deg": [0, 120]}, "studies[0].certified_envelope", "120"),
    ({"max_pieces": 2.5}, "studies[0].certified_envelope.max_pieces", "2.5"),
])
def test_bad_envelope_key_exits_2_naming_file_key_and_value(tmp_path, capsys, env, key_path, value):
    path = _campaign(tmp_path / "bad.yaml", env)
    out = tmp_path / "out"
    try:
        code = main(["run", str(path), "--out", str(out)])
    except SystemExit as stop:
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert str(path) in err and key_path in err and value in err, err
    assert not out.exists()


def test_envelope_on_a_nonlinear_airplane_is_refused_before_writing(tmp_path, capsys):
    path = tmp_path / "nl.yaml"
    nl = str(Path(__file__).resolve().parents[1] / "data" / "nonlinear_fighter.yaml")
    path.write_text(yaml.safe_dump({"name": "nl", "studies": [
        {"name": "s", "airplane": nl, "critical": False, "certified_envelope": {"tol_deg": 1.0}}]}))
    out = tmp_path / "out"
    try:
        code = main(["run", str(path), "--out", str(out)])
    except SystemExit as stop:
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert str(path) in err and "studies[0].certified_envelope" in err and "alpha-dependent" in err, err
    assert not out.exists()

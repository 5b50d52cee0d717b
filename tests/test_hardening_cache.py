"""Regression tests of issue 16, items 4-5: a cache that cannot lie, and one run per output folder."""

from __future__ import annotations

import json
import shutil

import pandas as pd
import pytest
import yaml
from rich.console import Console

from pss.campaign.jobs import job_key
from pss.campaign.runner import run_campaign
from pss.campaign.schema import CampaignError
from pss.campaign.store import STORE_FORMAT, CaseStore, RunLock, StoreError, temp_name

from tests.campaign.test_campaign_helpers import T1


def _campaign(path):
    data = {"name": "cache", "settings": {"checks": ["gravity_free"], "t_end_s": 3.0, "dt_out_s": 0.05,
                                          "bisection_tol_deg": 2.0, "scan_step_deg": 5.0},
            "studies": [{"name": "t1", "airplane": T1, "da_range_deg": [0, 40], "cases_da_deg": [10, 30],
                         "critical": True}]}
    path.write_text(yaml.safe_dump(data))
    return path


def _run(camp, out):
    console = Console(file=open("/dev/null", "w"), width=120)
    return run_campaign(camp, out, workers=1, console=console, report=False, recordings=False)


def _tables(out):
    return {p.name: p.read_bytes() for p in sorted((out / "tables").glob("*.csv"))}


def _entries(out):
    got = {}
    for p in sorted((out / "cases").glob("*.json")):
        got.setdefault(json.loads(p.read_text())["spec"]["kind"], []).append(p)
    return got


def test_damaged_edited_and_old_entries_are_found_said_and_recomputed(tmp_path):
    camp = _campaign(tmp_path / "c.yaml")
    clean = tmp_path / "clean"
    _run(camp, clean)
    ref = _tables(clean)
    run = tmp_path / "run"
    shutil.copytree(clean, run)
    e = _entries(run)
    sims = [p for p in e["sim"] if p.with_suffix(".parquet").exists()]
    assert len(sims) >= 3 and e["onset"]
    truncated, deleted_pq, old, edited_sim = sims[0], sims[1], sims[2], sims[-1]
    truncated.write_bytes(truncated.read_bytes()[:100])
    deleted_pq.with_suffix(".parquet").unlink()
    d = json.loads(old.read_text())
    d.pop("store_format")
    old.write_text(json.dumps(d))
    d = json.loads(edited_sim.read_text())
    d["result"]["jumped"] = not d["result"]["jumped"]
    edited_sim.write_text(json.dumps(d))
    onset = e["onset"][0]
    d = json.loads(onset.read_text())
    d["result"]["onset_da_deg"] = 99.0  # the edit that used to reach the agreement table
    onset.write_text(json.dumps(d))
    (run / "cases" / "stray.json.123-abcd.tmp").write_bytes(b"junk")

    m = _run(camp, run)
    assert m["stats"]["damaged_recomputed"] == 5
    assert _tables(run) == ref  # byte-identical to the clean run: nothing edited flows through
    agr = pd.read_csv(run / "tables" / "agreement.csv")
    assert 99.0 not in agr.filter(like="onset").abs().to_numpy()


def test_store_reasons(tmp_path):
    store = CaseStore(tmp_path)
    spec = {"kind": "sim", "x": 1.0}
    key = job_key(spec)
    df = pd.DataFrame({"t": [0.0, 1.0], "p": [0.0, 0.1]})
    store.put(key, spec, {"status": "ok", "v": float("nan")}, {"case": df})
    assert store.done(key) and store.get(key)["result"]["v"] is None
    assert json.loads((store.root / f"{key}.json").read_text())["store_format"] == STORE_FORMAT
    pq = store.root / f"{key}.parquet"
    pq.write_bytes(pq.read_bytes()[:-10])
    assert not store.done(key) and "time-history" in store.damaged[key]
    with pytest.raises(StoreError, match="run again to recompute"):
        store.get(key)
    store.put(key, spec, {"status": "ok"}, {})
    other = store.root / f"{job_key({'kind': 'sim', 'x': 2.0})}.json"
    shutil.copyfile(store.root / f"{key}.json", other)  # a valid entry under another key
    assert "does not match its key" in store.check(other.stem)
    assert temp_name(pq) != temp_name(pq)  # unique per call (and the pid is in it)


def test_a_second_run_on_a_folder_in_use_gets_a_clear_message(tmp_path):
    camp = _campaign(tmp_path / "c.yaml")
    out = tmp_path / "out"
    with RunLock(out):
        with pytest.raises(CampaignError, match="another pss run .* is writing into this folder"):
            _run(camp, out)
    assert not (out / "cases").exists()

"""The execution engine: Dask gives the same tables as the process pool; a killed run resumes exactly.

Expected values are the tables of an independent, uninterrupted local run of the same campaign: the
comparison is exact (``assert_frame_equal`` with no tolerance), because every job is deterministic and
tables are assembled in plan order, whatever the executor or the interruptions.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pss.campaign.runner import run_campaign

from tests.campaign.test_campaign_helpers import tiny_campaign

REPO = Path(__file__).resolve().parents[2]


def _tables(out: Path) -> dict[str, pd.DataFrame]:
    return {n: pd.read_parquet(out / "tables" / f"{n}.parquet") for n in ("agreement", "cases")}


def _assert_same(a: dict, b: dict) -> None:
    for name in a:
        pd.testing.assert_frame_equal(a[name], b[name], check_exact=True, obj=name)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted local-pool run of the tiny campaign (2 processes)."""
    d = tmp_path_factory.mktemp("ref")
    camp = tiny_campaign(d / "tiny.yaml", n_cases=3)
    man = run_campaign(camp, d / "out", workers=2, report=False, recordings=False)
    assert man["stats"]["ran"] == man["stats"]["total"] > 0
    return camp, d / "out"


def test_dask_localcluster_gives_identical_tables(reference, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    camp, ref_out = reference
    with distributed.LocalCluster(host="127.0.0.1", n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        man = run_campaign(camp, tmp_path / "out", scheduler=cluster.scheduler_address, report=False,
                           recordings=False)
    assert man["stats"]["engine"].startswith("dask tcp://127.0.0.1")
    assert man["stats"]["ran"] == man["stats"]["total"]
    _assert_same(_tables(ref_out), _tables(tmp_path / "out"))
    assert len(_tables(ref_out)["cases"]) > 6  # explicit cases + bisection steps


def test_rerun_of_a_finished_campaign_runs_nothing(reference):
    camp, ref_out = reference
    before = _tables(ref_out)
    man = run_campaign(camp, ref_out, workers=2, report=False, recordings=False)
    assert man["stats"]["ran"] == 0 and man["stats"]["skipped"] == man["stats"]["total"]
    _assert_same(before, _tables(ref_out))


def test_killed_run_resumes_and_ends_identical(tmp_path):
    """SIGKILL a `pss run` after a few jobs are persisted; the restart skips them and ends identical."""
    camp = tiny_campaign(tmp_path / "kill.yaml", n_cases=24, t_end_s=6.0, name="kill")
    ref = run_campaign(camp, tmp_path / "ref", workers=2, report=False, recordings=False)
    total = len(list((tmp_path / "ref" / "cases").glob("*.json")))  # every simulation and search
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "pss.cli", "run", str(camp), "--out", str(out),
                             "--workers", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 120
    n_done = 0
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            n_done = len(list((out / "cases").glob("*.json"))) if (out / "cases").exists() else 0
            if n_done >= 3:
                proc.send_signal(signal.SIGKILL)
                break
            time.sleep(0.005)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(30)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read().decode()[-2000:]
    persisted = len(list((out / "cases").glob("*.json")))
    assert 3 <= persisted < total, (persisted, total)  # really killed midway
    assert not (out / "tables").exists()                # no tables from the half run
    for f in (out / "cases").glob("*.json"):            # every persisted case is complete
        rec = json.loads(f.read_text())
        assert rec["key"] == f.stem and "status" in rec["result"]

    sims_done = sum(json.loads(f.read_text())["spec"]["kind"] == "sim" for f in (out / "cases").glob("*.json"))
    man = run_campaign(camp, out, workers=2, report=False, recordings=False)
    # no finished simulation runs again: the resumed run does exactly the rest
    assert man["stats"]["sims_run"] == ref["stats"]["sims_run"] - sims_done
    assert len(list((out / "cases").glob("*.json"))) == total
    _assert_same(_tables(tmp_path / "ref"), _tables(out))


def test_engine_runs_a_scan_round_as_one_batch(tmp_path, monkeypatch):
    """The engine's batch protocol: a search that yields a list of sim specs gets back their results
    in the same order, with a duplicate inside the batch run once and a spec finished earlier reused
    (oracle: the planted verdict 'jumps iff |da| >= 7', independent of the engine)."""
    from pss.airplane_file import load_airplane
    from pss.campaign import engine, jobs
    from pss.campaign.store import CaseStore
    from tests.campaign.test_campaign_helpers import T1, planted_da_deg, planted_run, planted_verdict

    t = np.arange(0, 1.0 + 1e-9, 0.1)
    calls = []

    def sim(ap_, schedule, *a, **k):
        calls.append(planted_da_deg(schedule))
        return planted_run(ap_, t)

    def det(trajectory, schedule, window, ap_, **kw):  # kw: the shipped reference cycles
        return planted_verdict(abs(planted_da_deg(schedule)) >= 7.0)

    monkeypatch.setattr(jobs, "simulate", sim)
    monkeypatch.setattr(jobs, "judge", det)
    common = dict(airplane="T1", fingerprint="f", model="appendix_a", de_deg=0.0, dr_deg=0.0, pulse_s=None,
                  t_end_s=1.0, window_s=1.0, dt_out_s=0.1)
    specs = [jobs.sim_spec(da_deg=d, **common) for d in (3.0, 9.0, 3.0, 5.0)]
    seen = []

    def fake_steps(spec):
        got = yield specs
        seen.append([r["jumped"] for r in got])
        got = yield specs[1:2]
        seen.append([r["jumped"] for r in got])
        return {"status": "ok", "iterates": []}

    store = CaseStore(tmp_path)
    ap = load_airplane(T1)
    first = jobs.sim_spec(da_deg=5.0, **common)  # finished before the search asks for it
    engine.execute([(jobs.job_key(first), first, ap)], store, workers=1)
    monkeypatch.setattr(engine, "onset_steps", fake_steps)
    sspec = {"kind": "onset"}
    skey = jobs.job_key(sspec)  # the store checks every entry's key against its spec (issue 16)
    stats = engine.execute([], store, searches=[(skey, sspec, ap)], workers=1)
    assert seen == [[False, True, False, False], [True]]
    assert sorted(calls) == [3.0, 5.0, 9.0]  # 5 deg ran once (the first call), 3 deg once
    assert stats["sims_run"] == 2 and store.done(skey)


def test_a_worker_keeps_one_airplane_object_per_airplane():
    """Each job reaches a worker with its own unpickled airplane; run_job interns it, so that the jump
    detector's memo of fold states (keyed by object identity) serves every job of the process, as it
    does inline (issue 14). An airplane differing in one bit of one derivative is another airplane."""
    import pickle

    from pss.airplane_file import load_airplane
    from pss.campaign.jobs import _interned

    a = load_airplane("A")
    copy = pickle.loads(pickle.dumps(a))
    assert copy is not a and copy == a
    assert _interned(a) is a
    assert _interned(copy) is a
    nudged = a.with_derivatives(L_p=float(np.nextafter(a.derivatives.L_p, 0.0)))
    assert _interned(nudged) is nudged
    other = load_airplane("B")
    assert _interned(other) is other and _interned(pickle.loads(pickle.dumps(other))) is other

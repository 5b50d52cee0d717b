"""Campaign files, job keys, divergence records, the onset bisection and the agreement rule."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from pss.campaign import CampaignError, load_campaign, parse_campaign
from pss.campaign import jobs
from pss.campaign.runner import find_default_campaign
from pss.campaign.tables import _agree
from pss.cli import main

from tests.campaign.test_campaign_helpers import T1, planted_da_deg, planted_run, planted_verdict, tiny_campaign

REPO = Path(__file__).resolve().parents[2]


def _run_cli(argv) -> int:
    try:
        return main(argv)
    except SystemExit as stop:
        return stop.code


def _write(tmp_path, data, name="c.yaml"):
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return p


GOOD = {"name": "ok", "studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5]}]}


@pytest.mark.parametrize("change, key_path, value", [
    ({"studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5], "elevatr_deg": 2}]},
     "studies[0].elevatr_deg", "2"),
    ({"studies": [{"name": "s", "airplane": T1, "de_deg": [0, "two"]}]}, "studies[0].de_deg", "'two'"),
    ({"settings": {"checks": ["appendix_a", "x15"]}}, "settings.checks[1]", "'x15'"),
    ({"settings": {"t_end_s": 5, "window_s": 8}}, "settings", "window_s (8.0)"),
    ({"settings": {"input": {"shape": "pulse"}}}, "settings.input", "pulse"),
    ({"studies": [{"name": "s", "airplane": T1, "da_range_deg": [10, -10]}]}, "studies[0].da_range_deg", "[10, -10]"),
    ({"studies": [{"name": "s", "airplane": T1, "da_range_deg": [0, 10], "cases_da_deg": [20]}]},
     "studies[0]", "20"),
    ({"studies": [{"name": "s", "airplane": "no_such_airplane_Z9"}]}, "studies[0].airplane", "'no_such_airplane_Z9'"),
    # manoeuvre window and onset scan (issue 10)
    ({"settings": {"window_s": 5, "window": {"time_s": 5}}}, "settings", "window_s: 5.0"),
    ({"settings": {"t_end_s": 5, "window": {"time_s": 8}}}, "settings", "window.time_s (8.0)"),
    ({"settings": {"window": {"bank": 360}}}, "settings.window.bank", "360"),
    ({"settings": {"scan_step_deg": 0.05}}, "settings", "scan_step_deg (0.05)"),
    ({"settings": {"bisection_tol_deg": 0.0}}, "settings.bisection_tol_deg", "0.0"),
    ({"settings": {"scan_step_deg": 0.01, "bisection_tol_deg": 0.01}}, "studies[0]", "scan_step_deg 0.01"),
    # structured claims
    ({"studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5],
                   "claims": [{"da_deg": 6, "jump": True, "text": "x"}]}]}, "studies[0]", "da_deg 6.0"),
    ({"studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5],
                   "claims": [{"da_deg": 5, "jump": True, "critical_da_deg": [1, 2], "text": "x"}]}]},
     "studies[0].claims[0]", "critical_da_deg"),
    ({"studies": [{"name": "s", "airplane": T1, "critical": False,
                   "claims": [{"critical_da_deg": [1, 2], "text": "x"}]}]}, "studies[0]", "critical: true"),
    ({"studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5],
                   "claims": [{"da_deg": 5, "jump": True, "text": "x", "calibrated_by": "T1.no_such_target"}]}]},
     "studies[0].claims[0].calibrated_by", "T1.no_such_target"),
])
def test_bad_campaign_names_file_key_and_value_and_exits_2_before_writing(tmp_path, capsys, change,
                                                                          key_path, value):
    """Expected message parts are the key path and value we planted in the file (exact by construction)."""
    path = _write(tmp_path, {**GOOD, **change})
    out = tmp_path / "out"
    assert _run_cli(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and key_path in err and value in err, err
    assert not out.exists()  # nothing half-written


def test_yaml_syntax_error_and_missing_file_exit_2(tmp_path, capsys):
    bad = _write(tmp_path, "name: x\nstudies: [\n")
    assert _run_cli(["run", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "not valid YAML" in capsys.readouterr().err
    assert _run_cli(["run", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o")]) == 2
    assert "nope.yaml" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_bad_workers_and_unreachable_scheduler_exit_2_before_writing(tmp_path, capsys):
    path = tiny_campaign(tmp_path / "c.yaml")
    out = tmp_path / "out"
    assert _run_cli(["run", str(path), "--out", str(out), "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err
    # port 9 (discard) on loopback: nothing listens there in a test environment
    assert _run_cli(["run", str(path), "--out", str(out), "--scheduler", "tcp://127.0.0.1:9"]) == 2
    assert "tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not out.exists()


def test_study_override_and_defaults():
    lc = parse_campaign({"name": "x", "settings": {"t_end_s": 6},
                         "studies": [{"name": "a", "airplane": T1, "cases_da_deg": [1], "t_end_s": 3,
                                      "input": {"shape": "pulse", "duration_s": 1.0}}]})
    st = lc.campaign.studies[0].settings(lc.campaign.settings)
    assert st.t_end_s == 3 and st.window_time_s == 3 and st.window_bank_deg is None and st.input.pulse_s == 1.0
    assert st.checks == ("appendix_a", "gravity_free", "jsbsim")  # the default: all three


def test_window_alias_and_study_override():
    """window_s is the older spelling of window: {time_s}; a study's window replaces the campaign's."""
    lc = parse_campaign({"name": "x", "settings": {"t_end_s": 8, "window_s": 6},
                         "studies": [{"name": "a", "airplane": T1, "cases_da_deg": [1]},
                                     {"name": "b", "airplane": T1, "window": {"bank_deg": 360}}]})
    a, b = (s.settings(lc.campaign.settings) for s in lc.campaign.studies)
    assert (a.window_time_s, a.window_bank_deg) == (6, None)
    assert (b.window_time_s, b.window_bank_deg) == (8, 360)  # time: the run's end, bank: 360 deg


def test_claim_roles_come_from_the_airplane_provenance():
    """calibrated_by must name a fitted target of the airplane file (A's provenance lists A.fold_de0)."""
    from pss.campaign.plan import paper_claims

    lc = parse_campaign({"name": "x", "studies": [{"name": "a", "airplane": "A", "cases_da_deg": [4, 5],
                         "claims": [{"da_deg": 4, "jump": False, "text": "t", "calibrated_by": "A.fold_de0"},
                                    {"da_deg": 5, "jump": True, "text": "t"}]}]})
    assert [c.role for c in paper_claims(lc)] == ["fitted", "held_out"]


def test_shipped_campaigns_validate_when_their_airplanes_exist():
    """Every campaigns/*.yaml passes the schema; airplanes not yet shipped are the only allowed error."""
    files = sorted((REPO / "campaigns").glob("*.yaml"))
    assert files, "no campaigns shipped"
    for f in files:
        data = yaml.safe_load(f.read_text())
        try:
            load_campaign(f)
        except CampaignError as err:
            assert "cannot load airplane" in str(err), f"{f}: {err}"
        assert data["name"] == f.stem


def test_default_campaign_found_in_cwd_then_repo(tmp_path):
    assert find_default_campaign(tmp_path) == REPO / "campaigns" / "schy_hannah_1977.yaml"
    (tmp_path / "campaigns").mkdir()
    mine = tmp_path / "campaigns" / "schy_hannah_1977.yaml"
    mine.write_text("name: schy_hannah_1977\n")
    assert find_default_campaign(tmp_path) == mine


def test_job_key_is_stable_across_processes_and_tracks_the_airplane():
    """The key of a spec must not depend on the process (hash seeds) or on float noise below 1e-9 deg."""
    from pss.airplane_file import load_airplane

    ap = load_airplane(T1)
    kw = dict(airplane="T1", fingerprint=jobs.airplane_fingerprint(ap), model="appendix_a", de_deg=0.0,
              dr_deg=0.0, pulse_s=None, t_end_s=4.0, window_s=4.0, dt_out_s=0.02, degree=5)
    k = jobs.job_key(jobs.sim_spec(da_deg=5.0, **kw))
    assert k == jobs.job_key(jobs.sim_spec(da_deg=5.0 + 1e-12, **kw))
    assert k != jobs.job_key(jobs.sim_spec(da_deg=5.1, **kw))
    code = ("from pss.campaign import jobs; from pss.airplane_file import load_airplane;"
            f"ap=load_airplane({T1!r}); kw={kw!r}; kw['fingerprint']=jobs.airplane_fingerprint(ap);"
            "print(jobs.job_key(jobs.sim_spec(da_deg=5.0, **kw)))")
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={"PYTHONHASHSEED": "123", "PATH": ""}).stdout.strip()
    assert other == k
    changed = ap.with_derivatives(L_p=ap.derivatives.L_p * 1.01)
    assert jobs.airplane_fingerprint(changed) != jobs.airplane_fingerprint(ap)


def _spec(**over):
    base = dict(airplane="T1", fingerprint="f", model="appendix_a", da_deg=5.0, de_deg=0.0, dr_deg=0.0,
                pulse_s=None, t_end_s=4.0, window_s=4.0, dt_out_s=0.02, degree=5)
    return jobs.sim_spec(**{**base, **over})


def test_divergence_is_recorded_with_reason_and_time(monkeypatch):
    """A run whose states turn NaN at t = 1.5 s (planted) is 'diverged' at 1.5 s; an exception is too."""
    from pss.airplane_file import load_airplane

    ap = load_airplane(T1)
    t = np.round(np.arange(0, 4.0 + 1e-9, 0.02), 10)

    def nan_sim(ap_, *a, **k):
        x = np.zeros((7, t.size))
        x[0, t >= 1.5] = np.nan
        return planted_run(ap_, t, x)

    monkeypatch.setattr(jobs, "simulate", nan_sim)
    res, df = jobs.run_simulation(_spec(), ap)
    assert res["status"] == "diverged" and res["reason"] == "non-finite state"
    assert res["t_fail_s"] == pytest.approx(1.5, abs=1e-12)
    assert len(df) == int(round(1.5 / 0.02))  # kept up to the failure
    assert res["jumped"] is True and res["onset_s"] == res["t_fail_s"]  # inside the window: a departure

    def boom(*a, **k):
        raise RuntimeError("FGFDMExec: simulation terminated")

    monkeypatch.setattr(jobs, "simulate", boom)
    res, df = jobs.run_simulation(_spec(model="jsbsim"), ap)
    assert res["status"] == "diverged" and "FGFDMExec" in res["reason"] and df is None


@pytest.mark.parametrize("threshold, hint", [(7.3, 7.0), (7.3, None), (7.3, 25.0), (0.0, 3.0),
                                             (45.0, 10.0)])
def test_onset_bisection_finds_a_planted_threshold(monkeypatch, threshold, hint):
    """Oracle: 'jumps iff |da| >= threshold' (planted); the onset must be within tol above it, and the
    jump set is the one interval [onset, 30]. ``hint`` is a PSS candidate added to the scan points."""
    from pss.airplane_file import load_airplane

    ap = load_airplane(T1)
    t = np.arange(0, 1.0 + 1e-9, 0.1)

    def sim(ap_, schedule, *a, **k):
        return planted_run(ap_, t)

    def det(trajectory, schedule, window, ap_, **kw):  # kw: the shipped reference cycles
        return planted_verdict(abs(planted_da_deg(schedule)) >= threshold)

    monkeypatch.setattr(jobs, "simulate", sim)
    monkeypatch.setattr(jobs, "judge", det)
    for side in (1, -1):
        spec = jobs.onset_spec(side=side, da_max_deg=30.0, extra_deg=[hint], tol_deg=0.1, step_deg=1.0,
                               airplane="T1",
                               fingerprint="f", model="appendix_a", de_deg=0.0, dr_deg=0.0, pulse_s=None,
                               t_end_s=1.0, window_s=1.0, dt_out_s=0.1, degree=5)
        res = jobs.run_onset(spec, ap)
        if threshold > 30:
            assert res["status"] == "no jump" and math.isnan(res["onset_da_deg"])
            continue
        assert res["status"] == "ok"
        onset = res["onset_da_deg"] * side
        assert threshold <= onset <= threshold + 0.1 + 1e-9
        # 31 grid points (+ the hint) and 4 halvings of the 1-deg gap around the threshold
        assert res["onset_s"] == 0.5 and res["n_sims"] == len(res["iterates"]) <= 32 + 5
        assert res["single_interval"] and res["intervals_deg"] == [[side * onset, side * 30.0]]
        assert all(np.sign(it["spec"]["da_deg"]) in (0, side) for it in res["iterates"])


def test_critical_claim_rule():
    """A critical claim holds when the onset's bracket (no jump, jump] overlaps the paper's range."""
    from types import SimpleNamespace

    from pss.campaign.tables import critical_matches

    near5 = SimpleNamespace(critical_lo_deg=4.5, critical_hi_deg=5.5)
    assert critical_matches(near5, 5.0, 4.9, "ok")
    assert critical_matches(near5, 4.55, 4.45, "ok")      # the change may lie at 4.5
    assert not critical_matches(near5, 4.45, 4.35, "ok")  # the change lies below 4.45
    assert critical_matches(near5, 5.6, 5.5, "ok") is False  # (5.5, 5.6]: above the range
    assert critical_matches(near5, -5.0, -4.9, "ok")      # the negative side: magnitudes
    assert critical_matches(near5, 4.5, math.nan, "ok")   # jumps from the range start at 4.5
    assert critical_matches(near5, math.nan, math.nan, "no jump") is False
    assert critical_matches(near5, math.nan, math.nan, "no verdict") is None


def test_agreement_rule():
    """The documented rule (tables module docstring), on hand-made values."""
    assert _agree(5.0, "ok", multi=4.0, fold=6.0, auto=False, tol=2.0)        # the paper's airplane A
    assert _agree(-6.0, "ok", multi=-3.5, fold=-4.0, auto=False, tol=2.0)     # the paper's C at de = 3
    assert not _agree(9.0, "ok", multi=4.0, fold=6.0, auto=False, tol=2.0)
    assert not _agree(1.0, "ok", multi=4.0, fold=6.0, auto=False, tol=2.0)
    assert _agree(0.5, "ok", multi=4.0, fold=6.0, auto=True, tol=1.0)         # autorotation: from 0
    assert not _agree(math.nan, "no jump", multi=4.0, fold=6.0, auto=False, tol=2.0)  # fold: jump certain
    # no fold, another stable branch (the paper's D at 56 deg): a jump is possible, not certain
    assert _agree(math.nan, "no jump", multi=56.0, fold=math.nan, auto=False, tol=2.0)
    assert _agree(57.0, "ok", multi=56.0, fold=math.nan, auto=False, tol=2.0)
    assert not _agree(20.0, "ok", multi=56.0, fold=math.nan, auto=False, tol=2.0)
    # PSS predicts nothing in the range
    assert _agree(math.nan, "no jump", multi=math.nan, fold=math.nan, auto=False, tol=2.0)
    assert not _agree(10.0, "ok", multi=math.nan, fold=math.nan, auto=False, tol=2.0)
    assert _agree(math.nan, "unavailable", 4.0, 6.0, False, 2.0) is None
    assert _agree(math.nan, "no verdict", 4.0, 6.0, False, 2.0) is None


def test_a_degree_9_critical_boundary_is_refused_when_the_campaign_is_loaded(tmp_path):
    """The (de, da) critical boundary is fifth-degree by design: a study asking for it with degree 9
    (its own or the campaign's) is refused at load time, naming the key; degree 5 is accepted."""
    ok = tiny_campaign(tmp_path / "ok.yaml", extra_study={"boundary_de_deg": [-2, 2], "degree": 5})
    assert load_campaign(ok).campaign.studies[0].boundary_de_deg == (-2.0, 2.0)
    bad = tiny_campaign(tmp_path / "bad.yaml", extra_study={"boundary_de_deg": [-2, 2], "degree": 9})
    with pytest.raises(CampaignError, match=r"studies\[0\]\.boundary_de_deg: .*fifth-degree.*degree: 9"):
        load_campaign(bad)
    data = yaml.safe_load(ok.read_text())
    data["settings"]["degree"] = 9
    del data["studies"][0]["degree"]
    (tmp_path / "bad2.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(CampaignError, match="boundary_de_deg"):
        load_campaign(tmp_path / "bad2.yaml")

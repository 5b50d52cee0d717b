"""The jump map over the flight envelope (pss.campaign.jump_map) and jsbsim: studies of any aircraft.

Expected values come from outside the map's own code: the f16's aileron stop is read from its shipped
adapter file; the F-16 cannot hold level flight at Mach 0.3 and 45,000 ft (its lift cannot carry the
weight: JSBSim's trim says so on the lift axis); a predicted fold is checked with ``pss.solve`` (the
basic solution exists just below it and not just above); the native onset is the one measured in
issue 23 on a 1 deg scan refined to 0.05 deg (f16, 20,000 ft, Mach 1.2, de 0: 31.98 deg).
"""

from __future__ import annotations

import math

import pandas as pd
import pytest
import yaml

pytest.importorskip("jsbsim")

import pss  # noqa: E402
from pss.campaign.jump_map import checked_conditions, grid, run_block, run_jump_map  # noqa: E402
from pss.campaign.schema import CampaignError, parse_campaign  # noqa: E402
from pss.cli import main  # noqa: E402
from pss.jsbsim_bridge.native import adapter_dir  # noqa: E402


def _map(**kw):
    block = {"name": "m", "aircraft": "f16", "altitude_ft": [20000], "mach": [1.2], **kw}
    return parse_campaign({"name": "x", "jump_map": [block]}).campaign.jump_map[0]


def _stop_deg() -> float:
    """The f16's aileron stop from its shipped adapter file (not from the import)."""
    ad = yaml.safe_load((adapter_dir() / "f16.yaml").read_text())
    return math.degrees(max(abs(x) for x in ad["surfaces"]["fcs/aileron-pos-rad"]["clip_rad"]))


@pytest.mark.parametrize("block, where, value", [
    ({"altitude_ft": "10000:3000:1000"}, "jump_map[0].altitude_ft", "10000:3000:1000"),
    ({"mach": [0.6, 9]}, "jump_map[0].mach", "9"),
    ({"mach": [0.6, 0.6]}, "jump_map[0].mach", "0.6"),
    ({"check": [[5000, 0.6]]}, "jump_map[0]", "5000"),
    ({"bogus": 1}, "jump_map[0].bogus", "1"),
    ({"aircraft": "T99"}, "jump_map[0].aircraft", "T99"),
    ({"da_max_deg": "40"}, "jump_map[0].da_max_deg", "'40'"),
    ({"trim": {"throttle": 3}}, "jump_map[0].trim.throttle", "3"),
    ({"surface_deg": {"fcs/aileron-pos-norm": [20, -20]}}, "jump_map[0].surface_deg", "[20, -20]"),
    ({"aircraft": "F80C", "trim": {"afterburner": True}}, "jump_map[0].trim", "afterburner"),
])
def test_bad_jump_map_key_names_the_key_and_the_value(block, where, value):
    data = {"name": "x", "jump_map": [{"name": "m", "aircraft": "f16", "altitude_ft": [20000], "mach": [0.6, 1.2],
                                       **block}]}
    with pytest.raises(CampaignError) as err:
        parse_campaign(data)
    assert where in str(err.value) and value in str(err.value), str(err.value)


def test_grid_and_checked_conditions():
    b = _map(altitude_ft="0:20000:10000", mach=[1.2, 0.6], check_every=4, check=[[20000, 1.2]])
    assert grid(b) == [(0.0, 0.6), (0.0, 1.2), (10000.0, 0.6), (10000.0, 1.2), (20000.0, 0.6), (20000.0, 1.2)]
    assert checked_conditions(b) == {(0.0, 0.6), (20000.0, 0.6), (20000.0, 1.2)}


def test_jsbsim_study_of_an_aircraft_without_adapter_and_the_names_of_earlier_imports():
    # F80C has no shipped adapter: the generic import takes it (aerodynamics on all six axes)
    study = {"name": "s", "jsbsim": {"aircraft": "F80C", "altitude_ft": 10000, "mach": 0.5,
                                     "trim": {"fuel_pct": 50}, "surface_deg": {"fcs/x-pos-norm": [-20, 20]}}}
    lc = parse_campaign({"name": "x", "studies": [study]})
    assert lc.campaign.studies[0].jsbsim.uses_adapter is False
    # the default import keeps the file name it had before these keys existed
    lc = parse_campaign({"name": "x", "studies": [{"name": "s", "jsbsim": {"aircraft": "f16", "altitude_ft": 20000,
                                                                          "mach": 1.2}}]})
    assert lc.campaign.studies[0].airplane == "jsbsim_f16_h20000_M1p2"


def test_cli_bad_option_exits_2_naming_it_nothing_written(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["jump-map", "f16", "--altitude-ft", "20000", "--mach", "0.5:0.4:0.1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--mach" in err and "0.5:0.4:0.1" in err, err
    assert not out.exists()


def test_tiny_map_predicts_marks_no_trim_and_resumes(tmp_path):
    """2 x 2 conditions, no native check (one condition does not trim); about 30 s on 2 busy cores."""
    out = tmp_path / "out"
    df, s = run_jump_map("f16", [20000, 45000], [0.3, 1.2], [0], out, workers=2, alpha_deg="-4:24:4")
    assert len(df) == 4 and s["conditions"] == 4 and not df["checked"].any()
    no = df[(df["altitude_ft"] == 45000) & (df["mach"] == 0.3)].iloc[0]
    assert no["status"] == "no_trim" and "lift" in no["reason"], no["reason"]
    assert pd.isna(no["critical_da_deg"]) and pd.isna(no["reachable"])
    ok = df[df["status"] == "ok"]
    assert len(ok) >= 2, df[["altitude_ft", "mach", "status", "reason"]]
    stop = _stop_deg()
    for _, r in ok.iterrows():
        assert r["da_limit_deg"] == pytest.approx(stop, abs=1e-9)
        crit = r["critical_da_deg"]
        assert bool(r["reachable"]) == (math.isfinite(crit) and crit <= stop)
        if r["critical_kind"] == "basic fold":  # the basic solution exists below the fold, not above
            ap = pss.load_airplane(str(out / r["import_file"]))
            below = pss.solve(ap, da_deg=crit - 0.3, de_deg=0, dr_deg=0, degree=5)
            above = pss.solve(ap, da_deg=crit + 0.3, de_deg=0, dr_deg=0, degree=5)
            assert below["basic"].any() and not above["basic"].any()
        assert r["gravity_dominated"] in (True, False) and r["gravity_reason"]
    # the map at Mach 1.2, 20,000 ft (the condition of issue 23) has its fold past the 21.5 deg stop
    r = ok[(ok["altitude_ft"] == 20000) & (ok["mach"] == 1.2)].iloc[0]
    assert r["critical_kind"] == "basic fold" and r["reachable"] == False  # noqa: E712
    assert (out / "tables" / "jump_map__f16.csv").is_file() and (out / "figures" / "jump_map__f16.png").stat().st_size
    # resume: every condition comes from the store, the table is the same
    cases = sorted((out / "jump_map" / "f16" / "cases").glob("*.json"))
    stamp = {p: p.stat().st_mtime_ns for p in cases}
    df2, _ = run_jump_map("f16", [20000, 45000], [0.3, 1.2], [0], out, workers=2, alpha_deg="-4:24:4")
    assert {p: p.stat().st_mtime_ns for p in cases} == stamp
    pd.testing.assert_frame_equal(df.drop(columns="condition_s"), df2.drop(columns="condition_s"))


def test_one_native_check_at_the_condition_of_issue_23(tmp_path):
    """f16, 20,000 ft, Mach 1.2, de 0: a coarse native onset search (8 deg scan, 2 deg refinement)
    must bracket the onset issue 23 measured finely (31.98 deg): 31.98 <= onset <= 31.98 + 2 deg + the
    0.05 deg of that measurement's own refinement."""
    b = _map(check_every=1, gravity=False, scan_step_deg=8.0, bisection_tol_deg=2.0, alpha_deg="-4:24:4")
    df = run_block(b, tmp_path, workers=2)
    r = df.iloc[0]
    assert r["checked"] and r["native_status"] == "ok", r["native_reason"]
    assert 31.98 - 0.05 <= r["native_onset_da_deg"] <= 31.98 + 2.0 + 0.05
    assert r["native_minus_predicted_deg"] == pytest.approx(r["native_onset_da_deg"] - r["critical_da_deg"])


def test_campaign_block_runs_in_pss_run_and_the_report_draws_it(tmp_path):
    """A campaign of a jump_map: block alone (no studies): pss run writes the table, the manifest entry
    and the report's section with its figure."""
    from pss.campaign.runner import run_campaign

    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({"name": "map_only", "jump_map": [
        {"name": "f16_one", "aircraft": "f16", "altitude_ft": [20000], "mach": [1.2], "gravity": False,
         "alpha_deg": "-4:24:4"}]}))
    man = run_campaign(path, tmp_path / "out", workers=1, recordings=False)
    entry = man["jump_maps"][0]
    assert entry["table"] == "tables/jump_map__f16_one.parquet" and entry["summary"]["trimmed"] == 1
    page = (tmp_path / "out" / "index.html").read_text()
    assert "id=jump-maps" in page and "figures/jump_map__f16_one.png" in page
    assert (tmp_path / "out" / "figures" / "jump_map__f16_one.png").stat().st_size > 0


def no_jump_predictor(ap, de_deg, da_max_deg, degree):
    """A stand-in predictor (the seam a full-model predictor plugs into): no fold, stable throughout."""
    return {"basic_fold_da_deg": math.nan, "stability_loss_da_deg": math.nan, "first_other_stable_da_deg": math.nan,
            "first_other_stable_branch": ""}


def test_the_predictor_is_a_parameter_and_no_critical_aileron_is_not_reachable(tmp_path):
    df = run_block(_map(gravity=False, alpha_deg="-4:24:4"), tmp_path, workers=1, predictor=no_jump_predictor)
    r = df.iloc[0]
    assert r["status"] == "ok" and r["critical_kind"] == "none in range" and math.isnan(r["critical_da_deg"])
    assert r["reachable"] == False and r["predictor"].endswith("no_jump_predictor")  # noqa: E712

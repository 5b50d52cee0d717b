"""The jump map over the flight envelope (pss.campaign.jump_map) and jsbsim: studies of any aircraft.

Expected values come from outside the map's own code: the f16's aileron stop is read from its shipped
adapter file; the F-16 cannot hold level flight at Mach 0.3 and 45,000 ft (its lift cannot carry the
weight: JSBSim's trim says so on the lift axis); the extracted file's predicted fold is checked with
``pss.solve`` (the basic solution exists just below it and not just above); the full model's basic fold
at 20,000 ft, Mach 1.2, de 0 is the issue's prototype's (32.54 deg, an implementation outside the
project); the native onset is the one measured in issue 23 on a 1 deg scan refined to 0.05 deg (f16,
20,000 ft, Mach 1.2, de 0: 31.98 deg).
"""

from __future__ import annotations

import math

import numpy as np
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
    ({"predictor": "fast"}, "jump_map[0].predictor", "fast"),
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
    """2 x 2 conditions, both predictors, no native check (one condition does not trim); about 40 s on 2
    busy cores."""
    out = tmp_path / "out"
    df, s = run_jump_map("f16", [20000, 45000], [0.3, 1.2], [0], out, workers=2, alpha_deg="-4:24:4",
                         predictor_key="both")
    assert len(df) == 4 and s["conditions"] == 4 and not df["checked"].any()
    assert (df["predictor"] == "pss.campaign.jump_map.full_model_predictor").all()
    no = df[(df["altitude_ft"] == 45000) & (df["mach"] == 0.3)].iloc[0]
    assert no["status"] == "no_trim" and "lift" in no["reason"], no["reason"]
    assert pd.isna(no["critical_da_deg"]) and pd.isna(no["reachable"])
    ok = df[df["status"] == "ok"]
    assert len(ok) >= 2, df[["altitude_ft", "mach", "status", "reason"]]
    stop = _stop_deg()
    for _, r in ok.iterrows():
        assert r["da_limit_deg"] == pytest.approx(stop, abs=1e-9)
        for c_crit, c_reach, c_kind in (("critical_da_deg", "reachable", "critical_kind"),
                                        ("file_critical_da_deg", "file_reachable", "file_critical_kind")):
            crit = r[c_crit]
            if r[c_kind] == "unstable at trim":  # no critical aileron, reachability does not apply
                assert math.isnan(crit) and pd.isna(r[c_reach])
            else:
                assert bool(r[c_reach]) == (math.isfinite(crit) and crit <= stop)
        if r["critical_kind"] == "unstable at trim" or r["trim_stable"]:
            # the full model's stability at trim by central differences (steps JAC_STEPS, not the
            # continuation's forward differences): an eigenvalue in the right half-plane or none
            from pss.jsbsim_bridge.full_model import FullModel

            fm = FullModel.from_airplane(pss.load_airplane(str(out / r["import_file"])))
            growth = float(np.linalg.eigvals(fm.jacobian(np.zeros(5), (0.0, 0.0, 0.0))).real.max())
            assert (growth > 0) == (r["critical_kind"] == "unstable at trim"), growth
        crit = r["file_critical_da_deg"]
        if r["file_critical_kind"] == "basic fold":  # the file's basic solution exists below its fold, not above
            ap = pss.load_airplane(str(out / r["import_file"]))
            below = pss.solve(ap, da_deg=crit - 0.3, de_deg=0, dr_deg=0, degree=5)
            above = pss.solve(ap, da_deg=crit + 0.3, de_deg=0, dr_deg=0, degree=5)
            assert below["basic"].any() and not above["basic"].any()
        assert r["gravity_dominated"] in (True, False) and r["gravity_reason"]
    # the map at Mach 1.2, 20,000 ft (the condition of issue 23) has its fold past the 21.5 deg stop: the full
    # model's is the prototype's 32.54 deg (printed to 0.01 deg; the continuation locates it to ~1e-6 deg)
    r = ok[(ok["altitude_ft"] == 20000) & (ok["mach"] == 1.2)].iloc[0]
    assert r["critical_kind"] == "basic fold" and r["reachable"] == False  # noqa: E712
    assert r["critical_da_deg"] == pytest.approx(32.54, abs=0.02)
    assert r["file_critical_kind"] == "basic fold" and r["file_reachable"] == False  # noqa: E712
    assert s["file_predicted"] == int(ok["file_critical_da_deg"].notna().sum())
    png = out / "figures" / "jump_map__f16.png"
    assert (out / "tables" / "jump_map__f16.csv").is_file() and png.stat().st_size
    # two rows of panels (the full model's and the file's): the figure is taller than it is wide
    import matplotlib.image as mpimg

    h, w = mpimg.imread(png).shape[:2]
    assert h > w, (h, w)
    # resume: every condition comes from the store, the table is the same
    cases = sorted((out / "jump_map" / "f16" / "cases").glob("*.json"))
    stamp = {p: p.stat().st_mtime_ns for p in cases}
    df2, _ = run_jump_map("f16", [20000, 45000], [0.3, 1.2], [0], out, workers=2, alpha_deg="-4:24:4",
                          predictor_key="both")
    assert {p: p.stat().st_mtime_ns for p in cases} == stamp
    pd.testing.assert_frame_equal(df, df2)


def test_one_native_check_at_the_condition_of_issue_23(tmp_path):
    """f16, 20,000 ft, Mach 1.2, de 0, the full model's prediction (the default), its states the jump rule's
    references: a coarse native onset search (8 deg scan, 2 deg refinement, the prediction added to the
    scan) must bracket the onset issue 23 measured finely (31.98 deg): 31.98 <= onset <= 31.98 + 2 deg +
    the 0.05 deg of that measurement's own refinement."""
    b = _map(check_every=1, gravity=False, scan_step_deg=8.0, bisection_tol_deg=2.0, alpha_deg="-4:24:4")
    df = run_block(b, tmp_path, workers=2)
    r = df.iloc[0]
    assert r["references"] == "full" and r["predictor"].endswith("full_model_predictor")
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
         "alpha_deg": "-4:24:4", "predictor": "file"}]}))
    man = run_campaign(path, tmp_path / "out", workers=1, recordings=False)
    entry = man["jump_maps"][0]
    assert entry["table"] == "tables/jump_map__f16_one.parquet" and entry["summary"]["trimmed"] == 1
    assert entry["predictor"] == "pss.campaign.jump_map.extracted_predictor"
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


@pytest.fixture(scope="module")
def f16_35000_m06(tmp_path_factory):
    """The f16 imported at 35,000 ft, Mach 0.6 on the jump map's default alpha grid."""
    from pss.jsbsim_bridge.importer import import_jsbsim

    out = tmp_path_factory.mktemp("f16_35k") / "f16.yaml"
    return import_jsbsim("f16", 35000, 0.6, alpha_deg="-10:40:2", out=out, step_checks=False).airplane


def test_the_detector_at_35000_ft_mach_0p6_stays_bounded(f16_35000_m06):
    """The condition whose native check once had no verdict: the detector's Appendix-B references (the
    file's solutions at the aileron and its branch diagram) asked for one array of 432 MiB (1.9 million
    rows of the curve at once) and failed. The verdict of a run that holds the basic state must come out
    (no jump) with the detector's Python allocations below 64 MiB (tracemalloc; the bounded trace peaks
    near 13 MiB here, its caps at ~100 MB for a forced worst case)."""
    import tracemalloc

    from pss.core.simulate import jump
    from pss.core.model.inputs import Schedule
    from pss.core.simulate.integrate import Trajectory

    ap = f16_35000_m06
    da = math.radians(4.0)
    s = pss.predictor(ap).solve(da, 0.0, 0.0, degree=9)
    xb = s.state(int(np.flatnonzero(s.basic)[0]))
    t = np.arange(0.0, 10.0 + 1e-9, 0.02)
    x = np.vstack([np.repeat(xb[:, None], t.size, axis=1), xb[0] * t, np.zeros_like(t)])
    tracemalloc.start()
    try:
        v = jump.verdict(Trajectory(t, x), Schedule.from_deg(4.0, 0.0, 0.0, None), jump.Window(10.0),
                         jump.References(ap))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert v.outcome is jump.Outcome.NO_JUMP, v.reason
    assert peak < 64 * 2**20, peak / 2**20


def test_the_basic_branch_at_35000_ft_mach_0p6_turns_at_a_table_kink(f16_35000_m06):
    """f16, 35,000 ft, Mach 0.6, de 0: the full model's basic branch reaches a kink of the equations near
    6.64 deg (body alpha near 10 deg) where plain Newton cycles between the kink's two sides. The
    continuation crosses it at its corner point and finds the branch turning back there: a fold of kind
    "corner", the critical aileron. Checked independently of the continuation with plain Newton on the
    full model's rates (central differences): the basic state exists 0.05 deg below the corner, next to
    the corner's state, and from the corner's state no state is found 0.05 deg above it (the branch ends
    there, as a turning point says). The native onset there is 22.0 deg: the disagreement is measured,
    not tuned."""
    from pss.campaign.jump_map import critical_of, full_model_predictor
    from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor

    pred = full_model_predictor(f16_35000_m06, 0.0, 40.0, 5)
    assert pred["critical_kind"] != "none in range" and not pred["critical_kind"].startswith("trace stops")
    crit, kind = critical_of(pred)
    # 6.64: where the previous trace stopped (the corner is within the old smallest step of it)
    assert crit == pytest.approx(6.64, abs=0.01)
    pr = FullModelPredictor.shared(f16_35000_m06)
    c = pr.critical_controls(0.0, 0.0, (0.0, math.radians(40.0)))[0]
    assert c.critical_kind == "corner" and c.end_kind == ""
    x_c = c.x_critical
    fm = pr.model
    scale = fm.residual_scale()

    def newton(x, da, iters=40):
        for _ in range(iters):
            f = fm.rates(x, (da, 0.0, 0.0))
            if np.max(np.abs(f / scale)) < 1e-10:
                return x
            A, _ = fm.jacobian_parts(x, (da, 0.0, 0.0))
            x = x - np.linalg.solve(A, f)
            if not np.all(np.isfinite(x)) or abs(x[0]) > 20:
                return None
        return None

    with fm.session():
        below = newton(x_c, c.da_critical - math.radians(0.05))
        above = newton(x_c, c.da_critical + math.radians(0.05))
    # 0.05 rad/s: the basic state's p changes by ~0.01 rad/s over 0.05 deg of aileron here
    assert below is not None and abs(below[0] - x_c[0]) < 0.05
    assert above is None or abs(above[0] - x_c[0]) > 0.1


@pytest.fixture(scope="module")
def f16_20000_m06(tmp_path_factory):
    """The f16 imported at 20,000 ft, Mach 0.6 on the jump map's default alpha grid."""
    from pss.jsbsim_bridge.importer import import_jsbsim

    out = tmp_path_factory.mktemp("f16_20k") / "f16.yaml"
    return import_jsbsim("f16", 20000, 0.6, alpha_deg="-10:40:2", out=out, step_checks=False).airplane


def test_a_basic_trace_that_ends_at_a_step_of_the_equations_is_no_prediction(f16_20000_m06):
    """f16, 20,000 ft, Mach 0.6, de 0: the full model's basic branch reaches body alpha 0.0873 rad (5 deg)
    near 8.40 deg of aileron, where the f16's leading-edge flap switches from 0 to 15 deg (a switch in
    alpha of its FCS, not a table kink): the rates themselves jump there, so no steady state of the near
    side goes on and nothing says where the aircraft goes. The map gives no critical aileron ("trace
    stops ... (a step in the equations)"), not "none in range" and not a prediction. Checked with the
    rates evaluated directly 1e-7 rad either side of the switch at the end state."""
    from pss.campaign.jump_map import critical_of, full_model_predictor
    from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor

    pred = full_model_predictor(f16_20000_m06, 0.0, 40.0, 5)
    assert pred["critical_kind"].startswith("trace stops at 8.4") and pred["critical_kind"].endswith(
        "(a step in the equations)")
    crit, kind = critical_of(pred)
    assert math.isnan(crit) and kind == pred["critical_kind"]
    pr = FullModelPredictor.shared(f16_20000_m06)
    c = pr.critical_controls(0.0, 0.0, (0.0, math.radians(40.0)))[0]
    assert c.end_kind == "discontinuity" and math.isnan(c.da_critical)
    b = next(b for b in pr.trace(0.0, 0.0, (0.0, math.radians(40.0))).branches if b.basic)
    fm, tr = pr.model, pr.model.trim
    switch = 0.0873  # the flap switch's alpha, rad (the f16's FCS: aero/alpha-rad gt 0.0873)
    assert tr.alpha0 + b.x[-1][3] + tr.eps_rad == pytest.approx(switch, abs=1e-4)
    f = []
    for d in (-1e-7, 1e-7):
        x = b.x[-1].copy()
        x[3] = switch + d - tr.alpha0 - tr.eps_rad
        f.append(fm.rates(x, (b.da[-1], 0.0, 0.0)) / fm.residual_scale())
    # a kink changes the scaled rates by at most |J| * 2e-7 ~ 1e-5 over this interval (|J| < 70); the step
    # measured here is 6.6e-3 in the alpha-dot row
    assert np.max(np.abs(f[1] - f[0])) > 1e-3

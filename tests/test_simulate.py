"""pss.simulate (tables, units at the edge, dispatch), the CLI commands `simulate` and
`validate-paper`, and the paper cases (run when the calibrated airplanes exist)."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import numpy as np
import pandas as pd
import json

import pytest

import importlib

# the module pss.simulation (pss.simulate is its function, re-exported by pss/__init__)
sim = importlib.import_module("pss.simulation")
from pss.airplane_file import AirplaneFileError, load_airplane
from pss.cli import main
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import integrate
from pss.validation import paper_cases as pc

DATA = Path(__file__).parent / "data"
T1 = str(DATA / "fighter_test.yaml")


@pytest.fixture(scope="module")
def ap():
    return load_airplane(T1)


def test_columns_units_and_initial_trim(ap):
    """Columns per issue 4; alpha_deg is absolute (alpha0 + dalpha) so at t = 0 it is the file's
    alpha0 = 4.0 deg; theta_deg(0) = theta0; rates in rad/s equal the core's states."""
    df = sim.simulate(T1, da_deg=6.0, t_end=5.0)
    assert tuple(df.columns) == sim.COLUMNS
    assert df["alpha_deg"].iloc[0] == pytest.approx(4.0, abs=1e-12)
    assert df["theta_deg"].iloc[0] == pytest.approx(np.degrees(ap.theta0), abs=1e-12)
    tr = integrate(ap, Schedule.from_deg(6.0), 5.0)
    assert np.array_equal(df["p"].to_numpy(), tr.x[0])
    assert np.allclose(np.radians(df["beta_deg"]), tr.x[4], rtol=0, atol=1e-15)
    t, x = sim.states_of(df, ap)
    assert np.allclose(x, tr.x, rtol=0, atol=1e-13)  # the degree conversion round-trips


def test_bank_times_are_where_phi_passes_the_marks(ap):
    """attrs["bank_times"][m]: |phi| interpolated there equals m (to the interpolation's accuracy
    on a 0.01 s grid: phi is smooth, 1e-3 deg), and times increase with the mark."""
    df = sim.simulate(ap, da_deg=10.0, t_end=10.0)
    bt = df.attrs["bank_times"]
    assert set(bt) == {90.0, 180.0, 270.0, 360.0}
    assert all(np.isfinite(v) for v in bt.values())
    assert list(bt.values()) == sorted(bt.values())
    for m, tm in bt.items():
        assert abs(np.interp(tm, df["t"], df["phi_deg"]) - m) < 1e-3


def test_pulse_and_schedule_arguments(ap):
    """pulse_s gives an aileron pulse (the same as the explicit Schedule), and a schedule
    overrides da/de/dr. Expected values: the core integrator run with the equivalent schedule."""
    a = sim.simulate(ap, da_deg=8.0, pulse_s=1.0, t_end=4.0)
    s = Schedule((Channel("da", np.radians(8.0), "pulse", 0.0, 1.0),))
    b = sim.simulate(ap, schedule=s, t_end=4.0)
    pd.testing.assert_frame_equal(a.to_frame(), b.to_frame())
    with pytest.raises(ValueError, match="pulse_s"):
        sim.simulate(ap, da_deg=8.0, pulse_s=-1.0)
    with pytest.raises(ValueError, match="model must be one of"):
        sim.simulate(ap, model="nonsense")


def test_gravity_free_model_drops_weight(ap):
    """With da = 0 and a 1 deg elevator the gravity-free run has no lateral input and no weight
    term, so beta, p, r and phi stay exactly zero; the Appendix-A run too (wings level). The
    longitudinal responses differ only by the weight term's effect (nonzero, since theta moves)."""
    g = sim.simulate(ap, de_deg=1.0, model="gravity_free", t_end=3.0)
    a = sim.simulate(ap, de_deg=1.0, model="appendix_a", t_end=3.0)
    for df in (g, a):
        assert np.all(df[["p", "r", "beta_deg", "phi_deg"]].to_numpy() == 0.0)
    assert np.max(np.abs(g["alpha_deg"] - a["alpha_deg"])) > 1e-4


def test_airplane_by_name_or_path_and_bad_names(ap):
    with pytest.raises(AirplaneFileError, match="no such airplane"):
        sim.simulate("no_such_plane", da_deg=1.0)


def test_jsbsim_model_dispatches_lazily(ap, monkeypatch):
    """model="jsbsim" calls pss.jsbsim_bridge.run.run_jsbsim(ap, schedule, t_end, dt_out=..., **kw)
    and converts its rows once (jsbsim_trajectory); the frame is built from that trajectory."""
    from pss.core.simulate.integrate import Trajectory

    calls = {}
    fake = types.ModuleType("pss.jsbsim_bridge.run")

    def run_jsbsim(a, schedule, t_end, dt_out=0.01, **kw):
        calls.update(ap=a, schedule=schedule, t_end=t_end, dt_out=dt_out, kw=kw)
        return "rows", float("nan")

    def jsbsim_trajectory(data, a, model, schedule, t_div):
        assert data == "rows" and a is ap and model == "jsbsim"
        t = np.array([0.0, 0.02])
        return Trajectory(t, np.zeros((7, 2)), schedule=schedule, model=model), {"V_fps": np.full(2, 691.0)}

    fake.run_jsbsim = run_jsbsim
    fake.jsbsim_trajectory = jsbsim_trajectory
    fake.DEFAULT_RATE_HZ, fake.DEFAULT_INTEGRATOR = 100.0, "ab3"
    import pss.jsbsim_bridge as bridge  # the package itself needs no jsbsim; its runner is replaced

    monkeypatch.setattr(bridge, "run", fake)
    out = sim.simulate(ap, da_deg=5.0, t_end=3.0, model="jsbsim", dt_out=0.02, extra=1)
    assert list(out.columns) == list(sim.COLUMNS) + ["V_fps"] and out.attrs["model"] == "jsbsim"
    assert calls["ap"] is ap and calls["t_end"] == 3.0 and calls["dt_out"] == 0.02
    assert calls["schedule"] == Schedule.from_deg(5.0) and calls["kw"] == {"extra": 1}


def test_simulate_batch_matches_simulate(ap):
    """Batch (vectorised DOP853) against single runs (solve_ivp): both within ~1e-9 of the truth
    (tests/core/simulate/test_integrate.py), compared here to 1e-7 in rad/s and 1e-5 deg."""
    cases = [{"da_deg": 4.0}, {"da_deg": 9.0, "pulse_s": 1.0}, Schedule.from_deg(3.0, 1.0)]
    br = sim.simulate_batch(ap, cases, t_end=5.0)
    assert len(br) == 3
    for j, c in enumerate(cases):
        one = sim.simulate(ap, schedule=c, t_end=5.0) if isinstance(c, Schedule) else sim.simulate(ap, t_end=5.0, **c)
        two = br.frame(j)
        assert np.max(np.abs(one["p"] - two["p"])) < 1e-7
        assert np.max(np.abs(one["alpha_deg"] - two["alpha_deg"])) < 1e-5
    with pytest.raises(ValueError, match="unknown key"):
        sim.simulate_batch(ap, [{"da": 1.0}])


def test_detect_jump_on_a_frame_equals_the_core(ap):
    """detect_jump(DataFrame) converts degrees back; same verdict and onset as the core on the
    raw trajectory."""
    from pss.core.simulate import jump

    weak = ap.with_derivatives(L_p=-1.0)
    df = sim.simulate(weak, da_deg=24.0)
    j = sim.detect_jump(df)
    tr = integrate(weak, Schedule.from_deg(24.0), 10.0)
    r = jump.verdict(tr, tr.schedule, jump.Window(), jump.References(weak))
    assert j["jumped"] == r.jumped and j["onset_s"] == r.onset_s
    assert j["jumped"] and not j["branch_basic"]
    assert (j["verdict"], j["left_s"], j["arrived"]) == (r.verdict, r.left_s, r.arrived)


def test_verdict_line_says_when_it_left_what_it_reached_and_the_bank(ap):
    """The printed verdict of a jump to a stable branch (T1 with weak roll damping at 24 deg, the
    case above) names the time it left I, what it arrived at, and the bank angle, and never calls
    an unstable solution a destination; with a window ending before the onset it says so."""
    weak = ap.with_derivatives(L_p=-1.0)
    df = sim.simulate(weak, da_deg=24.0)
    j = sim.detect_jump(df)
    line = sim.verdict_line(j)
    assert line.startswith(f"JUMP at t = {j['onset_s']:.2f} s (left I at {j['left_s']:.2f} s, arrived ")
    assert f"bank {j['bank_at_onset_deg']:.0f} deg" in line and "unstable" not in line
    late = sim.detect_jump(df, window_s=0.5 * j["onset_s"])
    assert late["verdict"] == "jump_after_window" and not late["in_window"]
    assert sim.verdict_line(late).startswith("JUMP AFTER THE WINDOW at t = ")
    assert f"window ended at {0.5 * j['onset_s']:.2f} s" in sim.verdict_line(late)


# --- CLI --------------------------------------------------------------------------------------------
def test_cli_simulate_prints_summary(capsys):
    assert main(["simulate", T1, "--da", "6", "--t-end", "5"]) == 0
    out = capsys.readouterr().out
    assert "bank angle reached" in out and "no jump" in out


def test_cli_simulate_writes_csv(tmp_path, capsys):
    f = tmp_path / "run.csv"
    assert main(["simulate", T1, "--da", "6", "--pulse", "1.0", "--t-end", "3", "--csv", str(f)]) == 0
    df = pd.read_csv(f)
    assert tuple(df.columns) == sim.COLUMNS and len(df) == 301
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob("*.tmp"))  # no temporary left


@pytest.mark.parametrize("argv", [
    ["simulate", "no_such_plane", "--da", "6"],
    ["simulate", T1, "--t-end", "-1"],
    ["simulate", T1, "--t-end", "1.005"],
    ["simulate", T1, "--pulse", "0"],
    ["simulate", T1, "--da", "nan"],
    ["validate-paper", "--cases", "fig99"],
    ["validate-paper", "--models", "wind_tunnel"],
    ["validate-paper", "--models", ","],
])
def test_cli_bad_input_exits_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"pss {argv[0]}:")


def test_cli_bad_model_choice_exits_2(capsys):
    with pytest.raises(SystemExit) as e:
        main(["simulate", T1, "--model", "wind_tunnel"])
    assert e.value.code == 2


# --- the paper's cases ---------------------------------------------------------------------------------
def test_paper_cases_are_well_formed():
    """Every case quotes the paper; airplane C is mirrored (our da = -paper da); ids are unique."""
    ids = [c.case for c in pc.CASES]
    assert len(ids) == len(set(ids))
    for c in pc.CASES:
        assert c.claim.startswith('"') and f"Fig. {c.figure}" in c.claim
        assert c.da_deg == (-c.paper_da_deg if c.airplane == "C" else c.paper_da_deg)
    assert {c.figure for c in pc.CASES} == {1, 3, 5, 7, 9, 12}


def test_paper_case_table_on_a_stand_in_airplane(tmp_path):
    """The table and plot machinery on two Fig. 1 cases flown by the test airplane T1 (not A; a
    plumbing check, not a validation): one row per (case, model), the difference column says
    'DIFFERS' exactly when our window verdict disagrees with the paper's, and PNGs are written."""
    import dataclasses

    cases = [dataclasses.replace(c, airplane=T1) for c in pc.CASES if c.figure == 1]
    table, runs = pc.run_cases(cases, keep_runs=True)
    assert len(table) == 2 * len(cases)
    for _, row in table.iterrows():
        assert row["difference"].startswith("DIFFERS") == (row["in_window"] != row["paper_jumped"])
    files = pc.plot_cases(runs, tmp_path, cases)
    assert len(files) == 2 and all(f.stat().st_size > 1000 for f in files)




def _a_has_fold_before(da_deg: float) -> bool:
    """Independent precondition of Fig. 3: the PSS basic branch of A ends (folds) below da_deg."""
    from pss.core import predictor

    return predictor.basic_state(load_airplane("A"), np.radians(da_deg), 0.0, 0.0, 9) is None


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "measured disagreement with the paper, reported not tuned away: with the reconstructed airplane A "
    "the Appendix-A response at 6 deg leaves branch I only at 8.7 s and at the end of the plotted 10 s "
    "its averaged state is nearest the saddle II (p 114 deg/s, III is at 132): no arrival yet, so no jump "
    "by the issue-10 rule; run on to 15 s it arrives at III with onset 10.07 s. By eye: a slow drift that "
    "becomes a jump after the plotted run, not the jump within the roll of Fig. 3; the paper puts the "
    "critical aileron near 5 deg, this airplane's is 6.2 deg (validate-paper). strict: the day it "
    "agrees, this marker must go."))
def test_fig3_airplane_a_da6_jumps_as_the_paper_states():
    """Fig. 3: 'the critical aileron magnitude is near 5 deg, rather than 6 deg' and the jumps
    'are seen to occur', so a constant 6 deg aileron on airplane A jumps within the plotted run
    (the paper states no bank limit for Fig. 3) of the Appendix-A model. Measured against the paper's words, not our own numbers.
    Precondition (Fig. 2, checked with the predictor): A's basic branch folds below 8 deg; an
    airplane file whose calibration misses that fold cannot be expected to jump, so the test
    skips and says so (the paper-case table still records the difference)."""
    if not _a_has_fold_before(8.0):
        pytest.skip("airplane A as calibrated has no basic-branch fold below 8 deg (paper, Fig. 2: "
                    "~6 deg), so Fig. 3's jump at 6 deg cannot be expected; see validate-paper table")
    c = next(c for c in pc.CASES if c.case == "fig3_A_da6")
    row = pc.run_cases([c], models=("appendix_a",)).iloc[0]
    assert row["verdict"] == "jump", (f"paper: a jump at 6 deg; ours: {row['verdict']}, left I at "
                                      f"{row['left_s']:.2f} s, onset {row['onset_s']:.2f} s")


@pytest.mark.slow
def test_fig7_airplane_c_da10_no_jump_as_the_paper_implies():
    """Fig. 7: the new stable branch III appears at -24 deg, so at paper da = -10 deg (ours +10)
    the Appendix-A response of C must not jump."""
    c = next(c for c in pc.CASES if c.case == "fig7_C_da10")
    row = pc.run_cases([c], models=("appendix_a",)).iloc[0]
    assert not row["jumped"], row.to_dict()


def test_cli_validate_paper_is_the_paper_campaign(tmp_path, capsys):
    """`pss validate-paper` is `pss run` on the paper campaign, restricted by --cases (study names) and
    --models (checks): exit 0, the campaign's tables with the paper's claim beside each verdict, and
    the claims summary on the terminal (plumbing; the verdicts are the measurement, not asserted)."""
    out = tmp_path / "pv"
    assert main(["validate-paper", "--cases", "fig1_A_pulse", "--models", "gravity_free",
                 "--out", str(out)]) == 0
    df = pd.read_csv(out / "tables" / "cases.csv")
    assert list(df["model"]) == ["gravity_free"] * 2 and list(df["da_deg"]) == [5.0, 10.0]
    assert list(df["paper_jump"]) == [False, True] and set(df["claim_role"]) == {"held_out"}
    assert df["assumption"].str.contains("pulse length").all()
    man = json.loads((out / "manifest.json").read_text())
    assert man["claims_summary"]["gravity_free"]["held_out"]["n"] == 2
    assert "the paper's claims reproduced" in capsys.readouterr().out


def test_paper_cases_agree_with_the_campaign_claims():
    """The quick single-run cases and the campaign's claims say the same (one set of paper verdicts)."""
    from pss.campaign.schema import load_campaign

    lc = load_campaign(Path(__file__).parents[1] / "campaigns" / "schy_hannah_1977.yaml")
    claims = {}
    for s in lc.campaign.studies:
        pulse = s.settings(lc.campaign.settings).input.pulse_s
        for c in s.claims:
            if c.kind == "case":
                claims[(lc.airplanes[s.airplane].name, s.de_deg[0] if c.de_deg is None else c.de_deg,
                        c.da_deg, pulse)] = c.jump
    for c in pc.CASES:
        assert claims[(c.airplane, c.de_deg, c.da_deg, c.pulse_s)] == c.paper_jumped, c.case




def test_simulate_returns_a_result_with_its_verdict_and_the_old_frame(ap):
    """pss.simulate gives a frozen result: .to_frame() is the DataFrame of the columns (degrees),
    .trajectory the radians it was built from, .verdict the one verdict on that trajectory (the
    same as judging the trajectory directly); for one release it still answers as the DataFrame."""
    import dataclasses

    from pss.core.simulate import jump

    weak = ap.with_derivatives(L_p=-1.0)
    res = sim.simulate(weak, da_deg=24.0)
    df = res.to_frame()
    assert list(df.columns) == list(sim.COLUMNS) and len(res) == len(df) == 1001
    assert np.array_equal(res["p"].to_numpy(), res.trajectory.x[0])
    assert np.allclose(np.radians(df["alpha_deg"]) - weak.alpha0, res.trajectory.x[3], atol=1e-15)
    assert res.attrs["model"] == "appendix_a" and res.attrs["bank_times"] == df.attrs["bank_times"]
    assert res["t"].iloc[-1] == 10.0 and res.iloc[0]["p"] == 0.0
    v = res.verdict
    direct = jump.verdict(res.trajectory, Schedule.from_deg(24.0), jump.Window(), jump.References(weak))
    assert v == direct and v.outcome is jump.Outcome.JUMP
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.trajectory = None

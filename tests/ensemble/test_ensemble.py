"""pss.ensemble (issue 12): priors with sources, members table against ordinary pss.simulate, claims CI,
separation measure, resume, CLI errors, the cross-validated pick.

One tiny ensemble of airplane D (3 samples, seed 1) is shared by the tests (module fixture, inline worker):
D accepts most samples and has three claims, so it is the cheapest airplane with accepted members.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from pss.airplane_file import load_airplane
from pss.calibration import COEFFICIENTS, TABLE1
from pss.cli import main
from pss.ensemble.claims import SIM_MODELS, claims_for
from pss.prior_file import PriorError, load_prior
from pss.ensemble.run import run_ensemble
from pss.ensemble.sample import member_airplane
from pss.ensemble.tables import separation, wilson


@pytest.fixture(scope="module")
def ens_d(tmp_path_factory):
    out = tmp_path_factory.mktemp("ensD")
    res = run_ensemble("D", 3, 1, out, workers=1, chunk=2, show_progress=False, report=True)
    return res


def test_every_range_has_a_source_and_guesses_say_so():
    for a in "ABCD":
        p = load_prior(a)
        assert set(p.ranges) | set(p.derived) == set(COEFFICIENTS) | {"alpha0_deg"}
        for k, r in p.ranges.items():
            assert r.lo < r.hi and len(r.source) > 10, (a, k)
        assert "guess" in p.ranges["alpha0_deg"].source  # Table 1 gives no alpha0: every alpha0 range is a guess
    assert "Clda" in load_prior("A").derived  # A: the paper's classical estimate


def test_malformed_prior_names_file_and_key(tmp_path):
    f = tmp_path / "bad.yaml"
    src = load_prior("A").file
    f.write_text(open(src).read().replace("CYb:  {lo: -1.2, hi: -0.65", "CYb:  {lo: -0.2, hi: -0.65"))
    with pytest.raises(PriorError, match=r"bad.yaml: coefficients.CYb: .*lo <= hi"):
        load_prior("A", f)


def test_members_table_verdicts_equal_ordinary_simulate(ens_d):
    """Rebuild accepted members from the table's coefficients and rerun each claim with pss.simulate one
    by one (not the batched integrator): the jump verdicts must be the same (exact equality of booleans:
    both paths integrate the same equations with the same DOP853 tolerances)."""
    from pss.simulation import detect_jump, simulate

    m = ens_d["members"]
    acc = m[m["accepted"]]
    assert len(acc) >= 2, "the fixture needs accepted members"
    names = load_prior("D").names
    for _, row in acc.head(2).iterrows():
        ap = member_airplane("D", {"member": row["member"], **{k: row[k] for k in names}})
        # the table's dimensional derivatives are this airplane's (file names), Table 1's omegas exact
        assert math.isclose(row["L_beta"], ap.derivatives.L_beta, rel_tol=1e-12)
        assert math.isclose(ap.omega_psi, TABLE1["D"].omega_psi, rel_tol=1e-9)
        for c in claims_for("D"):
            for model in SIM_MODELS:
                df = simulate(ap, t_end=10.0, model=model, schedule=c.schedule())
                j = detect_jump(df, ap, schedule=c.schedule())
                assert bool(j["in_window"]) == bool(row[f"{c.id}__{model}__jump"]), (row["member"], c.id, model)


def test_claims_table_counts_and_wilson(ens_d):
    c, m = ens_d["claims"], ens_d["members"]
    pss_row = c[c["model"] == "pss"].iloc[0]
    assert pss_row["n"] == 3 and pss_row["k"] == int(m["accepted"].sum())
    r = c[(c["claim"] == "fig12_D_da10") & (c["model"] == "appendix_a") & (c["criterion"] == "window")].iloc[0]
    assert r["n"] == pss_row["k"]
    assert r["k"] == int(m.loc[m["accepted"], "fig12_D_da10__appendix_a__match"].astype(bool).sum())
    # Wilson score interval, closed form: k = 0 -> (0, z^2 / (n + z^2)); z = 1.959964
    z2 = 1.959963984540054 ** 2
    lo, hi = wilson(0, 10)
    assert lo == pytest.approx(0.0, abs=1e-12) and hi == pytest.approx(z2 / (10 + z2), rel=1e-9)
    assert all(math.isnan(v) for v in wilson(0, 0))


def test_separation_auc_by_hand():
    """AUC = P(x_yes > x_no): yes = {3, 4}, no = {1, 2, 3.5} -> pairs won 1+0+... counted by hand = 5/6."""
    from pss.ensemble.claims import Claim
    from pss.validation.paper_cases import CASES

    c = Claim(next(x for x in CASES if x.case == "fig12_D_da10"))
    df = pd.DataFrame({"accepted": [True] * 5, "x": [3.0, 4.0, 1.0, 2.0, 3.5],
                       "fig12_D_da10__appendix_a__match": [True, True, False, False, False]})
    s = separation(df, [c], ["x"])
    # yes 3 beats 1, 2 (not 3.5): 2; yes 4 beats 1, 2, 3.5: 3 -> 5 of 6 pairs
    assert s.iloc[0]["auc"] == pytest.approx(5 / 6)


def _first_chunk(out):
    """The store entry (JSON) of the first chunk of members of an ensemble folder."""
    import json

    for f in sorted((out / "cases").glob("*.json")):
        spec = json.loads(f.read_text())["spec"]
        if spec["stage"] == "members" and spec["chunk"] == 0:
            return f
    raise AssertionError(f"{out}: no entry of the first chunk")


def test_resume_reuses_chunks_and_refuses_another_identity(ens_d):
    out = ens_d["out"]
    chunk = _first_chunk(out)
    before = chunk.stat().st_mtime_ns
    again = run_ensemble("D", 3, 1, out, workers=1, chunk=2, show_progress=False, report=False)
    assert chunk.stat().st_mtime_ns == before
    pd.testing.assert_frame_equal(again["claims"], ens_d["claims"])
    with pytest.raises(ValueError, match="different ensemble"):
        run_ensemble("D", 3, 2, out, workers=1, chunk=2, show_progress=False, report=False)  # another seed
    # fewer samples: the first chunk (members 0, 1) is the same prefix and is reused as it is
    fewer = run_ensemble("D", 2, 1, out, workers=1, chunk=2, show_progress=False, report=False)
    assert chunk.stat().st_mtime_ns == before and len(fewer["members"]) == 2


def test_damaged_chunk_is_recomputed_to_the_same_rows(ens_d, tmp_path):
    """The chunks live in the campaign store: a chunk whose rows file was cut short fails its checksum, is
    not used, and is computed again, giving the same members table as the first run (timings aside)."""
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(ens_d["out"], out)
    rows = _first_chunk(out).with_suffix(".parquet")
    rows.write_bytes(rows.read_bytes()[:-10])
    again = run_ensemble("D", 3, 1, out, workers=1, chunk=2, show_progress=False, report=False)
    assert pd.read_parquet(rows)["member"].tolist() == [0, 1]  # rewritten whole
    t = [c for c in again["members"] if c.startswith("t_")]
    pd.testing.assert_frame_equal(again["members"].drop(columns=t), ens_d["members"].drop(columns=t))


def test_report_page_written(ens_d):
    out = ens_d["out"]
    assert (out / "report.html").is_file() and (out / "critical_aileron.png").stat().st_size > 1000
    assert "claims" in (out / "report.html").read_text().lower()


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path, capsys):
    assert main(["ensemble", "D", "--n", "0", "--out", str(tmp_path / "x")]) == 2
    assert "--n" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
    assert main(["ensemble", "D", "--prior", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "y")]) == 2
    assert not (tmp_path / "y").exists()


def test_xv_pick_writes_a_loadable_airplane_with_provenance(ens_d, tmp_path):
    from pss.ensemble.xv import pick

    s = pick("D", ens_d["out"], out_dir=tmp_path)
    ap = load_airplane(tmp_path / "D_xv.yaml")
    assert ap.name == "D_xv" and "[held out] D.fig12:" in ap.provenance and f"Member {s['member']}" in ap.provenance
    # the roles are machine-readable by the campaign (pss.campaign.plan.fitted_targets): every PSS statement
    # of pss.calibrate that is not information is fitted (the acceptance required it), no figure is
    from pss.calibration import SPECS
    from pss.campaign.plan import fitted_targets

    assert fitted_targets(ap.provenance) == {t.key for t in SPECS["D"].targets if t.kind != "info"}
    assert s["fitted"] == [] and s["pss_statements_met"]
    # the table's batched verdicts and the ordinary pss.simulate verdicts of the pick agree
    assert all(r["pick_jump"] == r["members_table_jump"] for r in s["verdicts"])


def test_simulated_critical_brackets_with_ordinary_simulate():
    """The batched grid's first jumping aileron of the shipped airplane A: the grid point below it does not
    jump within the window and the point itself does, each checked with one ordinary pss.simulate run."""
    from pss.ensemble.claims import CRITICAL_GRID, simulated_critical
    from pss.simulation import detect_jump, simulate

    ap = load_airplane("A")
    crit = simulated_critical(ap, "A")
    assert np.isfinite(crit)
    de, grid = CRITICAL_GRID["A"]
    below = grid[grid.index(crit) - 1]
    for da, want in ((below, False), (crit, True)):
        df = simulate(ap, da_deg=da, de_deg=de, t_end=10.0)
        assert bool(detect_jump(df, ap)["in_window"]) is want, da


def test_report_says_no_member_reproduces_c_fig9_when_none_is_accepted():
    """C: no sample meets its PSS statements; the report names each figure, the samples tried, the other
    samplers tried and what the model lacks (hand-made claims table: 0 of 4096 accepted)."""
    from pss.ensemble.accept import SAMPLERS_TRIED
    from pss.report.ensemble import LACKS, not_reproduced

    tab = pd.DataFrame([
        dict(claim="PSS statements (all)", figure=None, model="pss", criterion=None, paper=None, n=4096, k=0),
        dict(claim="fig9_C_de3_da6", figure="fig9", model="appendix_a", criterion="window", paper="jump", n=0, k=0),
        dict(claim="fig9", figure="fig9", model="appendix_a", criterion="window", paper="all cases", n=0, k=0)])
    lines = not_reproduced(tab, "C", SAMPLERS_TRIED["C"])
    fig9 = [x for x in lines if x.startswith("fig9:")]
    assert len(fig9) == 1 and "no member reproduces it" in fig9[0] and "4096 samples" in fig9[0]
    assert LACKS["fig9"] in fig9[0] and "269 ft/s" in fig9[0]
    assert any(SAMPLERS_TRIED["C"] in x for x in lines)


def test_ensemble_identity_follows_the_sampled_ranges_not_the_prior_files_bytes(tmp_path):
    """Editing a prior's comments keeps an ensemble resumable; moving one bound makes it another ensemble."""
    import yaml

    from pss.prior_file import prior_path
    from pss.ensemble.run import identity

    text = prior_path("fighter_1970s").read_text()
    commented = tmp_path / "p.yaml"
    commented.write_text("# an added comment\n" + text)
    same = identity("A", 8, 1, commented)["prior_ranges_sha256"]
    assert same == identity("A", 8, 1)["prior_ranges_sha256"]
    data = yaml.safe_load(text)
    data["coefficients"]["CLa"]["hi"] = 5.1  # 5.0 in the shipped prior
    moved = tmp_path / "q.yaml"
    moved.write_text(yaml.safe_dump(data))
    assert identity("A", 8, 1, moved)["prior_ranges_sha256"] != same


def test_report_imports_no_simulator_and_no_predictor():
    """pss/report/ reads run folders: none of its modules imports a simulator, the predictor, the
    calibration, the ensemble, the validation or the campaign (read from the source, imports inside
    functions included)."""
    import ast
    from pathlib import Path

    import pss

    forbidden = ("pss.simulation", "pss.api", "pss.calibration", "pss.ensemble", "pss.validation", "pss.campaign",
                 "pss.jsbsim_bridge", "pss.gravity_dominance", "pss.core.predictor", "pss.core.simulate.integrate",
                 "pss.core.polynomial.solutions", "pss.core.polynomial.branches", "pss.core.polynomial.bifurcations", "pss.core.polynomial.critical",
                 "pss.core.polynomial.curve", "pss.core.polynomial.grid", "pss.core.model.appendix_a", "pss.core.appendix_b.predictor",
                 "pss.core.model.pss_equations", "pss.core.simulate.onset", "pss.core.model.stability")
    root = Path(pss.__file__).parent
    for f in sorted((root / "report").glob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                if node.level:
                    mod = "pss." + (mod if node.level == 2 else f"report.{mod}")
                names = [mod] + [f"{mod}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            bad = [n for n in names for p in forbidden if n == p or n.startswith(p + ".")]
            assert not bad, f"{f.name}:{node.lineno} imports {bad}"

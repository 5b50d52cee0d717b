"""The full model in campaigns: the schema's ``predictor`` key, and the verdict with the full model's states
as the jump rule's references and destinations (f16, 20,000 ft, Mach 1.2, open loop, stop removed)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pss.campaign.schema import CampaignError, parse_campaign

BASE = {"name": "t", "settings": {"checks": ["appendix_a"]}}


def _study(**kw):
    return {**BASE, "studies": [{"name": "s", "de_deg": [0], "da_range_deg": [0, 10], **kw}]}


@pytest.mark.parametrize("value, match", [(["full"], "must list"), (["file", "file"], "must list"),
                                          (["file", "jsbsim"], "predictor")])
def test_predictor_key_is_checked(value, match):
    with pytest.raises(CampaignError, match=match):
        parse_campaign(_study(airplane="A", predictor=value))


def test_the_full_model_needs_a_jsbsim_study():
    with pytest.raises(CampaignError, match=r"studies\[0\]\.predictor: full needs an airplane imported from JSBSim"):
        parse_campaign(_study(airplane="A", predictor=["file", "full"]))
    assert parse_campaign(_study(airplane="A")).campaign.studies[0].predictor == ("file",)


def test_a_run_that_settles_on_a_stable_full_model_state_is_judged_a_jump_to_it(tmp_path):
    """A synthetic history: 2 s at the full model's basic state, then at its first other stable state on the
    same controls. With the full model's references the rule finds the jump and the destination; the
    states come from the full model's equations (their residuals are checked), not from the rule."""
    pytest.importorskip("jsbsim")
    from pss.campaign.jobs import judge
    from pss.core.simulate import jump
    from pss.core.model.inputs import Schedule
    from pss.core.simulate.integrate import Trajectory
    from pss.jsbsim_bridge import importer as imp
    from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor

    res = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:12:4", out=tmp_path / "f16.yaml", step_checks=False)
    ap = res.airplane
    pr = FullModelPredictor.shared(ap)
    da = math.radians(25.0)
    s = pr.solve(da, 0.0)
    other = np.flatnonzero(s.stable & ~s.basic)
    assert s.basic.sum() == 1 and len(other) >= 1
    for i in (int(np.flatnonzero(s.basic)[0]), int(other[0])):
        assert np.max(np.abs(pr.model.rates(s.state(i), (da, 0.0, 0.0)) / pr.model.residual_scale())) < 1e-9
    xb, xo = s.state(int(np.flatnonzero(s.basic)[0])), s.state(int(other[0]))
    t = np.arange(0.0, 10.0 + 1e-9, 0.02)
    x5 = np.where(t[None, :] < 2.0, xb[:, None], xo[:, None])
    phi = np.concatenate([[0.0], np.cumsum(x5[0, 1:] * np.diff(t))])
    tr = Trajectory(t, np.vstack([x5, phi, np.zeros_like(t)]))
    v = judge(tr, Schedule.from_deg(25.0, 0.0, 0.0, None), jump.Window(10.0), ap, "full")
    assert v.outcome is jump.Outcome.JUMP and 1.5 < v.onset_s < 3.0
    # the rule's own solve of the same state: Newton from another start stops anywhere below its 1e-9 scaled
    # residual (JSBSim repeats an evaluation to ~1e-14 only), so the roll rate agrees to ~1e-8 rad/s; 1e-6 is
    # still a million times below the distance to any other state (the basic state, ~2.5 rad/s away)
    assert v.target is not None and abs(v.target["p"] - xo[0]) < 1e-6 and v.target["stable"]


def test_the_original_model_is_graded_against_the_full_model_and_the_integrators_against_the_file():
    """The agreement row of a study with predictor: [file, full], from planted search results: the
    jsbsim_native onset against the full model's critical aileron, appendix_a's against the file's fold
    (the grades follow from the module docstring's rule with the default 2-deg tolerance)."""
    import pandas as pd

    from pss.campaign.plan import OnsetSearch, Plan, setting_id
    from pss.campaign.schema import Settings, Study
    from pss.campaign.tables import agreement_table

    study = Study(name="s", airplane="A", de_deg=[0], da_range_deg=[0, 40])
    sid = setting_id("s", 0.0, 0.0)
    file_c = pd.DataFrame({"candidate": [0], "side": [1], "basic_fold_da_deg": [29.72],
                           "first_other_stable_da_deg": [float("nan")], "autorotation": [False]})
    full_c = pd.DataFrame({"side": [1], "basic_fold_da_deg": [32.54], "first_other_stable_da_deg": [float("nan")],
                           "autorotation": [False], "critical_da_deg": [32.54], "critical_kind": ["fold"],
                           "critical_p": [5.28], "loss_of_stability_da_deg": [32.54],
                           "first_other_stable_branch": [""], "n_solutions_at_zero": [1]})
    onsets = {"appendix_a": 29.3, "jsbsim_native": 32.0}
    searches = [OnsetSearch("s", "A", 0.0, 0.0, 1, m, f"k_{m}", None) for m in onsets]
    results = {f"k_{m}": {"result": {"status": "ok", "onset_da_deg": v, "onset_s": 4.0, "branch": "",
                                     "intervals_deg": [[v, 40.0]], "single_interval": True}}
               for m, v in onsets.items()}

    class Store:
        def get(self, key):
            return results[key]

    plan = Plan([], searches, [], [], {sid: file_c}, {"s": Settings()}, [], [], {sid: full_c})
    camp = type("Campaign", (), {"studies": [study]})()
    row = agreement_table(plan, Store(), camp).iloc[0]
    assert row["pss_full_critical_da_deg"] == 32.54 and row["pss_fold_da_deg"] == 29.72
    # 32.0 is 2.28 deg past the file's fold (beyond the 2-deg tolerance) and 0.54 deg below the full model's
    assert row["jsbsim_native_judged_against"] == "full" and row["jsbsim_native_grade"] == "sharp"
    assert row["jsbsim_native_minus_full_critical_deg"] == pytest.approx(32.0 - 32.54)
    assert row["appendix_a_grade"] == "sharp" and "appendix_a_judged_against" not in row.index
    # without the full model's prediction the same onset disagrees with the file's fold
    plan_file = Plan([], searches, [], [], {sid: file_c}, {"s": Settings()}, [], [])
    assert agreement_table(plan_file, Store(), camp).iloc[0]["jsbsim_native_grade"] == "disagrees"

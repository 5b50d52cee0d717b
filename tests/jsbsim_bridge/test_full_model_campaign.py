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
    from pss.core import jump
    from pss.core.inputs import Schedule
    from pss.core.integrate import Trajectory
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

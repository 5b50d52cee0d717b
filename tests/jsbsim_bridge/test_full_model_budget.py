"""The error budget's decomposition: the extracted file plus the full model's ingredients; its onset
tests; and the original model judged by both.

Two identities, each against code the decomposition does not share: with no ingredient the equations are
the extracted file's, so the continuation must find the basic fold that :mod:`pss.core.appendix_b.predictor` (rows
of constant alpha, exact roots in p) finds; with all four the rates are the full model's. The onset
searches are checked against tests whose answer is known exactly; the original model's runs against the
fold of its full model (below it the run stays, well above it the run jumps, by both tests).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.core.appendix_b import predictor as appendix_b  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge.full_model import FullModel  # noqa: E402
from pss.core.simulate.onset import DEPARTING  # noqa: E402
from pss.jsbsim_bridge.full_model_budget import (INGREDIENTS, IngredientModel, NativeRuns,  # noqa: E402
                                                 departure_onset_deg, first_onset_deg, full_model_references,
                                                 propulsion_change, simulate_full_model)
from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor  # noqa: E402


@pytest.fixture(scope="module")
def f16(tmp_path_factory):
    out = tmp_path_factory.mktemp("f16c") / "f16.yaml"
    res = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:20:2", out=out, step_checks=False)
    return res.airplane, FullModel.from_import(res)


def test_no_ingredient_is_the_extracted_file(f16):
    ap, fm = f16
    rng = (0.0, math.radians(31.0))  # the file's basic fold is near 29.7 deg
    pr = FullModelPredictor(IngredientModel(fm, ap, ()), extracted=None, multistart=False)
    mine = pr.critical_controls(0.0, 0.0, rng)[0]
    ref = next(r for r in appendix_b.critical_controls(ap, 0.0, 0.0, rng, 9) if r["side"] == 1)
    # both locate the same fold of the same equations to ~1e-9 rad; 1e-6 rad covers the continuation's
    # bisection tolerance (1e-6 in scaled arclength)
    assert mine.critical_kind == "fold"
    assert mine.da_fold == pytest.approx(ref["basic_fold_da"], abs=1e-6)


def test_all_ingredients_are_the_full_model(f16):
    ap, fm = f16
    allm = IngredientModel(fm, ap, INGREDIENTS)
    assert not fm.reads_alphadot  # the f16 has no alpha-dot terms, so the identity holds at every state
    rng = np.random.default_rng(7)
    for _ in range(5):
        x = rng.normal(size=5) * [3.0, 0.5, 1.0, 0.2, 0.15]
        u = rng.normal(size=3) * 0.2
        # the same sums in another order: roundoff of the largest terms (~1e-14 of the scale)
        assert np.allclose(allm.rates(x, u) / fm.residual_scale(), fm.rates(x, u) / fm.residual_scale(),
                           rtol=0, atol=1e-11)


def test_gravity_free_step_settles_on_the_basic_state(f16):
    """Below the fold, the gravity-free step run ends at the basic PSS state of the same equations."""
    ap, fm = f16
    da = math.radians(20.0)
    run = simulate_full_model(fm, da, 0.0, t_end=10.0)
    pr = FullModelPredictor(fm, extracted=None, multistart=False)
    s = pr.solve(da, 0.0)
    x_basic = s.x[s.basic][0]
    # the slowest mode of the basic state decays within the 10 s (its eigenvalues have real parts below
    # -0.5/s here): what remains after 10 s is far below 1e-3 of the roll rate
    assert np.allclose(run.x[-1, :5], x_basic, rtol=0, atol=1e-3 * abs(x_basic[0]))


def test_first_onset_is_the_threshold_of_a_known_test():
    """A test that departs from 23.37 deg on, and one that departs on [10.2, 12.9] and again from 30: the
    search brackets each change to the tolerance and reports the first departing stretch's low end."""
    on, res = first_onset_deg(lambda d: d >= 23.37, 0.0, 40.0, step_deg=1.0, tol_deg=0.05)
    assert 23.37 <= on <= 23.37 + 0.05 + 1e-9
    on2, res2 = first_onset_deg(lambda d: 10.2 <= d <= 12.9 or d >= 30.0, 0.0, 40.0, step_deg=1.0, tol_deg=0.05)
    assert 10.2 <= on2 <= 10.25 + 1e-9 and len(res2.intervals) == 2
    assert math.isnan(first_onset_deg(lambda d: False, 0.0, 40.0, step_deg=4.0)[0])
    # an unresolved run counts as no jump within the window (pss.core.simulate.onset)
    assert 20.0 <= first_onset_deg(lambda d: True if d >= 20 else DEPARTING if d >= 15 else False,
                                   0.0, 40.0, 1.0, 0.05)[0] <= 20.05 + 1e-9


def test_departure_onset_counts_a_run_that_left_the_tables_as_departed():
    late = lambda d: 1.0 if d < 17.0 else math.nan  # from 17 deg on the runs leave the tables
    assert 17.0 <= departure_onset_deg(late, 5.0, 0.0, 30.0, 1.0, 0.05) <= 17.05 + 1e-9


def test_thrust_is_constant_at_held_speed_and_throttle(f16):
    """The budget says thrust and engine moments are no ingredient of their own because JSBSim's propulsive
    force and moment do not change with the state at the held speed and throttle: measured here at a
    state far from trim (a turbofan's thrust depends on altitude, Mach and throttle only)."""
    ap, fm = f16
    dF, dM = propulsion_change(fm, [np.array([6.0, 0.4, 0.8, 0.15, -0.12])], [(0.5, 0.0, 0.0)])
    # |thrust| ~ 1e4 lb: anything above roundoff (1e-6 of it) would be a real dependence on the state
    assert dF < 1e-2 and dM < 1e-2


def test_native_runs_stay_below_the_fold_and_jump_well_above_it(f16):
    """The original model at 24 deg of aileron (8 deg below its full model's basic fold, 32.5 deg at de 0)
    stays near its basic state; at 38 deg (5.5 deg past the fold, no basic state) it jumps, by the jump rule
    with the full model's references and by the rule-free test (late p above the fold's p + 1 rad/s)."""
    ap, fm = f16
    pr = FullModelPredictor(fm, extracted=ap, multistart=False)
    crit = pr.critical_controls(0.0, 0.0, (0.0, math.radians(40.0)))[0]
    assert crit.critical_kind == "fold" and 31.5 < math.degrees(crit.da_critical) < 33.5
    thr = crit.p_critical + 1.0
    runs = NativeRuns(ap, 0.0, 10.0, full_model_references(ap, pr))
    assert runs.jumps(24.0) is False and runs.late_p(24.0) < thr
    assert runs.jumps(38.0) is True and runs.late_p(38.0) > thr


def test_a_campaign_asks_one_budget_per_elevator_with_its_own_native_onset():
    """``error_budget: true`` needs the full model; each elevator's request carries the campaign's own
    jsbsim_native onset (the budget does not search it again), NaN where the search found no jump."""
    import pandas as pd

    from pss.campaign import error_budget as ceb
    from pss.campaign.schema import CampaignError, parse_campaign

    study = {"name": "f16", "jsbsim": {"aircraft": "f16", "altitude_ft": 20000, "mach": 1.2}, "de_deg": [-2, 0],
             "da_range_deg": [0, 40], "error_budget": True}
    base = {"name": "t", "settings": {"checks": ["gravity_free", "jsbsim_native"], "window": {"time_s": 8.0}}}
    with pytest.raises(CampaignError, match=r"studies\[0\]\.error_budget: .*predictor: \[file, full\]"):
        parse_campaign({**base, "studies": [study]})
    lc = parse_campaign({**base, "studies": [{**study, "predictor": ["file", "full"]}]})
    agr = pd.DataFrame({"study": ["f16", "f16", "f16"], "de_deg": [-2.0, 0.0, 0.0], "dr_deg": [0.0] * 3,
                        "side": [1, 1, -1], "jsbsim_native_onset_da_deg": [30.1, math.nan, 5.0]})
    reqs = ceb.requests(lc, agr)
    assert [(r["de_deg"], r["da_max_deg"], r["t_end_s"]) for r in reqs] == [(-2.0, 40.0, 8.0), (0.0, 40.0, 8.0)]
    assert reqs[0]["native_jump_deg"] == 30.1 and math.isnan(reqs[1]["native_jump_deg"])

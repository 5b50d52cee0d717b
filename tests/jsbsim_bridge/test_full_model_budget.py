"""The error budget's decomposition: the extracted file plus the full model's ingredients.

Two identities, each against code the decomposition does not share: with no ingredient the equations are
the extracted file's, so the continuation must find the basic fold that :mod:`pss.core.appendix_b` (rows
of constant alpha, exact roots in p) finds; with all four the rates are the full model's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.core import appendix_b  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge.full_model import FullModel  # noqa: E402
from pss.jsbsim_bridge.full_model_budget import INGREDIENTS, IngredientModel, simulate_full_model  # noqa: E402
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

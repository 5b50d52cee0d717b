"""Branches of the f16's full model (20,000 ft, Mach 1.2, open loop, aileron stop removed): the basic
branch on a coarse continuation (seeded from the trim only), its fold and its loss of stability.

The fold and the Hopf point are checked by computations the locating code does not make: two
solutions that merge at the fold (Newton at fixed aileron just below it), none just above it, and
eigenvalues from central differences with other steps on the two sides of the Hopf point. The
prototype's figures are those of issue 23 (an independent implementation, outside the project).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.core.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge import native as nv  # noqa: E402
from pss.jsbsim_bridge.full_model import FullModel  # noqa: E402
from pss.jsbsim_bridge.full_model_branches import Continuation  # noqa: E402
from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor  # noqa: E402


@pytest.fixture(scope="module")
def f16(tmp_path_factory):
    out = tmp_path_factory.mktemp("f16b") / "f16.yaml"
    res = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:12:4", out=out, step_checks=False)
    # seeded from the trim only: the CI test traces the basic branch alone
    pr = FullModelPredictor(FullModel.from_import(res), extracted=None, multistart=False)
    pr.native = nv.NativeModel.from_import(res)
    return pr


RANGE = (0.0, math.radians(40.0))


def _newton(fm, x, da, iters=60):
    """Plain Newton at fixed controls with the central-difference Jacobian (not the continuation's)."""
    u = (da, 0.0, 0.0)
    scale = fm.residual_scale()
    for _ in range(iters):
        f = fm.rates(x, u)
        if np.max(np.abs(f / scale)) < 1e-10:
            return x
        A, _ = fm.jacobian_parts(x, u)
        x = x - np.linalg.solve(A, f)
        if not np.all(np.isfinite(x)) or abs(x[0]) > 20:
            return None
    return None


def test_basic_fold_de0_is_a_turning_point_where_two_solutions_merge(f16):
    crit = f16.critical_controls(0.0, 0.0, RANGE)[0]
    assert crit.critical_kind == "fold" and crit.fold_kind == "fold"
    # the prototype: 32.54 deg (printed to 0.01 deg); the same fold, located to ~1e-6 here
    assert math.degrees(crit.da_fold) == pytest.approx(32.54, abs=0.02)
    bs = f16.branches(0.0, 0.0, RANGE)
    fold = next(f for f in bs.folds if f.branch == 0 and f.kind == "fold")
    assert fold.residual < 1e-8
    cont = Continuation(f16.model, 0.0, 0.0)
    fm = f16.model

    def dist(x):
        return float(np.linalg.norm((x - fold.x) / cont.w[:5]))

    with fm.session():
        J, _ = cont.jac(np.append(fold.x / cont.w[:5], fold.da))
        null = np.linalg.svd(J[:, :5])[2][-1] * cont.w[:5]  # the direction in which the two solutions part
        null *= 0.005 / np.linalg.norm(null / cont.w[:5])
        below = {dd: [_newton(fm, fold.x + s * null, fold.da - math.radians(dd)) for s in (-1, 1)]
                 for dd in (0.002, 0.01)}
        above = [_newton(fm, fold.x + s * null, fold.da + math.radians(0.002)) for s in (-1, 0, 1)]
    d = {}
    for dd, (xa, xb) in below.items():
        assert xa is not None and xb is not None
        # two distinct solutions, one on each side of the fold, about equally far from it
        assert np.linalg.norm((xa - xb) / cont.w[:5]) > 1.5 * max(dist(xa), dist(xb))
        d[dd] = 0.5 * (dist(xa) + dist(xb))
    # a quadratic fold: the two solutions part as sqrt(da_fold - da); 5x the aileron distance gives
    # sqrt(5) = 2.236x the state distance, to O(sqrt(da)) ~ 1 % at these distances (10 % allowed)
    assert d[0.01] / d[0.002] == pytest.approx(math.sqrt(5.0), rel=0.1)
    # above the fold no solution is near it: the nearest lies beyond the corner that follows the fold
    # (0.012 away in these units), not at the sqrt(0.002 deg) distance of a solution through the fold
    assert all(x is None or dist(x) > 2 * d[0.002] for x in above)


def test_basic_branch_de_plus2_loses_stability_at_a_hopf_point_without_a_fold(f16):
    de = math.radians(2.0)
    crit = f16.critical_controls(de, 0.0, RANGE)[0]
    assert math.isnan(crit.da_fold) and crit.critical_kind.startswith("hopf")
    # the issue's prototype: "no fold up to 45 deg but loses stability at 36.13 deg, where a complex pair
    # crosses the axis at a table breakpoint": printed to 0.01 deg
    assert math.degrees(crit.da_critical) == pytest.approx(36.13, abs=0.02)
    bs = f16.branches(de, 0.0, RANGE)
    h = next(h for h in bs.hopf if h.branch == 0 and abs(h.da - crit.da_critical) < 1e-12)
    b = bs.branches[0]
    fm = f16.model
    # the pair crosses at a table breakpoint (body alpha = 0): take the nearest points of the branch on
    # either side whose alpha is more than 3 central-difference steps (1e-3 rad) from it, so that the
    # central differences do not straddle it
    far = np.abs(b.x[:, 3] - h.x[3]) > 3e-3
    before = max(k for k in range(h.index) if far[k])
    after = min(k for k in range(h.index, len(b.da)) if far[k])
    sides = []
    for k in (before, after):
        ev = np.linalg.eigvals(fm.jacobian(b.x[k], (b.da[k], de, 0.0)))
        cx = ev[np.abs(ev.imag) > 1e-6]
        sides.append(cx.real.max())
    assert sides[0] < 0 < sides[1]
    assert b.stable[before:h.index].all() and not b.stable[h.index:after + 1].any()


def test_solve_returns_the_basic_state_of_the_branch(f16):
    da = math.radians(20.0)
    s = f16.solve(da, 0.0)
    assert s.basic.sum() == 1
    x = s.x[s.basic][0]
    r = f16.model.rates(x, (da, 0.0, 0.0)) / f16.model.residual_scale()
    assert np.max(np.abs(r)) < 1e-9 and s.stable[s.basic][0]
    df = s.to_frame()
    assert list(df.columns)[:3] == ["branch", "basic", "p"]
    # the same solve again: JSBSim repeats an evaluation to ~1e-14 only (its roundoff depends on the state
    # it was set from), so the Newton iterates may differ below its 1e-9 residual tolerance
    assert np.allclose(f16.basic_state(da, 0.0), x, rtol=0, atol=1e-9)


@pytest.mark.parametrize("de_deg", [-2.0, 0.0])
def test_the_original_model_departs_within_1_deg_of_the_full_model_fold(f16, de_deg):
    """Issue 23's target, checked in the original JSBSim model (open loop, speed held, with gravity): no
    departure 1 deg below the predicted fold, a departure 1 deg above it. Departure: the rule-free test,
    late roll rate (mean of the last 2 s of a 10-s step) above the fold's roll rate + 1 rad/s."""
    de = math.radians(de_deg)
    crit = f16.critical_controls(de, 0.0, RANGE)[0]
    assert crit.critical_kind == "fold"
    late = {}
    for off in (-1.0, 1.0):
        df = f16.native.simulate(Schedule.from_deg(math.degrees(crit.da_critical) + off, de_deg, 0.0, None), 10.0)
        late[off] = float(df[df["t"] >= 8.0]["p"].mean())
    assert late[-1.0] < crit.p_critical + 1.0 < late[1.0]

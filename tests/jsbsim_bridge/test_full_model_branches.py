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

from pss.core.model.inputs import Schedule  # noqa: E402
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
    bs = f16.trace(0.0, 0.0, RANGE)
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
    bs = f16.trace(de, 0.0, RANGE)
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


# --- behind the predictor interface -----------------------------------------------------------------
def test_the_full_model_is_a_predictor_and_refuses_the_polynomial_capabilities(f16):
    from pss.core.errors import NotSupported
    from pss.core.interface import CAPABILITIES, Predictor

    assert isinstance(f16, Predictor)
    assert not any(f16.supports(c) for c in CAPABILITIES)
    for call in (lambda: f16.phillips_rates(), lambda: f16.certify(0, 0, 0),
                 lambda: f16.critical_boundary((-0.1, 0.1)), lambda: f16.solve(0.1, 0.0, jacobian_kind="eq17"),
                 lambda: f16.cycles(0.0, 0.0, (0.0, 0.5)), lambda: f16.stable_cycles(0.3, 0.0)):
        with pytest.raises(NotSupported):
            call()


def test_solve_is_a_core_solution_list_numbered_like_the_branch_diagram(f16):
    from pss.core.polynomial.solutions import Solutions as CoreSolutions

    da = math.radians(20.0)
    s = f16.solve(da, 0.0)
    assert isinstance(s, CoreSolutions) and len(s) == len(s.p) >= 1
    i = int(np.flatnonzero(s.basic)[0])
    # the basic state is a root of the full model's equations (independent of the continuation's scaling)
    r = f16.model.rates(s.state(i), (da, 0.0, 0.0)) / f16.model.residual_scale()
    assert np.max(np.abs(r)) < 1e-9
    # its segment is the one the labels call I, and the one of the solution at da = 0 nearest the trim
    assert f16.labels(0.0, 0.0)[int(s.segment[i])] == "I"
    s0 = f16.solve(0.0, 0.0)
    j = int(np.argmin(np.abs(s0.p)))
    assert s0.basic[j] and abs(s0.p[j]) < 1e-6  # no aileron, no roll: the trim itself


def test_branch_set_has_the_interface_fields_and_the_basic_fold_joins_I_to_II(f16):
    bs = f16.branches(0.0, 0.0, RANGE)
    crit = f16.critical_controls(0.0, 0.0, RANGE)[0]
    pts, folds, curve = bs.points, bs.folds, bs.curve
    for k in ("segment", "da", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "max_real_eig"):
        assert len(pts[k]) == len(pts["p"]) > 0
    for k in ("p", "da", "q", "r", "beta", "dalpha", "seg_a", "seg_b", "min_abs_eig", "near_q0"):
        assert len(folds[k]) == len(folds["da"])
    for k in ("p", "da", "segment", "omega", "q", "r", "beta", "dalpha"):
        assert len(bs.hopf[k]) == len(bs.hopf["da"])
    assert np.all((pts["da"] >= RANGE[0]) & (pts["da"] <= RANGE[1]))
    # the basic fold ends segment I and begins the segment it folds into, which pss.core.labels calls II
    j = int(np.argmin(np.abs(folds["da"] - crit.da_fold)))
    assert folds["da"][j] == crit.da_fold
    assert curve.basic_segment in (folds["seg_a"][j], folds["seg_b"][j])
    other = folds["seg_b"][j] if folds["seg_a"][j] == curve.basic_segment else folds["seg_a"][j]
    assert bs.labels[curve.basic_segment] == "I" and bs.labels[int(other)] == "II"
    # at the fold the 5 x 5 Jacobian is singular; the stability matrix (E^-1 A) is too, E being regular
    assert folds["min_abs_eig"][j] < 1e-3
    # every point of segment I below the fold is stable (the basic branch loses stability at the fold)
    on_I = (pts["segment"] == curve.basic_segment) & (pts["da"] < crit.da_fold - 1e-6)
    assert pts["stable"][on_I].all()


def test_critical_controls_answer_with_the_core_keys(f16):
    from pss.core.appendix_b import predictor as appendix_b

    crit = f16.critical_controls(0.0, 0.0, RANGE)[0]
    assert crit["side"] == 1 and crit["basic_fold_da"] == crit.da_fold
    assert crit["critical_da"] == crit.da_critical and crit["basic_fold_p"] == crit.p_critical
    # one solution at da = 0 (the trim): no autorotation
    assert crit["n_solutions_at_zero"] == 1 and crit["autorotation"] is False
    # the keys every other predictor's rows have (Appendix B's rows for the file of the same aircraft)
    ap = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:12:4", step_checks=False).airplane
    ref = appendix_b.critical_controls(ap, 0.0, 0.0, (0.0, math.radians(10.0)), 9)[0]
    assert set(ref) <= set(crit)

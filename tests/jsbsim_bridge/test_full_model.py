"""The full-model evaluator: JSBSim's own forces and moments in the pseudosteady equations.

The references are independent of the evaluator's code path: JSBSim's own trim accelerations (the
same moments reached through ``do_trim``), and the importer's derivative extraction, which differences
the same model through its own probe with its own, larger steps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge.full_model import FullModel, derivative_table, trim_check  # noqa: E402


@pytest.fixture(scope="module")
def f16(tmp_path_factory):
    out = tmp_path_factory.mktemp("f16") / "f16.yaml"
    res = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:12:2", out=out, step_checks=False)
    return res, FullModel.from_import(res)


def test_trim_is_a_root(f16):
    res, fm = f16
    chk = trim_check(fm)
    # p-, q-, r-dot at zero rates are the moments over the inertias: JSBSim's own accelerations of its
    # trim are the same numbers reached through do_trim; 1e-12 rad/s^2 is roundoff on moments of 1e6 lb ft
    assert np.allclose(chk.residual[:3], chk.jsbsim_accelerations, rtol=0, atol=1e-12)
    # do_trim stops at |qdot| ~ 1e-6 rad/s^2 and |wdot| ~ 1e-4 ft/s^2 (alpha-dot ~ wdot / V ~ 1e-7 1/s);
    # scaled by qbar S c / Iy (~60 rad/s^2) and g / V (0.026 1/s) both are below 1e-5
    assert np.max(np.abs(chk.scaled)) < 1e-5
    assert fm.trim.alpha0 == pytest.approx(res.airplane.alpha0, abs=1e-12)
    assert np.allclose(fm.trim.I, [res.airplane.Ix, res.airplane.Iy, res.airplane.Iz], rtol=1e-12)



def test_the_native_trims_engine_torque_enters_the_moments(f16):
    """A body moment held by the native trim (a turboprop's torque at a zero time step) is added to the
    moments: the rates change by exactly T M / I (principal axes), the kinematic rows not at all. The f16
    has no turboprop, so its own torque is zero; a torque is set here to see it enter."""
    res, fm = f16
    tq = getattr(fm.native_trim, "engine_torque_lbsft", None)
    assert tq is None or not np.any(tq)  # a jet: no torque to hold
    assert fm._torque == (0.0, 0.0, 0.0)
    x, u = np.array([0.3, 0.01, 0.02, 0.05, 0.02]), (0.01, 0.0, 0.0)
    with fm.session():
        f0 = fm.rates(x, u)
        fm._torque = (1.0e4, -2.0e3, 5.0e3)
        try:
            f1 = fm.rates(x, u)
        finally:
            fm._torque = (0.0, 0.0, 0.0)
    expect = fm.trim.T @ np.array([1.0e4, -2.0e3, 5.0e3]) / fm.trim.I
    # roundoff of moments near 1e6 lb ft over inertias near 1e4 .. 1e5 slug ft^2
    np.testing.assert_allclose(f1[:3] - f0[:3], expect, rtol=0, atol=1e-9)
    # the forces are untouched: the kinematic rows agree to JSBSim's repeatability of one run_ic
    np.testing.assert_allclose(f1[3:], f0[3:], rtol=0, atol=1e-12)

def test_fast_evaluation_equals_the_importer_probe(f16):
    """The evaluator sets only the state, controls and alpha-dot before each run_ic; the importer's probe
    restores the whole trim every time. Same forces to roundoff at states far from trim."""
    res, fm = f16
    probe = imp._Probe(fm._fdm, fm.native_trim, fm.trim.T, fm.trim.V_fps, fm.trim.mass_slug)
    for a, b, p, q, r, da, de, dr in [(0.1, -0.05, 1.0, 0.2, 0.3, 0.3, -0.02, 0.01),
                                      (0.3, 0.1, -3.0, 0.5, -1.0, 0.5, 0.03, -0.02)]:
        with fm.session():
            F1, M1 = probe(a, b, p, q, r, da, de, dr)
        F2, M2 = fm.forces_moments(a, b, p, q, r, da, de, dr)
        assert np.allclose(F1, F2, rtol=1e-12, atol=1e-6) and np.allclose(M1, M2, rtol=1e-12, atol=1e-5)


# At the file's grid points its tables hold the importer's central differences (steps: beta 1 deg,
# controls 0.5 deg, rates 0.005 of b/2V or c/2V) of the same model, and the full model's Jacobian is a
# central difference with much smaller steps (JAC_STEPS). Where the model is linear in the differenced
# variable over the larger step, both are the same slope and differ by roundoff only:
# - rates: JSBSim's rate coefficients are linear in p b/2V, q c/2V, r b/2V (C_lp * p b/2V ...), and the
#   kinematic parts are linear in the rates: 1e-5 relative is roundoff (~1e-16 of 1e6 lb ft over a
#   difference of ~1e-4 of it, ~1e-12) with a wide margin;
# - beta and the lateral controls: the f16's tables are linear in beta within +-1 deg about 0 except for
#   their curvature in alpha-beta products, measured below 1e-3 on this grid; 3e-3 is that margin;
# - the elevator is not linear (the horizontal tail's tables in de), so M_de and z_de are not compared.
RATE_DERIVATIVES = ("L_p", "L_r", "M_q", "N_p", "N_r", "z_q", "y_p", "y_r")
LINEAR_IN_STEP = ("L_beta", "N_beta", "y_beta", "L_da", "N_da", "L_dr", "N_dr", "y_dr")


@pytest.mark.parametrize("alpha_deg", [-2.0, 0.0, 4.0, 10.0])
def test_jacobian_equals_the_extracted_derivatives_where_the_model_is_linear(f16, alpha_deg):
    res, fm = f16
    tab = derivative_table(fm, res.airplane, math.radians(alpha_deg))
    got = dict(zip(tab.names, tab.full))
    want = dict(zip(tab.names, tab.file))
    for n in RATE_DERIVATIVES:
        assert got[n] == pytest.approx(want[n], rel=1e-5, abs=1e-9), n
    for n in LINEAR_IN_STEP:
        assert got[n] == pytest.approx(want[n], rel=3e-3), n


def test_jacobian_at_trim_differs_from_the_file_by_its_alpha_interpolation_only(f16):
    """At trim (between grid points) the file interpolates its tables linearly in alpha. For the rate
    derivatives the file's value at trim must then be the same interpolation of the full model's values
    at the two neighbouring grid points (to the roundoff tolerance above); what remains between the
    full model at trim and the file (N_p ~6 %, L_r ~3 % on the f16) is the curvature in alpha."""
    res, fm = f16
    tab = derivative_table(fm, res.airplane)
    df = tab.to_frame()
    assert list(df.columns) == ["derivative", "full_model", "file", "relative"]
    assert tab.alpha == fm.trim.alpha0
    grid = np.radians(np.arange(-4.0, 12.0 + 1e-9, 2.0))
    k = int(np.searchsorted(grid, tab.alpha)) - 1
    lo, hi = (derivative_table(fm, res.airplane, grid[k + j]) for j in (0, 1))
    w = (tab.alpha - grid[k]) / (grid[k + 1] - grid[k])
    for n in ("L_p", "L_r", "M_q", "N_p", "N_r"):
        i = tab.names.index(n)
        interp = (1 - w) * lo.full[i] + w * hi.full[i]
        assert tab.file[i] == pytest.approx(interp, rel=1e-5), n


def test_alphadot_terms_of_the_f15_equal_the_extracted_ones(tmp_path):
    """The f15 reads alpha-dot; the file holds M_alphadot and z_alphadot at their trim values (they vary
    by less than the importer's 2 % table threshold over alpha). At trim, the full model's b column (d rates
    / d alpha-dot seen by the aerodynamics) must be them to roundoff (1e-6: JSBSim's alpha-dot terms are
    linear in alpha-dot c/2V, so the importer's large step and this small one give one slope). The stability
    matrix folds b in as (I - b e_4^T)^-1 A, whose fourth row is A's divided by 1 - z_alphadot, exactly
    (A4)'s quotient, and whose second adds M_alphadot times that alpha-dot, as (A2) does."""
    res = imp.import_jsbsim("f15", 20000, 1.2, alpha_deg="-4:8:4", out=tmp_path / "f15.yaml", step_checks=False)
    fm = FullModel.from_import(res)
    assert fm.reads_alphadot
    d = res.airplane.derivatives_at(0.0)
    A, b = fm.jacobian_parts(np.zeros(5), (0.0, 0.0, 0.0))
    assert d.M_alphadot != 0 and b[1] == pytest.approx(d.M_alphadot, rel=1e-6)
    assert d.z_alphadot != 0 and b[3] == pytest.approx(d.z_alphadot, rel=1e-6)
    S = fm.stability_matrix(A, b)
    assert np.allclose(S[3], A[3] / (1.0 - b[3]), rtol=1e-12, atol=1e-15)
    assert np.allclose(S[1], A[1] + b[1] * S[3], rtol=1e-12, atol=1e-12)

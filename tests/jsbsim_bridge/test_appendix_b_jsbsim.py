"""Appendix B through JSBSim: alpha-dependent derivatives exported as functions of aero/alpha-rad.

Expected values: the core's derivative functions (pss.core.model.airplane.AlphaTable / AlphaPoly) times
the export's documented non-dimensionalisation, and the independent (A1)-(A7) integration of the
same airplane (scipy DOP853 on rhs7) for a small-amplitude run, as in tests/jsbsim_bridge/test_jsbsim_run.py.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from scipy.integrate import solve_ivp  # noqa: E402

from pss.airplane_file import load_airplane  # noqa: E402
from pss.core.model.appendix_a import rhs7  # noqa: E402
from pss.core.model.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import simulate_jsbsim  # noqa: E402
from pss.jsbsim_bridge import export as ex  # noqa: E402
from pss.jsbsim_bridge.run import build_fdm, quiet_jsbsim, set_trim_ic  # noqa: E402

NL = Path(__file__).resolve().parents[1] / "data" / "nonlinear_fighter.yaml"


@pytest.fixture(scope="module")
def nl():
    return load_airplane(NL)


def test_xml_has_tables_and_polynomials_in_alpha(nl):
    xml = ex.aircraft_xml(nl)
    assert xml.count('<independentVar lookup="row">aero/alpha-rad</independentVar>') == 1  # L_beta table
    assert xml.count("<pow><property>aero/alpha-rad</property><value>2</value></pow>") == 2  # L_da, N_beta
    assert xml == ex.aircraft_xml(nl)  # deterministic


@pytest.mark.parametrize("alpha_deg", [-25.0, -5.0, 4.0, 12.0, 30.0])
def test_jsbsim_moments_follow_the_alpha_functions(nl, alpha_deg):
    """JSBSim's rolling moment due to sideslip and due to aileron, and its yawing moment due to
    sideslip, at an arbitrary alpha: equal to Ix L_beta(alpha) beta, Ix L_da(alpha) da and
    Iz N_beta(alpha) beta of the core (scaled by JSBSim's qbar / qbar0). Tolerance 1e-9 relative:
    the only differences are rounding in the coefficient scaling and in JSBSim's table lookup."""
    alpha, beta, da = math.radians(alpha_deg), math.radians(2.0), math.radians(3.0)
    with quiet_jsbsim():
        fdm = build_fdm(nl)
        set_trim_ic(fdm, (da, 0.0, 0.0))
        V = nl.speed_fps
        fdm["ic/u-fps"] = V * math.cos(alpha) * math.cos(beta)
        fdm["ic/v-fps"] = V * math.sin(beta)
        fdm["ic/w-fps"] = V * math.sin(alpha) * math.cos(beta)
        fdm.run_ic()
        a_js, b_js, qbar = fdm["aero/alpha-rad"], fdm["aero/beta-rad"], fdm["aero/qbar-psf"]
        got = {k: fdm[f"aero/moment/{k}"] for k in ("Cl_beta", "Cl_da", "Cn_beta")}
    d, s = nl.derivatives, qbar / nl.qbar_psf
    expect = {"Cl_beta": nl.Ix * d.L_beta(a_js) * b_js * s, "Cl_da": nl.Ix * d.L_da(a_js) * da * s,
              "Cn_beta": nl.Iz * d.N_beta(a_js) * b_js * s}
    for k in got:
        assert got[k] == pytest.approx(expect[k], rel=1e-9), k


def test_trim_holds_and_small_aileron_agrees_with_appendix_a(nl):
    """Trim (zero inputs, 5 s) stays put; a 0.5 deg aileron step gives p within 1 % of the peak
    of the (A1)-(A7) integration of the same nonlinear airplane (the tolerance of
    tests/jsbsim_bridge/test_jsbsim_run.py, reasoned there)."""
    df0 = simulate_jsbsim(nl, Schedule(), 5.0)
    assert df0[["p", "q", "r"]].abs().to_numpy().max() < 1e-4
    da = math.radians(0.5)
    df = simulate_jsbsim(nl, Schedule.from_deg(da_deg=0.5), 5.0)
    t = df["t"].to_numpy()
    x0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, nl.theta0])
    sol = solve_ivp(lambda tt, x: rhs7(nl, x, da, 0.0, 0.0), (t[0], t[-1]), x0, t_eval=t,
                    method="DOP853", rtol=1e-11, atol=1e-13)
    p_ref = sol.y[0]
    err = np.abs(df["p"].to_numpy() - p_ref).max()
    assert err <= 0.01 * np.abs(p_ref).max()

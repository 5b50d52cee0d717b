"""The issue-13 force rate terms (z_q, z_alphadot, y_p, y_r) in the generated JSBSim model.

Expected values: the independent (A1)-(A7) integration of the same airplane (scipy DOP853 on rhs7
at rtol 1e-11), as tests/jsbsim_bridge/test_jsbsim_run.py and tests/jsbsim_bridge/test_appendix_b_jsbsim.py do. The JSBSim
model carries the terms as aerodynamic functions (CY_p, CY_r in the side force, CL_q, CL_alphadot
in the lift; pss.jsbsim_bridge.export) and integrates the full 6-DOF equations, so the comparison
checks the export's mapping of every term, its sign and its scaling, on a real time history.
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
from pss.jsbsim_bridge import export as ex  # noqa: E402
from pss.jsbsim_bridge import simulate_jsbsim  # noqa: E402

T1 = Path(__file__).resolve().parents[1] / "data" / "fighter_test.yaml"
#: f16-like sizes (the f16 import at 20,000 ft measures |z_q| ~ 0.05), as tests/core/model/test_rate_terms.py.
TERMS = dict(z_q=-0.06, z_alphadot=-0.03, y_p=0.02, y_r=0.05)
#: 1 % of each channel's peak. Reasoning of tests/jsbsim_bridge/test_jsbsim_run.py (SMALL_DA_TOL: small-angle
#: weight term of (A4), JSBSim's gravity at altitude, second-order kinematics, AB3 at 200 Hz), plus
#: for the elevator step the weight term acting on alpha-dot directly and JSBSim's alpha-dot of the
#: previous step in CL_alphadot and Cm_alphadot. Measured on T1 WITHOUT the terms: 0.06 % (p), 0.18 %
#: (r), 0.20 % (beta) of the aileron step, 0.43 % (q) and 0.11 % (alpha) of the elevator step; with
#: them 0.06, 0.17, 0.18, 0.48, 0.13 %. Zeroing the terms in the reference moves every channel by
#: 4-16 % of its peak (asserted below), so the tolerance sees each of them.
TOL = 0.01


def _reference(ap, u, t):
    x0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ap.theta0])
    sol = solve_ivp(lambda tt, x: rhs7(ap, x, *u), (t[0], t[-1]), x0, t_eval=t, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    assert sol.success
    return sol.y


def test_xml_carries_the_rate_terms_only_where_the_airplane_has_them():
    t1 = load_airplane(T1)
    plain, rates = ex.aircraft_xml(t1), ex.aircraft_xml(t1.with_derivatives(**TERMS))
    for name in ("aero/force/CY_p", "aero/force/CY_r"):
        assert name not in plain and name in rates
    assert "aero/alphadot-rad_sec</property><value>" in rates  # CL_alphadot in aero/pss/CL
    assert "velocities/q-aero-rad_sec</property><value>" in rates  # CL_q
    assert "velocities/q-aero-rad_sec</property><value>" not in plain


@pytest.mark.parametrize("control, cols", [("da", ("p", "r", "beta")), ("de", ("q", "dalpha"))])
def test_step_response_agrees_with_appendix_a_integrator(control, cols):
    """0.5 deg aileron step / 1 deg elevator step, 5 s, JSBSim (speed hold) vs (A1)-(A7), both
    with the terms: every listed channel within TOL of its peak; the reference without the terms
    is outside TOL in every channel."""
    t1 = load_airplane(T1)
    ap = t1.with_derivatives(**TERMS)
    amp = math.radians(0.5 if control == "da" else 1.0)
    u = (amp, 0.0, 0.0) if control == "da" else (0.0, amp, 0.0)
    sched = Schedule.from_deg(da_deg=0.5) if control == "da" else Schedule.from_deg(de_deg=1.0)
    df = simulate_jsbsim(ap, sched, 5.0)
    t = df["t"].to_numpy()
    ref, ref0 = _reference(ap, u, t), _reference(t1, u, t)
    idx = {"p": 0, "q": 1, "r": 2, "dalpha": 3, "beta": 4}
    got = {"p": df["p"].to_numpy(), "q": df["q"].to_numpy(), "r": df["r"].to_numpy(),
           "beta": np.radians(df["beta_deg"].to_numpy()),
           "dalpha": np.radians(df["alpha_deg"].to_numpy() - df["alpha_deg"].iloc[0])}
    for c in cols:
        y, y0 = ref[idx[c]], ref0[idx[c]]
        scale = np.abs(y).max()
        err = np.abs(got[c] - y).max()
        assert err <= TOL * scale, f"{c}: max error {err / scale:.2%} of peak"
        assert np.abs(got[c] - y0).max() > TOL * scale, f"{c}: the terms are not visible"


def test_alpha_table_rate_terms_are_jsbsim_functions_of_alpha():
    """z_q and y_r as alpha tables (Appendix B): JSBSim's lift and side force due to q and r, read
    as the difference of two states that differ only in q (resp. r), equal -m V z_q(alpha) q (lift
    enters alpha-dot as -lift/(m V)) and
    m V y_r(alpha) r at JSBSim's alpha (scaled by its qbar / qbar0 and V0 / V, which the
    coefficients hold fixed). Tolerance 1e-9 relative: rounding in the coefficient scaling and in
    JSBSim's table lookup only (as tests/jsbsim_bridge/test_appendix_b_jsbsim.py)."""
    from pss.core.model.airplane import G_FPS2, AlphaTable
    from pss.jsbsim_bridge.run import build_fdm, quiet_jsbsim, set_trim_ic

    a = tuple(np.radians([-20.0, 0.0, 10.0, 30.0]))
    ap = load_airplane(T1).with_derivatives(z_q=AlphaTable(a, (-0.02, -0.05, -0.08, -0.03)),
                                            y_r=AlphaTable(a, (0.02, 0.04, 0.09, 0.12)))
    m = ap.geometry.weight_lb / G_FPS2
    alpha, q, r = math.radians(7.0), 0.2, 0.3

    def forces(qq, rr):
        with quiet_jsbsim():
            fdm = build_fdm(ap)
            set_trim_ic(fdm)
            V = ap.speed_fps
            fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = V * math.cos(alpha), 0.0, V * math.sin(alpha)
            fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = qq, rr
            fdm.run_ic()
            return (fdm["forces/fwz-aero-lbs"], fdm["forces/fwy-aero-lbs"], fdm["aero/alpha-rad"],
                    fdm["aero/qbar-psf"], fdm["velocities/vt-fps"], fdm["aero/alphadot-rad_sec"])

    # (run_ic's alpha-dot differs between the states, but T1 has no lift due to alpha-dot)
    z0, y0, a_js, qbar, V, _ = forces(0.0, 0.0)
    zq, _, a_q, _, _, _ = forces(q, 0.0)
    _, yr, a_r, _, _, _ = forces(0.0, r)
    assert a_q == a_js == a_r
    s = qbar / ap.qbar_psf * ap.speed_fps / V  # coefficient scaling at JSBSim's qbar and V
    # forces/fwz-aero-lbs is the lift (as in tests/jsbsim_bridge/test_jsbsim_export.py); that of CL_q is -m V0 z_q q
    assert zq - z0 == pytest.approx(-m * ap.speed_fps * ap.derivatives.z_q(a_js) * q * s, rel=1e-9)
    assert yr - y0 == pytest.approx(m * ap.speed_fps * ap.derivatives.y_r(a_js) * r * s, rel=1e-9)

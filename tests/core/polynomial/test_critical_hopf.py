"""Critical controls that know cycles: the basic branch's loss of stability at a Hopf point, its
first Lyapunov coefficient, and where the unstable cycle that bounds the basic state's basin is born.

References are independent of the code under test: the eigenvalues of the basic state on either side
of the Hopf point (pss.solve), the stability of the first orbit of the family (its Floquet multipliers,
computed by the collocation system, not by the Lyapunov formula), and gravity-free time histories by
solve_ivp started inside and outside the unstable cycle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pss
from pss.core.cycles.families import airplane_field
from pss.core.interface import predictor_for
from pss.core.simulate.jump import scaled_distance

R = math.radians


@pytest.fixture(scope="module")
def c9():
    """Airplane C, de = 0, degree 9: the critical controls with cycles on both sides."""
    return pss.critical_controls("C", de_deg=0.0, da_deg=(-40, 40), degree=9)


def test_basic_branch_of_c_loses_stability_at_a_subcritical_hopf_point(c9):
    hopf = pss.hopf("C", de_deg=0.0, da_deg=(-40, 40), degree=9).to_frame()
    for side in (+1, -1):
        r = c9.on_side(side)
        # no basic fold in +-40 deg: the Hopf point is the basic branch's first loss of stability
        assert math.isnan(r.basic_fold_da_deg)
        h = hopf[(hopf["branch"] == "I") & (np.sign(hopf["da_deg"]) == side)].iloc[0]
        assert r.hopf_da_deg == pytest.approx(h["da_deg"], abs=1e-12) and abs(r.hopf_da_deg) == pytest.approx(36.44, abs=0.01)
        assert r.hopf_p == pytest.approx(h["p"], abs=1e-12)
        assert r.hopf_lyapunov1 == pytest.approx(h["lyapunov1"], rel=1e-9) and r.hopf_lyapunov1 > 0
        assert r.hopf_criticality == "subcritical"
        # the basic state is stable 0.2 deg inside the Hopf point and unstable 0.2 deg outside it
        # (the eigenvalues of pss.solve, not the Hopf search)
        for off, stable in ((-0.2, True), (0.2, False)):
            s = pss.solve("C", da_deg=r.hopf_da_deg + side * off, de_deg=0.0, degree=9).to_frame()
            assert bool(s[s["basic"]]["stable"].iloc[0]) is stable
        # the unstable cycle ends homoclinic at 34.097 deg (the family's period blows up there)
        assert r.cycle_kind == "homoclinic"
        assert abs(r.cycle_da_deg) == pytest.approx(34.097, abs=0.001)
        assert abs(r.cycle_da_deg) < abs(r.hopf_da_deg)


def test_first_lyapunov_sign_matches_the_stability_of_the_first_orbit():
    """l1 (the multilinear formula) against the Floquet multipliers of the family's first orbit:
    subcritical Hopf points start unstable cycles, supercritical ones stable cycles."""
    for de, deg_ in ((0.0, 9), (3.0, 5)):
        ap = pss.load_airplane("C")
        h = pss.hopf(ap, de_deg=de, da_deg=(-5 if de else -40, 5 if de else 40), degree=deg_).to_frame()
        ac = predictor_for(ap).cycles(R(de), 0.0, (R(-5 if de else -40), R(5 if de else 40)), degree=deg_)
        for st, fam in zip(ac.hopf, ac.families):
            if fam.lam_h != st.da:  # a family joining two Hopf points starts at the first only
                continue
            row = h.iloc[int(np.argmin(np.abs(h["da_deg"] - math.degrees(st.da))))]
            assert (row["criticality"] == "subcritical") == (not fam.orbits[0].stable)


def test_unstable_cycle_bounds_the_basin_of_the_basic_state():
    """Between the homoclinic end (34.097 deg) and the Hopf point (36.44 deg) the basic state is
    stable and the unstable cycle around it bounds its basin: a gravity-free run started 10 % of the
    way short of the cycle returns to the basic state, one 10 % beyond it leaves (solve_ivp, DOP853).
    At 35.1 deg the basic state's slowest pair decays as exp(-0.031 t): after 200 s a start 0.5 unit
    away is within 1e-3 of it (measured 0.0026 from 0.37 units), hence the bound 0.01; the run
    outside ends 2.94 units away (on branch III), far beyond the rule's LEAVE of 1."""
    ap = pss.load_airplane("C")
    pred = predictor_for(ap)
    ac = pred.cycles(0.0, 0.0, (0.0, R(40)), degree=9)
    fam = ac.families[0]
    o = min(fam.orbits, key=lambda o: abs(o.lam - R(35.1)))
    da = o.lam
    xb = np.asarray(pred.basic_state(da, 0.0, 0.0, degree=9), float)
    xc = o.X[int(np.argmax(o.X[:, 0]))]  # the orbit's point of largest p
    field = airplane_field(ap, 0.0, 0.0, 9)
    ends = {}
    for s in (0.9, 1.1):
        x0 = xb + s * (xc - xb)
        sol = solve_ivp(lambda t, x: field(x[:, None], da)[:, 0], (0, 200.0), x0, method="DOP853",
                        rtol=1e-9, atol=1e-11)
        xe = sol.y[:, -1]
        ends[s] = float(scaled_distance(xe[0], xe[3], xe[4], (xb[0], xb[3], xb[4])))
    assert ends[0.9] < 0.01  # back on the basic state
    assert ends[1.1] > 1.0  # out of the basic state's neighbourhood (the jump rule's LEAVE)


def test_a_hopf_point_where_the_basic_branch_gains_stability_is_no_critical_control():
    """C at de = 3 deg (degree 5): the basic branch is unstable at small da and becomes stable at its
    Hopf points (+-0.516 deg); the critical controls name no Hopf point."""
    cc = pss.critical_controls("C", de_deg=3.0, da_deg=(-30, 30), degree=5)
    s = pss.solve("C", da_deg=0.3, de_deg=3.0).to_frame()
    assert not bool(s[s["basic"]]["stable"].iloc[0])  # unstable inside the Hopf point
    for r in cc.rows:
        assert math.isnan(r.hopf_da_deg) and r.hopf_criticality == "none" and r.cycle_kind == "none"


def test_without_cycles_the_hopf_point_is_reported_and_the_family_not_computed():
    cc = pss.critical_controls("C", de_deg=0.0, da_deg=(0, 40), degree=5, cycles=False)
    r = cc.on_side(+1)
    assert abs(r.hopf_da_deg) == pytest.approx(37.27, abs=0.01) and r.hopf_criticality == "subcritical"
    assert math.isnan(r.cycle_da_deg) and r.cycle_kind == "not computed"


def test_appendix_b_airplane_gets_the_same_keys():
    """The Appendix-B predictor reports through the same hook: the nonlinear fighter's basic branch
    has supercritical Hopf points at +-1.15 deg where it gains stability (unstable at da = 0.5 deg)."""
    from pathlib import Path

    path = Path(__file__).parents[2] / "data" / "nonlinear_fighter.yaml"
    rows = predictor_for(pss.load_airplane(path)).critical_controls(R(-5), 0.0, (R(-10), R(10)), degree=9,
                                                                   cycles=True)
    s = pss.solve(path, da_deg=0.5, de_deg=-5.0, degree=9).to_frame()
    assert not bool(s[s["basic"]]["stable"].iloc[0])
    for r in rows:
        assert math.isnan(r["hopf_da"]) and r["hopf_kind"] == "none"

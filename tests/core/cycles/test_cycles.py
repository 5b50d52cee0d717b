"""Limit cycles (pss.core.cycles.families): against a normal form with exact cycles, against solve_ivp, and
against the Hopf points' own frequencies.

References used here are independent of the collocation code: closed-form cycles, periods,
multipliers, fold and Lyapunov coefficient of a planar normal form; scipy's solve_ivp (DOP853) for
the closure of each orbit and for its monodromy matrix (variational equations); the eigenvalue pair
of the Hopf point from the predictor for the limit period 2 pi / omega.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pss
from pss.core.cycles.families import TRIVIAL_TOL, airplane_field, continue_family, first_lyapunov
from pss.core.interface import predictor_for
from pss.core.cycles.collocation import Field


# --- the normal form r' = r (c + a r^2 - b r^4), theta' = omega, in Cartesian coordinates ----------
def normal_form(a: float, b: float, omega: float) -> Field:
    def f(X, c):
        x, y = X
        rho = x * x + y * y
        g = c + a * rho - b * rho * rho
        return np.array([x * g - omega * y, y * g + omega * x])

    return Field(f, 2)


def exact_radii(a, b, c):
    """Positive roots r of c + a r^2 - b r^4 = 0."""
    disc = a * a + 4 * b * c
    if disc < 0:
        return []
    s = [(a - math.sqrt(disc)) / (2 * b), (a + math.sqrt(disc)) / (2 * b)]
    return [math.sqrt(v) for v in s if v > 0]


A_NF, B_NF, OM_NF = 0.8, 0.5, 1.5


@pytest.fixture(scope="module")
def nf_family():
    return continue_family(normal_form(A_NF, B_NF, OM_NF), np.zeros(2), 0.0, OM_NF, (-1.0, 0.6))


def test_normal_form_cycles_period_and_multiplier(nf_family):
    """Every orbit is a circle of an exact radius, period 2 pi/omega, multiplier exp(T g'(r)).

    Tolerances: the collocation node values are accurate to O(h^(2 ncol)) (h = 2 pi / NTST in the
    phase of the circle, (2 pi/60)^8 ~ 1e-8 as a bound before the constant 1/(2 ncol)!-sized factor),
    so 1e-8 on radius and period; the multiplier is a product of 60 interval transition matrices,
    each with that relative accuracy, so 1e-6 relative on it."""
    fam = nf_family
    assert len(fam.orbits) > 10
    for o in fam.orbits:
        r_nodes = np.sqrt((o.X ** 2).sum(axis=1))
        r = float(r_nodes.mean())
        assert np.ptp(r_nodes) < 1e-8 * max(r, 1e-3)
        radii = exact_radii(A_NF, B_NF, o.lam)
        assert radii, o.lam
        assert min(abs(r - rr) for rr in radii) < 1e-8
        assert abs(o.T - 2 * math.pi / OM_NF) < 1e-8
        dg = o.lam + 3 * A_NF * r ** 2 - 5 * B_NF * r ** 4  # d/dr [r g(r)]
        mu = math.exp(o.T * dg)
        assert len(o.multipliers) == 1
        assert abs(o.multipliers[0].real - mu) < 1e-6 * mu + 1e-12
        assert o.stable == (mu < 1)
        assert o.trivial_dev < 1e-10


def test_normal_form_fold_located_by_its_test_function(nf_family):
    """The cycles fold at c = -a^2/(4b); the located fold (Illinois on the tangent's c-component to
    1e-9 of the step) must match to the mesh accuracy bound of 1e-8 (above), not to a step size."""
    folds = [e for e in nf_family.events if e.kind == "fold"]
    assert len(folds) == 1
    assert abs(folds[0].lam - (-A_NF ** 2 / (4 * B_NF))) < 1e-8
    ends = [e for e in nf_family.events if e.kind == "end"]
    assert len(ends) == 1 and ends[0].reason == "range" and ends[0].lam == pytest.approx(0.6, abs=1e-12)
    # the steps around the fold are much coarser than the location's error
    lams = np.array([o.lam for o in nf_family.orbits])
    assert np.min(np.abs(lams - folds[0].lam)) > 1e-6


@pytest.mark.parametrize("a,omega", [(0.8, 1.5), (-0.7, 3.0)])
def test_normal_form_lyapunov_coefficient(a, omega):
    """l1 = Re(c1)/omega (Kuznetsov Eq. (3.21)) with c1 = 2a for the eigenvector normalised to |q| = 1
    (x = z q + conj(z q) puts z = (x1 + i x2)/sqrt 2, so a|w|^2 w becomes 2a|z|^2 z). The rates are
    polynomial of degree 5, so the central differences of step 1e-3 are exact to ~1e-6."""
    l1 = first_lyapunov(normal_form(a, 0.5, omega), np.zeros(2), 0.0, omega)
    assert l1 == pytest.approx(2 * a / omega, rel=1e-6)


def test_supercritical_normal_form_gives_stable_small_cycles():
    """a < 0: supercritical; the cycles exist where the equilibrium is unstable (c > 0) and are stable."""
    fam = continue_family(normal_form(-1.0, 0.5, 2.0), np.zeros(2), 0.0, 2.0, (-0.5, 0.5))
    assert all(o.lam > 0 and o.stable for o in fam.orbits)
    assert not [e for e in fam.events if e.kind == "fold"]


def test_budget_ends_a_family_with_its_reason():
    fam = continue_family(normal_form(A_NF, B_NF, OM_NF), np.zeros(2), 0.0, OM_NF, (-1.0, 0.6), max_steps=3)
    assert len(fam.orbits) <= 3
    assert fam.events[-1].kind == "end" and fam.events[-1].reason.startswith("budget")


# --- airplane C, delta_e = 0, degree 9: the basic branch's Hopf points at about +-36.44 deg ----------
@pytest.fixture(scope="module")
def c_cycles():
    ap = pss.load_airplane("C")
    return ap, predictor_for(ap).cycles(0.0, 0.0, (math.radians(-40), math.radians(40)), degree=9)


def test_airplane_c_hopf_points_and_lyapunov_sign(c_cycles):
    ap, res = c_cycles
    das = sorted(math.degrees(h.da) for h in res.hopf)
    assert len(das) == 2 and das[0] == pytest.approx(-36.44, abs=0.01) and das[1] == pytest.approx(36.44, abs=0.01)
    for st, fam in zip(res.hopf, res.families):
        # the direction of the family agrees with the sign of l1: subcritical (l1 > 0) -> unstable
        # small cycles on the side where the equilibrium is stable
        first = fam.orbits[0]
        sol = pss.solve(ap, da_deg=math.degrees(first.lam), de_deg=0.0, degree=9).to_frame()
        eq = sol.iloc[int(np.argmin(np.abs(sol["p"] - st.x[0])))]
        assert st.l1 > 0
        assert not first.stable
        assert bool(eq["stable"])
        assert abs(first.lam) < abs(st.da)


def test_period_tends_to_two_pi_over_omega(c_cycles):
    """T - 2 pi/omega is proportional to the amplitude^2 near a Hopf point: the extrapolation to zero
    amplitude of the first orbits must give 2 pi/omega (to 1e-6 relative: the quadratic term of
    the fit is O(amplitude^4) ~ 1e-7 over the first orbits)."""
    _, res = c_cycles
    for st, fam in zip(res.hopf, res.families):
        T0 = 2 * math.pi / st.omega
        amp2 = np.array([o.amplitude ** 2 for o in fam.orbits[:4]])
        T = np.array([o.T for o in fam.orbits[:4]])
        assert amp2[0] < 1e-3
        fit = np.polyfit(amp2, T, 1)
        assert fit[1] == pytest.approx(T0, rel=1e-6)
        assert abs(T[0] - T0) / T0 < 1e-3


def _variational(field, lam):
    def rhs(t, y):
        x = y[:5]
        Phi = y[5:].reshape(5, 5)
        J = field.jac_at(x, lam)
        return np.concatenate([field(x[:, None], lam)[:, 0], (J @ Phi).ravel()])

    return rhs


def test_orbits_close_under_solve_ivp_and_monodromy_agrees(c_cycles):
    """Each orbit of C's families with a moderate largest multiplier (<= 50), integrated over one
    period by DOP853 at rtol 1e-12, returns within 1e-8 of its start, relative to its peak-to-peak
    amplitude: the collocation node error (~1e-12 here) and the integrator's (~1e-12) are amplified
    by at most the largest multiplier over one period. The monodromy matrix of that integration has
    the collocation's multipliers (1e-5 relative to the largest) and the same stability verdict."""
    ap, res = c_cycles
    field = airplane_field(ap, 0.0, 0.0, 9)
    checked = 0
    for fam in res.families:
        for o in fam.orbits[::3]:
            if o.floquet_max_abs > 50:
                continue
            x0 = o.X[0]
            y0 = np.concatenate([x0, np.eye(5).ravel()])
            sol = solve_ivp(_variational(field, o.lam), (0, o.T), y0, method="DOP853", rtol=1e-12, atol=1e-13)
            xT = sol.y[:5, -1]
            amp = np.ptp(o.X, axis=0).max()
            assert np.linalg.norm(xT - x0) / amp < 1e-8
            mu_ref = np.linalg.eigvals(sol.y[5:, -1].reshape(5, 5))
            k = int(np.argmin(np.abs(mu_ref - 1)))
            assert abs(mu_ref[k] - 1) < 1e-6
            nontriv = np.sort(np.abs(np.delete(mu_ref, k)))
            assert np.sort(np.abs(o.multipliers)) == pytest.approx(nontriv, abs=1e-5 * nontriv.max())
            assert o.stable == bool(np.all(nontriv < 1))
            assert o.trivial_dev < TRIVIAL_TOL
            checked += 1
    assert checked >= 6


def test_airplane_c_families_end_in_homoclinic_period_blowup(c_cycles):
    _, res = c_cycles
    for fam in res.families:
        end = fam.events[-1]
        assert end.kind == "end" and end.reason.startswith("homoclinic")
        assert end.T > 5 * 2 * math.pi / fam.omega_h


# --- the public API ---------------------------------------------------------------------------------
def test_api_columns_and_empty_result():
    res = pss.cycles("A", de_deg=0.0, da_deg=(-1.0, 1.0), degree=5)
    assert len(res.orbits) == 0 and "no Hopf point" in res.reason and "no Hopf point" in repr(res)
    for col in ("family", "hopf_da_deg", "da_deg", "period_s", "p_min", "p_max", "stable", "floquet_max_abs",
                "trivial_multiplier_dev", "floquet_ok", "flow_residual"):
        assert col in res.orbits.columns
    for col in ("family", "kind", "hopf_da_deg", "da_deg", "period_s"):
        assert col in res.events.columns
    with pytest.raises(ValueError):
        pss.cycles("A", degree=7)
    with pytest.raises(ValueError):
        pss.cycles("A", da_deg=(1.0, -1.0))


def test_family_between_two_hopf_points_ends_at_the_other():
    """C at de = 3 deg (degree 5): the family born at one Hopf point (-0.516 deg) dies at the other."""
    res = predictor_for(pss.load_airplane("C")).cycles(math.radians(3.0), 0.0, (math.radians(-5), math.radians(5)),
                                                     degree=5)
    hopf = sorted(h.da for h in res.hopf)
    assert len(hopf) == 2
    fam = res.families[0]
    assert res.families[1] is fam  # one family joins both: computed once
    end = fam.events[-1]
    other = hopf[1] if fam.lam_h == hopf[0] else hopf[0]
    assert end.kind == "end" and end.reason == "hopf" and end.lam == other
    api = pss.cycles("C", de_deg=3.0, da_deg=(-5.0, 5.0), degree=5)
    assert list(api.hopf["family"]) == [0, 0] and set(api.orbits["family"]) == {0}
    assert len(api.orbits) == len(fam.orbits)
    # each orbit's flow residual (the collocation error of one interval: 1e-13 ... 1e-9 on this short family)
    assert np.array_equal(api.orbits["flow_residual"].to_numpy(), [o.flow_residual for o in fam.orbits])
    assert (api.orbits["flow_residual"] < 1e-6).all()


def test_period_doubling_has_a_multiplier_at_minus_one():
    """B at de = 3 deg (degree 5): the family from the Hopf point at -1.68 deg doubles its period at
    about -0.78 deg. At the located event, the monodromy of the orbit integrated by solve_ivp
    (independent of the collocation) has a real multiplier at -1 (to 1e-5: the event is located to
    1e-9 of a step, and the integration and mesh errors are ~1e-9 for this orbit's multipliers ~O(1))."""
    ap = pss.load_airplane("B")
    de = math.radians(3.0)
    h = pss.core.interface.predictor_for(ap).bifurcations(de, 0.0, (math.radians(-1.75), math.radians(-1.6)),
                                                          degree=5).hopf
    assert len(h["da"]) == 1
    field = airplane_field(ap, de, 0.0, 5)
    x = np.array([h["p"][0], h["q"][0], h["r"][0], h["dalpha"][0], h["beta"][0]])
    fam = continue_family(field, x, h["da"][0], h["omega"][0], (math.radians(-1.75), math.radians(-0.6)))
    pd = [e for e in fam.events if e.kind == "period_doubling"]
    assert len(pd) == 1 and math.degrees(pd[0].lam) == pytest.approx(-0.78, abs=0.01)
    e = pd[0]
    y0 = np.concatenate([e.X[0], np.eye(5).ravel()])
    sol = solve_ivp(_variational(field, e.lam), (0, e.T), y0, method="DOP853", rtol=1e-12, atol=1e-13)
    mu = np.linalg.eigvals(sol.y[5:, -1].reshape(5, 5))
    assert np.min(np.abs(mu + 1)) < 1e-5
    assert np.min(np.abs(e.multipliers + 1)) < 1e-8


def test_alpha_dependent_airplane_uses_the_same_cycles():
    """An Appendix-B airplane (derivatives polynomial in alpha, tests/data/nonlinear_fighter.yaml) at
    de = -5 deg, degree 9: its predictor's Hopf points start families of the same code; the family
    from one Hopf point ends at the other, and its orbits close under solve_ivp (1e-8, as above)."""
    ap = pss.load_airplane(Path(__file__).parents[2] / "data" / "nonlinear_fighter.yaml")
    assert not ap.is_linear
    de = math.radians(-5.0)
    res = predictor_for(ap).cycles(de, 0.0, (math.radians(-10), math.radians(10)), degree=9)
    assert len(res.hopf) == 2
    field = airplane_field(ap, de, 0.0, 9)
    fam = res.families[0]
    assert fam.events[-1].reason == "hopf" and fam.events[-1].lam == pytest.approx(-res.hopf[0].da, abs=1e-12)
    for o in fam.orbits[::4]:
        assert o.trivial_dev < 1e-10
        sol = solve_ivp(lambda t, x: field(x[:, None], o.lam)[:, 0], (0, o.T), o.X[0], method="DOP853",
                        rtol=1e-12, atol=1e-13)
        assert np.linalg.norm(sol.y[:, -1] - o.X[0]) / np.ptp(o.X, axis=0).max() < 1e-8


def test_a_step_that_overshoots_onto_the_equilibrium_is_retried_not_an_end():
    """C at de = 3 deg (degree 9): the family from the Hopf point at -0.539 deg returns to the one at
    +0.539 deg. A long step near the return lets the corrector converge to the equilibrium itself
    (amplitude ~1e-12, at a da past the Hopf point); that is not an orbit of the family and must be
    retried shorter, so that the end is the listed Hopf point (exactly its da), not a secant root
    through the equilibrium, and every orbit kept has a finite amplitude."""
    ap = pss.load_airplane("C")
    de = math.radians(3.0)
    da_range = (math.radians(-40.0), math.radians(40.0))
    h = predictor_for(ap).bifurcations(de, 0.0, da_range, degree=9).hopf
    assert len(h["da"]) == 2
    k = int(np.argmin(h["da"]))
    x = np.array([h[c][k] for c in ("p", "q", "r", "dalpha", "beta")])
    other = float(h["da"][1 - k])
    fam = continue_family(airplane_field(ap, de, 0.0, 9), x, h["da"][k], h["omega"][k], da_range, [other])
    end = fam.events[-1]
    assert end.kind == "end" and end.reason == "hopf" and end.lam == other
    # amplitude of the orbits: the first one is the initial step ds0 = 0.01 along the unit eigenvector
    assert min(o.amplitude for o in fam.orbits) > 1e-3

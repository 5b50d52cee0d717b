"""Appendix B through the simulators: the integrators honour alpha-dependent derivatives.

The nonlinear test airplane (tests/data/nonlinear_fighter.yaml, L_beta a strongly alpha-dependent
table, L_da and N_beta polynomials) has a PSS diagram (pss.core.appendix_b.predictor) with a basic branch that
folds near da = 6.1 deg and a stable branch beyond it. The gravity-free integrator
(pss.core.simulate.integrate, independent code: DOP853 on rhs7) must settle on the predicted stable states.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.appendix_a import rates5
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import integrate, integrate_batch

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module")
def nl():
    return load_airplane(DATA / "nonlinear_fighter.yaml")


@pytest.mark.parametrize("da_deg, on_basic", [(4.0, True), (10.0, False), (20.0, False)])
def test_gravity_free_time_histories_settle_on_predicted_stable_states(nl, da_deg, on_basic):
    """From trim, an aileron step; after 60 s the gravity-free run has settled on a PSS solution.

    Expected: one of appendix_b.solve's degree-9 solutions (q r included, as in rhs7), and a stable
    one; at 4 deg the basic branch, at 10 and 20 deg (beyond the basic fold near 6.1 deg) another
    branch: the predicted jump. Tolerance 1e-6: settling residue after 60 s (the slowest stable
    eigenvalue of these states is below -0.1/s, and the state is checked to have stopped moving).
    """
    da = math.radians(da_deg)
    tr = integrate(nl, Schedule((Channel("da", da),)), 60.0, "gravity_free")
    assert tr.success
    xf = tr.x[:5, -1]
    assert np.max(np.abs(tr.x[:5, -1] - tr.x[:5, -101])) < 1e-7  # settled
    sol = B.solve(nl, da, 0.0, 0.0, 9)
    d = [np.max(np.abs(sol.state(k) - xf)) for k in range(len(sol))]
    k = int(np.argmin(d))
    assert d[k] < 1e-6, (xf, [sol.state(j) for j in range(len(sol))])
    assert sol.stable[k]
    assert bool(sol.basic[k]) is on_basic


def test_settled_state_is_not_an_equilibrium_of_the_trim_linearisation(nl):
    """The integrator uses the derivatives at the current alpha: the state it settles on at 10 deg
    (alpha ~ -0.4 deg, far from trim) is an equilibrium of the nonlinear airplane but not of the
    airplane with derivatives frozen at trim (residual >> the 1e-6 settling residue)."""
    da = math.radians(10.0)
    tr = integrate(nl, Schedule((Channel("da", da),)), 60.0, "gravity_free")
    xf = tr.x[:5, -1]
    assert np.max(np.abs(rates5(nl, *xf, da, 0.0, 0.0))) < 1e-6
    assert np.max(np.abs(rates5(nl.linearised(), *xf, da, 0.0, 0.0))) > 1e-2


def test_batch_integrator_honours_alpha_dependence(nl):
    """The batch integrator (own RK scheme, same rhs7) agrees with the single-case DOP853 run.

    Tolerance 1e-6: both integrators' documented accuracy on a 10 s run (tests/core/simulate/test_integrate.py).
    """
    scheds = [Schedule((Channel("da", math.radians(a)),)) for a in (4.0, 10.0)]
    batch = integrate_batch(nl, scheds, 10.0, "gravity_free")
    for j, s in enumerate(scheds):
        one = integrate(nl, s, 10.0, "gravity_free")
        assert np.max(np.abs(batch.x[:, :, j] - one.x)) < 1e-6


def test_appendix_a_model_with_gravity_runs_from_trim(nl):
    """With the weight terms, the nonlinear airplane at zero input stays in trim exactly."""
    tr = integrate(nl, Schedule((Channel("da", 0.0),)), 5.0, "appendix_a")
    assert np.max(np.abs(tr.x[:5])) == 0.0


def test_jump_detector_uses_the_appendix_b_branches_for_nonlinear_airplanes(nl):
    """pss.simulate + detect_jump on an alpha-dependent airplane: the basic branch I of Appendix B is
    the reference. Expected verdicts from the Appendix B diagram of this airplane (basic fold at
    6.1 deg, checked in test_gravity_free_time_histories_settle_on_predicted_stable_states): 4 deg
    stays on branch I, 10 deg is beyond the fold and must leave it."""
    import pss

    verdicts = {}
    for da in (4.0, 10.0):
        df = pss.simulate(nl, da_deg=da, t_end=10.0, model="gravity_free")
        verdicts[da] = pss.detect_jump(df, nl, schedule=Schedule.from_deg(da))["jumped"]
    assert verdicts == {4.0: False, 10.0: True}

"""Integrators of (A1)-(A7): accuracy against an independent DOP853 reference, the gravity-free
model's equilibria against the PSS predictor, input schedules, batch against single, divergence.

Test airplane: tests/data/fighter_test.yaml (T1, hand-made) with L_p = -1.0 /s instead of -2.0 ("T1
weak roll damping"). With it the gravity-free and Appendix-A responses jump for da >= ~18 deg: the
predictor finds a second stable branch (p ~ 3.8 rad/s at 18 deg) beside the basic one, so the runs
below include a genuine jump, which is where integration errors grow fastest.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pss.airplane_file import load_airplane
from pss.core import predictor
from pss.core.model.appendix_a import rates5, rhs7
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import (ATOL, RTOL, initial_state, integrate, integrate_batch,
                                output_grid)

DATA = Path(__file__).resolve().parents[2] / "data"


@pytest.fixture(scope="module")
def ap():
    return load_airplane(DATA / "fighter_test.yaml").with_derivatives(L_p=-1.0)


def reference(ap, pieces, t_end=10.0, dt=0.01, gravity=True, x0=None, rtol=1e-11, atol=1e-14):
    """Independent reference: plain solve_ivp DOP853 at rtol 1e-11, atol 1e-14 (the issue's
    reference), integrated stretch by stretch with hand-written control functions.

    pieces: list of (t_start, t_stop, controls(t) -> (da, de, dr)), covering [0, t_end].
    """
    t_out = np.arange(int(round(t_end / dt)) + 1) * dt
    x = initial_state(ap) if x0 is None else np.array(x0, float)
    out = np.empty((7, t_out.size))
    out[:, 0] = x
    for a, b, u in pieces:
        sel = (t_out > a + 1e-12) & (t_out <= b + 1e-12)
        te = np.append(t_out[sel], b) if not np.isclose(t_out[sel][-1], b) else t_out[sel]
        sol = solve_ivp(lambda t, y: rhs7(ap, y, *u(t), gravity), (a, b), x, method="DOP853",
                        t_eval=np.clip(te, a, b), rtol=rtol, atol=atol)
        assert sol.success
        out[:, sel] = sol.y[:, :int(sel.sum())]
        x = sol.y[:, -1]
    return t_out, out


def const(da=0.0, de=0.0, dr=0.0):
    return lambda t: (da, de, dr)


@pytest.mark.parametrize("da_deg", [18.0, 24.0])
def test_default_tolerances_match_dop853_reference_through_a_jump(ap, da_deg):
    """Issue 4: defaults agree with DOP853 at rtol 1e-11 to better than 1e-6 in every state,
    10 s, a run with a jump. Expected value: the independent reference above. Tolerance 1e-6 is
    the issue's; measured errors are ~1e-9 (default rtol 1e-10)."""
    da = np.radians(da_deg)
    t_ref, x_ref = reference(ap, [(0.0, 10.0, const(da))])
    # the run must contain a jump: p ends far above the basic-branch p (independent predictor)
    pb = predictor.basic_state(ap, da, 0.0, 0.0, 9)
    assert np.max(np.abs(x_ref[0, 500:] - pb[0])) > 1.0  # > 57 deg/s away from branch I
    sched = Schedule((Channel("da", da),))
    tr = integrate(ap, sched, 10.0)
    assert tr.success and np.allclose(tr.t, t_ref, atol=1e-12, rtol=0)
    err = np.max(np.abs(tr.x - x_ref), axis=1)
    assert np.all(err < 1e-6), f"max error per state {err}"
    bt = integrate_batch(ap, [sched], 10.0)
    errb = np.max(np.abs(bt.x[:, :, 0] - x_ref), axis=1)
    assert np.all(errb < 1e-6), f"batch: max error per state {errb}"


def test_pulse_step_ramp_schedules_match_hand_written_reference(ap):
    """Pulse, step and ramp, combined on three surfaces, against a reference that integrates
    between the breakpoints with the control laws written out by hand. Tolerance 1e-6 as above."""
    da0, de0, dr0 = np.radians(20.0), np.radians(1.0), np.radians(-2.0)
    sched = Schedule((Channel("da", da0, "pulse", 0.0, 1.5),      # on 0..1.5 s
                      Channel("de", de0, "step", 2.25),            # from 2.25 s
                      Channel("dr", dr0, "ramp", 3.0, 2.0)))       # 0 -> dr0 over 3..5 s
    pieces = [(0.0, 1.5, const(da0)),
              (1.5, 2.25, const()),
              (2.25, 3.0, const(de=de0)),
              (3.0, 5.0, lambda t: (0.0, de0, dr0 * (t - 3.0) / 2.0)),
              (5.0, 10.0, const(0.0, de0, dr0))]
    for gravity, model in ((True, "appendix_a"), (False, "gravity_free")):
        t_ref, x_ref = reference(ap, pieces, gravity=gravity)
        tr = integrate(ap, sched, 10.0, model)
        bt = integrate_batch(ap, [sched], 10.0, model)
        assert np.max(np.abs(tr.x - x_ref)) < 1e-6
        assert np.max(np.abs(bt.x[:, :, 0] - x_ref)) < 1e-6


def _plain_controls(sched, a, b):
    """Controls the plain way: ControlTable.values at every call (numpy scalars), with t_mid."""
    from pss.core.simulate.integrate import ControlTable

    table, mid = ControlTable([sched]), 0.5 * (a + b)
    return lambda t: tuple(u[0] for u in table.values(t, mid))


@pytest.mark.parametrize("case", ["pulse", "ramp", "poly", "table"])
def test_integrate_is_bit_identical_to_the_plain_formulation(ap, case):
    """integrate() precomputes the controls of a stretch without a ramp and hands rhs7 the state as
    Python floats (speed, issue 14). Neither may change a single bit: the same IEEE operations in the
    same order. Expected values: solve_ivp at the same tolerances on the plain right-hand side
    (rhs7 on the numpy state, ControlTable.values at every call), stretch by stretch. Exact equality:
    any difference would be a different computation, not rounding."""
    if case in ("poly", "table"):
        plane = load_airplane(DATA / ("nonlinear_fighter.yaml" if case == "poly" else "table_fighter.yaml"))
        sched = Schedule((Channel("da", np.radians(15.0)), Channel("de", np.radians(1.0))))
    else:
        plane = ap
        sched = Schedule((Channel("da", np.radians(20.0), "pulse", 0.0, 1.5),
                          Channel("dr", np.radians(-2.0), "ramp" if case == "ramp" else "step", 3.0, 2.0)))
    edges = [0.0, *[b for b in sched.breakpoints() if b < 10.0], 10.0]
    pieces = [(a, b, _plain_controls(sched, a, b)) for a, b in zip(edges[:-1], edges[1:])]
    for gravity, model in ((True, "appendix_a"), (False, "gravity_free")):
        _, x_ref = reference(plane, pieces, gravity=gravity, rtol=RTOL, atol=ATOL)
        tr = integrate(plane, sched, 10.0, model)
        assert tr.success and tr.x.shape == x_ref.shape
        assert np.array_equal(tr.x, x_ref), f"{case}, {model}: max diff {np.max(np.abs(tr.x - x_ref)):.3g}"


def test_trim_is_held_until_a_step(ap):
    """Straight level trimmed flight is an equilibrium of (A1)-(A7) (all terms vanish at
    phi = 0, theta = theta0), so before a step at 2 s the state must stay exactly at trim."""
    sched = Schedule((Channel("da", np.radians(5.0), "step", 2.0),))
    for run in (integrate(ap, sched, 4.0).x, integrate_batch(ap, [sched], 4.0).x[:, :, 0]):
        assert np.all(run[:, :201] == initial_state(ap)[:, None])
        assert abs(run[0, 250]) > 1e-3


def test_gravity_free_converges_to_stable_pss_state(ap):
    """Issue 4: gravity-free started near a stable PSS state converges to that state.
    The PSS state comes from the predictor (Eq. 15, degree 9), checked first against rates5 == 0
    (an identity, independent of the predictor's algebra); the integrator is independent code.
    Tolerance: the perturbation (0.02) decays at least as fast as exp(max Re(eig) t)."""
    da = np.radians(8.0)
    sol = predictor.solve(ap, da, 0.0, 0.0, degree=9)
    i = int(np.flatnonzero(sol.basic & sol.stable)[0])
    s = sol.state(i)  # p, q, r, dalpha, beta
    res = np.array(rates5(ap, *s, da, 0.0, 0.0))
    assert np.max(np.abs(res)) < 1e-9
    t_end = 40.0
    bound = 0.02 * 10 * np.exp(sol.max_real_eig[i] * t_end) + 1e-8
    x0 = initial_state(ap, p=s[0] + 0.02, q=s[1], r=s[2] - 0.02, dalpha=s[3] + 0.02, beta=s[4])
    sched = Schedule((Channel("da", da),))
    tr = integrate(ap, sched, t_end, "gravity_free", x0=x0)
    final = tr.x[:5, -1]
    assert np.max(np.abs(final - s)) < bound, (final - s, bound)


@pytest.mark.parametrize("da_deg", [6.0, 24.0])
def test_gravity_free_equilibria_are_pss_solutions(ap, da_deg):
    """Issue 4: the gravity-free model's equilibria are exactly the PSS solutions. From trim,
    a long gravity-free run settles (6 deg: on the basic branch; 24 deg: after a jump, on another
    stable branch); its end state must be a root of rates5 and coincide with one of the
    predictor's degree-9 solutions. Tolerance 1e-6: the run's settling residue after 60 s."""
    da = np.radians(da_deg)
    tr = integrate(ap, Schedule((Channel("da", da),)), 60.0, "gravity_free")
    xf = tr.x[:5, -1]
    assert np.max(np.abs(tr.x[:5, -1] - tr.x[:5, -101])) < 1e-7  # settled
    assert np.max(np.abs(rates5(ap, *xf, da, 0.0, 0.0))) < 1e-6
    sol = predictor.solve(ap, da, 0.0, 0.0, degree=9)
    d = [np.max(np.abs(sol.state(k) - xf)) for k in range(len(sol))]
    k = int(np.argmin(d))
    assert d[k] < 1e-6
    assert sol.stable[k] or sol.attractor[k]
    assert bool(sol.basic[k]) == (da_deg == 6.0)


def test_batch_equals_single_path(ap):
    """The batch path against a loop of single runs, both models, mixed schedules. Both are
    within ~1e-9 of the truth (test above), so they must agree to 1e-7."""
    scheds = [Schedule.from_deg(d) for d in (2.0, 12.0, 18.0, 26.0)]
    scheds += [Schedule.from_deg(15.0, 1.0, pulse_s=1.3), Schedule.from_deg(10.0, -1.0, 2.0, pulse_s=0.77), Schedule.from_deg(19.0, pulse_s=1.2345),
               Schedule((Channel("da", np.radians(22.0), "ramp", 0.5, 1.5),))]
    for model in ("appendix_a", "gravity_free"):
        bt = integrate_batch(ap, scheds, 10.0, model)
        assert bt.success.all()
        for j, s in enumerate(scheds):
            tr = integrate(ap, s, 10.0, model)
            assert np.max(np.abs(tr.x - bt.x[:, :, j])) < 1e-7


def test_divergence_is_reported_with_its_time_not_raised(ap):
    """A statically unstable airplane (M_alpha > 0: a pitch divergence) runs in a batch beside a
    case that stays at trim (an exact equilibrium): the first is flagged with a time before the
    end and holds NaN from there; the second is untouched and exactly at trim. The single path
    reports the same time within one output step (both stop at DIVERGENCE_BOUND)."""
    bad = ap.with_derivatives(M_alpha=+6.0)
    scheds = [Schedule.from_deg(0.0, 1.0), Schedule.from_deg(0.0)]
    bt = integrate_batch(bad, scheds, 10.0)
    assert not bt.success[0] and 0 < bt.t_diverged[0] < 10.0
    assert np.isnan(bt.x[:, -1, 0]).all() and np.isfinite(bt.x[:, 0, 0]).all()
    tr = integrate(bad, scheds[0], 10.0)
    assert not tr.success and "diverged" in tr.message
    assert abs(tr.t_diverged - bt.t_diverged[0]) < 0.05
    assert tr.t[-1] <= tr.t_diverged
    assert bt.success[1] and np.all(bt.x[:, :, 1] == initial_state(bad)[:, None])


def test_bad_arguments_raise_clear_errors(ap):
    with pytest.raises(ValueError, match="model must be one of"):
        integrate(ap, Schedule(), 1.0, "gravity")
    with pytest.raises(ValueError, match="whole number of dt_out"):
        output_grid(1.005, 0.01)
    with pytest.raises(ValueError, match="unknown state"):
        initial_state(ap, omega=1.0)
    assert RTOL <= 1e-10 and ATOL <= 1e-12  # the documented defaults the accuracy test covers

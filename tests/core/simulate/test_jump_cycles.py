"""The jump rule learns cycles: arrival at a stable periodic orbit of the gravity-free equations is a
jump to another attractor (destination "cycle"); a run that stays on a small cycle about the basic
state is no jump.

The runs are independent of the references: the orbit the rule compares with comes from the
collocation continuation (pss.core.cycles.families), the time histories from solve_ivp (DOP853) and from the
project's batched gravity-free integrator.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pss
from pss.core.simulate import jump
from pss.core.cycles.families import airplane_field
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import integrate_batch
from pss.core.interface import predictor_for

R = math.radians


def test_arrival_at_a_stable_cycle_apart_from_the_basic_state_is_a_jump_to_the_cycle():
    """Airplane B, de = 2 deg, da = 2.24 deg (degree 9): the family from the Hopf point at 2.257 deg
    (on a branch near p = 4 rad/s, supercritical) is stable down to its fold at 2.223 deg. A history
    that holds the basic state for 3 s and then runs on that cycle (integrated by solve_ivp from one of
    its points, so its samples are not the collocation's) arrives at the cycle."""
    ap = pss.load_airplane("B")
    da, de = R(2.24), R(2.0)
    pred = predictor_for(ap)
    orbits = pred.stable_cycles(da, de, 0.0, degree=9)
    assert len(orbits) == 1
    xb = np.asarray(pred.basic_state(da, de, 0.0, degree=9), float)
    field = airplane_field(ap, de, 0.0, 9)
    dt = 0.02
    t = np.arange(0.0, 15.0 + 1e-9, dt)
    n0 = int(round(3.0 / dt))
    sol = solve_ivp(lambda _, x: field(x[:, None], da)[:, 0], (0.0, t[-1] - t[n0]), orbits[0][:, 0],
                    method="DOP853", rtol=1e-10, atol=1e-12, t_eval=t[n0:] - t[n0])
    x = np.zeros((7, t.size))
    x[:5, :n0] = xb[:, None]
    x[:5, n0:] = sol.y
    x[5] = np.cumsum(x[0]) * dt
    run = SimpleNamespace(t=t, x=x, success=True, t_diverged=float("nan"))
    sched = Schedule((Channel("da", da), Channel("de", de)))
    v = jump.verdict(run, sched, jump.Window(), jump.References(ap))
    assert v.outcome is jump.Outcome.JUMP and v.destination == "cycle"
    assert v.arrived.startswith("stable cycle") and v.target["kind"] == "cycle"
    # the history jumps at 3 s; the raw state is on the cycle from its first sample there
    assert v.onset_s == pytest.approx(3.0, abs=0.05)
    assert v.target["p_min"] == pytest.approx(float(orbits[0][0].min()), abs=1e-3)  # da rounded to 1e-8 rad there
    # without the cycles the same history is judged by its averaged state alone (a steady target)
    w = jump.verdict(run, sched, jump.Window(), jump.References(ap, cycles=False))
    assert w.jumped and w.destination != "cycle"


def test_a_run_on_a_small_cycle_about_the_basic_state_is_no_jump():
    """Airplane C, de = 3 deg, da = 0.3 deg: the basic state is unstable and the supercritical Hopf
    point at 0.539 deg (degree 9) gives a small stable cycle about it. The gravity-free run settles on
    that cycle (it keeps oscillating, p over about 0.1 rad/s) and is no jump: the cycle comes within
    LEAVE of the basic state, so it is no target."""
    ap = pss.load_airplane("C")
    da, de = R(0.3), R(3.0)
    orbits = predictor_for(ap).stable_cycles(da, de, 0.0, degree=9)
    assert len(orbits) == 1
    xb = predictor_for(ap).basic_state(da, de, 0.0, degree=9)
    orb = orbits[0]
    assert np.min(jump.scaled_distance(orb[0], orb[3], orb[4], (xb[0], xb[3], xb[4]))) < jump.LEAVE
    sched = Schedule((Channel("da", da), Channel("de", de)))
    run = integrate_batch(ap, [sched], 30.0, "gravity_free", 0.02).case(0)
    late = run.x[0][run.t > 20.0]
    assert late.max() - late.min() > 0.05  # on the cycle, not at the (unstable) equilibrium
    # and the run is on the predicted orbit: within 0.05 rad/s of its p range
    assert late.max() == pytest.approx(float(orb[0].max()), abs=0.05)
    assert late.min() == pytest.approx(float(orb[0].min()), abs=0.05)
    v = jump.verdict(run, sched, jump.Window(), jump.References(ap))
    assert v.outcome is jump.Outcome.NO_JUMP and v.destination == ""


def test_references_without_cycles_or_with_stand_ins_have_none():
    ap = pss.load_airplane("A")
    assert jump.References(ap).cycles_fn is not None
    assert jump.References(ap, cycles=False).cycles_fn is None
    pred = predictor_for(ap)
    stand_in = jump.References(ap, basic_fn=lambda a, da, de, dr, d: pred.basic_state(da, de, dr, degree=d),
                               solve_fn=lambda a, da, de, dr, d: pred.solve(da, de, dr, degree=d))
    assert stand_in.cycles_fn is None

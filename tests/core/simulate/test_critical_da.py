"""The API driver of the one onset search: pss.core.simulate.jump.critical_da (batched integrator) and
pss.simulation.critical_da_deg (degrees, the campaign's verdict), checked against independent runs."""

from pathlib import Path

import numpy as np
import pytest

from pss import simulation as sim
from pss.airplane_file import load_airplane
from pss.core import predictor
from pss.core.simulate import jump
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import integrate

DATA = Path(__file__).resolve().parents[2] / "data"


@pytest.fixture(scope="module")
def weak():
    """T1 with weak roll damping (L_p = -1): its PSS has a second stable branch from ~18 deg."""
    return load_airplane(DATA / "fighter_test.yaml").with_derivatives(L_p=-1.0)


def test_critical_aileron_bracket_and_pss_necessary_condition(weak):
    """Critical da of the gravity-free model by the batched scan: (1) the bracket of the first onset
    is <= 0.1 deg wide and its ends re-check (no jump / jump) on the independent single-run path;
    (2) the paper's necessary condition: a jump needs a second stable PSS solution, so the onset
    cannot lie below the smallest da where the predictor finds one (scanned here on 0.25 deg)."""
    r = jump.critical_da(weak, np.radians(10.0), np.radians(26.0), model="gravity_free",
                         step=np.radians(2.0))
    assert r.converged and r.da_above - r.da_below <= np.radians(0.1) + 1e-12
    assert r.intervals[0][0] == r.da_critical
    for da, expect in ((r.da_below, False), (r.da_above, True)):
        sched = Schedule((Channel("da", da),))
        tr = integrate(weak, sched, 10.0, "gravity_free")
        assert jump.verdict(tr, sched, jump.Window(), jump.References(weak)).in_window == expect
    first_multi = None
    for d in np.arange(10.0, 26.0, 0.25):
        s = predictor.solve(weak, np.radians(d), 0.0, 0.0, 9)
        if np.any(s.attractor & ~s.basic):
            first_multi = d
            break
    assert first_multi is not None
    assert np.degrees(r.da_critical) >= first_multi - 0.25
    # every evaluation agrees with the reported jump set (the tables' consistency rule)
    for a, j, _ in r.evaluations:
        assert j == any(lo - 1e-12 <= a <= hi + 1e-12 for lo, hi in r.intervals)


def test_no_jump_in_range_and_bad_range(weak):
    r = jump.critical_da(weak, np.radians(2.0), np.radians(4.0), model="gravity_free", step=np.radians(1.0))
    assert not r.converged and np.isnan(r.da_critical) and r.intervals == [] and "no jump" in r.message
    with pytest.raises(ValueError):
        jump.critical_da(weak, np.radians(5.0), np.radians(-8.0))
    with pytest.raises(ValueError, match="round to zero"):
        jump.critical_da(weak, 0.0, np.radians(8.0), tol=0.0)


def test_jsbsim_critical_aileron_brackets_a_real_transition():
    """The JSBSim search (one 6-DOF run per point) returns a first-onset bracket of width <= 0.1 deg
    whose ends, re-simulated from scratch and judged with the same window, are no-jump and jump."""
    pytest.importorskip("jsbsim")
    r = sim.critical_da_deg("B", 4.0, 8.0, de_deg=2.0, model="jsbsim", step_deg=2.0, window_bank_deg=360.0)
    assert r["converged"] and r["da_above_deg"] - r["da_below_deg"] <= 0.1 + 1e-9
    b = load_airplane("B")
    verdicts = []
    for da in (r["da_below_deg"], r["da_above_deg"]):
        df = sim.simulate(b, da_deg=da, de_deg=2.0, t_end=10.0, model="jsbsim")
        verdicts.append(sim.detect_jump(df, b, window_s=10.0, window_bank_deg=360.0)["in_window"])
    assert verdicts == [False, True]

"""The jump rule's stable-orbit references computed once by the planning process and shipped with each
job to the workers (:func:`pss.campaign.jobs.reference_cycles_of`): a worker given them answers with
the same orbits as the predictor's own computation, and computes no family of its own."""

import pickle

import numpy as np

from pss.airplane_file import load_airplane
from pss.campaign import jobs
from pss.core.cycles import families
from pss.core.interface import predictor_for

#: B_xv at de = 2 deg: the stable cycle that runs at da = 6 deg arrive at (issue 25's re-judged case)
SPEC = dict(airplane="B_xv", fingerprint="f", model="appendix_a", de_deg=2.0, dr_deg=0.0,
            t_end_s=10.0, window_s=10.0, dt_out_s=0.05)


def _shipped(da_deg, pulse_s=None):
    ap = load_airplane("B_xv")
    spec = jobs.sim_spec(da_deg=da_deg, pulse_s=pulse_s, **SPEC)
    return ap, pickle.loads(pickle.dumps(jobs.reference_cycles_of(spec, ap)))  # as a worker receives them


def test_shipped_references_are_the_predictors_orbits():
    """Exactly equal (0.0): the cut families hold the same consecutive orbits, and the polish uses the
    same vector field rebuilt from the airplane, so the arithmetic is the same."""
    ap, refs = _shipped(6.0, pulse_s=1.0)
    assert np.allclose([np.degrees(r.lo) for r in refs], [0.0, 6.0], rtol=0, atol=1e-6)  # the pulse's two settings
    # (as the verdict asks for them: rounded to 1e-8 rad, 5.7e-7 deg)
    pred = predictor_for(load_airplane("B_xv"))  # another airplane object: its own computation
    n = 0
    for r in refs:
        mine = r.at(ap, r.lo)
        own = pred.stable_cycles(r.lo, r.de, r.dr, degree=jobs.REFERENCE_DEGREE)
        assert len(mine) == len(own)
        for a, b in zip(mine, own):
            assert a.shape == b.shape and np.array_equal(a, b)
            n += 1
    assert n >= 1  # the case has a stable cycle at 6 deg (else the test would compare nothing)
    assert len(pickle.dumps(refs)) < 200_000  # two orbits and their mesh, not the families' caches


def test_a_worker_with_shipped_references_computes_no_family(monkeypatch):
    """The verdict of a real run asks for exactly the settings that were shipped (the references'
    rounding of the controls included): a worker computes no family."""
    from pss.core.model.inputs import Schedule
    from pss.core.simulate import integrate, jump

    ap, refs = _shipped(6.0)
    asked = []
    monkeypatch.setattr(families, "airplane_cycles", lambda *a, **k: asked.append(a) or None)
    sched = Schedule.from_deg(6.0, 2.0, 0.0)
    tr = integrate.integrate(ap, sched, 10.0, "appendix_a", 0.05)
    called = []
    fn = jobs._shipped(refs)
    jump.verdict(tr, sched, jump.Window(), jump.References(ap, cycles_fn=lambda *a: called.append(a) or fn(*a)))
    assert called and not asked  # the run left the basic state and asked; nothing was computed
    assert not refs[0].covers(refs[0].lo + 1e-3, refs[0].de, refs[0].dr, jobs.REFERENCE_DEGREE)


def test_no_shipped_references_for_the_full_model():
    ap = load_airplane("B_xv")
    spec = jobs.sim_spec(da_deg=6.0, pulse_s=None, references="full", **SPEC)
    assert jobs.reference_cycles_of(spec, ap) == ()

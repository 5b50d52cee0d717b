"""The memo of fold states (the jump rule's reference beyond the basic fold) must not mix two basic-state
functions. It was keyed by ``id(basic_fn)``: the lambdas and closures made for each run die after it, their
ids are reused, and a later run's references could get the fold state of another function (in a campaign's
worker, the JSBSim full model's fold state as the ghost of the airplane file's references: JSBSim's f15
at 69.5 deg of aileron then 'left the basic state' at 0.30 s instead of 0.64 s)."""

import gc

import numpy as np

import pss
from pss.core.model.inputs import Schedule
from pss.core.simulate import integrate, jump


def test_two_basic_state_functions_never_share_a_fold_state():
    ap = pss.load_airplane("A")
    from pss.core.interface import predictor_for

    pred = predictor_for(ap)
    sched = Schedule.from_deg(20.0, 0.0, 0.0)  # beyond A's basic fold (~5.3 deg): the fold ghost is used
    tr = integrate.integrate(ap, sched, 4.0, "appendix_a", 0.05)
    da = float(jump.settings(sched, tr.t)[0, -1])  # the aileron as the references ask for it (rounded)
    true_fold = jump.fold_state(ap, da, 0.0, 0.0, 9,
                                lambda a_, da, de, dr, d: pred.basic_state(da, de, dr, degree=d))
    assert true_fold is not None

    def basic_of(scale):  # a run's basic-state function, made per run as the campaign's references are
        return lambda a_, da, de, dr, d: pred.basic_state(scale * da, de, dr, degree=d)

    def solve(a_, da, de, dr, d):
        return pred.solve(da, de, dr, degree=d)

    seen: dict = {}  # id -> scale of the functions made so far
    recurred = 0
    for k in range(40):  # many short-lived functions: without a strong key their ids recur
        # odd k: the airplane's basic states; even k: another model's (its fold elsewhere)
        fn = basic_of(1.0 if k % 2 else 2.0)
        recurred += seen.get(id(fn), k % 2) != k % 2  # this id was another model's function before
        seen[id(fn)] = k % 2
        want = true_fold if k % 2 else jump.fold_state(ap, da, 0.0, 0.0, 9, fn)
        refs = jump.References(ap, basic_fn=fn, solve_fn=solve, name_branches=False)
        got = jump._references(ap, sched, tr.t, 9, refs.basic_fn, refs.solve_fn, True, refs.fold_fn,
                               *([refs.fold_key] if hasattr(refs, "fold_key") else []))[0][:, -1]
        # the same bisection on the same function: equal to rounding (the shifted function's fold state
        # differs from the true one by ~1e-2, so a mixed-up memo fails by far more)
        assert np.allclose(got, np.asarray(want)[[0, 3, 4]], rtol=0, atol=1e-12), k
        del fn, refs
        gc.collect()
    # either a function got the id of a dead function of the other model and its fold state was still
    # its own (the hazard was exercised), or no id recurred at all (the memo holds each function in its
    # key). The code before this fix fails above, at k = 2: the other model's fold state, 2e-5 away.
    assert recurred or len(seen) == 40

"""The jump rule of pss.core.simulate.jump ("a jump is an arrival") on histories whose answer is known by
construction, and the critical-aileron search on a real integration.

The synthetic histories use stand-ins for the predictor (``basic_fn``, ``solve_fn``), so the
expected onset, bank angle and branch follow from how the history was built, not from the code.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core import predictor
from pss.core.simulate import jump
from pss.core.model.inputs import Channel, Schedule
from pss.core.simulate.integrate import integrate

DATA = Path(__file__).resolve().parents[2] / "data"
T = np.arange(1001) * 0.01  # 0..10 s
P_BASIC = 1.0  # rad/s, the stand-in basic branch
P_OTHER = 3.0  # rad/s, the stand-in second branch


@pytest.fixture(scope="module")
def ap():
    return load_airplane(DATA / "fighter_test.yaml")


def basic_const(ap, da, de, dr, degree):
    return np.array([P_BASIC, 0.0, 0.0, 0.0, 0.0])


def basic_none(ap, da, de, dr, degree):
    return None


def solve_two(ap, da, de, dr, degree):
    return SimpleNamespace(p=np.array([P_BASIC, P_OTHER]), dalpha=np.zeros(2), beta=np.zeros(2),
                           basic=np.array([True, False]), stable=np.array([True, True]),
                           attractor=np.array([True, True]))


def history(p, phi_rate=0.5):
    """States with the given p(t); phi = phi_rate * t (rad), so bank at time t is known."""
    x = np.zeros((7, T.size))
    x[0] = p
    x[5] = phi_rate * T
    return x


SCHED = Schedule((Channel("da", 0.1),))


def judge(ap, t, x, sched, basic_fn=None, solve_fn=None, window_s=None, window_bank_deg=None, **rule):
    """:func:`pss.core.simulate.jump.verdict` on states ``x`` at times ``t`` (a run that did not diverge)."""
    return jump.verdict(SimpleNamespace(t=t, x=x, success=True, t_diverged=float("nan")), sched,
                        jump.Window(window_s, window_bank_deg),
                        jump.References(ap, basic_fn=basic_fn, solve_fn=solve_fn), jump.Rule(**rule))


def detect(x, basic=basic_const, **kw):
    return judge(None, T, x, SCHED, basic_fn=basic, solve_fn=solve_two, **kw)


def test_step_away_from_basic_branch_is_a_jump_at_its_start():
    """p sits on the basic branch, then from t = 4.00 s on the second branch: distance 2 > 1 for
    6 s > dwell, so onset = 4.00 s exactly, bank = 0.5 rad/s * 4 s = 2 rad = 114.6 deg, and the
    branch attracted to is the second one (distance 0)."""
    p = np.where(T < 4.0 - 1e-9, P_BASIC, P_OTHER)
    r = detect(history(p), window_bank_deg=720.0)
    assert r.jumped and r.in_window and r.verdict == "jump"
    assert r.onset_s == pytest.approx(4.0, abs=1e-12)
    assert r.bank_at_onset_deg == pytest.approx(np.degrees(2.0), rel=1e-12)
    assert r.branch["index"] == 1 and r.branch["distance"] == pytest.approx(0.0, abs=1e-12)
    assert not r.basic_missing


def test_excursion_shorter_than_dwell_is_not_a_jump():
    """An excursion of 0.5 s (< the 1 s dwell) and back: not a jump; the branch is the basic one."""
    p = np.where((T >= 4.0) & (T < 4.5), P_OTHER, P_BASIC)
    r = detect(history(p))
    assert not r.jumped and np.isnan(r.onset_s)
    assert r.branch["index"] == 0


def test_dwell_is_measured_in_seconds():
    """The same 1.5 s excursion is a jump with dwell 1 s and not with dwell 2 s."""
    p = np.where((T >= 4.0) & (T < 5.5), P_OTHER, P_BASIC)
    assert detect(history(p)).jumped
    assert not detect(history(p), dwell=2.0).jumped


def test_initial_approach_to_the_basic_branch_is_not_a_jump():
    """p starts 2.2 above branch I and closes in linearly over 3 s: the distance stays above 1
    for 1.64 s (> dwell), but the clock only starts at capture, so this approach is no jump."""
    p = np.where(T < 3.0, P_BASIC + 2.2 * (1 - T / 3.0), P_BASIC)
    assert np.sum(np.abs(p - P_BASIC) >= 1.0) * 0.01 > jump.DWELL  # would trip a naive rule
    r = detect(history(p))
    assert not r.jumped


def test_never_reaching_the_basic_branch_is_a_jump_from_the_start():
    """p = 2.5 + 0.5 t for t < 1 s, then 3: nearer the second branch than branch I (which is 1.5
    or more away) from t = 0 to the end: it went straight to the other state, a jump with onset
    and left_s at 0, arrived at the second branch (p = 3, stable; the stand-ins have no numerals)."""
    p = np.where(T < 1.0, 2.5 + 0.5 * T, P_OTHER)
    r = detect(history(p))
    assert r.jumped and r.onset_s == 0.0 and r.left_s == 0.0
    assert r.arrived == "p = 3.00 rad/s (stable)" and r.target["p"] == P_OTHER


def test_slow_first_approach_is_not_a_departure():
    """Away from branch I (distance 2) from t = 0 to 6 s, then on it to the end: the response
    never *left* the basic branch, it reached it late (an overshooting approach), so no jump."""
    p = np.where(T < 6.0, P_OTHER, P_BASIC)
    assert not detect(history(p)).jumped


def test_missing_basic_branch_is_a_jump_and_said_so():
    """basic_state returns None everywhere (no fold state either): only arrival at a target can
    count, and p sits on the second branch: jumped, flagged and explained."""
    r = detect(history(np.full(T.size, P_OTHER)), basic=basic_none)
    assert r.jumped and r.basic_missing and r.arrived.endswith("(stable)")
    assert "basic branch missing" in r.reason


def test_jump_after_the_360_degree_window_is_outside_it():
    """phi = 1 rad/s * t passes 360 deg at 2 pi s = 6.28 s; a jump at 7 s is a jump, but after
    a 360-deg window; a 6.5-s time window ends first when both are given; no window at all is
    the whole run (10 s), and the jump is inside it."""
    p = np.where(T < 7.0 - 1e-9, P_BASIC, P_OTHER)
    r = detect(history(p, phi_rate=1.0), window_bank_deg=360.0)
    assert r.jumped and not r.in_window and r.verdict == "jump_after_window"
    assert r.onset_s == pytest.approx(7.0, abs=1e-12)
    assert r.window_end_s == pytest.approx(2 * np.pi, abs=1e-9)
    assert detect(history(p, phi_rate=1.0), window_s=6.0, window_bank_deg=360.0).window_end_s == 6.0
    whole = detect(history(p, phi_rate=1.0))
    assert whole.verdict == "jump" and whole.window_end_s == T[-1]


def test_bank_times_interpolate_linearly():
    """phi = 0.5 t rad: 90 deg is reached at (pi/2)/0.5 = pi s, 360 deg at 4 pi s (beyond 10 s)."""
    bt = jump.bank_times(T, 0.5 * T)
    assert bt[90.0] == pytest.approx(np.pi, abs=1e-9)
    assert bt[180.0] == pytest.approx(2 * np.pi, abs=1e-9)
    assert np.isnan(bt[360.0])
    assert jump.bank_times(T, -0.5 * T)[90.0] == pytest.approx(np.pi, abs=1e-9)  # left rolls too


def test_control_discontinuity_restarts_capture():
    """A pulse ends at 2 s; the stand-in basic branch moves with the aileron (p_b = 10 da), so
    after 2 s branch I is at p = 0 and the decaying p (time constant 0.3 s) is an approach, not
    a jump."""
    sched = Schedule((Channel("da", 0.1, "pulse", 0.0, 2.0),))

    def basic_lin(ap, da, de, dr, degree):
        return np.array([10 * da, 0, 0, 0, 0])

    p = np.where(T < 2.0, 1.0, np.exp(-(T - 2.0) / 0.3) * 1.9)  # 1.9 away right after the pulse
    r = judge(None, T, history(p), sched, basic_fn=basic_lin, solve_fn=solve_two)
    assert not r.jumped


# --- on real integrations -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def weak():
    """T1 with weak roll damping (L_p = -1): its PSS has a second stable branch from ~18 deg."""
    return load_airplane(DATA / "fighter_test.yaml").with_derivatives(L_p=-1.0)


def test_jump_to_stable_branch_iii_is_detected_and_named(weak):
    """At 26 deg the gravity-free run ends on a stable non-basic PSS solution (checked against the
    predictor's list, independent of the detector); the detector must say jumped and name it."""
    da = np.radians(26.0)
    sched = Schedule((Channel("da", da),))
    tr = integrate(weak, sched, 10.0, "gravity_free")
    sol = predictor.solve(weak, da, 0.0, 0.0, 9)
    k = int(np.argmin(np.abs(sol.p - tr.x[0, -1])))
    assert abs(sol.p[k] - tr.x[0, -1]) < 0.05 and not sol.basic[k] and sol.stable[k]
    r = judge(weak, tr.t, tr.x, sched)
    assert r.jumped and r.in_window
    assert r.branch["index"] == k and not r.branch["basic"]


def test_small_aileron_is_not_a_jump(weak):
    """At 4 deg the PSS has a single stable basic solution nearby: no jump in either model."""
    sched = Schedule((Channel("da", np.radians(4.0)),))
    for model in ("appendix_a", "gravity_free"):
        tr = integrate(weak, sched, 10.0, model)
        r = judge(weak, tr.t, tr.x, sched)
        assert not r.jumped and r.branch["basic"]


# the critical-aileron search (core.jump.critical_da over core.onset) is tested in tests/core/simulate/test_critical_da.py


def _basic_only_at_zero(ap, da, de, dr, degree):
    return np.zeros(5) if da == 0 else None  # branch I missing whenever the aileron is on


@pytest.mark.parametrize("pulse_s, expect", [(0.5, False), (1.5, True)])
def test_pulse_toward_another_state_needs_the_dwell(pulse_s, expect):
    """During an aileron pulse branch I does not exist (stand-in; its fold state is trim, p = 0),
    and p = 2 is 2 away from it and nearer the second branch (p = 3): "toward" it. Afterwards p
    returns to branch I (p = 0) at once. The pulse stretch is averaged on its own (the mean is
    exactly 2 inside it), so a 0.5 s pulse is shorter than the 1 s dwell: no jump; a 1.5 s pulse
    is a jump at t = 0, toward the second branch. basic_missing either way."""
    sched = Schedule((Channel("da", 0.1, "pulse", 0.0, pulse_s),))
    p = np.where(T < pulse_s, 2.0, 0.0)
    r = judge(None, T, history(p), sched, basic_fn=_basic_only_at_zero, solve_fn=solve_two)
    assert r.jumped == expect and r.basic_missing
    if expect:
        assert r.onset_s == 0.0 and r.arrived == "toward p = 3.00 rad/s"


def _basic_with_fold(ap, da, de, dr, degree):
    return np.array([10 * da, 0, 0, 0, 0]) if da < 0.05 else None  # fold at da = 0.05 rad


def test_fold_state_is_found_by_bisection():
    """Stand-in branch I: p = 10 da up to a fold at da = 0.05; the fold state is p = 0.5 (to the
    bisection's 30 halvings of 0.1 rad: 1e-10 rad in da, 1e-9 in p)."""
    x = jump.fold_state(None, 0.1, 0.0, 0.0, 9, _basic_with_fold)
    assert x[0] == pytest.approx(0.5, abs=1e-8)
    assert jump.fold_state(None, 0.1, 0.0, 0.0, 9, basic_none) is None


def test_beyond_the_fold_onset_is_when_the_response_leaves_the_fold_state():
    """Constant da = 0.1 beyond the stand-in fold (0.05): the response lingers at the fold state
    p = 0.5 until 5 s (the saddle-node bottleneck) and then goes to p = 3: onset 5.00 s, flagged
    as beyond the fold (the 2-s mean of the step crosses the half-way point 1.75 at 5.00 s).
    With fold_ghost=False there is no basic reference, so only arrival counts: the mean, rising
    linearly from 0.5 at 4 s to 3 at 6 s, comes within ARRIVE = 0.5 of p = 3 at 5.6 s."""
    p = np.where(T < 5.0 - 1e-9, 0.5, P_OTHER)
    x = history(p)
    r = judge(None, T, x, SCHED, basic_fn=_basic_with_fold, solve_fn=solve_two)
    assert r.jumped and r.basic_missing and r.onset_s == pytest.approx(5.0, abs=1e-12)
    assert "fold" in r.reason
    r0 = judge(None, T, x, SCHED, basic_fn=_basic_with_fold, solve_fn=solve_two, fold_ghost=False)
    assert r0.jumped and r0.onset_s == pytest.approx(5.6, abs=0.011)  # one sample


# --- constructed cases on the paper's airplane C (answers known without the detector) ------------
@pytest.fixture(scope="module")
def c_plane():
    return load_airplane("C")


def _fold_da(ap, de, hi):
    """da (rad) where branch I ends between 0 and ``hi`` at elevator de: bisection on the
    predictor's existence of the basic state (independent of the detector)."""
    lo = 0.0
    assert predictor.basic_state(ap, 0.0, de, 0.0, 9) is not None
    assert predictor.basic_state(ap, hi, de, 0.0, 9) is None
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if predictor.basic_state(ap, mid, de, 0.0, 9) is None else (mid, hi)
    return hi


def _final_solution(ap, tr, da, de):
    """Index of the PSS solution (predictor) nearest to the mean of the last 2 s of a run, and
    that distance in the scaled metric: how a person reads off where the run ended."""
    sol = predictor.solve(ap, da, de, 0.0, 9)
    fin = tr.t >= tr.t[-1] - 2.0
    mean = tr.x[[0, 3, 4]][:, fin].mean(axis=1)
    d = jump.scaled_distance(mean[0], mean[1], mean[2], np.array([sol.p, sol.dalpha, sol.beta]))
    return sol, int(np.argmin(d)), float(np.min(d))


def test_gravity_free_beyond_the_fold_jumps_and_arrives_at_the_named_attractor(c_plane):
    """C, de = 3 deg, da = 6 deg: beyond the fold of branch I (predictor: the fold is below 6 deg),
    the gravity-free model (whose equilibria are exactly the degree-9 PSS solutions) ends within
    0.1 scaled units of a stable non-basic solution (read off the run, not the detector). The
    detector must call it a jump inside the whole-run window and name that very solution."""
    de, da = np.radians(3.0), np.radians(6.0)
    assert _fold_da(c_plane, de, da) < da
    sched = Schedule((Channel("de", de), Channel("da", da)))
    tr = integrate(c_plane, sched, 10.0, "gravity_free")
    sol, k, dist = _final_solution(c_plane, tr, da, de)
    assert dist < 0.1 and sol.stable[k] and not sol.basic[k]
    r = judge(c_plane, tr.t, tr.x, sched)
    assert r.verdict == "jump" and r.basic_missing
    # the detector rounds controls to 1e-8 rad to share predictor calls: the same solution to 1e-6
    assert r.target["p"] == pytest.approx(sol.p[k], abs=1e-6) and r.target["stable"]
    assert r.arrived == f"{r.arrived_branch} (stable)" and r.arrived_branch
    assert 0.0 <= r.left_s <= r.onset_s < tr.t[-1] - jump.DWELL


def test_basic_state_with_a_large_superimposed_oscillation_is_no_jump(c_plane):
    """C, de = 3 deg, da = 2 deg: branch I exists (p = 0.25 rad/s) beside two stable branches III.
    The "true basic-state trajectory" is the basic state itself (an exact equilibrium of the
    gravity-free model). Add a known oscillation of period 6 s (the period measured for C's
    weight-driven oscillation) and about twice its measured amplitude: 0.8 rad/s in p, 8 deg in
    alpha and 6 deg in beta, phased the worst way, toward branch III. Its peaks are 1.18 scaled
    units from the basic state, beyond LEAVE for 1.07 s per swing: the pre-issue-10 rule
    (distance > 1 for 1 s) calls that a jump. It is a bounded oscillation about the basic state
    that arrives nowhere: no jump. The same airplane with its weight (Appendix A) at these
    controls (it stays about branch I, as gravity-free does): no jump either."""
    de, da = np.radians(3.0), np.radians(2.0)
    sched = Schedule((Channel("de", de), Channel("da", da)))
    b = predictor.basic_state(c_plane, da, de, 0.0, 9)
    sol = predictor.solve(c_plane, da, de, 0.0, 9)
    assert b is not None and np.sum(sol.stable & ~sol.basic) >= 1
    t = np.arange(1001) * 0.01
    osc = np.sin(2 * np.pi * t / 6.0)
    x = np.zeros((7, t.size))
    x[0], x[3], x[4] = b[0] + 0.8 * osc, b[3] + np.radians(8.0) * osc, b[4] - np.radians(6.0) * osc
    x[5] = np.cumsum(x[0]) * 0.01
    raw = jump.scaled_distance(x[0], x[3], x[4], (b[0], b[3], b[4]))
    assert max(ln for _, ln in jump._runs(raw > jump.LEAVE)) * 0.01 >= jump.DWELL  # old trigger
    r = judge(c_plane, t, x, sched)
    assert r.verdict == "no_jump" and not r.jumped and r.arrived == ""
    tra = integrate(c_plane, sched, 10.0, "appendix_a")
    assert judge(c_plane, tra.t, tra.x, sched).verdict == "no_jump"


def test_slow_passage_past_the_fold_jumps_after_the_window(c_plane):
    """C, de = 3 deg, gravity-free, da ramped from 0 to 6 deg over 12 s: branch I exists until the
    ramp passes its fold (predictor: t_fold = 12 s * da_fold / 6 deg), so no jump can start before
    t_fold (the basic state is there and stable); the run ends on a stable non-basic solution
    (read off the run). With the window ending at t_fold the verdict must be
    "jump_after_window", with an onset after t_fold and the bank angle at that time."""
    de, amp, dur = np.radians(3.0), np.radians(6.0), 12.0
    t_fold = dur * _fold_da(c_plane, de, amp) / amp
    sched = Schedule((Channel("de", de), Channel("da", amp, "ramp", 0.0, dur)))
    tr = integrate(c_plane, sched, 22.0, "gravity_free", 0.05)  # 0.05 s: 441 predictor calls
    sol, k, dist = _final_solution(c_plane, tr, amp, de)
    assert dist < 0.1 and sol.stable[k] and not sol.basic[k]
    r = judge(c_plane, tr.t, tr.x, sched, window_s=t_fold)
    assert r.verdict == "jump_after_window" and not r.in_window and r.jumped
    assert r.window_end_s == pytest.approx(t_fold) and r.onset_s > t_fold
    assert r.bank_at_onset_deg == pytest.approx(np.degrees(abs(np.interp(r.onset_s, tr.t, tr.x[5]))))
    assert r.target is not None and r.target["p"] * sol.p[k] > 0  # heading for that side's branch
    assert r.onset_s < tr.t[-1]  # so with no window (the whole run) it is a "jump"


def test_divergence_is_a_jump_from_when_it_left():
    """p on the basic branch until 5 s, then growing as exp(3 (t - 5)) - 1 + P_BASIC until it
    passes the integrator's divergence bound (1e3) at t = 5 + ln(1e3) / 3 = 7.30 s, where the run
    stops (the states after it are NaN, as a simulator that gave up would leave them). The
    verdict is a jump that 'diverged' (it passes the second branch, p = 3, on the way, but does
    not stop there), with onset and left_s when the raw p leaves the basic state by LEAVE = 1:
    exp(3 (t - 5)) - 1 = 1 at t = 5 + ln(2) / 3 = 5.231 s (to one 0.01-s sample)."""
    from pss.core.simulate.integrate import DIVERGENCE_BOUND

    p = P_BASIC + np.where(T < 5.0, 0.0, np.expm1(3.0 * np.clip(T - 5.0, 0, None)))
    p[p > DIVERGENCE_BOUND] = np.nan
    r = detect(history(p))
    assert r.jumped and r.arrived == "diverged"
    assert r.left_s == pytest.approx(5.0 + np.log(2.0) / 3.0, abs=0.011) and r.onset_s == r.left_s


def test_ninth_degree_target_is_named_after_its_fifth_degree_branch():
    """B at de = 2, da = 5 (Fig. 5) jumps to a stable branch; the detector's degree-9 target must carry
    the numeral of the fifth-degree branch it coincides with (the paper numbers fifth-degree diagrams),
    taken here independently from ``pss.solve(..., degree=5, label=True)`` at the same controls: the
    stable non-basic solution nearest the run's final state."""
    import pss

    df = pss.simulate("B", da_deg=5.0, de_deg=2.0, t_end=10.0, model="gravity_free")
    j = pss.detect_jump(df)
    assert j["verdict"] == "jump"
    sol = pss.solve("B", da_deg=5.0, de_deg=2.0, degree=5, label=True)
    other = sol[(~sol["basic"]) & sol["stable"]]
    end = df.iloc[-200:]
    k = ((other["p"] - end["p"].mean()) ** 2).idxmin()
    assert j["arrived_branch"] == other.loc[k, "branch"] == "III"


# --- the Verdict object and the divergence clause ---------------------------------------------------
def test_verdict_is_frozen_with_an_enum_outcome_and_a_record():
    """The verdict of the step case above: an Outcome, a frozen object, and a record with the keys the
    public detect_jump returns (the values read off the object itself)."""
    import dataclasses

    p = np.where(T < 4.0 - 1e-9, P_BASIC, P_OTHER)
    r = detect(history(p))
    assert r.outcome is jump.Outcome.JUMP and r.outcome == "jump" and r.verdict == "jump"
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.onset_s = 0.0
    d = r.to_dict()
    assert set(d) == {"verdict", "jumped", "onset_s", "destination", "in_window", "window_end_s", "bank_at_onset_deg",
                      "left_s", "arrived", "arrived_branch", "basic_missing", "reason", "threshold",
                      "branch_p", "branch_alpha_deg", "branch_beta_deg", "branch_basic", "branch_stable",
                      "branch_distance", "branch_spread", "branch_steady"}
    assert (d["onset_s"], d["left_s"], d["jumped"], d["branch_p"]) == (r.onset_s, r.left_s, True, P_OTHER)
    assert d["destination"] == r.destination == "steady"  # it arrived at the other PSS state


def test_a_divergence_inside_the_window_is_a_jump_at_its_time():
    """A run on the basic branch that the simulator reports diverged at 3.00 s (planted): with the
    window ending at 5 s it is a jump at 3.00 s that arrived at "diverged"; with the window ending at
    2 s the rule judges it: it never left the basic state before the divergence, so the onset is the
    divergence's time, after the window."""
    n = 301  # 0..3 s
    run = SimpleNamespace(t=T[:n], x=history(np.full(T.size, P_BASIC))[:, :n], success=False, t_diverged=3.0)
    refs = jump.References(None, basic_fn=basic_const, solve_fn=solve_two)
    inside = jump.verdict(run, SCHED, jump.Window(5.0), refs)
    assert inside.outcome is jump.Outcome.JUMP and inside.onset_s == 3.0 and inside.arrived == "diverged"
    after = jump.verdict(run, SCHED, jump.Window(2.0), refs)
    assert after.outcome is jump.Outcome.JUMP_AFTER_WINDOW
    assert after.onset_s == pytest.approx(3.0, abs=1e-12) and after.arrived == "diverged"


# --- unresolved: still departing when the run ends ----------------------------------------------------
def test_a_run_still_away_at_its_end_that_arrived_nowhere_is_unresolved():
    """p leaves the basic branch at 4 s for p = P_BASIC - 1.5 (1.5 scaled units from it, 3.5 from
    the other branch: away, but toward nothing) and is still there at 10 s: unresolved, with left_s
    the time the averaged state is 1 unit out."""
    p = np.where(T < 4.0 - 1e-9, P_BASIC, P_BASIC - 1.5)
    r = detect(history(p))
    assert r.outcome is jump.Outcome.UNRESOLVED and r.verdict == "unresolved"
    assert not r.jumped and not r.in_window and np.isnan(r.onset_s)
    # the centred 2-s mean of a 1.5-unit step reaches 1 unit where 2/3 of its window lies past the
    # step: at 4 s - 1 s + 2 s * 2/3 = 4.33 s
    assert r.left_s == pytest.approx(4.0 - 1.0 + 2.0 * 2.0 / 3.0, abs=0.011)
    assert r.reason.startswith("unresolved: ")
    back = np.where((T >= 4.0) & (T < 7.0), P_BASIC - 1.5, P_BASIC)  # the same excursion, back by 7 s
    assert detect(history(back)).outcome is jump.Outcome.NO_JUMP


def _planted(outcome, onset=float("nan")):
    return jump.Verdict(outcome, onset, 8.0, 10.0, float("nan"), "", "", False, "planted")


def test_an_unresolved_run_is_extended_up_to_three_times_its_length():
    """The driver's rule: run again 2x, 3x as long while unresolved, with the window of the requested
    run (its end stays 10 s); resolved at 20 s -> that verdict, said so; never -> unresolved at 30 s."""
    asked, windows = [], []

    def judge_at(resolve_at):
        def judge(run, window):
            windows.append(window)
            return _planted(jump.Outcome.JUMP_AFTER_WINDOW, 12.0) if run >= resolve_at else \
                _planted(jump.Outcome.UNRESOLVED)
        return judge

    def run_fn(t):
        asked.append(t)
        return t

    run, v = jump.extend_until_resolved(run_fn, judge_at(20.0), 10.0, jump.Window())
    assert asked == [10.0, 20.0] and run == 20.0 and v.outcome is jump.Outcome.JUMP_AFTER_WINDOW
    assert all(w == jump.Window(10.0, None) for w in windows) and "running it to 20 s" in v.reason
    asked.clear()
    run, v = jump.extend_until_resolved(run_fn, judge_at(1e9), 10.0, jump.Window(None, 360.0))
    assert asked == [10.0, 20.0, 30.0] and v.outcome is jump.Outcome.UNRESOLVED
    assert windows[-1] == jump.Window(10.0, 360.0) and "still unresolved when run to 30 s" in v.reason
    asked.clear()
    run, v = jump.extend_until_resolved(run_fn, lambda r, w: _planted(jump.Outcome.NO_JUMP), 10.0, jump.Window())
    assert asked == [10.0] and v.reason == "planted"  # resolved: never extended


def test_airplane_a_at_6_deg_is_still_departing_at_10_s_and_arrives_later():
    """The case of the report (A, da = 6 deg, Appendix A, 10 s): at 10 s the run is more than LEAVE
    from the basic PSS state (computed here from the predictor, not the verdict) and p is still
    climbing, so 10 s cannot tell: unresolved. Run on, it arrives at another state after 10 s."""
    from pss import simulation

    ap = load_airplane("A")
    sched = Schedule.from_deg(6.0)
    tr = integrate(ap, sched, 10.0, "appendix_a")
    b = predictor.basic_state(ap, np.radians(6.0), 0.0, 0.0, 9)
    d_end = jump.scaled_distance(tr.x[0, -1], tr.x[3, -1], tr.x[4, -1], (b[0], b[3], b[4]))
    assert d_end > jump.LEAVE and tr.x[0, -1] > tr.x[0, -101] > tr.x[0, -201]  # away, p still rising
    v10 = jump.verdict(tr, sched, jump.Window(), jump.References(ap))
    assert v10.outcome is jump.Outcome.UNRESOLVED and v10.left_s < 10.0
    last, v = simulation.judged(ap, sched, 10.0, "appendix_a")
    assert v.outcome is jump.Outcome.JUMP_AFTER_WINDOW and v.onset_s > 10.0 and last.trajectory.t[-1] > 10.0

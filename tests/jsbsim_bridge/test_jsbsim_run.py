"""JSBSim runs (issue 5): trim, small-amplitude agreement with Appendix A, speed hold, quiet console.

Expected values come from the issue's acceptance numbers (trim, 0.5 % speed band), from an
independent integration of (A1)-(A7) (pss.core.model.appendix_a.rhs7 with scipy's DOP853 at 1e-11),
from the documented drag model, or from exact identities.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from scipy.integrate import solve_ivp  # noqa: E402

from pss.airplane_file import builtin_names, load_airplane  # noqa: E402
from pss.core.model.airplane import G_FPS2  # noqa: E402
from pss.core.model.appendix_a import rhs7  # noqa: E402
from pss.core.model.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import simulate_jsbsim  # noqa: E402
from pss.jsbsim_bridge import export as ex  # noqa: E402
from pss.jsbsim_bridge.run import COLUMNS, build_fdm, quiet_jsbsim, set_trim_ic  # noqa: E402


T1 = str(Path(__file__).resolve().parents[1] / "data" / "fighter_test.yaml")
AIRPLANES = [T1] + builtin_names()


@pytest.mark.parametrize("name", AIRPLANES)
def test_trim_holds_for_10_s_with_zero_inputs(name):
    """Issue 5 acceptance: zero inputs, 10 s: |p|, |q|, |r| < 1e-4 rad/s and |alpha - alpha0| < 0.05 deg.

    (Level flight round the planet pitches at -V/r ~ 3e-5 rad/s, inside the bound.)
    """
    ap = load_airplane(name)
    df = simulate_jsbsim(ap, Schedule(), 10.0)
    assert list(df.columns) == list(COLUMNS)
    assert df["t"].iloc[-1] == pytest.approx(10.0)
    assert df[["p", "q", "r"]].abs().to_numpy().max() < 1e-4
    assert (df["alpha_deg"] - math.degrees(ap.alpha0)).abs().max() < 0.05
    assert df["V_fps"].iloc[0] == pytest.approx(ap.speed_fps, rel=1e-12)


def _appendix_a_p(ap, da, t):
    """p(t) of (A1)-(A7) for constant da from trim (independent, tight-tolerance reference)."""
    x0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ap.theta0])
    sol = solve_ivp(lambda tt, x: rhs7(ap, x, da, 0.0, 0.0), (t[0], t[-1]), x0, t_eval=t,
                    method="DOP853", rtol=1e-11, atol=1e-13)
    assert sol.success
    return sol.y[0]


#: 1 % of the peak roll rate. Reasoning: both models have the same derivatives, inertia coupling
#: and (to first order) kinematics; at small amplitude they differ only by (i) the small-angle
#: weight term of (A4), whose linear part has an extra (g/V) sin(theta0) dtheta that the exact
#: term lacks, (ii) JSBSim's gravity at h0, g0 (R/(R + h0))^2 (-0.3 % at 32 000 ft), (iii)
#: second-order kinematic terms (p beta (1 - cos alpha), r beta sin alpha), and (iv) integration
#: error (AB3 at 200 Hz, below 1e-5 of p). Each reaches p only through the alpha and beta it
#: perturbs, so each is well under 0.3 % of p over 5 s; 1 % keeps a margin while a 2 % error
#: in one lateral derivative (checked below) would already exceed it.
SMALL_DA_TOL = 0.01


@pytest.mark.parametrize("name", AIRPLANES)
def test_small_aileron_p_agrees_with_appendix_a_integrator(name):
    """Issue 5 acceptance: da = 0.5 deg, 5 s, JSBSim (speed hold) vs (A1)-(A7): |dp| <= 1 % of max |p|."""
    ap = load_airplane(name)
    da = math.radians(0.5)
    df = simulate_jsbsim(ap, Schedule.from_deg(da_deg=0.5), 5.0)
    t = df["t"].to_numpy()
    p_ref = _appendix_a_p(ap, da, t)
    scale = np.abs(p_ref).max()
    err = np.abs(df["p"].to_numpy() - p_ref).max()
    assert err <= SMALL_DA_TOL * scale, f"max |dp| = {err:.3e} rad/s, {err / scale:.2%} of peak p"
    # the tolerance can fail: a 2 % change of L_p in the reference is already outside it
    p_bad = _appendix_a_p(ap.with_derivatives(L_p=1.02 * ap.derivatives.L_p), da, t)
    assert np.abs(df["p"].to_numpy() - p_bad).max() > SMALL_DA_TOL * scale


def test_speed_hold_force_cancels_drag_at_trim():
    """At trim the total force along the velocity, plus the weight component, is zero.

    Exact identity for V-dot = 0 (forces from JSBSim's totals, which include the external force;
    weight from JSBSim's gravity and mass); with the hold off the same sum is minus the drag of the
    documented drag model, qbar S (CD0 + CL^2/(pi e AR)). Tolerance 1e-9 of the drag (round-off).
    """
    ap = load_airplane(T1)
    g = ap.geometry
    cl = ex.trim_condition(ap)["CL_trim"]
    drag = ap.qbar_psf * g.wing_area_ft2 * (0.020 + cl ** 2 / (math.pi * 0.80 * g.span_ft ** 2 / g.wing_area_ft2))
    for hold, want in ((True, 0.0), (False, -drag)):
        with quiet_jsbsim() as log:
            fdm = build_fdm(ap, speed_hold=hold, log=log)
            set_trim_ic(fdm)
        a, b = fdm["aero/alpha-rad"], fdm["aero/beta-rad"]
        th, ph = fdm["attitude/theta-rad"], fdm["attitude/phi-rad"]
        v_hat = np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
        f_body = np.array([fdm[f"forces/fb{k}-total-lbs"] for k in "xyz"])
        weight = fdm["inertia/mass-slugs"] * fdm["accelerations/gravity-ft_sec2"] * np.array(
            [-math.sin(th), math.sin(ph) * math.cos(th), math.cos(ph) * math.cos(th)])
        assert float((f_body + weight) @ v_hat) == pytest.approx(want, abs=1e-9 * drag)


def test_speed_hold_keeps_speed_in_a_roll():
    """Issue 5: with the speed hold, V stays within 0.5 % through a rolling manoeuvre (> 360 deg)."""
    ap = load_airplane(T1)
    df = simulate_jsbsim(ap, Schedule.from_deg(da_deg=10.0), 10.0)
    assert np.isfinite(df.attrs["bank_times"][360])  # it really rolled all the way round
    assert (df["V_fps"] / ap.speed_fps - 1.0).abs().max() < 0.005


def test_speed_hold_off_decelerates_by_drag():
    """Without the hold, in trimmed flight, V falls at the drag deceleration of the drag model.

    Expected: V(1 s) = V0 - D0/m * 1 s with D0 = qbar S (CD0 + CL_trim^2/(pi e AR)) (documented
    constants), to 2 % of the decrement: over 1 s qbar falls by ~1 % and the path starts to bend.
    After 10 s the airplane has lost more than 2 % of its speed.
    """
    ap = load_airplane(T1)
    g = ap.geometry
    cl = ex.trim_condition(ap)["CL_trim"]
    ar = g.span_ft ** 2 / g.wing_area_ft2
    d0 = ap.qbar_psf * g.wing_area_ft2 * (0.020 + cl ** 2 / (math.pi * 0.80 * ar))
    df = simulate_jsbsim(ap, Schedule(), 10.0, speed_hold=False)
    dv = ap.speed_fps - df.loc[df["t"].sub(1.0).abs().idxmin(), "V_fps"]
    assert dv == pytest.approx(d0 / (g.weight_lb / G_FPS2) * 1.0, rel=0.02)
    assert df["V_fps"].iloc[-1] < 0.98 * ap.speed_fps


def test_jsbsim_prints_nothing(capfd):
    """Build, run and tear down JSBSim without a byte on stdout or stderr (issue 5)."""
    ap = load_airplane(T1)
    simulate_jsbsim(ap, Schedule.from_deg(da_deg=2.0), 0.5)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_simulate_dispatches_to_jsbsim_with_same_columns():
    """pss.simulate(model="jsbsim") gives the integrators' columns plus V_fps, h_ft, and bank times."""
    import pss.simulation as sim

    a = sim.simulate(T1, da_deg=10.0, t_end=4.0)
    j = sim.simulate(T1, da_deg=10.0, t_end=4.0, model="jsbsim")
    assert list(j.columns) == list(a.columns) + ["V_fps", "h_ft"]
    assert len(j) == len(a)
    assert set(j.attrs["bank_times"]) == set(a.attrs["bank_times"])
    assert j.attrs["bank_times"][90] == pytest.approx(a.attrs["bank_times"][90], abs=0.05)


def test_phi_is_unwrapped_like_the_integrators():
    """JSBSim wraps phi to +-180 deg; the harness unwraps it so 360-deg rolls show up."""
    ap = load_airplane(T1)
    df = simulate_jsbsim(ap, Schedule.from_deg(da_deg=20.0), 6.0)
    assert df["phi_deg"].iloc[-1] > 360.0
    assert np.all(np.diff(df["phi_deg"].to_numpy()) > -1.0)  # no 360-deg jumps


def test_dt_out_must_be_whole_steps():
    ap = load_airplane(T1)
    with pytest.raises(ValueError, match="dt_out"):
        simulate_jsbsim(ap, Schedule(), 1.0, dt_out=0.0123)


def _worker(name):
    from pss.airplane_file import load_airplane
    from pss.core.model.inputs import Schedule
    from pss.jsbsim_bridge import simulate_jsbsim

    return float(simulate_jsbsim(load_airplane(name), Schedule.from_deg(da_deg=2.0), 1.0)["p"].iloc[-1])


def test_runs_in_a_spawned_worker_process():
    """FGFDMExec is built inside the worker (it cannot be pickled); results equal the parent's."""
    import multiprocessing as mp

    with mp.get_context("spawn").Pool(1) as pool:
        p_child = pool.apply(_worker, (T1,))
    assert p_child == _worker(T1)


def test_200_hz_ab3_is_converged():
    """The default integration (AB3, 200 Hz) is within 1e-4 of peak p of AB4 at 800 Hz (da = 0.5 deg, 5 s).

    Source: a self-convergence check (the finer run is the reference); 1e-4 is ten times below
    the smallest modelling difference we report (6e-4 of peak p against Appendix A for T1), so
    the rate choice does not colour the comparison. Euler at 100 Hz fails it.
    """
    ap = load_airplane(T1)
    sched = Schedule.from_deg(da_deg=0.5)
    fine = simulate_jsbsim(ap, sched, 5.0, rate_hz=800, integrator="ab4")["p"].to_numpy()
    scale = np.abs(fine).max()
    default = simulate_jsbsim(ap, sched, 5.0)["p"].to_numpy()
    assert np.abs(default - fine).max() < 1e-4 * scale
    euler = simulate_jsbsim(ap, sched, 5.0, rate_hz=100, integrator="euler")["p"].to_numpy()
    assert np.abs(euler - fine).max() > 1e-3 * scale


def test_committed_model_is_used_only_when_unchanged(tmp_path, monkeypatch):
    """An airplane whose model equals the committed file runs from the committed root; a changed one
    from a generated root (exact identity of the model text decides)."""
    from pss.jsbsim_bridge import export_jsbsim
    from pss.jsbsim_bridge import run as run_mod

    ap = load_airplane(T1)
    export_jsbsim([ap], tmp_path)
    monkeypatch.setattr(run_mod, "COMMITTED_ROOT", tmp_path)
    assert run_mod._model_root(ap, ex.aircraft_xml(ap)) == tmp_path
    changed = ap.with_derivatives(L_p=1.1 * ap.derivatives.L_p)
    other = run_mod._model_root(changed, ex.aircraft_xml(changed))
    assert other != tmp_path
    assert (other / "aircraft" / "T1" / "T1.xml").read_text() == ex.aircraft_xml(changed)

"""Time histories: ``run`` (radians), ``simulate``, ``simulate_batch`` and ``detect_jump`` (degrees at the edge).

The numerics live in :mod:`pss.core.simulate.integrate` and :mod:`pss.core.simulate.jump`; this room dispatches the
simulators (``model="jsbsim"`` and ``"jsbsim_native"`` to :mod:`pss.jsbsim_bridge`, imported lazily,
so jsbsim is only needed by those who ask for it; the bridge converts JSBSim's states to the
integrators' once), and builds the DataFrames in degrees (:meth:`SimulationResult.to_frame`).

Columns of a run: ``t`` (s), ``p``, ``q``, ``r`` (rad/s, principal body axes), ``alpha_deg``
(absolute, alpha0 + dalpha), ``beta_deg``, ``phi_deg``, ``theta_deg`` (Euler angles, phi not
wrapped so that whole rolls count). ``df.attrs`` holds ``bank_times`` ({90: s, 180: s, 270: s,
360: s}, NaN where not reached), ``airplane``, ``model``, ``schedule``, ``success``, ``message``
and ``t_diverged``.
"""

from __future__ import annotations

import math
import warnings
import functools
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

import numpy as np
import pandas as pd
from rich.progress import Progress

from . import simulators
from .api import load_airplane
from .core.model.airplane import Airplane
from .core.errors import ArgumentError
from .core.model.inputs import Schedule
from .core.simulate import integrate as _int
from .core.simulate import jump as _jump
from .core.simulate.jump import References, Verdict, Window
from .time_history import COLUMNS, frame, states_of  # noqa: F401  (a run's table)



_airplane = load_airplane  # an Airplane, a built-in name or a YAML path


def _schedule(da_deg, de_deg, dr_deg, pulse_s, schedule) -> Schedule:
    if schedule is not None:
        if not isinstance(schedule, Schedule):
            raise TypeError(f"schedule must be a pss.core.model.inputs.Schedule, got {type(schedule).__name__}")
        return schedule
    for name, v in (("da_deg", da_deg), ("de_deg", de_deg), ("dr_deg", dr_deg)):
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ArgumentError(f"{name} must be a finite number of degrees, got {v!r}")
    if pulse_s is not None and not (isinstance(pulse_s, (int, float)) and pulse_s > 0):
        raise ArgumentError(f"pulse_s must be a positive duration in seconds, got {pulse_s!r}")
    return Schedule.from_deg(da_deg, de_deg, dr_deg, pulse_s)


@dataclass(frozen=True)
class SimulationResult:
    """One time history in radians, as the simulator gave it, and its verdict.

    Attributes
    ----------
    airplane : the airplane simulated.
    trajectory : :class:`pss.core.simulate.integrate.Trajectory`: ``t`` (s), ``x`` (7, nt) in rad/s and rad
        (p, q, r, dalpha, beta, phi, theta; phi not wrapped), ``success``, ``message``, ``t_diverged``.
    outputs : further outputs of the simulator by name (JSBSim: ``V_fps`` ft/s, ``h_ft`` ft).
    meta : what the run records beside its states (model, schedule, success, message, t_diverged,
        and the simulator's own settings); the frame's ``attrs``.
    verdict : :class:`pss.core.simulate.jump.Verdict` of the run (from :func:`simulate`: judged over the whole
        run on first use, the run extended up to three times its length while it is unresolved;
        None from :func:`run`).

    For one release the object also answers as the DataFrame :func:`simulate` used to return
    (``res["p"]``, ``len(res)``, ``res.attrs``, ``res.to_csv``, ...); use :meth:`to_frame`.
    """

    airplane: Airplane
    trajectory: _int.Trajectory
    outputs: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    judge: Callable[[], Verdict] | None = field(default=None, repr=False, compare=False)

    @functools.cached_property
    def verdict(self) -> Verdict | None:
        return self.judge() if self.judge is not None else None

    def to_frame(self) -> pd.DataFrame:
        """The run as a DataFrame of :data:`COLUMNS` (degrees at this edge) and the extra outputs."""
        tr = self.trajectory
        df = frame(self.airplane, tr.t, tr.x, **self.meta)
        for name, values in self.outputs.items():
            df[name] = values
        return df

    # --- the DataFrame of earlier releases (one release more) ------------------------------------
    @functools.cached_property
    def _frame(self) -> pd.DataFrame:
        return self.to_frame()

    def __getitem__(self, key):
        return self._frame[key]

    def __len__(self) -> int:
        return len(self.trajectory.t)

    def __getattr__(self, name: str):
        if name.startswith("_"):  # pickling and dataclass machinery must not reach the frame
            raise AttributeError(name)
        return getattr(self._frame, name)


def _run_integrator(ap, schedule, t_end, model, dt_out, kw):
    return _int.integrate(ap, schedule, t_end, model, dt_out, **kw), {}, {}


def _run_jsbsim(ap, schedule, t_end, model, dt_out, kw):
    from .jsbsim_bridge import run as bridge  # lazy: only this simulator needs jsbsim

    data, t_div = bridge.run_jsbsim(ap, schedule, t_end, dt_out=dt_out, **kw)
    tr, extra = bridge.jsbsim_trajectory(data, ap, model, schedule, t_div)
    attrs = {"speed_hold": bool(kw.get("speed_hold", True)),
             "rate_hz": float(kw.get("rate_hz", bridge.DEFAULT_RATE_HZ)),
             "integrator": kw.get("integrator", bridge.DEFAULT_INTEGRATOR)}
    return tr, extra, attrs


def _run_native(ap, schedule, t_end, model, dt_out, kw):
    """The shipped JSBSim aircraft an imported file came from."""
    from .jsbsim_bridge.native import NativeModel  # lazy: only this simulator needs jsbsim
    from .jsbsim_bridge.run import jsbsim_trajectory

    native = kw.pop("native", None) or NativeModel.from_airplane(ap)
    data, t_div = native.run(schedule, t_end, dt_out=dt_out, **kw)
    tr, extra = jsbsim_trajectory(data, ap, model, schedule, t_div)
    return tr, extra, {"speed_hold": bool(kw.get("speed_hold", True)), **native.attrs()}


#: how :func:`run` runs each :attr:`pss.simulators.Simulator.runner`
_RUNNERS = {"integrator": _run_integrator, "jsbsim": _run_jsbsim, "jsbsim_native": _run_native}


def run(ap, schedule: Schedule, t_end: float = 10.0, model: str = "appendix_a", dt_out: float = 0.01,
        **kw) -> SimulationResult:
    """One time history of any simulator, in radians (no verdict): the one place that dispatches
    ``model`` (a name of :data:`pss.simulators.SIMULATORS`; see :func:`simulate` for the models and
    ``**kw``). A divergent run is flagged (``trajectory.success`` False, ``t_diverged``) with a
    RuntimeWarning, never raised; an unknown model raises :class:`pss.simulators.UnknownSimulator`."""
    ap = _airplane(ap)
    sim = simulators.get(model)
    tr, extra, attrs = _RUNNERS[sim.runner](ap, schedule, t_end, model, dt_out, kw)
    if not tr.success:
        warnings.warn(f"{ap.name}, {model}: {tr.message}", RuntimeWarning, stacklevel=2)
    attrs = {"model": model, "schedule": schedule, "success": tr.success, "message": tr.message,
             "t_diverged": tr.t_diverged, **attrs}
    return SimulationResult(ap, tr, extra, attrs)


def judged(ap, schedule: Schedule, t_end: float, model: str = "appendix_a", dt_out: float = 0.01,
           window: Window | None = None, references: References | None = None,
           first: SimulationResult | None = None, **kw):
    """Run and judge: :func:`run`, then :func:`pss.core.simulate.jump.verdict` (default window: the whole
    run; default references: the predictor's, degree 9), the run extended up to three times its
    length while it is unresolved (:func:`pss.core.simulate.jump.extend_until_resolved`).

    Parameters
    ----------
    first : the requested run, if it was run already (only its extensions are simulated then).
    **kw : the simulator's options, as for :func:`run`.

    Returns
    -------
    (SimulationResult of the last run, Verdict or None when there is no history to judge)
    """
    ap = _airplane(ap)
    refs = references if references is not None else _jump.References(ap)

    def judge(res, w):
        if len(res.trajectory.t) < 2 and res.trajectory.success:
            return None
        return _jump.verdict(res.trajectory, schedule, w, refs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a divergence is judged, not warned

        def run_for(t):
            if first is not None and t == t_end:
                return first
            return run(ap, schedule, t, model, dt_out, **kw)

        return _jump.extend_until_resolved(run_for, judge, t_end, window or _jump.Window())


def simulate(ap, da_deg: float = 0.0, de_deg: float = 0.0, dr_deg: float = 0.0, t_end: float = 10.0,
             model: str = "appendix_a", pulse_s: float | None = None, schedule: Schedule | None = None,
             dt_out: float = 0.01, **kw) -> pd.DataFrame:
    """One time history of an airplane for constant controls, an aileron pulse, or any schedule.

    Parameters
    ----------
    ap : :class:`Airplane`, built-in name (``"A"``) or path to an airplane YAML file.
    da_deg, de_deg, dr_deg : deg, controls from trim, constant from t = 0 (``de > 0`` pitch-down).
    t_end : s.
    model : ``"appendix_a"`` (Eqs. A1-A7 with weight), ``"gravity_free"`` (g/V dropped; its
        equilibria are the PSS solutions), ``"jsbsim"`` (6-DOF, :mod:`pss.jsbsim_bridge`) or
        ``"jsbsim_native"`` (the shipped JSBSim aircraft an imported file came from, open loop through
        its adapter, :mod:`pss.jsbsim_bridge.native`; ``native=`` a ``NativeModel`` to reuse).
    pulse_s : s; if given, the aileron is a rectangular pulse of this length from t = 0 (Fig. 1).
    schedule : a :class:`Schedule` (rad) replacing da/de/dr/pulse (steps, ramps, combinations).
    dt_out : s, uniform output spacing.
    **kw : passed to :func:`pss.core.simulate.integrate.integrate` (``x0``, ``rtol``, ``atol``) or to
        ``pss.jsbsim_bridge.simulate_jsbsim``.

    Returns
    -------
    SimulationResult
        ``.to_frame()``: the DataFrame of :data:`COLUMNS` (degrees at the edge);
        ``attrs["bank_times"]`` = {90, 180, 270, 360 deg: first time, s}. ``.verdict``: the jump
        verdict (:class:`pss.core.simulate.jump.Verdict`) over the whole run, computed on first use; a run
        still departing at ``t_end`` is run on up to three times as long before it is called
        unresolved (the result keeps the requested run). ``.trajectory``: the states in radians.
        A divergent run is not an exception: the table stops at the divergence, ``attrs["success"]``
        is False and ``attrs["t_diverged"]`` gives the time (a warning is issued). For one release
        the result also answers as that DataFrame (``res["p"]``, ``len(res)``, ``res.attrs``).
    """
    sched = _schedule(da_deg, de_deg, dr_deg, pulse_s, schedule)
    res = run(ap, sched, t_end, model, dt_out, **kw)

    def judge():  # on first use of .verdict: the whole run, extended while unresolved
        return judged(res.airplane, sched, t_end, model, dt_out, first=res, **kw)[1]
    return replace(res, judge=judge)


@dataclass
class BatchResult:
    """Many runs of one airplane: the raw arrays and a lazy per-case DataFrame."""

    airplane: Airplane
    trajectories: _int.BatchTrajectory

    def __len__(self) -> int:
        return len(self.trajectories.success)

    def frame(self, j: int) -> pd.DataFrame:
        tr = self.trajectories.case(j)
        return frame(self.airplane, tr.t, tr.x, model=tr.model, schedule=tr.schedule,
                     success=tr.success, message=tr.message, t_diverged=tr.t_diverged)

    def frames(self) -> list[pd.DataFrame]:
        return [self.frame(j) for j in range(len(self))]


def simulate_batch(ap, cases: Sequence, t_end: float = 10.0, model: str = "appendix_a",
                   dt_out: float = 0.01, progress: bool = False, **kw) -> BatchResult:
    """Many time histories of one airplane at once (vectorised DOP853, :func:`integrate_batch`).

    Parameters
    ----------
    ap : airplane, name or path.
    cases : sequence of :class:`Schedule` (rad), or of dicts with keys ``da_deg``, ``de_deg``,
        ``dr_deg``, ``pulse_s`` (deg, s).
    t_end, dt_out : s.
    model : ``"appendix_a"`` or ``"gravity_free"``.
    progress : show a rich progress bar.
    **kw : ``x0``, ``rtol``, ``atol`` of :func:`pss.core.simulate.integrate.integrate_batch`.

    Returns
    -------
    BatchResult
        Divergent cases are flagged (``trajectories.success``, ``t_diverged``), never raised.
    """
    ap = _airplane(ap)
    if not len(cases):
        raise ArgumentError("simulate_batch: cases is empty; give at least one Schedule or dict")
    scheds = []
    for i, c in enumerate(cases):
        if isinstance(c, Schedule):
            scheds.append(c)
        elif isinstance(c, dict):
            unknown = set(c) - {"da_deg", "de_deg", "dr_deg", "pulse_s"}
            if unknown:
                raise ArgumentError(f"case {i}: unknown key(s) {sorted(unknown)}")
            scheds.append(_schedule(c.get("da_deg", 0.0), c.get("de_deg", 0.0), c.get("dr_deg", 0.0),
                                    c.get("pulse_s"), None))
        else:
            raise TypeError(f"case {i}: expected a Schedule or a dict, got {type(c).__name__}")
    if model not in simulators.BATCHABLE:
        raise ArgumentError(f"simulate_batch: model must be one of {simulators.BATCHABLE}, got {model!r}")
    if progress:
        with Progress(transient=True) as bar:
            task = bar.add_task(f"{len(scheds)} runs of {ap.name}", total=1.0)
            bt = _int.integrate_batch(ap, scheds, t_end, model, dt_out,
                                      progress=lambda f: bar.update(task, completed=f), **kw)
    else:
        bt = _int.integrate_batch(ap, scheds, t_end, model, dt_out, **kw)
    return BatchResult(ap, bt)


def _trajectory(run_, ap):
    """(trajectory in radians, schedule or None) of a DataFrame from :func:`simulate` (its degrees
    converted back: the public edge for a user's table), a :class:`SimulationResult` or a
    :class:`pss.core.simulate.integrate.Trajectory`."""
    if isinstance(run_, pd.DataFrame):
        t, x = states_of(run_, ap)
        ok, t_div = run_.attrs.get("success", True), run_.attrs.get("t_diverged")
        t_div = float("nan") if t_div is None else float(t_div)
        return _int.Trajectory(t, x, bool(ok), "", t_div), run_.attrs.get("schedule")
    if isinstance(run_, SimulationResult):
        return run_.trajectory, run_.attrs.get("schedule")
    return run_, getattr(run_, "schedule", None)


def detect_jump(run, ap=None, schedule: Schedule | None = None, degree: int = 9, *,
                window_s: float | None = None, window_bank_deg: float | None = None, **kw) -> dict:
    """Jump verdict of one run by the rule of :mod:`pss.core.simulate.jump` (:func:`pss.core.simulate.jump.verdict`),
    as a record (degrees at the edge). The run is judged as given: one still departing at its end is
    "unresolved" here, where ``pss.simulate(...).verdict`` runs it on to resolve it.

    Parameters
    ----------
    run : DataFrame from :func:`simulate` (its ``attrs`` carry the schedule), a
        :class:`SimulationResult` or a :class:`pss.core.simulate.integrate.Trajectory`.
    ap : airplane, name or path (default: the DataFrame's ``attrs["airplane"]``).
    schedule : the controls, if ``run`` does not carry them.
    degree : PSS degree of the references (9: exact equilibria of the gravity-free model).
    window_s, window_bank_deg : end of the manoeuvre window: a time (s) and/or a bank angle |phi|
        (deg); either may be None (not used); both None: the whole run.
    **kw : the numbers of :class:`pss.core.simulate.jump.Rule` (``leave``, ``arrive``, ``envelope``,
        ``dwell``, ``average_s``, ``final_window``, ``fold_ghost``) and ``name_branches`` of
        :class:`pss.core.simulate.jump.References`.

    Returns
    -------
    dict
        :meth:`pss.core.simulate.jump.Verdict.to_dict`: verdict ("jump", "jump_after_window", "no_jump",
        "unresolved"),
        jumped (anywhere in the run), onset_s, in_window (verdict == "jump"), window_end_s,
        bank_at_onset_deg, left_s, arrived, arrived_branch, basic_missing, reason, threshold, and the
        PSS solution nearest the final state (branch_p, branch_alpha_deg, branch_beta_deg,
        branch_basic, branch_stable, branch_distance, branch_spread, branch_steady; None when there
        is none).
    """
    if isinstance(run, pd.DataFrame) and ap is None:
        ap = run.attrs.get("airplane_object", run.attrs.get("airplane"))
    elif isinstance(run, SimulationResult) and ap is None:
        ap = run.airplane
    ap = _airplane(ap)
    tr, carried = _trajectory(run, ap)
    schedule = schedule if schedule is not None else carried
    if schedule is None:
        raise ArgumentError("detect_jump needs the run's control schedule")
    name_branches = kw.pop("name_branches", True)
    unknown = set(kw) - set(_jump.Rule.__dataclass_fields__)
    if unknown:
        raise TypeError(f"detect_jump: unknown option(s) {sorted(unknown)}")
    return _jump.verdict(tr, schedule, _jump.Window(window_s, window_bank_deg),
                         _jump.References(ap, degree, name_branches=name_branches),
                         _jump.Rule(**kw)).to_dict()


def branch_label(j: dict) -> str:
    """Short text for the PSS solution nearest the final state of a :func:`detect_jump` record
    (:func:`pss.core.simulate.jump.describe_final_state`)."""
    return _jump.describe_final_state(j)


def critical_da_deg(ap, da_lo_deg: float, da_hi_deg: float, de_deg: float = 0.0,
                    dr_deg: float = 0.0, model: str = "appendix_a", t_end: float = 10.0,
                    tol_deg: float = 0.1, step_deg: float = 0.5, window_s: float | None = None,
                    window_bank_deg: float | None = None, extra_deg=(), dt_out: float = 0.01,
                    **kw) -> dict:
    """Where a simulator jumps within the manoeuvre window, on one side of the aileron (deg).

    The one onset search (:mod:`pss.core.simulate.onset`, through :func:`pss.core.simulate.jump.critical_da`): |da| in
    ``[|da_lo_deg|, |da_hi_deg|]`` (the side is the sign of ``da_hi_deg``) is scanned every
    ``step_deg`` (plus ``extra_deg``), then every change of verdict is refined to ``tol_deg``. The
    integrators run each round as one batch; JSBSim runs one case at a time.

    Each run is judged by :func:`pss.core.simulate.jump.verdict`: a jump counts when its onset lies inside
    the window, which ends at the first of ``window_s`` (default: ``t_end``) and |phi| reaching
    ``window_bank_deg`` (default: not used); a divergence inside the window counts as a jump at its
    time.

    Returns
    -------
    dict
        da_critical_deg (first onset, NaN if none), da_below_deg / da_above_deg (its bracket),
        intervals_deg [(low, high), ...], single_interval, converged, message, evaluations
        [(da deg, jumped bool or None, onset s), ...].
    """
    ap = _airplane(ap)
    if not (isinstance(tol_deg, (int, float)) and math.isfinite(tol_deg) and tol_deg >= 1e-3):
        raise ArgumentError(f"tol_deg must be at least 1e-3 deg (a smaller search never ends), got {tol_deg!r}")
    window = _jump.Window(t_end if window_s is None else float(window_s), window_bank_deg)
    sim = simulators.get(model)
    if not sim.batchable:  # same search, each point one run of the simulator
        if sim.needs_native and "native" not in kw:
            from .jsbsim_bridge.native import NativeModel

            kw["native"] = NativeModel.from_airplane(ap)
        sim_kw = {k: kw.pop(k) for k in ("native",) if k in kw}

        def run_many(schedules, t_run):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # a divergence is judged, not warned
                return [run(ap, sched, t_run, model, dt_out, **sim_kw).trajectory for sched in schedules]

        kw["run_many"] = run_many

    r = _jump.critical_da(ap, math.radians(da_lo_deg), math.radians(da_hi_deg), math.radians(de_deg),
                          math.radians(dr_deg), model, t_end, math.radians(tol_deg),
                          math.radians(step_deg), extra=[math.radians(e) for e in extra_deg],
                          dt_out=dt_out, window=window, **kw)
    return {"da_critical_deg": math.degrees(r.da_critical), "da_below_deg": math.degrees(r.da_below),
            "da_above_deg": math.degrees(r.da_above),
            "intervals_deg": [(math.degrees(a), math.degrees(b)) for a, b in r.intervals],
            "single_interval": r.single_interval, "converged": r.converged, "message": r.message,
            "evaluations": [(math.degrees(a), j, o) for a, j, o in r.evaluations]}


def summary(df: pd.DataFrame, jump: dict | None = None) -> str:
    """A few lines for the command line: bank-angle times and the jump verdict."""
    bt = df.attrs.get("bank_times", {})
    lines = [f"airplane {df.attrs.get('airplane')}, model {df.attrs.get('model')}, "
             f"t_end {df['t'].iloc[-1]:.2f} s, {len(df)} samples"]
    if not df.attrs.get("success", True):
        lines.append(f"DIVERGED: {df.attrs.get('message')}")
    lines.append("bank angle reached: " + ", ".join(
        f"{int(k)} deg at {v:.2f} s" if np.isfinite(v) else f"{int(k)} deg never" for k, v in bt.items()))
    lines.append(f"final p = {df['p'].iloc[-1]:.3f} rad/s, alpha = {df['alpha_deg'].iloc[-1]:.2f} deg, "
                 f"beta = {df['beta_deg'].iloc[-1]:.2f} deg")
    if jump is not None:
        lines.append(verdict_line(jump))
        if jump["basic_missing"]:
            lines.append("note: " + jump["reason"].split("; ")[-1])
    return "\n".join(lines)


def verdict_line(j: dict) -> str:
    """One line: ``JUMP at t = 4.50 s (left I at 4.10 s, arrived at III (stable), bank 290 deg)``,
    ``JUMP AFTER THE WINDOW ...`` (with the window's end), ``UNRESOLVED ...: <reason>`` or
    ``no jump: <reason>``."""
    if j["verdict"] == _jump.Outcome.UNRESOLVED:
        return "UNRESOLVED (neither jump nor no jump): " + j["reason"].removeprefix("unresolved: ")
    if not j["jumped"]:
        return "no jump: " + j["reason"]
    ref = "I's fold state" if j.get("basic_missing") else "I"  # beyond the fold I is gone
    left = f"left {ref} at {j['left_s']:.2f} s, " if np.isfinite(j["left_s"]) else ""
    what = "diverged" if j["arrived"] == "diverged" else (
        f"arrived {j['arrived']}" if j["arrived"].startswith(("toward", "beyond")) else f"arrived at {j['arrived']}")
    head = "JUMP" if j["verdict"] == "jump" else "JUMP AFTER THE WINDOW"
    tail = "" if j["verdict"] == "jump" else f"; the window ended at {j['window_end_s']:.2f} s"
    return f"{head} at t = {j['onset_s']:.2f} s ({left}{what}, bank {j['bank_at_onset_deg']:.0f} deg{tail})"

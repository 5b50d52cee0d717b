"""Time histories as tables: ``simulate``, ``simulate_batch`` and ``detect_jump`` (degrees at the edge).

The numerics live in :mod:`pss.core.integrate` and :mod:`pss.core.jump`; this room converts units,
builds DataFrames and dispatches ``model="jsbsim"`` to :mod:`pss.jsbsim_bridge` (imported lazily,
so jsbsim is only needed by those who ask for it).

Columns of a run: ``t`` (s), ``p``, ``q``, ``r`` (rad/s, principal body axes), ``alpha_deg``
(absolute, alpha0 + dalpha), ``beta_deg``, ``phi_deg``, ``theta_deg`` (Euler angles, phi not
wrapped so that whole rolls count). ``df.attrs`` holds ``bank_times`` ({90: s, 180: s, 270: s,
360: s}, NaN where not reached), ``airplane``, ``model``, ``schedule``, ``success``, ``message``
and ``t_diverged``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pandas as pd

from .api import load_airplane
from .core.airplane import Airplane
from .core.inputs import Schedule
from .core import integrate as _int
from .core import jump as _jump

COLUMNS = ("t", "p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg")
MODELS = ("appendix_a", "gravity_free", "jsbsim")


_airplane = load_airplane  # an Airplane, a built-in name or a YAML path


def _schedule(da_deg, de_deg, dr_deg, pulse_s, schedule) -> Schedule:
    if schedule is not None:
        if not isinstance(schedule, Schedule):
            raise TypeError(f"schedule must be a pss.core.inputs.Schedule, got {type(schedule).__name__}")
        return schedule
    for name, v in (("da_deg", da_deg), ("de_deg", de_deg), ("dr_deg", dr_deg)):
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"{name} must be a finite number of degrees, got {v!r}")
    if pulse_s is not None and not (isinstance(pulse_s, (int, float)) and pulse_s > 0):
        raise ValueError(f"pulse_s must be a positive duration in seconds, got {pulse_s!r}")
    return Schedule.from_deg(da_deg, de_deg, dr_deg, pulse_s)


def frame(ap: Airplane, t: np.ndarray, x: np.ndarray, **attrs) -> pd.DataFrame:
    """DataFrame of :data:`COLUMNS` from times (s) and states (7, nt) in rad/s and rad."""
    df = pd.DataFrame({
        "t": t, "p": x[0], "q": x[1], "r": x[2],
        "alpha_deg": np.degrees(ap.alpha0 + x[3]), "beta_deg": np.degrees(x[4]),
        "phi_deg": np.degrees(x[5]), "theta_deg": np.degrees(x[6]),
    })
    df.attrs.update(attrs)
    df.attrs["airplane"] = ap.name
    df.attrs["airplane_object"] = ap  # so detect_jump(df) needs no file look-up
    df.attrs["bank_times"] = _jump.bank_times(np.asarray(t), np.asarray(x[5]))
    return df


def states_of(df: pd.DataFrame, ap: Airplane) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`frame`: (t, x) with x (7, nt) in rad/s and rad."""
    x = np.array([df["p"], df["q"], df["r"], np.radians(df["alpha_deg"]) - ap.alpha0,
                  np.radians(df["beta_deg"]), np.radians(df["phi_deg"]), np.radians(df["theta_deg"])])
    return df["t"].to_numpy(float), x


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
    **kw : passed to :func:`pss.core.integrate.integrate` (``x0``, ``rtol``, ``atol``) or to
        ``pss.jsbsim_bridge.simulate_jsbsim``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`; ``attrs["bank_times"]`` = {90, 180, 270, 360 deg: first time, s}.
        A divergent run is not an exception: the table stops at the divergence, ``attrs["success"]``
        is False and ``attrs["t_diverged"]`` gives the time (a warning is issued).
    """
    ap = _airplane(ap)
    sched = _schedule(da_deg, de_deg, dr_deg, pulse_s, schedule)
    if model == "jsbsim":
        from .jsbsim_bridge import simulate_jsbsim  # lazy: only this model needs jsbsim

        return simulate_jsbsim(ap, sched, t_end, dt_out=dt_out, **kw)
    if model == "jsbsim_native":  # the shipped JSBSim aircraft an imported file came from (issue 13)
        from .jsbsim_bridge.native import NativeModel

        native = kw.pop("native", None) or NativeModel.from_airplane(ap)
        return native.simulate(sched, t_end, dt_out=dt_out, **kw)
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    tr = _int.integrate(ap, sched, t_end, model, dt_out, **kw)
    if not tr.success:
        warnings.warn(f"{ap.name}, {model}: {tr.message}", RuntimeWarning, stacklevel=2)
    return frame(ap, tr.t, tr.x, model=model, schedule=sched, success=tr.success,
                 message=tr.message, t_diverged=tr.t_diverged)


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
    **kw : ``x0``, ``rtol``, ``atol`` of :func:`pss.core.integrate.integrate_batch`.

    Returns
    -------
    BatchResult
        Divergent cases are flagged (``trajectories.success``, ``t_diverged``), never raised.
    """
    ap = _airplane(ap)
    if not len(cases):
        raise ValueError("simulate_batch: cases is empty; give at least one Schedule or dict")
    scheds = []
    for i, c in enumerate(cases):
        if isinstance(c, Schedule):
            scheds.append(c)
        elif isinstance(c, dict):
            unknown = set(c) - {"da_deg", "de_deg", "dr_deg", "pulse_s"}
            if unknown:
                raise ValueError(f"case {i}: unknown key(s) {sorted(unknown)}")
            scheds.append(_schedule(c.get("da_deg", 0.0), c.get("de_deg", 0.0), c.get("dr_deg", 0.0),
                                    c.get("pulse_s"), None))
        else:
            raise TypeError(f"case {i}: expected a Schedule or a dict, got {type(c).__name__}")
    if model not in _int.MODELS:
        raise ValueError(f"simulate_batch: model must be one of {tuple(_int.MODELS)}, got {model!r}")
    if progress:
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task(f"{len(scheds)} runs of {ap.name}", total=1.0)
            bt = _int.integrate_batch(ap, scheds, t_end, model, dt_out,
                                      progress=lambda f: bar.update(task, completed=f), **kw)
    else:
        bt = _int.integrate_batch(ap, scheds, t_end, model, dt_out, **kw)
    return BatchResult(ap, bt)


def detect_jump(run, ap=None, schedule: Schedule | None = None, degree: int = 9, *,
                window_s: float | None = None, window_bank_deg: float | None = None, **kw) -> dict:
    """Jump verdict of one run by the rule of :mod:`pss.core.jump` (degrees at the edge).

    Parameters
    ----------
    run : DataFrame from :func:`simulate` (its ``attrs`` carry the schedule), or a
        :class:`pss.core.integrate.Trajectory`.
    ap : airplane, name or path (default: the DataFrame's ``attrs["airplane"]``).
    schedule : the controls, if ``run`` does not carry them.
    degree : PSS degree of the references (9: exact equilibria of the gravity-free model).
    window_s, window_bank_deg : end of the manoeuvre window: a time (s) and/or a bank angle |phi|
        (deg); either may be None (not used); both None: the whole run.
    **kw : ``leave``, ``arrive``, ``envelope``, ``dwell``, ``average_s``, ``final_window``,
        ``name_branches`` of :func:`pss.core.jump.detect`.

    Returns
    -------
    dict
        verdict ("jump", "jump_after_window", "no_jump"), jumped (anywhere in the run), onset_s,
        in_window (verdict == "jump"), window_end_s, bank_at_onset_deg, left_s, arrived,
        arrived_branch, basic_missing, reason, and the PSS solution nearest the final state
        (branch_p, branch_alpha_deg, branch_beta_deg, branch_basic, branch_stable,
        branch_distance, branch_spread, branch_steady; None when there is none).
    """
    if isinstance(run, pd.DataFrame):
        ap = _airplane(ap if ap is not None else run.attrs.get("airplane_object", run.attrs.get("airplane")))
        schedule = schedule if schedule is not None else run.attrs.get("schedule")
        t, x = states_of(run, ap)
        ok, t_div = run.attrs.get("success", True), run.attrs.get("t_diverged")
    else:
        ap = _airplane(ap)
        schedule = schedule if schedule is not None else run.schedule
        t, x = run.t, run.x
        ok, t_div = getattr(run, "success", True), getattr(run, "t_diverged", None)
    if schedule is None:
        raise ValueError("detect_jump needs the run's control schedule")
    if not ok and t_div is not None and np.isfinite(t_div):
        kw.setdefault("diverged_s", float(t_div))
    r = _jump.detect(ap, t, x, schedule, degree, window_s=window_s, window_bank_deg=window_bank_deg, **kw)
    out = {"verdict": r.verdict, "jumped": r.jumped, "onset_s": r.onset_s, "in_window": r.in_window,
           "window_end_s": r.window_end_s, "bank_at_onset_deg": r.bank_at_onset_deg,
           "left_s": r.left_s, "arrived": r.arrived, "arrived_branch": r.arrived_branch,
           "basic_missing": r.basic_missing, "reason": r.reason}
    b = r.branch
    thr = kw.get("leave", kw.get("threshold", _jump.LEAVE))
    out["threshold"] = thr
    out.update({
        "branch_p": b["p"] if b else float("nan"),
        "branch_alpha_deg": math.degrees(ap.alpha0 + b["dalpha"]) if b else float("nan"),
        "branch_beta_deg": math.degrees(b["beta"]) if b else float("nan"),
        "branch_basic": b["basic"] if b else None,
        "branch_stable": b["stable"] if b else None,
        "branch_distance": b["distance"] if b else float("nan"),
        "branch_spread": b["spread"] if b else float("nan"),
        # a steady final state near a PSS solution, rather than an oscillation or a drift
        "branch_steady": bool(b and b["distance"] < thr and b["spread"] < 0.5 * thr),
    })
    return out


def branch_label(j: dict) -> str:
    """Short text for the PSS solution nearest the final state, e.g. ``"p=5.20 rad/s (not basic,
    stable)"``.

    The mean state over the final window is compared with every PSS solution at the final
    controls; "none near" when the nearest is farther than the leave distance, and "oscillating"
    when the state swings by more than half of it about its mean (the weight terms of Appendix A,
    or a limit cycle). An unstable solution is never a place the run settled on: "none steady".
    """
    if j["branch_basic"] is None:
        return "none (run did not finish)"
    thr = j.get("threshold", _jump.LEAVE)
    kind = ("basic" if j["branch_basic"] else "not basic") + (", stable" if j["branch_stable"] else ", unstable")
    swing = f", oscillating +-{j['branch_spread']:.2f}" if j["branch_spread"] >= 0.5 * thr else ""
    if j["branch_distance"] >= thr:
        return f"none near (nearest p={j['branch_p']:.2f} rad/s, {kind}, distance {j['branch_distance']:.2f}{swing})"
    if not j["branch_stable"]:
        return f"none steady (nearest p={j['branch_p']:.2f} rad/s, {kind}{swing})"
    return f"p={j['branch_p']:.2f} rad/s ({kind}{swing})"


def critical_da_deg(ap, da_lo_deg: float, da_hi_deg: float, de_deg: float = 0.0,
                    dr_deg: float = 0.0, model: str = "appendix_a", t_end: float = 10.0,
                    tol_deg: float = 0.1, step_deg: float = 0.5, window_s: float | None = None,
                    window_bank_deg: float | None = None, extra_deg=(), dt_out: float = 0.01,
                    **kw) -> dict:
    """Where a simulator jumps within the manoeuvre window, on one side of the aileron (deg).

    The one onset search (:mod:`pss.core.onset`, through :func:`pss.core.jump.critical_da`): |da| in
    ``[|da_lo_deg|, |da_hi_deg|]`` (the side is the sign of ``da_hi_deg``) is scanned every
    ``step_deg`` (plus ``extra_deg``), then every change of verdict is refined to ``tol_deg``. The
    integrators run each round as one batch; JSBSim runs one case at a time.

    The verdict of each run is the campaign's (:func:`pss.campaign.adapters.detect_jump`): a jump
    counts when its onset lies inside the window, which ends at the first of ``window_s`` (default:
    the run's end) and |phi| reaching ``window_bank_deg`` (default: not used); a divergence inside
    the window counts as a jump at its time.

    Returns
    -------
    dict
        da_critical_deg (first onset, NaN if none), da_below_deg / da_above_deg (its bracket),
        intervals_deg [(low, high), ...], single_interval, converged, message, evaluations
        [(da deg, jumped bool or None, onset s), ...].
    """
    from .campaign.adapters import detect_jump as _verdict

    ap = _airplane(ap)
    if not (isinstance(tol_deg, (int, float)) and math.isfinite(tol_deg) and tol_deg >= 1e-3):
        raise ValueError(f"tol_deg must be at least 1e-3 deg (a smaller search never ends), got {tol_deg!r}")
    window_s = t_end if window_s is None else float(window_s)
    if model in ("jsbsim", "jsbsim_native"):  # same search, each point one JSBSim run (not batchable)
        from .jsbsim_bridge import simulate_jsbsim

        if model == "jsbsim_native":
            from .jsbsim_bridge.native import NativeModel

            native = kw.pop("native", None) or NativeModel.from_airplane(ap)
            sim = lambda ap_, sched, t_end_, dt_out: native.simulate(sched, t_end_, dt_out=dt_out)  # noqa: E731
        else:
            sim = simulate_jsbsim

        def run_many(schedules):
            out = []
            for sched in schedules:
                df = sim(ap, sched, t_end, dt_out=dt_out)
                t, x = states_of(df, ap)
                ok = bool(df.attrs.get("success", True))
                out.append((t, x, ok, df.attrs.get("t_diverged", t[-1] if len(t) else 0.0)))
            return out

        kw["run_many"] = run_many

    def judge(t, x, sched, success, t_div):
        df = frame(ap, t, x, schedule=sched)
        end = window_s
        if window_bank_deg is not None:
            hit = np.flatnonzero(np.abs(df["phi_deg"].to_numpy()) >= window_bank_deg)
            if hit.size:
                end = min(end, float(t[hit[0]]))
        if not success and (not math.isfinite(t_div) or t_div <= end):
            return True, float(t_div)  # a divergence inside the window: away from every steady state
        if len(df) < 2:
            return None, float("nan")
        da, de, dr = (math.degrees(v) for v in sched.final())
        r = _verdict(df, ap, da, de, dr, None, window_s, 9, window_bank_deg=window_bank_deg)
        return r["jumped"], r["onset_s"]

    r = _jump.critical_da(ap, math.radians(da_lo_deg), math.radians(da_hi_deg), math.radians(de_deg),
                          math.radians(dr_deg), model, t_end, math.radians(tol_deg),
                          math.radians(step_deg), extra=[math.radians(e) for e in extra_deg],
                          dt_out=dt_out, judge=judge, **kw)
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
    ``JUMP AFTER THE WINDOW ...`` (with the window's end), or ``no jump: <reason>``."""
    if not j["jumped"]:
        return "no jump: " + j["reason"]
    ref = "I's fold state" if j.get("basic_missing") else "I"  # beyond the fold I is gone
    left = f"left {ref} at {j['left_s']:.2f} s, " if np.isfinite(j["left_s"]) else ""
    what = "diverged" if j["arrived"] == "diverged" else (
        f"arrived {j['arrived']}" if j["arrived"].startswith(("toward", "beyond")) else f"arrived at {j['arrived']}")
    head = "JUMP" if j["verdict"] == "jump" else "JUMP AFTER THE WINDOW"
    tail = "" if j["verdict"] == "jump" else f"; the window ended at {j['window_end_s']:.2f} s"
    return f"{head} at t = {j['onset_s']:.2f} s ({left}{what}, bank {j['bank_at_onset_deg']:.0f} deg{tail})"

"""Thin adapters between the campaign runner and the other rooms (predictor, simulators, jump detector).

Every call the campaign makes into another module goes through one function here, so that an interface
change is fixed in one place. The predictor is optional at run time: without it the onset searches run
without PSS hints and the PSS columns stay empty (the run says so); nothing is ever invented.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
import pandas as pd

STATE_COLUMNS = ("p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg")


def _call_with_known(func, /, *args, **kwargs):
    """Call ``func`` with only the keyword arguments its signature accepts."""
    try:
        params = inspect.signature(func).parameters
    except (TypeError, ValueError):
        return func(*args, **kwargs)
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return func(*args, **kwargs)
    return func(*args, **{k: v for k, v in kwargs.items() if k in params})


# --- simulators ----------------------------------------------------------------------------------
def simulate(ap, da_deg: float, de_deg: float, dr_deg: float, t_end: float, model: str,
             pulse_s: float | None, dt_out: float) -> pd.DataFrame:
    """One time history: :func:`pss.simulation.simulate` (all three models behind one call).

    Returns the simulator's DataFrame (t [s], p, q, r [rad/s], alpha_deg, beta_deg, phi_deg, theta_deg,
    and for JSBSim V_fps, h_ft; ``attrs`` success, message, t_diverged, bank_times). Exceptions
    propagate; :func:`pss.campaign.jobs.run_simulation` turns them into recorded divergences.
    """
    from ..simulation import simulate as _sim

    return _sim(ap, da_deg=da_deg, de_deg=de_deg, dr_deg=dr_deg, t_end=t_end, model=model,
                pulse_s=pulse_s, dt_out=dt_out)


# --- jump detector ---------------------------------------------------------------------------------
def _detector_takes_windows() -> bool:
    """Does :func:`pss.core.jump.detect` take ``window_s``/``window_bank_deg`` (issue 10's detector)?"""
    from ..core import jump

    try:
        params = inspect.signature(jump.detect).parameters
    except (TypeError, ValueError):
        return False
    return "window_bank_deg" in params


def detect_jump(df: pd.DataFrame, ap, da_deg: float, de_deg: float, dr_deg: float,
                pulse_s: float | None, window_s: float, degree: int, *,
                window_bank_deg: float | None = None) -> dict:
    """The jump rule of :mod:`pss.core.jump` (through :func:`pss.simulation.detect_jump`) on any
    simulator's frame (all three share the columns), with the study's manoeuvre window.

    The window ends at the first of ``window_s`` (s) and |phi| reaching ``window_bank_deg`` (deg; None:
    not used). The verdict is "jump" (onset inside the window), "jump_after_window" or "no_jump";
    ``jumped`` is ``verdict == "jump"``. ``degree`` is the campaign's PSS degree; the detector keeps its
    own default (9: the exact equilibria of the gravity-free model) for the basic branch.

    With the detector of issue 10 the windows are passed through and its verdict, ``left_s`` and
    ``arrived`` are used; with the older detector (which knows only a bank window, ``window_deg``) the
    same three-way verdict is mapped from its ``jumped``/``in_window`` and the time window applied here.

    Returns a dict: jumped, verdict, onset_s (s or NaN; for jump_after_window the onset after the
    window), left_s, arrived, branch (short text: the PSS solution attracted to), bank_at_onset_deg,
    basic_exists, note (the detector's reason).
    """
    from ..core.inputs import Schedule
    from ..simulation import branch_label
    from ..simulation import detect_jump as _dj

    sched = Schedule.from_deg(da_deg, de_deg, dr_deg, pulse_s)
    if _detector_takes_windows():
        r = _dj(df, ap, schedule=sched, window_s=window_s, window_bank_deg=window_bank_deg)
        verdict = str(r["verdict"])
    else:  # today's detector: bank window only; no bank limit = a bank no run reaches
        r = _dj(df, ap, schedule=sched, window_deg=1e12 if window_bank_deg is None else window_bank_deg)
        in_window = bool(r["jumped"] and r["in_window"] and float(r["onset_s"]) <= window_s + 1e-9)
        verdict = "jump" if in_window else ("jump_after_window" if r["jumped"] else "no_jump")
    onset = float(r["onset_s"])
    jumped = verdict == "jump"
    note = str(r["reason"])
    if verdict == "jump_after_window" and "window" not in note:
        note += " (after the manoeuvre window)"
    label = str(branch_label(r))
    return {"jumped": jumped, "verdict": verdict, "onset_s": onset if verdict != "no_jump" else math.nan,
            "left_s": float(r.get("left_s", onset if verdict != "no_jump" else math.nan)),
            "arrived": str(r.get("arrived", label if verdict != "no_jump" else "")),
            "branch": label,
            "bank_at_onset_deg": float(r["bank_at_onset_deg"]) if verdict != "no_jump" else math.nan,
            "basic_exists": not bool(r["basic_missing"]), "note": note}


# --- predictor ---------------------------------------------------------------------------------------
def _api():
    from .. import api  # the lead's public layer (degrees at the edges)

    return api


def predictor_available() -> bool:
    try:
        api = _api()
    except ImportError:
        return False
    return all(hasattr(api, f) for f in ("branches", "critical_controls"))


def branches(ap, de_deg: float, dr_deg: float, da_range_deg, degree: int) -> pd.DataFrame:
    """``pss.branches``: columns branch, basic, da_deg, p, q, r, beta_deg, alpha_deg, stable, attractor."""
    return _api().branches(ap, de_deg=de_deg, dr_deg=dr_deg, da_deg=tuple(da_range_deg), degree=degree).to_frame()


def solve(ap, da_deg: float, de_deg: float, dr_deg: float, degree: int, label: bool = False) -> pd.DataFrame:
    """``pss.solve``: every PSS solution at one control setting (``label``: first a ``branch`` column)."""
    return _api().solve(ap, da_deg=da_deg, de_deg=de_deg, dr_deg=dr_deg, degree=degree, label=label).to_frame()


def critical_controls(ap, de_deg: float, dr_deg: float, da_range_deg, degree: int) -> pd.DataFrame:
    """``pss.critical_controls``: one row per candidate, with (at least) side, basic_fold_da_deg,
    first_other_stable_da_deg, autorotation. Missing columns are added as NaN so the tables keep shape."""
    df = _api().critical_controls(ap, de_deg=de_deg, dr_deg=dr_deg, da_deg=tuple(da_range_deg),
                                  degree=degree).to_frame()
    for col, fill in (("side", np.nan), ("basic_fold_da_deg", np.nan),
                      ("first_other_stable_da_deg", np.nan), ("autorotation", False)):
        if col not in df:
            df[col] = fill
    return df


def critical_boundary(ap, de_range_deg, dr_deg: float, degree: int) -> pd.DataFrame:
    """``pss.critical_boundary``: columns de_deg, da_deg, p (the (de, da) multiple-solution boundary)."""
    api = _api()
    return _call_with_known(api.critical_boundary, ap, de_deg=tuple(de_range_deg), dr_deg=dr_deg,
                            degree=degree)

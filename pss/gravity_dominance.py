"""Gravity-dominance flag: where the PSS method does not apply.

The pseudosteady states are the equilibria of the *gravity-free* equations. When the weight
terms of (A4)-(A5) drive the motion (a slow airplane that tumbles nose-down once it banks, as
JSBSim's f16 at 20,000 ft and Mach 0.7 from 2.5 deg of aileron), the Appendix-A run leaves the
gravity-free one long before any jump, and a PSS verdict says nothing about it.

:func:`gravity_dominance` runs both models for the same input. The flag is raised when they
*end* in different places: for any of p, q, r (rad/s) or alpha, beta (deg), the means over the
last ``settle_s`` of the two runs differ by more than ``tolerance`` times the larger of the two
magnitudes and by more than :data:`END_FLOOR` (0.2 rad/s, 5 deg), or one run diverges and the
other does not. Then the gravity-free attractor, which is what a PSS verdict
is about, does not tell where the motion goes. Euler angles are not compared (the weight turns
the flight path in every run). The time at which the runs first part (same test, sample by
sample, with the gravity-free run's peak as scale) is reported as information only: a jump
reaches the same PSS in both models with a slightly different timing (f16 at Mach 1.2), which
is no gravity dominance.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .simulation import simulate

#: Floors of the scales (rates rad/s, angles deg) so that a variable near zero is not amplified.
SCALE_FLOOR = {"p": 0.1, "q": 0.1, "r": 0.1, "alpha_deg": 2.0, "beta_deg": 2.0}
#: Smallest end difference that counts (rates rad/s, angles deg): several g/V (~0.05 rad/s for
#: these airplanes), the rates that weight alone gives a rolling airplane, and 5 deg of angle.
END_FLOOR = {"p": 0.2, "q": 0.2, "r": 0.2, "alpha_deg": 5.0, "beta_deg": 5.0}


def parting_time(gf, aa, tolerance: float = 0.25) -> tuple[float, str]:
    """First time (s) at which two runs (DataFrames, same times) part, and the variable that parts first.

    Parameters
    ----------
    gf, aa : pandas.DataFrame or SimulationResult
        The gravity-free and the Appendix-A run, sampled at the same times from t = 0: columns t (s),
        p, q, r (rad/s), alpha_deg, beta_deg (degrees).
    tolerance : float, default 0.25
        The runs part at the first sample where, for one variable, |aa - gf| exceeds ``tolerance``
        times the gravity-free run's peak |value| (alpha: its change from the first sample), floored
        by :data:`SCALE_FLOOR`; a NaN counts as parted.

    Returns
    -------
    tuple of (float, str)
        The time, s, and the variable (``"diverged"`` when one run stops before they part);
        (NaN, "") when they never part.
    """
    n = min(len(gf), len(aa))
    t = gf["t"].to_numpy()[:n]
    first, which = math.inf, ""
    for col, floor in SCALE_FLOOR.items():
        g = gf[col].to_numpy()[:n]
        a = aa[col].to_numpy()[:n]
        if col == "alpha_deg":
            g, a = g - g[0], a - a[0]
        scale = max(float(np.nanmax(np.abs(g))), floor)
        bad = np.flatnonzero(~(np.abs(a - g) <= tolerance * scale))  # NaN counts as parted
        if bad.size and t[bad[0]] < first:
            first, which = float(t[bad[0]]), col
    if n < max(len(gf), len(aa)) and t[-1] < first:  # one run diverged first
        first, which = float(t[-1]), "diverged"
    return (first if math.isfinite(first) else float("nan")), which


def end_difference(gf, aa, settle_s: float = 1.0, tolerance: float = 0.25) -> tuple[bool, str]:
    """Do two runs end in different places? (differs, text naming the variables that differ).

    Parameters
    ----------
    gf, aa : pandas.DataFrame or SimulationResult
        The gravity-free and the Appendix-A run: columns t (s), p, q, r (rad/s), alpha_deg, beta_deg
        (degrees); ``attrs["success"]`` False marks a divergent run.
    settle_s : float, default 1.0
        The last ``settle_s`` seconds of each run, whose means are compared.
    tolerance : float, default 0.25
        A variable differs when its two means differ by more than ``tolerance`` times the larger
        magnitude and by more than its :data:`END_FLOOR`.

    Returns
    -------
    tuple of (bool, str)
        Whether they differ (or exactly one run diverged), and the text naming each differing
        variable with both means ("" if none).
    """
    def late(df):
        t = df["t"].to_numpy()
        return df[t >= t[-1] - settle_s]

    ok_g = bool(gf.attrs.get("success", True))
    ok_a = bool(aa.attrs.get("success", True))
    if ok_g != ok_a:
        return True, "gravity-free " + ("diverged" if not ok_g else "ok") + ", Appendix A " + \
            ("diverged" if not ok_a else "ok")
    lg, la = late(gf), late(aa)
    diffs = []
    for col, floor in END_FLOOR.items():
        g, a = float(lg[col].mean()), float(la[col].mean())
        d = abs(a - g)
        if not (d <= tolerance * max(abs(g), abs(a)) or d <= floor):
            diffs.append(f"{col} {g:.3g} (gravity-free) vs {a:.3g} (Appendix A)")
    return bool(diffs), "; ".join(diffs)


def gravity_dominance(ap, da_deg: float, de_deg: float = 0.0, dr_deg: float = 0.0, t_end: float = 10.0,
                      settle_s: float = 1.0, tolerance: float = 0.25) -> dict:
    """Do the gravity-free and Appendix-A runs part early? ``dominated`` True means the PSS method
    does not apply at this input (the verdict of a jump detector there is not a PSS verdict).

    Returns a dict: ``dominated`` (bool), ``why`` (the variables whose end values differ),
    ``parting_s`` (s, NaN if never; information), ``parting_variable``, ``tolerance``, and the final states of both runs (``gravity_free_end``,
    ``appendix_a_end``: p, q, r rad/s, alpha_deg, beta_deg, theta_deg).

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``) or the path
        of an airplane YAML file.
    da_deg : float
        Aileron from trim, degrees, constant from t = 0.
    de_deg : float, default 0.0
        Elevator from trim, degrees (positive pitch-down).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    t_end : float, default 10.0
        Length of both runs, s.
    settle_s : float, default 1.0
        The last ``settle_s`` seconds of each run, whose means are compared.
    tolerance : float, default 0.25
        Relative difference (of the larger magnitude) above which end values differ; also the
        relative test of the parting time (against the gravity-free run's peak).

    Returns
    -------
    dict
        dominated : bool
            The runs end in different places (or exactly one of them diverges).
        why : str
            The variables whose end means differ, with both means, or which run diverged ("" if
            neither).
        parting_s : float
            First time the runs part, s (NaN if never); information only.
        parting_variable : str
            The variable that parts first ("diverged" if a run ends first; "" if never).
        tolerance : float
            The ``tolerance`` used.
        gravity_free_end, appendix_a_end : dict
            The last sample of each run: p, q, r (rad/s), alpha_deg, beta_deg, theta_deg (degrees).

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a divergent run is a result here
        gf = simulate(ap, da_deg, de_deg, dr_deg, t_end=t_end, model="gravity_free")
        aa = simulate(ap, da_deg, de_deg, dr_deg, t_end=t_end, model="appendix_a")
    t_part, var = parting_time(gf, aa, tolerance)
    differs, why = end_difference(gf, aa, settle_s, tolerance)
    cols = ["p", "q", "r", "alpha_deg", "beta_deg", "theta_deg"]
    return {
        "dominated": differs, "why": why,
        "parting_s": t_part, "parting_variable": var, "tolerance": tolerance,
        "gravity_free_end": {c: float(gf[c].iloc[-1]) for c in cols},
        "appendix_a_end": {c: float(aa[c].iloc[-1]) for c in cols},
    }

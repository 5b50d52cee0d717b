"""Objective jump-onset detection on a time history, and the critical aileron of a simulator.

The rule (issue 4: "a jump is the response leaving the neighbourhood of the basic PSS branch for
another attractor, or for no steady state at all"):

1. At every output time, take the basic-branch PSS state ``(p_b, dalpha_b, beta_b)`` at the
   controls of that instant (:func:`pss.core.predictor.basic_state`), and the scaled distance

       d(t) = sqrt( ((p - p_b)/S_P)^2 + ((dalpha - dalpha_b)/S_ALPHA)^2 + ((beta - beta_b)/S_BETA)^2 ).

   Where the basic branch does not exist (beyond its fold) the reference is the basic state at
   the fold (found by bisection in da at the same de, dr): beyond a saddle-node fold the
   response lingers near the vanished equilibrium before it leaves (the "bottleneck" of a
   saddle-node), which is why the paper's jumps beyond the fold come seconds after the input
   (Fig. 7: "between 3 and 4 sec"). The result flags that the branch was missing and says so.
   With ``fold_ghost=False``, d = inf there instead.
2. The response is *on* the basic branch while d < THRESHOLD. After t = 0 and after every
   discontinuity of the controls the state must first travel to the (new) basic state; the
   clock starts when d first falls below the threshold ("capture"), however long that takes:
   a jump is a *departure* (issue 4: "the response leaving the neighbourhood of the basic PSS
   branch"), so a slow or overshooting first approach is not one.
3. A jump is an excursion d >= THRESHOLD, after capture, lasting at least DWELL seconds inside
   one stretch between control discontinuities (an excursion still open at the end of the run
   counts only if it lasted DWELL). Its onset is the start of that excursion.
   A stretch that is never captured, and lasts at least APPROACH + DWELL, is also a jump (the
   response went for another attractor, or none, without ever reaching branch I); its onset is
   then the time of closest approach to branch I in that stretch. A shorter stretch (a brief
   pulse) is no verdict by itself: the state may simply not have had time to get there.

Default scales and why (``S_P = 1 rad/s``, ``S_ALPHA = S_BETA = 0.2 rad``, threshold 1, dwell 1 s):
the jumps of the paper change p by 1-3 rad/s (60-200 deg/s, Figs. 3, 5, 7, 9) and alpha or beta
by 10-30 deg, while the weight terms make the Appendix-A response oscillate about the PSS values
by a few degrees in alpha and beta (g/V is 0.05-0.12 1/s for airplanes A-D). A one-unit distance
is therefore 57 deg/s of roll rate or 11.5 deg of incidence: larger than the gravity wobble and
the coupling transients of non-jumping runs, smaller than any jump the paper shows. The dwell of
1 s is longer than the roll-mode lag (1/|L_p|, 0.2-1 s) and the short-period transients that
follow a control step, and short compared with the 3-6 s of a 360-degree roll. APPROACH = 1 s
is the allowance for reaching a new basic state before "never reached" can be said.

Everything is in radians and seconds. References: Schy & Hannah (1977), "Preliminary remarks"
and "Results and discussion"; the basic branch is the branch through p = 0 at zero lateral input.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from .airplane import Airplane
from .inputs import Schedule

S_P = 1.0  # rad/s
S_ALPHA = 0.2  # rad
S_BETA = 0.2  # rad
THRESHOLD = 1.0
DWELL = 1.0  # s
APPROACH = 1.0  # s
FINAL_WINDOW = 2.0  # s, for the branch attracted to
BANK_MARKS_DEG = (90.0, 180.0, 270.0, 360.0)


@dataclass
class JumpResult:
    """Verdict of :func:`detect`.

    Attributes
    ----------
    jumped : a jump by the rule of the module docstring, anywhere in the run.
    onset_s : s, onset of the first jump (NaN if none).
    in_window : the onset is within the manoeuvre window (up to 360 deg of bank, or the run's end).
    window_end_s : s, end of that window.
    bank_at_onset_deg : |phi| at onset, deg.
    basic_missing : the basic branch does not exist at some controls of the run.
    reason : one sentence: why it is (not) a jump.
    branch : nearest PSS solution to the mean state over the final window (dict), or None.
    distance : (nt,) the scaled distance d(t) (inf where the basic branch is missing).
    """

    jumped: bool
    onset_s: float
    in_window: bool
    window_end_s: float
    bank_at_onset_deg: float
    basic_missing: bool
    reason: str
    branch: dict | None = None
    distance: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)


def bank_times(t: np.ndarray, phi: np.ndarray, marks_deg: Sequence[float] = BANK_MARKS_DEG) -> dict:
    """First times (s) at which |phi| reaches each mark (deg), linearly interpolated; NaN if never.

    ``phi`` (rad) is the integrated Euler angle, not wrapped, so it counts whole rolls; the
    absolute value serves rolls of either sign.
    """
    a = np.degrees(np.abs(np.asarray(phi)))
    out = {}
    for m in marks_deg:
        k = np.flatnonzero(a >= m)
        if not k.size:
            out[m] = float("nan")
        elif k[0] == 0:
            out[m] = float(t[0])
        else:
            i = k[0]
            out[m] = float(t[i - 1] + (m - a[i - 1]) * (t[i] - t[i - 1]) / (a[i] - a[i - 1]))
    return out


def scaled_distance(p, dalpha, beta, ref) -> np.ndarray:
    """d of the module docstring between states and reference states (p, dalpha, beta) (rad/s, rad)."""
    return np.sqrt(((p - ref[0]) / S_P) ** 2 + ((dalpha - ref[1]) / S_ALPHA) ** 2
                   + ((beta - ref[2]) / S_BETA) ** 2)


def fold_state(ap, da, de, dr, degree, basic_fn, iters: int = 30):
    """Basic state at the fold that ends branch I on the way from da = 0 to ``da`` (de, dr fixed).

    Bisection on the existence of :func:`basic_state` between 0 (where it must exist) and ``da``;
    30 halvings give the fold's da to ~1e-9 of |da|. ``None`` if branch I is missing at da = 0.
    """
    if basic_fn(ap, 0.0, de, dr, degree) is None:
        return None
    lo, hi = 0.0, float(da)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if basic_fn(ap, mid, de, dr, degree) is None:
            hi = mid
        else:
            lo = mid
    return basic_fn(ap, lo, de, dr, degree)


def _basic_refs(ap, schedule: Schedule, t: np.ndarray, degree: int, basic_fn, ghost: bool):
    """(3, nt) reference (p, dalpha, beta) at the controls of each time, the missing mask (nt,),
    the distinct control settings and their missing flags. The reference is branch I, or beyond
    its fold the fold state (``ghost``), or NaN."""
    da, de, dr = schedule.controls(t)
    u = np.round(np.stack([da, de, dr]), 8)  # settings equal to 1e-8 rad share one predictor call
    uniq, inv = np.unique(u, axis=1, return_inverse=True)
    inv = np.ravel(inv)
    refs = np.full((3, uniq.shape[1]), np.nan)
    miss = np.zeros(uniq.shape[1], dtype=bool)
    for k in range(uniq.shape[1]):
        a, e, r = (float(v) for v in uniq[:, k])
        x = basic_fn(ap, a, e, r, degree)
        if x is None:
            miss[k] = True
            x = fold_state(ap, a, e, r, degree, basic_fn) if ghost else None
        if x is not None:
            refs[:, k] = (x[0], x[3], x[4])
    return refs[:, inv], miss[inv], uniq, miss


def _stretches(schedule: Schedule, t: np.ndarray):
    """Index ranges of the output grid between discontinuities of the controls."""
    cuts = []
    for b in schedule.breakpoints():
        u_before = np.array(schedule.controls(b - 1e-9))
        u_after = np.array(schedule.controls(b))
        if np.any(np.abs(u_after - u_before) > 1e-12):  # a ramp's kink is no discontinuity
            cuts.append(int(np.searchsorted(t, b - 1e-9)))
    cuts = [c for c in cuts if 0 < c < t.size]
    edges = [0] + sorted(set(cuts)) + [t.size]
    return list(zip(edges[:-1], edges[1:]))


def detect(ap: Airplane, t: np.ndarray, x: np.ndarray, schedule: Schedule, degree: int = 9,
           threshold: float = THRESHOLD, dwell: float = DWELL, final_window: float = FINAL_WINDOW,
           window_deg: float = 360.0, approach: float = APPROACH, fold_ghost: bool = True,
           basic_fn: Callable | None = None,
           solve_fn: Callable | None = None) -> JumpResult:
    """Apply the jump rule of the module docstring to one time history.

    Parameters
    ----------
    ap : airplane.
    t : (nt,) uniform output times, s.
    x : (7, nt) states (p, q, r, dalpha, beta, phi, theta), rad/s and rad.
    schedule : the controls of the run (rad).
    degree : PSS polynomial used for the basic branch: 9 (default; its solutions are exactly the
        equilibria of the gravity-free model) or 5.
    threshold, dwell, approach, final_window : see module docstring (dimensionless, s, s, s).
    window_deg : bank angle ending the manoeuvre window, deg (the paper: 360).
    fold_ghost : beyond the fold of branch I, measure from the fold state (module docstring);
        ``False``: the distance is infinite there.
    basic_fn, solve_fn : replacements for :func:`pss.core.predictor.basic_state` and
        :func:`pss.core.predictor.solve` (same signatures), e.g. for tests.

    Returns
    -------
    JumpResult
    """
    if basic_fn is None or solve_fn is None:
        from . import appendix_b, predictor

        core = predictor if ap.is_linear else appendix_b  # Appendix B for alpha-dependent aero
        basic_fn = basic_fn or core.basic_state
        solve_fn = solve_fn or core.solve
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 2:
        raise ValueError("a time history needs at least two samples")
    dt = float(t[1] - t[0])
    need = int(round(dwell / dt))
    need_uncaptured = int(round((approach + dwell) / dt))
    ref, missing, uniq, miss_u = _basic_refs(ap, schedule, t, degree, basic_fn, fold_ghost)
    d = np.where(np.isfinite(ref[0]), scaled_distance(x[0], x[3], x[4], ref), np.inf)
    d = np.where(np.isfinite(x[0]), d, np.inf)  # a diverged run is away from every branch
    bt = bank_times(t, x[5], (window_deg,))
    window_end = bt[window_deg] if np.isfinite(bt[window_deg]) else float(t[-1])

    onset, how = float("nan"), ""
    for i0, i1 in _stretches(schedule, t):
        seg = d[i0:i1]
        below = np.flatnonzero(seg < threshold)
        if not below.size:  # never captured in this stretch
            if i1 - i0 >= need_uncaptured:
                k = int(np.argmin(seg)) if np.isfinite(seg).any() else 0
                onset = float(t[i0 + k])
                how = ("the response never reached the basic branch" if not missing[i0:i1].all()
                       else "the basic branch does not exist at these controls"
                       + (" and the response never came near its fold state" if fold_ghost else ""))
                break
            continue
        above = seg >= threshold
        above[: below[0]] = False  # the approach before capture is not a departure
        k = int(below[0])
        while k < seg.size:
            starts = np.flatnonzero(above[k:])
            if not starts.size:
                break
            s0 = k + starts[0]
            ends = np.flatnonzero(~above[s0:])
            length = ends[0] if ends.size else seg.size - s0
            if length >= need:
                onset = float(t[i0 + s0])
                how = ("left the neighbourhood of the basic branch's fold (the branch does not "
                       "exist at these controls)" if missing[i0 + s0] else "left the basic branch")
                break
            k = s0 + length
        if np.isfinite(onset):
            break
    jumped = bool(np.isfinite(onset))
    basic_missing = bool(missing.any())

    # branch attracted to: nearest PSS solution to the mean state over the final window
    fin = t >= t[-1] - final_window
    branch = None
    xf = x[:, fin]
    if np.all(np.isfinite(xf)):
        da, de, dr = schedule.final()
        sol = solve_fn(ap, da, de, dr, degree)
        mean = xf[[0, 3, 4]].mean(axis=1)
        if len(sol.p):
            dist = scaled_distance(mean[0], mean[1], mean[2], np.array([sol.p, sol.dalpha, sol.beta]))
            i = int(np.argmin(dist))
            spread = float(np.max(scaled_distance(xf[0], xf[3], xf[4], mean[:, None])))
            branch = {"index": i, "p": float(sol.p[i]), "dalpha": float(sol.dalpha[i]),
                      "beta": float(sol.beta[i]), "basic": bool(sol.basic[i]),
                      "stable": bool(sol.stable[i]), "attractor": bool(sol.attractor[i]),
                      "distance": float(dist[i]), "spread": spread,
                      "near": bool(dist[i] < threshold)}

    if jumped:
        reason = f"jump at t = {onset:.2f} s: {how}"
    elif basic_missing:
        reason = "no sustained excursion, although the basic branch is missing at some controls"
    else:
        reason = "stayed within the threshold of the basic branch"
    if basic_missing:
        reason += "; basic branch missing at da = " + ", ".join(
            f"{np.degrees(v):.2f}" for v in uniq[0, miss_u][:5]) + " deg"
        if fold_ghost:
            reason += " (distance measured there from the basic state at its fold)"
    bank = float(np.degrees(abs(np.interp(onset, t, x[5])))) if jumped else float("nan")
    return JumpResult(jumped, onset, bool(jumped and onset <= window_end), window_end, bank,
                      basic_missing, reason, branch, d)


@dataclass
class CriticalResult:
    """Result of :func:`critical_da`: smallest |da| (rad) that jumps within the window."""

    da_critical: float
    da_below: float
    da_above: float
    evaluations: list  # (da rad, jumped-in-window bool, onset s)
    converged: bool
    message: str


def critical_da(ap: Airplane, da_nojump: float, da_jump: float, de: float = 0.0, dr: float = 0.0,
                model: str = "appendix_a", t_end: float = 10.0, tol: float = np.radians(0.1),
                per_round: int = 7, make_schedule: Callable | None = None, degree: int = 9,
                dt_out: float = 0.01, run_many: Callable | None = None, **detect_kw) -> CriticalResult:
    """Smallest |da| that jumps within the manoeuvre window, by bracketing to ``tol``.

    Bisection generalised to ``per_round`` interior points per round, all integrated in one call
    of :func:`pss.core.integrate.integrate_batch` (a batch of 7 costs little more than one case,
    so each round shrinks the bracket 8-fold instead of 2-fold). In each round the new bracket is
    the largest non-jumping value below the smallest jumping value. If jumping is not monotonic in
    |da| the result is the first transition found from ``da_nojump`` upward, and the message says
    whether a non-monotonic pattern was seen.

    Parameters
    ----------
    da_nojump, da_jump : rad, a bracket (same sign; |da_nojump| < |da_jump|), checked first.
    de, dr : rad, constant from t = 0.
    make_schedule : ``f(da) -> Schedule``; default constant controls from t = 0.
    tol : rad, final bracket width (default 0.1 deg).
    run_many : ``f(schedules) -> list of (t, x, success, t_diverged)`` with x the (7, nt) state of
        :data:`pss.core.appendix_a.STATE7`; default the batched integrator of ``model``. This is how
        a simulator outside the core (JSBSim) gets the same bisection.
    **detect_kw : passed to :func:`detect`.

    A run that diverges (:data:`pss.core.integrate.DIVERGENCE_BOUND`) counts as a jump at its
    divergence time.

    Returns
    -------
    CriticalResult
        ``da_critical`` is the jumping end of the final bracket. ``converged`` is False (with the
        reason) when the bracket is not a bracket.
    """
    from .integrate import integrate_batch

    if make_schedule is None:
        def make_schedule(da):
            from .inputs import Channel

            chans = [Channel("da", da)]
            if de:
                chans.append(Channel("de", de))
            if dr:
                chans.append(Channel("dr", dr))
            return Schedule(tuple(chans))
    if not (np.sign(da_nojump) in (0, np.sign(da_jump)) and abs(da_nojump) < abs(da_jump)):
        raise ValueError("da_nojump and da_jump must have the same sign and |da_nojump| < |da_jump|")
    evals = []

    if run_many is None:
        def run_many(schedules):
            bt = integrate_batch(ap, schedules, t_end, model, dt_out)
            return [(tr.t, tr.x, tr.success, tr.t_diverged) for tr in (bt.case(j) for j in range(len(schedules)))]

    def run(das):
        schedules = [make_schedule(a) for a in das]
        out = []
        for a, sched, (t, x, success, t_div) in zip(das, schedules, run_many(schedules)):
            if not success:  # diverged: away from every steady state
                res = True, float(t_div)
            else:
                r = detect(ap, t, x, sched, degree, **detect_kw)
                res = r.in_window, r.onset_s
            evals.append((float(a), bool(res[0]), float(res[1])))
            out.append(res[0])
        return np.array(out, dtype=bool)

    lo, hi = float(da_nojump), float(da_jump)
    ends = run([lo, hi])
    if ends[0] or not ends[1]:
        return CriticalResult(float("nan"), lo, hi, evals, False,
                              f"not a bracket: da={np.degrees(lo):.2f} deg jumped={ends[0]}, "
                              f"da={np.degrees(hi):.2f} deg jumped={ends[1]}")
    nonmono = False
    while abs(hi - lo) > tol:
        grid = np.linspace(lo, hi, per_round + 2)[1:-1]
        jumped = run(list(grid))
        k = np.flatnonzero(jumped)
        if k.size and (~jumped[k[0]:]).any():
            nonmono = True
        if k.size:
            hi = float(grid[k[0]])
            lo = float(grid[k[0] - 1]) if k[0] > 0 else lo
        else:
            lo = float(grid[-1])
    msg = "converged" + ("; jumping was not monotonic in |da| inside the bracket" if nonmono else "")
    return CriticalResult(hi, lo, hi, evals, True, msg)

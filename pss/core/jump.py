"""Objective jump detection on a time history ("a jump is an arrival"), and the critical aileron.

A jump, as the paper uses the word (Schy & Hannah 1977, "Results and discussion"; issue 10), is the
response *leaving the neighbourhood of the basic PSS branch I and arriving at another PSS state*:
a second stable state or attractor (the autorotations of Figs. 1, 5, 7, 9), a large excursion
heading for one (alpha running off toward branch III), growth beyond anything the airplane does
at a clearly sub-critical aileron, or divergence. A bounded oscillation about the basic state,
however large its amplitude from the weight terms (airplane C has the largest g/V), is no jump.

The rule, on the states (p, dalpha, beta) (rad/s, rad) of the run:

1. **Scaled distance.** ``d(u, v) = sqrt(((p_u-p_v)/S_P)^2 + ((da_u-da_v)/S_ALPHA)^2 +
   ((b_u-b_v)/S_BETA)^2)`` with ``S_P = 1 rad/s``, ``S_ALPHA = S_BETA = 0.2 rad``: one unit is
   57 deg/s of roll rate or 11.5 deg of incidence or sideslip. The jumps of the paper change p by
   1-3 rad/s and alpha or beta by 10-30 deg (2-6 units); the weight terms of Appendix A move the
   state about the PSS values by a few degrees and a few tenths of a rad/s (at most 0.88 unit
   in the runs at half the paper's critical aileron, about 1 unit for C at de = 3 deg).
2. **Averaged state.** ``m(t)``: the centred moving average of the state over ``AVERAGE_S = 2 s``
   (shrinking symmetrically near the ends of the run and at every discontinuity of the controls,
   so that it stays centred and a pulse is never averaged with what follows it). It smooths the
   short-period and roll-mode wiggles and the large irregular oscillation of an autorotation
   (Fig. 7: "a large, irregular oscillation appears near 200 deg/sec") about its mean, while a
   step of the mean state (the jump itself) still crosses its midpoint at the step's own time
   (the mean of a step is symmetric about it), so the averaging does not shift the onset. It
   does *not* remove the weight-driven oscillation (measured periods 4.5-9 s for A-D: a 2-s
   mean keeps 70-92 % of its amplitude); what keeps that from being a jump is step 4: it does
   not carry the mean state past the half-way plane toward another stable state.
3. **References, at the controls of each instant** (one predictor call per distinct setting):
   the basic state ``b`` (branch I; beyond its fold, the basic state at the fold, where a
   saddle-node's "ghost" holds the response for seconds before it leaves, as in Fig. 7's jump
   "between 3 and 4 sec"); and the *targets*: every non-basic PSS solution that is stable or an
   attractor (unstable ones, such as the saddle II between I and III, are never destinations).
4. **Arrival.** At time t the response is *away toward target k* when
   ``d(m, b) >= LEAVE`` (1 unit: it has left the neighbourhood of the basic state), and the
   target is the PSS state nearest to ``m``: ``d(m, k) < d(m, b)`` (past the half-way plane
   between them, which a bounded oscillation about ``b`` does not cross unless its mean moves)
   and nearer than every unstable solution (a response lingering at the saddle II between I and
   III, as C's gravity-free run at 25 deg does for seconds before falling back to I, has not
   committed to III), or when ``d(m, b) >= ENVELOPE`` (3 units: 172 deg/s or 34 deg from the
   basic state, more than three times the largest such distance, 0.88, of the paper airplanes'
   Appendix-A runs at half the paper's critical aileron, airplane B at 2.25 deg; measured by
   ``python -m pss.validation.detector_sensitivity``).
   It has *arrived at k* when moreover ``d(m, k) < ARRIVE`` (0.5 unit: 29 deg/s or 6 deg).
   Where the basic state is missing altogether (no fold state), only arrival counts (``d(m, k) <
   ARRIVE``, k nearer than every unstable solution).
5. **Jump.** The condition of 4 holding for ``DWELL = 1 s`` without a break inside one stretch
   between control discontinuities, and after the response first came within ``LEAVE`` of ``b``
   in that stretch, unless it never does (an overshoot of the initial transient toward III that
   then settles on I, as C's gravity-free run at 25 deg does, is not a jump; a response that
   never reaches I and stays away is one). One second is longer than the roll-mode lag 1/|L_p|
   of 0.2-1 s and the short-period transient after a step, and short against the 3-6 s of a
   roll. Or the run diverging (a non-finite state, or one beyond :data:`pss.core.integrate.DIVERGENCE_BOUND`).
   The **onset** is the start of that interval (for the averaged state: the half-way crossing);
   for a run that diverges without coming back first, it is the last time the raw state was
   within ``LEAVE`` of ``b`` (an average over explosive growth would lead it).
   ``left_s`` is when the averaged state last came out of the ``LEAVE`` neighbourhood of ``b``
   before the onset (the start of the run's stretch if it never was inside it). Without a jump,
   ``left_s`` is the first time, after the response first came within ``LEAVE`` of ``b``, that
   it stayed out of it for ``DWELL`` (an oscillation that left but went nowhere), or NaN.
6. **Verdict and window.** The manoeuvre window ends at the first of ``window_s`` (s) and the
   time |phi| reaches ``window_bank_deg``; either may be None; both None is the whole run.
   ``verdict`` is "jump" (onset inside the window), "jump_after_window", or "no_jump".
   ``arrived`` says what was reached ("III (stable)", "attractor III", "toward III", "beyond the
   sub-critical envelope", "diverged"), judged over the rest of the stretch after the onset.

Everything is in radians and seconds. The basic branch is the branch through p = 0 at zero lateral
input; branch numerals come from the predictor's branch diagram at the run's (de, dr).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from .airplane import Airplane
from .inputs import Schedule
from .interface import predictor_for

S_P = 1.0  # rad/s
S_ALPHA = 0.2  # rad
S_BETA = 0.2  # rad
LEAVE = 1.0  # scaled units: out of the basic state's neighbourhood
ARRIVE = 0.5  # scaled units: at a target
ENVELOPE = 3.0  # scaled units: beyond what a sub-critical run does
AVERAGE_S = 2.0  # s, moving-average length
DWELL = 1.0  # s
THRESHOLD = LEAVE  # the name of LEAVE before issue 10
FINAL_WINDOW = 2.0  # s, for the branch attracted to
BANK_MARKS_DEG = (90.0, 180.0, 270.0, 360.0)
VERDICTS = ("jump", "jump_after_window", "no_jump")


@dataclass
class JumpResult:
    """Verdict of :func:`detect`.

    Attributes
    ----------
    jumped : a jump by the rule of the module docstring, anywhere in the run.
    onset_s : s, onset of the first jump (NaN if none).
    in_window : the onset is inside the manoeuvre window (``verdict == "jump"``).
    window_end_s : s, end of that window.
    bank_at_onset_deg : |phi| at onset, deg (NaN without a jump).
    basic_missing : the basic branch does not exist at some controls of the run.
    reason : one sentence: why it is (not) a jump.
    branch : nearest PSS solution to the mean state over the final window (dict), or None.
    distance : (nt,) scaled distance of the averaged state from the basic reference (inf where none).
    verdict : "jump", "jump_after_window" or "no_jump".
    left_s : s, when the averaged state left the basic state's neighbourhood (NaN if never).
    arrived : what it reached ("III (stable)", "attractor III", "toward III", "beyond the
        sub-critical envelope", "diverged"), "" without a jump.
    arrived_branch : branch numeral of the target ("" if none or unnamed).
    target : the target PSS solution (dict: p, dalpha, beta, stable, attractor, da), or None.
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
    verdict: str = "no_jump"
    left_s: float = float("nan")
    arrived: str = ""
    arrived_branch: str = ""
    target: dict | None = None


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


_FOLD_CACHE: dict = {}
_LABEL_CACHE: dict = {}


def _cached(cache: dict, key, ap, make):
    """Memo keyed by ``key`` (which starts with id(ap)); the airplane object is kept beside the
    value so that a recycled id never returns another airplane's entry. At most 64 entries."""
    hit = cache.get(key)
    if hit is not None and hit[0] is ap:
        return hit[1]
    val = make()
    if len(cache) >= 64:
        cache.pop(next(iter(cache)))
    cache[key] = (ap, val)
    return val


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


def _moving_average(y: np.ndarray, half: int, stretches) -> np.ndarray:
    """Centred moving mean of the rows of ``y`` over 2 * half + 1 samples; near the ends of each
    stretch the window shrinks symmetrically (so it stays centred, and the mean at a stretch's
    first sample is that sample: the start of a run is not pulled toward what follows it).
    Cumulative sums: O(n)."""
    out = np.empty_like(y)
    for i0, i1 in stretches:
        seg = y[:, i0:i1]
        n = seg.shape[1]
        c = np.concatenate([np.zeros((y.shape[0], 1)), np.cumsum(seg, axis=1)], axis=1)
        k = np.arange(n)
        h = np.minimum(np.minimum(k, n - 1 - k), half)
        lo = k - h
        hi = k + h + 1
        out[:, i0:i1] = (c[:, hi] - c[:, lo]) / (hi - lo)
    return out


def _runs(mask: np.ndarray):
    """(start, length) of each run of True in a boolean array."""
    m = np.concatenate([[False], mask, [False]])
    d = np.flatnonzero(np.diff(m.astype(np.int8)))
    return list(zip(d[::2], d[1::2] - d[::2]))


def _default_label(ap, de, dr, degree, side, reach, core=None):
    """{(segment-free) lookup} -> the predictor's branch diagram at (de, dr) on the side of the
    aileron, over 0..``reach`` rad (cached per airplane, de, dr, side, reach), its branches numbered
    by :mod:`pss.core.labels`. The airplane's predictor is asked (:func:`predictor_for`); ``core``,
    the module :func:`detect` picked, is not needed."""
    pred = predictor_for(ap)
    key = (id(ap), round(de, 10), round(dr, 10), degree, side, reach, pred.kind)

    def make():
        lo, hi = (0.0, side * reach) if side > 0 else (side * reach, 0.0)
        try:
            bs = pred.branches(de, dr, (lo, hi), degree=degree)
        except Exception:  # no diagram, no numeral: the verdict does not depend on it
            return None
        pts = bs.points
        if not len(pts["p"]):
            return None
        return (np.asarray(pts["segment"]), np.asarray(pts["da"]), np.asarray(pts["p"]),
                np.asarray(pts["dalpha"]), np.asarray(pts["beta"]), bs.labels, hi - lo)

    return _cached(_LABEL_CACHE, key, ap, make)


def _name_of(ap, target: dict, de, dr, degree, reach, core=None) -> str:
    """Branch numeral of a PSS solution: the label of the nearest sample of the predictor's branch
    diagram (in da and the scaled state); "" when there is no diagram.

    The paper numbers the branches of its fifth-degree diagrams; the ninth degree adds branches near
    the roots of Q that would take numerals first (B's stable branch III would read VIII). So for a
    linear airplane a ninth-degree target is named after the fifth-degree branch it lies on, when one
    lies within ``ARRIVE`` of it (the two are "practically coincident", Fig. 6), else by the ninth
    (the predictor's :meth:`~pss.core.interface.Predictor.naming_degrees`)."""
    side = 1.0 if reach[1] >= 0 and target["da"] >= 0 else -1.0
    span = max(abs(reach[0]), abs(reach[1]), math.radians(45.0))
    span = math.radians(15.0) * math.ceil(math.degrees(span) / 15.0 - 1e-9)
    degrees = predictor_for(ap).naming_degrees(degree)
    for k, deg in enumerate(degrees):
        d = _default_label(ap, de, dr, deg, side, span)
        if d is None:
            continue
        seg, da, p, dal, be, labels, width = d
        state = scaled_distance(p, dal, be, (target["p"], target["dalpha"], target["beta"]))
        i = int(np.argmin(np.hypot(state, (da - target["da"]) / max(width, 1e-9) * 20.0)))
        if k == len(degrees) - 1 or state[i] <= ARRIVE:
            return str(labels.get(int(seg[i]), ""))
    return ""


def _references(ap, schedule: Schedule, t: np.ndarray, degree: int, basic_fn, solve_fn, ghost: bool,
                fold_basic_fn=None):
    """Per output time: the basic reference (3, nt) (branch I, or beyond its fold the fold state,
    or NaN), the missing mask (nt,), the setting index (nt,), and per distinct setting the
    controls and its targets (non-basic stable or attractor PSS solutions)."""
    da, de, dr = schedule.controls(t)
    u = np.round(np.stack([np.broadcast_to(da, t.shape), np.broadcast_to(de, t.shape),
                           np.broadcast_to(dr, t.shape)]), 8)  # 1e-8 rad apart: one predictor call
    if np.all(u == u[:, :1]):  # constant controls (every step of an onset scan): no sort
        uniq, inv = u[:, :1], np.zeros(t.size, dtype=int)
    else:
        uniq, inv = np.unique(u, axis=1, return_inverse=True)
        inv = np.ravel(inv)
    refs = np.full((3, uniq.shape[1]), np.nan)
    miss = np.zeros(uniq.shape[1], dtype=bool)
    targets = []
    for k in range(uniq.shape[1]):
        a, e, r = (float(v) for v in uniq[:, k])
        sol = solve_fn(ap, a, e, r, degree)
        x = basic_fn(ap, a, e, r, degree) if basic_fn is not None else _basic_of(sol)
        if x is None:
            miss[k] = True
            if ghost:
                fb = fold_basic_fn or basic_fn
                key = (id(ap), round(e, 10), round(r, 10), degree, math.copysign(1.0, a), id(fb))
                x = _cached(_FOLD_CACHE, key, ap, lambda: fold_state(ap, a, e, r, degree, fb))
        if x is not None:
            refs[:, k] = (x[0], x[3], x[4])
        good = (np.asarray(sol.stable) | np.asarray(sol.attractor)) & ~np.asarray(sol.basic)
        keep, other = np.flatnonzero(good), np.flatnonzero(~good & ~np.asarray(sol.basic))
        targets.append({"state": np.array([np.asarray(sol.p)[keep], np.asarray(sol.dalpha)[keep],
                                           np.asarray(sol.beta)[keep]]),
                        "others": np.array([np.asarray(sol.p)[other], np.asarray(sol.dalpha)[other],
                                            np.asarray(sol.beta)[other]]),
                        "stable": np.asarray(sol.stable)[keep], "attractor": np.asarray(sol.attractor)[keep],
                        "da": a})
    return refs[:, inv], miss[inv], inv, uniq, miss, targets


def _basic_of(sol):
    """The basic state in a solution list, as :func:`pss.core.predictor.basic_state` picks it
    (the basic solution of smallest |p|), or None: saves a second predictor call."""
    idx = np.flatnonzero(np.asarray(sol.basic))
    if not len(idx):
        return None
    return sol.state(int(idx[np.argmin(np.abs(np.asarray(sol.p)[idx]))]))


def _window_end(t, phi, window_s, window_bank_deg) -> float:
    end = float(t[-1])
    if window_s is not None:
        end = min(end, float(window_s))
    if window_bank_deg is not None:
        tb = bank_times(t, phi, (float(window_bank_deg),))[float(window_bank_deg)]
        if np.isfinite(tb):
            end = min(end, tb)
    return end


def detect(ap: Airplane, t: np.ndarray, x: np.ndarray, schedule: Schedule, degree: int = 9, *,
           window_s: float | None = None, window_bank_deg: float | None = None,
           leave: float = LEAVE, arrive: float = ARRIVE, envelope: float = ENVELOPE,
           dwell: float = DWELL, average_s: float = AVERAGE_S, final_window: float = FINAL_WINDOW,
           fold_ghost: bool = True, diverged_s: float | None = None, name_branches: bool = True,
           basic_fn: Callable | None = None, solve_fn: Callable | None = None,
           threshold: float | None = None, window_deg: float | None = None) -> JumpResult:
    """Apply the jump rule of the module docstring to one time history.

    Parameters
    ----------
    ap : airplane.
    t : (nt,) uniform output times, s.
    x : (7, nt) states (p, q, r, dalpha, beta, phi, theta), rad/s and rad.
    schedule : the controls of the run (rad).
    degree : PSS polynomial of the references: 9 (default; its solutions are exactly the
        equilibria of the gravity-free model) or 5.
    window_s, window_bank_deg : end of the manoeuvre window (s; |phi| in deg), None = not used.
    leave, arrive, envelope : scaled distances of the rule (module docstring).
    dwell, average_s, final_window : s.
    fold_ghost : beyond the fold of branch I, the basic reference is the fold state; ``False``:
        there is no basic reference there (only arrival at a target counts).
    diverged_s : s, the simulator's divergence time, if it reported one (the run ends there).
    name_branches : look up the branch numeral of the target (one branch diagram per airplane,
        de, dr and side, cached); ``False`` skips it (faster, ``arrived_branch`` is "").
    basic_fn, solve_fn : replacements for :func:`pss.core.predictor.basic_state` and
        :func:`pss.core.predictor.solve` (same signatures), e.g. for tests.
    threshold, window_deg : former names of ``leave`` and ``window_bank_deg``.

    Returns
    -------
    JumpResult
    """
    core = None
    memo: dict = {}
    if basic_fn is None or solve_fn is None:
        from . import appendix_b, predictor

        core = predictor if ap.is_linear else appendix_b  # Appendix B for alpha-dependent aero
        own_solve = solve_fn is None
        solve_fn = solve_fn or core.solve
        if basic_fn is None and own_solve:
            basic_fn = core.basic_state  # for the fold bisection; the references use _basic_of
            ref_basic = None
        else:
            basic_fn = basic_fn or core.basic_state
            ref_basic = basic_fn
    else:
        ref_basic = basic_fn
    raw_solve = solve_fn

    def solve_fn(ap_, a, e, r, deg):  # noqa: F811  one predictor call per setting and history
        key = (round(a, 8), round(e, 8), round(r, 8))
        if key not in memo:
            memo[key] = raw_solve(ap_, a, e, r, deg)
        return memo[key]
    if threshold is not None:
        leave = float(threshold)
    if window_deg is not None and window_bank_deg is None:
        window_bank_deg = window_deg
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 2:
        raise ValueError("a time history needs at least two samples")
    dt = float(t[1] - t[0])
    need = max(1, int(round(dwell / dt)))
    half = max(0, int(round(0.5 * average_s / dt)))
    from .integrate import DIVERGENCE_BOUND

    # divergence: non-finite, beyond the bound, or reported by the simulator
    bad = ~np.all(np.isfinite(x[:5]), axis=0) | (np.max(np.abs(np.nan_to_num(x[:5], nan=np.inf)), axis=0)
                                                  >= 0.999 * DIVERGENCE_BOUND)
    i_div = int(np.flatnonzero(bad)[0]) if bad.any() else None
    t_div = float(diverged_s) if diverged_s is not None else (float(t[i_div]) if i_div is not None else None)
    n_ok = i_div if i_div is not None else t.size
    stretches = [(a, min(b, n_ok)) for a, b in _stretches(schedule, t) if a < n_ok]

    ref, missing, inv, uniq, miss_u, targets = _references(ap, schedule, t, degree, ref_basic, solve_fn,
                                                          fold_ghost, basic_fn)
    s = x[[0, 3, 4]].copy()
    s[:, n_ok:] = np.nan
    m = np.full_like(s, np.nan)
    if stretches:
        m[:, :n_ok] = _moving_average(s[:, :n_ok], half, stretches)
    has_ref = np.isfinite(ref[0])
    d_b = np.where(has_ref, scaled_distance(m[0], m[1], m[2], ref), np.inf)
    d_b = np.where(np.isfinite(m[0]), d_b, np.inf)

    # nearest target at each time
    nt = t.size
    d_t = np.full(nt, np.inf)
    d_u = np.full(nt, np.inf)  # nearest unstable non-basic solution (a saddle such as II)
    j_t = np.full(nt, -1)
    for k, tg in enumerate(targets):
        idx = np.flatnonzero((inv == k) & np.isfinite(m[0]))
        if not idx.size:
            continue
        if tg["others"].shape[1]:
            d_u[idx] = np.min(scaled_distance(m[0, idx, None], m[1, idx, None], m[2, idx, None],
                                              tg["others"][:, None, :]), axis=1)
        if not tg["state"].shape[1]:
            continue
        dd = scaled_distance(m[0, idx, None], m[1, idx, None], m[2, idx, None], tg["state"][:, None, :])
        j = np.argmin(dd, axis=1)
        d_t[idx] = dd[np.arange(idx.size), j]
        j_t[idx] = j
    away = has_ref & (d_b >= leave)
    nearest = d_t < d_u  # lingering at a saddle is not yet a commitment to the target beyond it
    toward = away & (d_t < d_b) & nearest
    at = np.where(has_ref, toward, nearest) & (d_t < arrive)
    beyond = has_ref & np.isfinite(d_b) & (d_b >= envelope)
    cond = toward | at | beyond

    onset, i_on, stretch_on, overshoot = float("nan"), None, None, None
    for i0, i1 in stretches:
        inside = np.flatnonzero(d_b[i0:i1] < leave)
        c0 = int(inside[0]) if inside.size else None  # first capture by the basic state
        for r0, ln in _runs(cond[i0:i1]):
            # before the first capture the response is still in its transient toward the new basic
            # state (or carries the previous controls' state over): an arrival then counts only if
            # the response never comes to the basic state in this stretch at all
            if ln >= need and (c0 is None or r0 > c0):
                i_on, stretch_on = i0 + int(r0), (i0, i1)
                break
            if ln >= need and overshoot is None:
                overshoot = float(t[i0 + r0])
        if i_on is not None:
            break
    # a divergence that the response did not come back from before it: that is the verdict
    diverged = t_div is not None and (i_on is None or not np.any(d_b[i_on:n_ok] < leave))
    if i_on is not None:
        onset = float(t[i_on])

    # when it left
    left = float("nan")
    if diverged:
        # timed on the raw state: an average over the explosive growth would lead it
        with np.errstate(invalid="ignore", over="ignore"):
            raw = np.where(has_ref, scaled_distance(x[0], x[3], x[4], ref), np.inf)
        i0 = stretches[-1][0] if stretches else 0
        below = np.flatnonzero(raw[i0:n_ok] < leave)
        k = i0 + int(below[-1]) + 1 if below.size else i0
        left = float(t[min(k, nt - 1)])
        onset = left if k < n_ok else float(t_div)
        i_on, stretch_on = int(min(np.searchsorted(t, onset), nt - 1)), (i0, n_ok)
    elif i_on is not None:
        i0 = stretch_on[0]
        k = i_on
        while k > i0 and away[k - 1]:
            k -= 1
        left = float(t[k])
    else:
        for i0, i1 in stretches:
            inside = np.flatnonzero(d_b[i0:i1] < leave)
            if not inside.size:
                continue
            ok = away[i0:i1].copy()
            ok[: inside[0]] = False
            for r0, ln in _runs(ok):
                if ln >= need:
                    left = float(t[i0 + r0])
                    break
            if np.isfinite(left):
                break

    # what it reached: after the onset, to the end of its stretch
    arrived, target, arrived_branch = "", None, ""
    if diverged:
        arrived = "diverged"
    elif i_on is not None:
        i1 = stretch_on[1]
        hit = np.flatnonzero(at[i_on:i1])
        if hit.size:
            i = i_on + int(hit[0])
            kind = "at"
        else:
            tw = np.flatnonzero(toward[i_on:i1])
            i = i_on + int(tw[0]) if tw.size else i_on
            kind = "toward" if tw.size else "beyond"
        if kind != "beyond" and j_t[i] >= 0:
            tg = targets[inv[i]]
            j = int(j_t[i])
            target = {"p": float(tg["state"][0, j]), "dalpha": float(tg["state"][1, j]),
                      "beta": float(tg["state"][2, j]), "stable": bool(tg["stable"][j]),
                      "attractor": bool(tg["attractor"][j]), "da": float(tg["da"]),
                      "distance": float(d_t[i]), "t": float(t[i])}
            if name_branches and core is not None:
                da_all = schedule.controls(t)[0]
                reach = (float(np.min(da_all)), float(np.max(da_all)))
                arrived_branch = _name_of(ap, target, float(uniq[1, inv[i]]), float(uniq[2, inv[i]]),
                                          degree, reach, core)
            nm = arrived_branch or f"p = {target['p']:.2f} rad/s"
            if kind == "at":
                arrived = f"{nm} (stable)" if target["stable"] else f"attractor {nm}"
            else:
                arrived = f"toward {nm}"
        else:
            arrived = "beyond the sub-critical envelope"
    jumped = i_on is not None
    basic_missing = bool(missing[:max(n_ok, 1)].any())

    # branch attracted to: nearest PSS solution to the mean state over the final window
    fin = t >= t[-1] - final_window
    branch = None
    xf = x[:, fin]
    if np.all(np.isfinite(xf)) and i_div is None:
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
                      "near": bool(dist[i] < leave)}

    window_end = _window_end(t, x[5], window_s, window_bank_deg)
    in_window = bool(jumped and onset <= window_end + 1e-9)
    verdict = "jump" if in_window else ("jump_after_window" if jumped else "no_jump")
    bank = float(np.degrees(abs(np.interp(onset, t, x[5])))) if jumped else float("nan")
    if jumped:
        reason = (f"jump at t = {onset:.2f} s: left the basic state's neighbourhood at {left:.2f} s and "
                  f"{'diverged' if arrived == 'diverged' else 'reached: ' + arrived}")
        if verdict == "jump_after_window":
            reason += f" (after the manoeuvre window, which ends at {window_end:.2f} s)"
    elif overshoot is not None and not np.isfinite(left):
        reason = (f"the initial transient headed for another PSS state (from {overshoot:.2f} s) but then "
                  "settled near the basic state: an overshoot, not a jump")
    elif np.isfinite(left) and away[n_ok - 1]:
        reason = (f"left the basic state's neighbourhood at {left:.2f} s and was still out of it at the "
                  "end of the run, but had not come nearer any other PSS state than the basic one")
    elif np.isfinite(left):
        reason = (f"left the basic state's neighbourhood at {left:.2f} s but arrived at no other "
                  "PSS state (a bounded excursion about the basic state)")
    else:
        reason = "stayed within the neighbourhood of the basic state"
    if basic_missing:
        reason += "; basic branch missing at da = " + ", ".join(
            f"{np.degrees(v):.2f}" for v in uniq[0, miss_u][:5]) + " deg"
        if fold_ghost:
            reason += " (its reference there is the basic state at the fold)"
    return JumpResult(jumped, onset, in_window, window_end, bank, basic_missing, reason, branch, d_b,
                      verdict, left, arrived, arrived_branch, target)


@dataclass
class CriticalResult:
    """Result of :func:`critical_da`: where a simulator jumps within the window, on one side (rad).

    Attributes
    ----------
    da_critical : first onset (signed like the side): the smallest |da| found to jump; NaN if none.
    da_below, da_above : the bracket of the first onset (no jump, jump); NaN where there is none.
    intervals : [(low, high), ...] signed, where it jumps within the window (:mod:`pss.core.onset`).
    single_interval : exactly one interval.
    evaluations : [(da rad, jumped-in-window bool or None, onset s), ...] in the order run.
    converged : every change of verdict was located to the tolerance (False: no jump in the range,
        or points without a verdict; the message says which).
    message : one sentence.
    """

    da_critical: float
    da_below: float
    da_above: float
    intervals: list
    single_interval: bool
    evaluations: list
    converged: bool
    message: str


def critical_da(ap: Airplane, da_lo: float, da_hi: float, de: float = 0.0, dr: float = 0.0,
                model: str = "appendix_a", t_end: float = 10.0, tol: float = np.radians(0.1),
                step: float = np.radians(0.5), per_round: int = 3, extra: Sequence[float] = (),
                make_schedule: Callable | None = None, degree: int = 9, dt_out: float = 0.01,
                run_many: Callable | None = None, judge: Callable | None = None,
                **detect_kw) -> CriticalResult:
    """The onset search of :mod:`pss.core.onset` over ``|da|`` in ``[|da_lo|, |da_hi|]``, driven by
    the batched integrator: every scan or refinement round is one call of
    :func:`pss.core.integrate.integrate_batch` (a batch costs little more than one run, hence the
    default of 3 points per gap and round, which quarters each bracket).

    Parameters
    ----------
    da_lo, da_hi : rad, the scanned range on one side (same sign or zero; |da_lo| < |da_hi|).
    de, dr : rad, constant from t = 0.
    step, tol : rad, grid spacing of the first scan and final width of each change of verdict.
    extra : rad, more scan points (e.g. PSS candidates).
    make_schedule : ``f(da) -> Schedule``; default constant controls from t = 0.
    run_many : ``f(schedules) -> list of (t, x, success, t_diverged)`` with x the (7, nt) state of
        :data:`pss.core.appendix_a.STATE7`; default the batched integrator of ``model``. This is how
        a simulator outside the core (JSBSim) gets the same search.
    judge : ``f(t, x, schedule, success, t_diverged) -> (jumped-in-window bool or None, onset s)``;
        default: :func:`detect` (``**detect_kw``) and its ``in_window``, a divergence counting as a
        jump at its time.
    """
    from .integrate import integrate_batch
    from .onset import onset_scan

    if make_schedule is None:
        def make_schedule(da):
            from .inputs import Channel

            chans = [Channel("da", da)]
            if de:
                chans.append(Channel("de", de))
            if dr:
                chans.append(Channel("dr", dr))
            return Schedule(tuple(chans))
    if not (np.sign(da_lo) in (0, np.sign(da_hi)) and abs(da_lo) < abs(da_hi)):
        raise ValueError("da_lo and da_hi must have the same sign (or da_lo = 0) and |da_lo| < |da_hi|")
    side = 1.0 if da_hi > 0 else -1.0
    if run_many is None:
        def run_many(schedules):
            bt = integrate_batch(ap, schedules, t_end, model, dt_out)
            return [(tr.t, tr.x, tr.success, tr.t_diverged) for tr in (bt.case(j) for j in range(len(schedules)))]
    if judge is None:
        def judge(t, x, sched, success, t_div):
            if not success:  # diverged: away from every steady state
                return True, float(t_div)
            r = detect(ap, t, x, sched, degree, **detect_kw)
            return r.in_window, r.onset_s

    evals, onset_of = [], {}

    def evaluate(mags):
        das = [side * m for m in mags]
        scheds = [make_schedule(a) for a in das]
        out = []
        for m, a, sched, (t, x, success, t_div) in zip(mags, das, scheds, run_many(scheds)):
            j, onset = judge(t, x, sched, success, t_div)
            evals.append((float(a), None if j is None else bool(j), float(onset)))
            onset_of[m] = float(onset)
            out.append(j)
        return out

    from .onset import run_scan

    r = run_scan(onset_scan(abs(da_lo), abs(da_hi), step, tol, extra=[abs(e) for e in extra],
                            per_round=per_round), evaluate)
    ivs = [(side * a, side * b) for a, b in r.intervals]
    if not ivs:
        return CriticalResult(float("nan"), float("nan"), float("nan"), [], False, evals, False,
                              f"no jump within the window for |da| in [{np.degrees(abs(da_lo)):.2f}, "
                              f"{np.degrees(abs(da_hi)):.2f}] deg")
    first = r.first_onset
    below = [b[0] for b in r.brackets if b[1] == first]
    msg = "converged" if len(ivs) == 1 else (f"converged; jumping is not monotonic in |da|: {len(ivs)} "
                                             "intervals")
    if not below:
        msg += f"; jumps already at the lower end ({np.degrees(abs(da_lo)):.2f} deg)"
    if r.unresolved:
        msg += f"; {len(r.unresolved)} point(s) without a verdict"
    return CriticalResult(side * first, side * below[0] if below else float("nan"), side * first, ivs,
                          len(ivs) == 1, evals, not r.unresolved, msg)

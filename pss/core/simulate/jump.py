"""Objective jump detection on a time history ("a jump is an arrival"), and the critical aileron.

A jump, as the paper uses the word (Schy & Hannah 1977, "Results and discussion"), is the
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
   **Cycles.** The targets include the stable periodic orbits of the gravity-free equations at the
   controls (supplied by the predictor, :meth:`~pss.core.interface.Predictor.stable_cycles`) that
   stay at least ``LEAVE`` from the basic state everywhere: the response has *arrived at* such a
   cycle when the **raw** state's distance to the orbit as a set (the minimum over its points) is
   below ``ARRIVE`` (an oscillation is not at its own mean, so the averaged state cannot judge it).
   A cycle that comes within ``LEAVE`` of the basic state (the small cycles of a supercritical Hopf
   point about it) is no target: a run that stays on one is no jump.
5. **Jump.** The condition of 4 holding for ``DWELL = 1 s`` without a break inside one stretch
   between control discontinuities, and after the response first came within ``LEAVE`` of ``b``
   in that stretch, unless it never does (an overshoot of the initial transient toward III that
   then settles on I, as C's gravity-free run at 25 deg does, is not a jump; a response that
   never reaches I and stays away is one). One second is longer than the roll-mode lag 1/|L_p|
   of 0.2-1 s and the short-period transient after a step, and short against the 3-6 s of a
   roll. Or the run diverging (a non-finite state, or one beyond :data:`pss.core.simulate.integrate.DIVERGENCE_BOUND`).
   The **onset** is the start of that interval (for the averaged state: the half-way crossing);
   for a run that diverges without coming back first, it is the last time the raw state was
   within ``LEAVE`` of ``b`` (an average over explosive growth would lead it).
   ``left_s`` is when the averaged state last came out of the ``LEAVE`` neighbourhood of ``b``
   before the onset (the start of the run's stretch if it never was inside it). Without a jump,
   ``left_s`` is the first time, after the response first came within ``LEAVE`` of ``b``, that
   it stayed out of it for ``DWELL`` (an oscillation that left but went nowhere), or NaN.
6. **Verdict and window.** The manoeuvre window (:class:`Window`) ends at the first of
   ``end_s`` (s; None: the run's last sample) and the time |phi| reaches ``bank_deg`` (linearly
   interpolated between samples; None: no bank limit). The outcome (:class:`Outcome`) is "jump"
   (onset inside the window), "jump_after_window", "no_jump", or "unresolved": no jump, but the
   response left the basic state (``left_s`` set) and is still at least ``LEAVE`` from it when the
   run ends, so the run cannot tell; the driver that runs the simulation then runs it again up to
   ``EXTEND`` = 3 times as long (:func:`extend_until_resolved`), and only a run still departing
   then is reported unresolved. A run that diverged (the
   simulator says so) inside the window, or at an unknown time, is a jump at the divergence's
   time, away from every steady state; one that diverged after the window is judged by the rule.
   ``arrived`` says what was reached ("III (stable)", "attractor III", "stable cycle (p 1.2 to 3.4
   rad/s)", "toward III", "beyond the sub-critical envelope", "diverged"), judged over the rest of the
   stretch after the onset, and ``destination`` its kind ("steady", "cycle", "toward", "beyond",
   "diverged").

Everything is in radians and seconds. The basic branch is the branch through p = 0 at zero lateral
input; branch numerals come from the predictor's branch diagram at the run's (de, dr).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Callable, Sequence

import numpy as np

from ..model.airplane import Airplane
from ..errors import NotSupported
from ..model.inputs import Channel, Schedule
from .integrate import DIVERGENCE_BOUND, integrate_batch
from ..interface import predictor_for
from .onset import DEPARTING, onset_scan, run_scan

S_P = 1.0  # rad/s
S_ALPHA = 0.2  # rad
S_BETA = 0.2  # rad
LEAVE = 1.0  # scaled units: out of the basic state's neighbourhood
ARRIVE = 0.5  # scaled units: at a target
ENVELOPE = 3.0  # scaled units: beyond what a sub-critical run does
AVERAGE_S = 2.0  # s, moving-average length
DWELL = 1.0  # s
FINAL_WINDOW = 2.0  # s, for the branch attracted to
BANK_MARKS_DEG = (90.0, 180.0, 270.0, 360.0)


class Outcome(str, Enum):
    """What a run did, by the rule of the module docstring (a ``str``, so stored values compare)."""

    JUMP = "jump"  # a jump whose onset lies inside the manoeuvre window
    JUMP_AFTER_WINDOW = "jump_after_window"  # a jump, but its onset is after the window's end
    NO_JUMP = "no_jump"
    #: left the basic state, arrived nowhere, and still at least LEAVE away from it when the run ends
    #: (even after :func:`extend_until_resolved` ran it up to EXTEND times its length)
    UNRESOLVED = "unresolved"


#: an unresolved run is extended up to this many times its length before it is called unresolved
EXTEND = 3

VERDICTS = tuple(o.value for o in Outcome)
#: What a jump reached (:attr:`Verdict.destination`).
DESTINATIONS = ("steady", "cycle", "toward", "beyond", "diverged")


@dataclass(frozen=True)
class Window:
    """The manoeuvre window: it ends at the first of ``end_s`` (s) and the time |phi| reaches
    ``bank_deg`` (deg, linearly interpolated between samples); ``end_s`` None is the run's last
    sample, ``bank_deg`` None is no bank limit."""

    end_s: float | None = None
    bank_deg: float | None = None

    def end(self, t: np.ndarray, phi: np.ndarray) -> float:
        """s, the window's end on a run with times ``t`` (s) and bank ``phi`` (rad, not wrapped)."""
        end = float(self.end_s) if self.end_s is not None else float(t[-1])
        if self.bank_deg is not None and len(t):
            tb = bank_times(t, phi, (float(self.bank_deg),))[float(self.bank_deg)]
            if np.isfinite(tb):
                end = min(end, tb)
        return end


def extend_until_resolved(run_fn: Callable, judge_fn: Callable, t_end: float, window: Window):
    """The driver's rule for an unresolved run: run it again, 2, ..., :data:`EXTEND` times as long,
    until :func:`verdict` resolves it.

    Parameters
    ----------
    run_fn : ``f(t_end s) -> run`` (None: it could not be run; the last run is kept).
    judge_fn : ``f(run, window) -> Verdict`` (or None: no verdict; nothing to extend).
    t_end : s, the requested length.
    window : the manoeuvre window of the requested run; the extended runs keep its end (``end_s``
        None becomes ``t_end``), so a jump found in the extension is one after the window.

    Returns
    -------
    (run, Verdict or None)
        The last run and its verdict; its reason says when the run was extended, and an outcome
        still :attr:`Outcome.UNRESOLVED` says to what length.
    """
    fixed = Window(float(t_end) if window.end_s is None else window.end_s, window.bank_deg)
    run = run_fn(t_end)
    v = judge_fn(run, fixed) if run is not None else None
    k = 1
    while v is not None and v.outcome is Outcome.UNRESOLVED and k < EXTEND:
        longer = run_fn((k + 1) * t_end)
        if longer is None:
            break
        k += 1
        run, v = longer, judge_fn(longer, fixed)
    if v is not None and k > 1:
        tail = (f"; still unresolved when run to {k * t_end:g} s ({k} times its length)"
                if v.outcome is Outcome.UNRESOLVED else
                f" (resolved by running it to {k * t_end:g} s: it was unresolved at {t_end:g} s)")
        v = dataclasses.replace(v, reason=v.reason + tail)
    return run, v


@dataclass(frozen=True)
class Rule:
    """The numbers of the jump rule (module docstring): scaled distances ``leave``, ``arrive``,
    ``envelope``; times ``dwell``, ``average_s``, ``final_window`` (s); ``fold_ghost``: beyond the
    fold of branch I the basic reference is the fold state (``False``: there is none there, only
    arrival at a target counts)."""

    leave: float = LEAVE
    arrive: float = ARRIVE
    envelope: float = ENVELOPE
    dwell: float = DWELL
    average_s: float = AVERAGE_S
    final_window: float = FINAL_WINDOW
    fold_ghost: bool = True


class References:
    """The PSS states a run is compared with, supplied by the predictor (rad/s, rad; controls rad).

    Parameters
    ----------
    ap : airplane (its trim incidence ``alpha0`` gives the absolute incidence in the record).
    degree : PSS polynomial: 9 (default; its solutions are exactly the equilibria of the
        gravity-free model) or 5.
    basic_fn, solve_fn : replacements for the predictor's ``basic_state`` and ``solve`` (same
        signatures ``f(ap, da, de, dr, degree)``), e.g. stand-ins in tests; without them the
        predictor of the airplane's aerodynamics (linear, or Appendix B) answers.
    name_branches : look up the branch numeral of a target in the predictor's branch diagram
        (cached per airplane, de, dr and side); ``False`` skips it (``arrived_branch`` is "").
    cycles_fn : ``f(ap, da, de, dr, degree) -> list of (5, m) arrays``: the stable periodic orbits of
        the gravity-free equations at the controls (states along each); default the predictor's
        :meth:`~pss.core.interface.Predictor.stable_cycles` when the predictor answers ``solve``
        (none with stand-ins for both ``basic_fn`` and ``solve_fn``); ``cycles=False``: none.
    fold_key : hashable naming what ``basic_fn`` computes, for the memo of fold states (one per
        airplane, setting and side): default the function object itself (or, for the predictor's own
        basic states, the predictor); give one (e.g. the predictor object a lambda wraps) so that the
        references of many runs share it.
    """

    def __init__(self, ap: Airplane | None, degree: int = 9, *, basic_fn: Callable | None = None,
                 solve_fn: Callable | None = None, name_branches: bool = True,
                 cycles_fn: Callable | None = None, cycles: bool = True, fold_key=None):
        self.airplane = ap
        self.degree = degree
        self.name_branches = name_branches
        self.core = None
        self.cycles_fn = cycles_fn if cycles else None
        if basic_fn is None or solve_fn is None:
            pred = predictor_for(ap)  # the airplane's predictor (linear or Appendix B)
            self.core = pred
            own_solve = solve_fn is None

            def pred_solve(ap_, da, de, dr, degree):
                return pred.solve(da, de, dr, degree=degree)

            def pred_basic(ap_, da, de, dr, degree):
                return pred.basic_state(da, de, dr, degree=degree)

            solve_fn = solve_fn or pred_solve
            if cycles and cycles_fn is None and own_solve and hasattr(pred, "stable_cycles"):
                def pred_cycles(ap_, da, de, dr, degree):
                    try:
                        return pred.stable_cycles(da, de, dr, degree=degree)
                    except NotSupported:  # a predictor without periodic orbits: steady references only
                        return []

                self.cycles_fn = pred_cycles
            if basic_fn is None and own_solve:
                self.fold_fn = pred_basic  # for the fold bisection; the references use the solve list
                self.basic_fn = None
            else:
                self.basic_fn = self.fold_fn = basic_fn or pred_basic
        else:
            self.basic_fn = self.fold_fn = basic_fn
        self.solve_fn = solve_fn
        # what the fold bisection's basic states are, for the memo of fold states: the airplane's own
        # predictor (a function of the airplane alone), or the stated key, or the function object
        # itself (held by the memo's key, so that its id cannot be reused by another function)
        self.fold_key = fold_key if fold_key is not None else (
            "predictor" if self.fold_fn is not basic_fn else self.fold_fn)

    @property
    def alpha0(self) -> float:
        """rad, the airplane's trim incidence (NaN without an airplane)."""
        return float(getattr(self.airplane, "alpha0", float("nan")))

    def name(self, target: dict, de: float, dr: float, reach: tuple[float, float]) -> str:
        """Branch numeral of a target PSS solution ("" when not looked up or unnamed)."""
        if not self.name_branches or self.core is None:
            return ""
        return _name_of(self.airplane, target, de, dr, self.degree, reach, self.core)


@dataclass(frozen=True)
class Verdict:
    """The verdict of :func:`verdict` on one run (seconds, radians; the bank in degrees as named).

    Attributes
    ----------
    outcome : :class:`Outcome`.
    onset_s : s, onset of the first jump (NaN if none; for a divergence inside the window, its time).
    left_s : s, when the averaged state left the basic state's neighbourhood (NaN if never).
    window_end_s : s, end of the manoeuvre window (:class:`Window`).
    bank_at_onset_deg : |phi| at onset, deg (NaN without a jump).
    arrived : what it reached ("III (stable)", "attractor III", "toward III", "beyond the
        sub-critical envelope", "diverged"), "" without a jump.
    arrived_branch : branch numeral of the target ("" if none or unnamed).
    basic_missing : the basic branch does not exist at some controls of the run.
    reason : one sentence: why it is (not) a jump.
    branch : nearest PSS solution to the mean state over the final window (dict: index, p,
        dalpha, beta, basic, stable, attractor, distance, spread, near), or None.
    target : the target PSS solution (dict: p, dalpha, beta, stable, attractor, da, distance, t), or None.
    leave : the rule's leave distance (scaled units), which the final-state text measures against.
    alpha0 : rad, the airplane's trim incidence (absolute incidence of ``branch`` in the record).
    distance : (nt,) scaled distance of the averaged state from the basic reference (inf where none).
    destination : the kind of what a jump reached (:data:`DESTINATIONS`): "steady" (a stable or
        attractor PSS state), "cycle" (a stable periodic orbit of the gravity-free equations),
        "toward" (heading for a steady state), "beyond" (the sub-critical envelope), "diverged";
        "" without a jump.
    """

    outcome: Outcome
    onset_s: float
    left_s: float
    window_end_s: float
    bank_at_onset_deg: float
    arrived: str
    arrived_branch: str
    basic_missing: bool
    reason: str
    branch: dict | None = None
    target: dict | None = None
    leave: float = LEAVE
    alpha0: float = float("nan")
    distance: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False, compare=False)
    destination: str = ""

    @property
    def jumped(self) -> bool:
        """A jump anywhere in the run (inside the window or after it)."""
        return self.outcome in (Outcome.JUMP, Outcome.JUMP_AFTER_WINDOW)

    @property
    def in_window(self) -> bool:
        """A jump whose onset is inside the manoeuvre window."""
        return self.outcome is Outcome.JUMP

    @property
    def verdict(self) -> str:
        """The outcome's name ("jump", "jump_after_window", "no_jump", "unresolved")."""
        return self.outcome.value

    @property
    def branch_steady(self) -> bool:
        """The final state is steady near a PSS solution (rather than an oscillation or a drift)."""
        b = self.branch
        return bool(b and b["distance"] < self.leave and b["spread"] < 0.5 * self.leave)

    def final_state(self) -> str:
        """Short text for the PSS solution nearest the final state (:func:`describe_final_state`)."""
        return describe_final_state(self.to_dict())

    def to_dict(self) -> dict:
        """The record of the verdict: verdict, jumped, onset_s, in_window, window_end_s,
        bank_at_onset_deg, left_s, arrived, arrived_branch, basic_missing, reason, threshold (the
        leave distance), and the PSS solution nearest the final state (branch_p rad/s,
        branch_alpha_deg and branch_beta_deg deg, branch_basic, branch_stable, branch_distance,
        branch_spread, branch_steady; NaN/None when there is none)."""
        b = self.branch
        nan = float("nan")
        return {"verdict": self.verdict, "jumped": self.jumped, "onset_s": self.onset_s,
                "destination": self.destination,
                "in_window": self.in_window, "window_end_s": self.window_end_s,
                "bank_at_onset_deg": self.bank_at_onset_deg, "left_s": self.left_s,
                "arrived": self.arrived, "arrived_branch": self.arrived_branch,
                "basic_missing": self.basic_missing, "reason": self.reason, "threshold": self.leave,
                "branch_p": b["p"] if b else nan,
                "branch_alpha_deg": math.degrees(self.alpha0 + b["dalpha"]) if b else nan,
                "branch_beta_deg": math.degrees(b["beta"]) if b else nan,
                "branch_basic": b["basic"] if b else None,
                "branch_stable": b["stable"] if b else None,
                "branch_distance": b["distance"] if b else nan,
                "branch_spread": b["spread"] if b else nan,
                "branch_steady": self.branch_steady}


def describe_final_state(j: dict) -> str:
    """Short text for the PSS solution nearest the final state of a verdict record
    (:meth:`Verdict.to_dict`), e.g. ``"p=5.20 rad/s (not basic, stable)"``.

    The mean state over the final window is compared with every PSS solution at the final
    controls; "none near" when the nearest is farther than the leave distance, and "oscillating"
    when the state swings by more than half of it about its mean (the weight terms of Appendix A,
    or a limit cycle). An unstable solution is never a place the run settled on: "none steady".
    A run that diverged before its final window is "diverged".
    """
    if j["branch_basic"] is None:
        return "diverged" if j.get("arrived") == "diverged" else "none (run did not finish)"
    thr = j.get("threshold", LEAVE)
    kind = ("basic" if j["branch_basic"] else "not basic") + (", stable" if j["branch_stable"] else ", unstable")
    swing = f", oscillating +-{j['branch_spread']:.2f}" if j["branch_spread"] >= 0.5 * thr else ""
    if j["branch_distance"] >= thr:
        return f"none near (nearest p={j['branch_p']:.2f} rad/s, {kind}, distance {j['branch_distance']:.2f}{swing})"
    if not j["branch_stable"]:
        return f"none steady (nearest p={j['branch_p']:.2f} rad/s, {kind}{swing})"
    return f"p={j['branch_p']:.2f} rad/s ({kind}{swing})"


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


def settings(schedule: Schedule, t: np.ndarray) -> np.ndarray:
    """The controls (da, de, dr) (3, nt) (rad) at times ``t`` as the references are asked for them:
    rounded to 1e-8 rad, so that controls that close share one predictor call."""
    t = np.asarray(t, dtype=float)
    da, de, dr = schedule.controls(t)
    return np.round(np.stack([np.broadcast_to(da, t.shape), np.broadcast_to(de, t.shape),
                              np.broadcast_to(dr, t.shape)]), 8)


def _references(ap, schedule: Schedule, t: np.ndarray, degree: int, basic_fn, solve_fn, ghost: bool,
                fold_basic_fn=None, fold_key=None):
    """Per output time: the basic reference (3, nt) (branch I, or beyond its fold the fold state,
    or NaN), the missing mask (nt,), the setting index (nt,), and per distinct setting the
    controls and its targets (non-basic stable or attractor PSS solutions)."""
    u = settings(schedule, t)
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
                key = (id(ap), round(e, 10), round(r, 10), degree, math.copysign(1.0, a),
                       fb if fold_key is None else fold_key)  # an object, not its id: never reused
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



def _on_cycle(references: References, ap, degree: int, x: np.ndarray, n_ok: int, raw_b: np.ndarray,
              ref: np.ndarray, inv: np.ndarray, uniq: np.ndarray, leave: float, arrive: float):
    """Where the raw state is on a stable cycle apart from the basic state (rule 4 for cycles).

    At each distinct setting the stable periodic orbits of the gravity-free equations
    (``references.cycles_fn``) that stay at least ``leave`` from the basic reference everywhere
    (a small cycle around the basic state is not another attractor) are the cycle targets; the raw
    state (p, dalpha, beta) is *on* one when its scaled distance to the orbit as a set (the minimum
    over its points) is below ``arrive``. Asked only when the raw state ever leaves the basic
    state's neighbourhood. Returns (mask (nt,), per-sample dict p_min, p_max, da, distance or None)."""
    nt = x.shape[1]
    mask = np.zeros(nt, dtype=bool)
    info: list = [None] * nt
    fn = references.cycles_fn
    if fn is None or not np.any(raw_b[:n_ok] >= leave):
        return mask, info
    for k in range(uniq.shape[1]):
        idx = np.flatnonzero(inv[:n_ok] == k)
        if not idx.size:
            continue
        a, e, r = (float(v) for v in uniq[:, k])
        orbits = fn(ap, a, e, r, degree) or []
        b = ref[:, idx[0]]
        best = np.full(idx.size, np.inf)
        which = np.full(idx.size, -1)
        for j, orb in enumerate(orbits):
            pts = np.asarray(orb)[[0, 3, 4]]
            if np.all(np.isfinite(b)) and np.min(scaled_distance(pts[0], pts[1], pts[2], b)) < leave:
                continue  # passes through the basic state's neighbourhood: a cycle about the basic state
            d = np.min(scaled_distance(x[0, idx, None], x[3, idx, None], x[4, idx, None], pts[:, None, :]), axis=1)
            closer = d < best
            best[closer], which[closer] = d[closer], j
        for c, i in enumerate(idx):
            if best[c] < arrive:
                mask[i] = True
                orb = np.asarray(orbits[which[c]])
                info[i] = {"p_min": float(orb[0].min()), "p_max": float(orb[0].max()), "da": a,
                           "distance": float(best[c])}
    return mask, info


def verdict(trajectory, schedule: Schedule, window: Window, references: References,
            rule: Rule = Rule()) -> Verdict:
    """Apply the jump rule of the module docstring to one time history: the one verdict.

    Parameters
    ----------
    trajectory : a run with ``t`` (nt,) uniform times (s), ``x`` (7, nt) states (p, q, r, dalpha,
        beta, phi, theta) in rad/s and rad, ``success`` (False: it diverged or the simulator
        failed) and ``t_diverged`` (s, NaN if unknown), as :class:`pss.core.simulate.integrate.Trajectory`.
    schedule : the controls of the run (rad).
    window : the manoeuvre window.
    references : the PSS states to compare with (:class:`References`).
    rule : the numbers of the rule.

    Returns
    -------
    Verdict
        A divergence inside the window (or at an unknown time) is a jump at its time, away from
        every steady state; one after the window leaves the verdict to the rule on the run before it.
    """
    t = np.asarray(trajectory.t, dtype=float)
    x = np.asarray(trajectory.x, dtype=float)
    ok = bool(getattr(trajectory, "success", True))
    t_fail = float(getattr(trajectory, "t_diverged", float("nan")))
    if not ok:
        end = window.end(t, x[5]) if t.size else (float(window.end_s) if window.end_s is not None else math.inf)
        if not math.isfinite(t_fail) or t_fail <= end:
            return Verdict(Outcome.JUMP, t_fail, t_fail, end, float("nan"), "diverged", "", False,
                           f"diverged at t = {t_fail:.2f} s, inside the manoeuvre window (which ends at "
                           f"{end:.2f} s): away from every steady state",
                           leave=rule.leave, alpha0=references.alpha0, destination="diverged")
    diverged_s = t_fail if (not ok and math.isfinite(t_fail)) else None
    ap, degree = references.airplane, references.degree
    leave, arrive, envelope = rule.leave, rule.arrive, rule.envelope
    memo: dict = {}
    raw_solve = references.solve_fn

    def solve_fn(ap_, a, e, r, deg):  # one predictor call per setting and history
        key = (round(a, 8), round(e, 8), round(r, 8))
        if key not in memo:
            memo[key] = raw_solve(ap_, a, e, r, deg)
        return memo[key]
    if t.size < 2:
        raise ValueError("a time history needs at least two samples")
    dt = float(t[1] - t[0])
    need = max(1, int(round(rule.dwell / dt)))
    half = max(0, int(round(0.5 * rule.average_s / dt)))

    # divergence: non-finite, beyond the bound, or reported by the simulator
    bad = ~np.all(np.isfinite(x[:5]), axis=0) | (np.max(np.abs(np.nan_to_num(x[:5], nan=np.inf)), axis=0)
                                                  >= 0.999 * DIVERGENCE_BOUND)
    i_div = int(np.flatnonzero(bad)[0]) if bad.any() else None
    t_div = float(diverged_s) if diverged_s is not None else (float(t[i_div]) if i_div is not None else None)
    n_ok = i_div if i_div is not None else t.size
    stretches = [(a, min(b, n_ok)) for a, b in _stretches(schedule, t) if a < n_ok]

    ref, missing, inv, uniq, miss_u, targets = _references(ap, schedule, t, degree, references.basic_fn,
                                                          solve_fn, rule.fold_ghost, references.fold_fn,
                                                          getattr(references, "fold_key", None))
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
    with np.errstate(invalid="ignore", over="ignore"):
        raw_b = np.where(has_ref, scaled_distance(x[0], x[3], x[4], ref), np.inf)
    on_cycle, cyc_at = _on_cycle(references, ap, degree, x, n_ok, raw_b, ref, inv, uniq, leave, arrive)
    cond = toward | at | beyond | on_cycle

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
    arrived, target, arrived_branch, destination = "", None, "", ""
    if diverged:
        arrived, destination = "diverged", "diverged"
    elif i_on is not None:
        i1 = stretch_on[1]
        hit = np.flatnonzero(at[i_on:i1])
        ring = np.flatnonzero(on_cycle[i_on:i1])
        if ring.size and (not hit.size or ring[0] < hit[0]):  # a stable cycle first (or only)
            i = i_on + int(ring[0])
            c = cyc_at[i]
            target = {"kind": "cycle", "p_min": c["p_min"], "p_max": c["p_max"], "da": c["da"],
                      "distance": c["distance"], "t": float(t[i])}
            arrived = f"stable cycle (p {c['p_min']:.2f} to {c['p_max']:.2f} rad/s)"
            destination = kind = "cycle"
        elif hit.size:
            i = i_on + int(hit[0])
            kind = "at"
        else:
            tw = np.flatnonzero(toward[i_on:i1])
            i = i_on + int(tw[0]) if tw.size else i_on
            kind = "toward" if tw.size else "beyond"
        if kind == "cycle":
            pass  # the cycle's target and text are set above
        elif kind != "beyond" and j_t[i] >= 0:
            tg = targets[inv[i]]
            j = int(j_t[i])
            target = {"p": float(tg["state"][0, j]), "dalpha": float(tg["state"][1, j]),
                      "beta": float(tg["state"][2, j]), "stable": bool(tg["stable"][j]),
                      "attractor": bool(tg["attractor"][j]), "da": float(tg["da"]),
                      "distance": float(d_t[i]), "t": float(t[i])}
            if references.name_branches and references.core is not None:
                da_all = schedule.controls(t)[0]
                reach = (float(np.min(da_all)), float(np.max(da_all)))
                arrived_branch = references.name(target, float(uniq[1, inv[i]]), float(uniq[2, inv[i]]), reach)
            nm = arrived_branch or f"p = {target['p']:.2f} rad/s"
            if kind == "at":
                arrived = f"{nm} (stable)" if target["stable"] else f"attractor {nm}"
                destination = "steady"
            else:
                arrived = f"toward {nm}"
                destination = "toward"
        else:
            arrived = "beyond the sub-critical envelope"
            destination = "beyond"
    jumped = i_on is not None
    basic_missing = bool(missing[:max(n_ok, 1)].any())

    # branch attracted to: nearest PSS solution to the mean state over the final window
    fin = t >= t[-1] - rule.final_window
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

    window_end = window.end(t, x[5])
    in_window = bool(jumped and onset <= window_end + 1e-9)
    outcome = Outcome.JUMP if in_window else (Outcome.JUMP_AFTER_WINDOW if jumped else Outcome.NO_JUMP)
    bank = float(np.degrees(abs(np.interp(onset, t, x[5])))) if jumped else float("nan")
    if jumped:
        reason = (f"jump at t = {onset:.2f} s: left the basic state's neighbourhood at {left:.2f} s and "
                  f"{'diverged' if arrived == 'diverged' else 'reached: ' + arrived}")
        if outcome is Outcome.JUMP_AFTER_WINDOW:
            reason += f" (after the manoeuvre window, which ends at {window_end:.2f} s)"
    elif overshoot is not None and not np.isfinite(left):
        reason = (f"the initial transient headed for another PSS state (from {overshoot:.2f} s) but then "
                  "settled near the basic state: an overshoot, not a jump")
    elif np.isfinite(left) and away[n_ok - 1]:
        outcome = Outcome.UNRESOLVED  # still departing: neither a jump nor no jump (yet)
        reason = (f"unresolved: left the basic state's neighbourhood at {left:.2f} s and was still "
                  f"{d_b[n_ok - 1]:.2f} scaled units from it at the end of the run ({t[n_ok - 1]:.2f} s), "
                  "but had not come nearer any other PSS state than the basic one")
    elif np.isfinite(left):
        reason = (f"left the basic state's neighbourhood at {left:.2f} s but arrived at no other "
                  "PSS state (a bounded excursion about the basic state)")
    else:
        reason = "stayed within the neighbourhood of the basic state"
    if basic_missing:
        reason += "; basic branch missing at da = " + ", ".join(
            f"{np.degrees(v):.2f}" for v in uniq[0, miss_u][:5]) + " deg"
        if rule.fold_ghost:
            reason += " (its reference there is the basic state at the fold)"
    return Verdict(outcome, onset, left, window_end, bank, arrived, arrived_branch, basic_missing, reason,
                   branch, target, leave, references.alpha0, d_b, destination if jumped else "")


@dataclass
class CriticalResult:
    """Result of :func:`critical_da`: where a simulator jumps within the window, on one side (rad).

    Attributes
    ----------
    da_critical : first onset (signed like the side): the smallest |da| found to jump; NaN if none.
    da_below, da_above : the bracket of the first onset (no jump, jump); NaN where there is none.
    intervals : [(low, high), ...] signed, where it jumps within the window (:mod:`pss.core.simulate.onset`).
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
                make_schedule: Callable | None = None, dt_out: float = 0.01,
                run_many: Callable | None = None, window: Window = Window(),
                references: References | None = None, rule: Rule = Rule()) -> CriticalResult:
    """The onset search of :mod:`pss.core.simulate.onset` over ``|da|`` in ``[|da_lo|, |da_hi|]``, each run
    judged by :func:`verdict` (a jump counts when it is inside ``window``), driven by the batched
    integrator: every scan or refinement round is one call of :func:`pss.core.simulate.integrate.integrate_batch`
    (a batch costs little more than one run, hence the default of 3 points per gap and round, which
    quarters each bracket).

    Parameters
    ----------
    da_lo, da_hi : rad, the scanned range on one side (same sign or zero; |da_lo| < |da_hi|).
    de, dr : rad, constant from t = 0.
    step, tol : rad, grid spacing of the first scan and final width of each change of verdict.
    extra : rad, more scan points (e.g. PSS candidates).
    make_schedule : ``f(da) -> Schedule``; default constant controls from t = 0.
    run_many : ``f(schedules, t_end s) -> list of trajectories`` (``t`` s, ``x`` (7, nt) rad/s and
        rad, ``success``, ``t_diverged`` s, as :class:`pss.core.simulate.integrate.Trajectory`); default the
        batched integrator of ``model``. This is how a simulator outside the core (JSBSim) gets the
        same search. Unresolved runs are run again up to :data:`EXTEND` times as long (the window
        keeps its end); one still unresolved counts as no jump within the window and the message
        says how many there were.
    window, references, rule : of :func:`verdict` (default references: the predictor's, degree 9).
    """
    if make_schedule is None:
        def make_schedule(da):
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
        def run_many(schedules, t_run):
            bt = integrate_batch(ap, schedules, t_run, model, dt_out)
            return [bt.case(j) for j in range(len(schedules))]
    refs = references if references is not None else References(ap)
    fixed = Window(float(t_end) if window.end_s is None else window.end_s, window.bank_deg)

    evals = []

    def judge(tr, sched):
        if len(tr.t) < 2 and getattr(tr, "success", True):
            return None  # no history to judge
        return verdict(tr, sched, fixed, refs, rule)

    def evaluate(mags):
        das = [side * m for m in mags]
        scheds = [make_schedule(a) for a in das]
        vs = [judge(tr, sc) for tr, sc in zip(run_many(scheds, t_end), scheds)]
        # the rule of extend_until_resolved, batched: the unresolved runs of a round run again together
        for k in range(2, EXTEND + 1):
            todo = [i for i, v in enumerate(vs) if v is not None and v.outcome is Outcome.UNRESOLVED]
            if not todo:
                break
            for i, tr in zip(todo, run_many([scheds[i] for i in todo], k * t_end)):
                vs[i] = judge(tr, scheds[i])
        out = []
        for a, v in zip(das, vs):
            j = None if v is None else v.in_window
            onset = float("nan") if v is None else v.onset_s
            evals.append((float(a), j, float(onset)))
            # still departing at EXTEND times the length: no jump seen inside the window (listed apart)
            out.append(DEPARTING if v is not None and v.outcome is Outcome.UNRESOLVED else j)
        return out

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
    if r.departing:
        msg += (f"; {len(r.departing)} point(s) unresolved (still departing at {EXTEND} times the run's "
                "length), counted as no jump within the window")
    if r.unresolved:
        msg += f"; {len(r.unresolved)} point(s) without a verdict"
    return CriticalResult(side * first, side * below[0] if below else float("nan"), side * first, ivs,
                          len(ivs) == 1, evals, not r.unresolved, msg)

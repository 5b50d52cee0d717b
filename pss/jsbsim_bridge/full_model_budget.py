"""What separates a PSS prediction from the original JSBSim model's onset: step simulations of the full
model, the rule-free departure test, the original model judged both ways, and the error budget.

- :func:`simulate_full_model`: the full model's equations (:class:`~pss.jsbsim_bridge.full_model.FullModel`,
  JSBSim as the evaluator) integrated in time under a step of the controls at t = 0, speed held; either
  gravity-free (the weight held at its trim value, as in the PSS equations, whose equilibria are then
  exactly the PSS states) or with the weight terms of the wind-axis equations and the Euler angles
  (A6), (A7) of the principal frame. The alpha-dot the aerodynamics see is the previous step's, the
  one-step lag JSBSim itself has (:mod:`pss.jsbsim_bridge.run`).
- :func:`departure_onset_deg`: the rule-free departure test: the smallest aileron at which the late roll
  rate (mean over the last ``late_s`` of the run) exceeds a threshold (the full model's critical roll
  rate + 1 rad/s), found by the one onset search (:func:`pss.core.simulate.onset.onset_scan`). It needs no PSS
  destinations, so it judges a run the jump rule cannot.
- :class:`NativeRuns`: the original model's step runs, each made once and judged by the rule-free test
  and by the one jump rule (:func:`pss.core.simulate.jump.verdict`) with the full model's states as references
  (:func:`full_model_references`).
- :class:`IngredientModel`: the extracted file with chosen parts of the full model added; and
  :func:`error_budget`, which puts it all in one table (``pss error-budget``, and a campaign's
  ``error_budget: true``).

Units: rad, rad/s, s inside; the onset functions take and return degrees (named ``_deg``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..core.appendix_b import predictor as appendix_b

from ..core.simulate import jump
from ..core.model.appendix_a import rates5
from ..core.model.inputs import Schedule
from ..core.simulate.integrate import Trajectory
from ..core.simulate.onset import DEPARTING, OnsetResult, onset_scan, run_scan
from .full_model import FORWARD_STEPS, FullModel
from .full_model_predictor import FullModelPredictor
from .native import NativeModel
from .run import jsbsim_trajectory


@dataclass(frozen=True)
class FullModelRun:
    """A time history of the full model: ``t`` (n,) s and ``x`` (n, 7) = (p, q, r, dalpha, beta, phi, theta)."""

    t: np.ndarray
    x: np.ndarray
    gravity: bool

    def late_p(self, late_s: float = 2.0) -> float:
        """Mean roll rate over the last ``late_s`` seconds, rad/s."""
        return float(np.mean(self.x[self.t >= self.t[-1] - late_s + 1e-9, 0]))


def _rhs(model: FullModel, y, u, alphadot, gravity: bool):
    """d/dt of (p, q, r, dalpha, beta, phi, theta): the full model's rates, with the weight terms if ``gravity``."""
    f = model.rates(y[:5], u, alphadot)
    phi, theta = y[5], y[6]
    p, q, r = y[0], y[1], y[2]
    out = np.empty(7)
    out[:5] = f
    if gravity:
        tr = model.trim
        a, b = tr.alpha0 + y[3], y[4]
        g = tr.g_fps2
        gx, gy, gz = -g * math.sin(theta), g * math.sin(phi) * math.cos(theta), g * math.cos(phi) * math.cos(theta)
        ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
        # the weight's share of the wind-axis kinematics replaces the held trim value
        out[3] += (gz * ca - gx * sa) / (tr.V_fps * cb) - model.weight_alpha
        out[4] += (-gx * ca * sb + gy * cb - gz * sa * sb) / tr.V_fps
    out[5] = p + math.tan(theta) * (q * math.sin(phi) + r * math.cos(phi))  # (A6)
    out[6] = q * math.cos(phi) - r * math.sin(phi)  # (A7)
    return out


def simulate_full_model(model: FullModel, da: float, de: float, dr: float = 0.0, t_end: float = 10.0,
                        dt: float = 0.01, gravity: bool = False) -> FullModelRun:
    """The full model from its trim under a step of (da, de, dr) (rad) at t = 0: classical RK4, step ``dt`` s.

    Why RK4 at 10 ms: the fastest modes of these fighters are a few rad/s (|lambda dt| ~ 0.05, far inside
    its stability region); a run stops early (the rest NaN) if a state leaves the bounds of the tables.
    """
    n = int(round(t_end / dt))
    y = np.zeros(7)
    y[6] = model.trim.theta0 if gravity else 0.0
    u = (float(da), float(de), float(dr))
    out = np.full((n + 1, 7), np.nan)
    out[0] = y
    ad = 0.0
    with model.session():
        for i in range(n):
            k1 = _rhs(model, y, u, ad, gravity)
            k2 = _rhs(model, y + 0.5 * dt * k1, u, ad, gravity)
            k3 = _rhs(model, y + 0.5 * dt * k2, u, ad, gravity)
            k4 = _rhs(model, y + dt * k3, u, ad, gravity)
            y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            ad = k4[3]
            if not (np.all(np.isfinite(y)) and abs(y[0]) < 50 and abs(y[4]) < 1.2 and -1.2 < y[3] < 1.6):
                break
            out[i + 1] = y
    return FullModelRun(np.arange(n + 1) * dt, out, gravity)


# --- the extracted file with one ingredient of the full model added -------------------------------------
#: The ingredients that separate the extracted (Appendix-B) file from the full model; their sum is exact:
#: rates_full = rates_file + sum of the four (see :class:`IngredientModel`). Mach dependence and the
#: propulsion are not among them: the speed is held, so the Mach number is that of the trim in both, and
#: the propulsive force and moment enter every force and moment of both (thrust at its trim setting).
INGREDIENTS = ("kinematics", "alpha_tables", "beta", "rates_controls")


class IngredientModel:
    """The extracted airplane file's pseudosteady equations plus chosen parts of the full model's.

    With A(alpha, beta, w, d) the full model's aerodynamic and propulsive share of the five rates (its rates
    minus the inertia coupling and the exact kinematics), the full model's rates are exactly

        rates_file + d_kinematics + d_alpha_tables + d_beta + d_rates_controls,

    - ``kinematics``: exact wind-axis kinematics, q - (p cos a + r sin a) tan b and p sin a - r cos a,
      minus the file's (A4), (A5) forms q - p beta and -r cos a0 + p (sin a0 + dalpha);
    - ``alpha_tables``: A(alpha, 0, 0, 0) minus the file's tables in alpha (2 deg grid, interpolated);
    - ``beta``: A(alpha, beta, 0, 0) - A(alpha, 0, 0, 0) minus the file's linear beta terms (L_beta, N_beta,
      y_beta at that alpha): the nonlinearity in beta, and the pitch moment and lift of sideslip;
    - ``rates_controls``: A(alpha, beta, w, d) - A(alpha, beta, 0, 0) minus the file's linear rate and
      control terms: their nonlinearity and cross terms (the f16's flaperon: aileron to lift and pitch).

    Each part enters the numerators of the file's equations, whose alpha-dot coupling (M_alphadot,
    z_alphadot) is kept, so the equilibria of all four together are exactly the full model's.
    The interface is the one :class:`~pss.jsbsim_bridge.full_model_branches.Continuation` uses.
    """

    def __init__(self, model: FullModel, ap, ingredients=()):
        bad = set(ingredients) - set(INGREDIENTS)
        if bad:
            raise ValueError(f"unknown ingredients {sorted(bad)} (known: {', '.join(INGREDIENTS)})")
        self.model, self.ap, self.ingredients = model, ap, tuple(ingredients)
        self.trim = model.trim
        self.weight_alpha = model.weight_alpha
        self.reads_alphadot = False  # the file's alpha-dot coupling is solved inside rates5
        self.session = model.session
        self.residual_scale = model.residual_scale
        self.stability_matrix = FullModel.stability_matrix

    @property
    def n_evaluations(self) -> int:
        return self.model.n_evaluations

    def _A(self, x, u):
        """The full model's aerodynamic + propulsive share of the rates (5,) at x, u (alpha-dot 0)."""
        p, q, r, dal, b = x
        tr = self.trim
        Ix, Iy, Iz = tr.I
        a = tr.alpha0 + dal
        f = self.model.rates(x, u)
        kin = np.array([(Iy - Iz) * q * r / Ix, (Iz - Ix) * p * r / Iy, (Ix - Iy) * p * q / Iz,
                        q - (p * math.cos(a) + r * math.sin(a)) * math.tan(b), p * math.sin(a) - r * math.cos(a)])
        return f - kin

    def _file(self, x, u):
        """(rates5 numerators (5,), their linear parts): the file's equations with alpha-dot coupling undone."""
        ap = self.ap
        d = ap.derivatives_at(x[3])
        one_m = 1.0 - d.z_alphadot

        def num(x_, u_):
            v = np.array(rates5(ap, *x_, *u_), float)
            ad = v[3]
            v[1] -= d.M_alphadot * ad  # undo the coupling: numerators of (A2), (A4)
            v[3] = ad * one_m
            return v
        return num, d, one_m

    def rates(self, x, u, alphadot: float = 0.0) -> np.ndarray:
        x = np.asarray(x, float)
        u = tuple(float(v) for v in u)
        num, d, one_m = self._file(x, u)
        p, q, r, dal, b = x
        ap = self.ap
        base = num(x, u)
        delta = np.zeros(5)
        ing = self.ingredients
        if "kinematics" in ing:
            a = self.trim.alpha0 + dal
            exact = np.array([0, 0, 0, q - (p * math.cos(a) + r * math.sin(a)) * math.tan(b),
                              p * math.sin(a) - r * math.cos(a)])
            file_k = np.array([0, 0, 0, q - p * b, -r * math.cos(ap.alpha0) + p * (math.sin(ap.alpha0) + dal)])
            delta += exact - file_k
        zero_u = (0.0, 0.0, 0.0)
        x_a = np.array([0.0, 0.0, 0.0, dal, 0.0])
        x_ab = np.array([0.0, 0.0, 0.0, dal, b])
        need = [k for k in ("alpha_tables", "beta", "rates_controls") if k in ing]
        if need:
            A_a = self._A(x_a, zero_u) if ("alpha_tables" in ing or "beta" in ing) else None
            A_ab = self._A(x_ab, zero_u) if ("beta" in ing or "rates_controls" in ing) else None
            F_a, F_ab = num(x_a, zero_u), num(x_ab, zero_u)  # the file's alpha part, and with its beta terms
            if "alpha_tables" in ing:
                delta += A_a - F_a
            if "beta" in ing:
                delta += (A_ab - A_a) - (F_ab - F_a)
            if "rates_controls" in ing:
                A_all = self._A(x, u)
                file_kin = np.array([-ap.Jx * q * r, ap.Jy * p * r, -ap.Jz * p * q, q - p * b,
                                     -r * math.cos(ap.alpha0) + p * (math.sin(ap.alpha0) + dal)])
                delta += (A_all - A_ab) - (base - file_kin - F_ab)
        out = base + delta
        # redo the file's alpha-dot coupling on the completed numerators
        ad = out[3] / one_m
        out[3] = ad
        out[1] += d.M_alphadot * ad
        return out

    def forward_jacobian(self, x, u, f0=None):
        """Forward differences (the steps of :meth:`FullModel.forward_jacobian`)."""
        x = np.asarray(x, float)
        u = np.asarray(u, float)
        f0 = self.rates(x, u) if f0 is None else f0
        tr = self.trim
        hp = FORWARD_STEPS["rate_hat"] * 2 * tr.V_fps / tr.span_ft
        hq = FORWARD_STEPS["rate_hat"] * 2 * tr.V_fps / tr.chord_ft
        h = (hp, hq, hp, FORWARD_STEPS["angle"], FORWARD_STEPS["angle"])
        A = np.empty((5, 5))
        for k in range(5):
            e = np.zeros(5)
            e[k] = h[k]
            A[:, k] = (self.rates(x + e, u) - f0) / h[k]
        e = np.array([FORWARD_STEPS["angle"], 0.0, 0.0])
        return A, np.zeros(5), (self.rates(x, u + e) - f0) / FORWARD_STEPS["angle"]


# --- onsets ---------------------------------------------------------------------------------------------
def first_onset_deg(departs: Callable[[float], object], lo_deg: float, hi_deg: float, step_deg: float = 0.5,
                    tol_deg: float = 0.05) -> tuple[float, OnsetResult]:
    """The first onset (deg) of a test over [lo_deg, hi_deg], by the one onset search.

    Parameters
    ----------
    departs : ``f(da_deg)`` -> True (departs / jumps), False, :data:`pss.core.simulate.onset.DEPARTING` or None
        (no verdict), as :func:`pss.core.simulate.onset.onset_scan` takes them.
    lo_deg, hi_deg : the scanned aileron magnitudes, deg (``0 <= lo_deg < hi_deg``).
    step_deg : the scan's grid step, deg; a departing stretch narrower than it may be missed.
    tol_deg : every change of the test's answer is bracketed to this, deg.

    Returns
    -------
    (onset_deg, OnsetResult)
        The smallest departing aileron of the first departing stretch (NaN if none in the range), and the
        search's result (radians) with every evaluation.
    """
    gen = onset_scan(math.radians(lo_deg), math.radians(hi_deg), math.radians(step_deg), math.radians(tol_deg))
    res = run_scan(gen, lambda pts: [departs(math.degrees(a)) for a in pts])
    return math.degrees(res.first_onset), res


def departure_onset_deg(late_p: Callable[[float], float], p_threshold: float, lo_deg: float, hi_deg: float,
                        step_deg: float = 0.5, tol_deg: float = 0.05) -> float:
    """The rule-free departure test's onset, deg: the smallest aileron in [lo_deg, hi_deg] whose run's late
    roll rate ``late_p(da_deg)`` (rad/s) exceeds ``p_threshold`` (a NaN late p, a run that left the tables,
    counts as departed), by :func:`first_onset_deg`. NaN if none departs.
    """
    return first_onset_deg(lambda d: not late_p(d) <= p_threshold, lo_deg, hi_deg, step_deg, tol_deg)[0]


def full_model_references(ap, pr: FullModelPredictor) -> jump.References:
    """The jump rule's references from the full model: its basic state, and its stable states as the
    destinations. Branch names are those of the file's diagrams, on which the full model's states do not
    lie, so these references name none.

    Parameters
    ----------
    ap : the imported airplane file (its trim incidence places the states).
    pr : the full model's predictor (:class:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor`).

    Returns
    -------
    pss.core.simulate.jump.References
    """
    return jump.References(ap, basic_fn=lambda ap_, da, de, dr, degree: pr.basic_state(da, de, dr),
                           solve_fn=lambda ap_, da, de, dr, degree: pr.solve(da, de, dr), name_branches=False,
                           fold_key=("full model", pr))


class NativeRuns:
    """The original JSBSim model (:class:`~pss.jsbsim_bridge.native.NativeModel`, open loop, speed held)
    under aileron steps at one elevator; each run is made once and judged by both tests.

    Parameters
    ----------
    ap : the imported airplane file.
    de_deg : elevator, deg from trim.
    t_end : s, the run's length and the manoeuvre window's end.
    references : the jump rule's references (:func:`full_model_references`), or None (only the
        rule-free test is asked).
    dt_out : s, the output step of the runs.
    """

    def __init__(self, ap, de_deg: float, t_end: float = 10.0, references: jump.References | None = None,
                 dt_out: float = 0.01):
        self.ap, self.de_deg, self.t_end, self.refs, self.dt_out = ap, float(de_deg), float(t_end), references, dt_out
        self.native = NativeModel.from_airplane(ap)
        self._runs: dict = {}

    def run(self, da_deg: float, t_end: float | None = None) -> Trajectory:
        """The run at aileron ``da_deg`` (deg) for ``t_end`` s (default: the window), made once."""
        t_end = self.t_end if t_end is None else float(t_end)
        key = (round(float(da_deg), 9), round(t_end, 9))
        if key not in self._runs:
            sched = Schedule.from_deg(da_deg, self.de_deg, 0.0, None)
            data, t_div = self.native.run(sched, t_end, dt_out=self.dt_out)
            self._runs[key] = jsbsim_trajectory(data, self.ap, "jsbsim_native", sched, t_div)[0]
        return self._runs[key]

    def late_p(self, da_deg: float, late_s: float = 2.0) -> float:
        """Mean roll rate over the last ``late_s`` s of the run, rad/s (NaN if it diverged before)."""
        tr = self.run(da_deg)
        t, p = np.asarray(tr.t), np.asarray(tr.x[0])
        if not tr.success or t[-1] < self.t_end - 0.5 * self.dt_out:
            return math.nan
        return float(np.mean(p[t >= t[-1] - late_s + 1e-9]))

    def jumps(self, da_deg: float):
        """The jump rule's answer at ``da_deg``: True (a jump in the window), False, DEPARTING (unresolved,
        even extended; :func:`pss.core.simulate.jump.extend_until_resolved`) or None (no verdict)."""
        if self.refs is None:
            raise ValueError("NativeRuns: the jump rule needs references")
        sched = Schedule.from_deg(da_deg, self.de_deg, 0.0, None)
        _, v = jump.extend_until_resolved(lambda t: self.run(da_deg, t),
                                          lambda tr, w: jump.verdict(tr, sched, w, self.refs) if len(tr.t) > 1 else None,
                                          self.t_end, jump.Window(self.t_end))
        if v is None:
            return None
        return DEPARTING if v.outcome is jump.Outcome.UNRESOLVED else bool(v.jumped)


# --- what cannot be separated -------------------------------------------------------------------------
_PROP_PROPS = ("forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs",
               "moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft")


def propulsion_change(model: FullModel, states, controls) -> tuple[float, float]:
    """Largest change of JSBSim's propulsive force and moment from their trim values: what the thrust and
    engine moments would add beyond the constant the extracted file holds in its trim.

    Parameters
    ----------
    model : the full model.
    states : (p, q, r, dalpha, beta) states (rad/s, rad), each (5,).
    controls : (da, de, dr) (rad from trim) at each state.

    Returns
    -------
    (force_lb, moment_lbft)
        The largest absolute change of any force component (lb) and of any moment component (lb ft).
    """
    def prop(x, u):
        model.rates(np.asarray(x, float), u)
        fdm = model._fdm  # the evaluation's own JSBSim instance: its propulsion, read apart from the sum
        return np.array([fdm[n] for n in _PROP_PROPS])
    with model.session():
        p0 = prop(np.zeros(5), (0.0, 0.0, 0.0))
        d = np.max(np.abs([prop(x, u) - p0 for x, u in zip(states, controls)]), axis=0)
    return float(np.max(d[:3])), float(np.max(d[3:]))


# --- the budget -----------------------------------------------------------------------------------------
#: the rows of :class:`ErrorBudget`, in order; the ingredient rows are named by :data:`INGREDIENT_ROWS`
ROW_FILE = "extracted file"
ROW_FILE_CORE = "extracted file (pss.core.appendix_b.predictor)"
ROW_MACH = "file + Mach"
ROW_THRUST = "file + thrust and engine moments"
ROW_INTERACTION = "interaction of the ingredients"
ROW_FULL = "full model"
ROW_STEP = "full model step, gravity-free"
ROW_WEIGHT = "full model step, with weight terms"
ROW_NATIVE_FREE = "native, rule-free departure"
ROW_NATIVE_JUMP = "native, jump rule"
ROW_ERROR = "native (jump rule) - full model"
ROW_ERROR_FREE = "native (rule-free) - full model"
INGREDIENT_ROWS = {"kinematics": "file + exact kinematics", "alpha_tables": "file + alpha tables",
                   "beta": "file + beta nonlinearity", "rates_controls": "file + nonlinear rate and control terms"}
_INGREDIENT_WHAT = {
    "kinematics": "the exact wind-axis kinematics instead of the file's (A4), (A5)",
    "alpha_tables": "the full model's forces and moments in alpha (beta, rates, controls 0) instead of the "
                    "file's tables",
    "beta": "the full model's change with beta (its nonlinearity, and the lift and pitch of sideslip) instead "
            "of the file's linear beta terms",
    "rates_controls": "the full model's change with rates and controls instead of the file's linear terms",
}


@dataclass(frozen=True)
class ErrorBudget:
    """Predictions, onsets and the steps between them for one aircraft, condition and elevator (deg).

    ``rows`` is a tuple of (row, da_deg, change_deg, what), in the order of :func:`error_budget`'s
    docstring: ``da_deg`` the prediction or onset of that row (NaN where it cannot be separated, the
    reason in ``what``), ``change_deg`` what that step moves the prediction by (an ingredient's row: from
    the extracted file's; the interaction row: the full model minus the file minus the sum of the
    ingredients alone; then each row from the row above it; the last rows: the error of each native test
    against the full model's prediction). ``p_threshold`` is the rule-free test's roll rate (rad/s).
    """

    de_deg: float
    rows: tuple
    p_threshold: float

    def value(self, name: str) -> float:
        """``da_deg`` of the row ``name``."""
        return next(v for n, v, _, _ in self.rows if n == name)

    def change(self, name: str) -> float:
        """``change_deg`` of the row ``name``."""
        return next(c for n, _, c, _ in self.rows if n == name)

    def to_frame(self):
        """The rows as a table: de_deg, row, da_deg, change_deg, what."""
        import pandas as pd

        df = pd.DataFrame(list(self.rows), columns=["row", "da_deg", "change_deg", "what"])
        df.insert(0, "de_deg", self.de_deg)
        return df


def _critical(model, de, rng):
    pr = FullModelPredictor(model, extracted=None, multistart=False)
    return pr.critical_controls(de, 0.0, rng)[0]


def _what(c) -> str:
    """The kind of a critical aileron, with the basic fold beside it when stability is lost before it."""
    if c.critical_kind in ("fold", "corner") or not math.isfinite(c.da_fold):
        return c.critical_kind or "none in range"
    return f"{c.critical_kind} (basic fold {math.degrees(c.da_fold):.3f})"


def error_budget(model: FullModel, ap, de_deg: float, da_max_deg: float, *, native_jump_deg: float | None = None,
                 native: bool = True, predictor: FullModelPredictor | None = None, window_deg: float = 6.0,
                 late_s: float = 2.0, t_end: float = 10.0, step_deg: float = 0.5, jump_step_deg: float = 2.0,
                 tol_deg: float = 0.05, progress: Callable[[str], None] | None = None) -> ErrorBudget:
    """The error budget of an imported aircraft at one elevator: the prediction of its extracted file, of
    the file with each missing ingredient added alone, of the full model, then the step's transient and
    the weight terms, against the original model's onset by the jump rule and by the rule-free test.

    Rows (see :class:`ErrorBudget`): the extracted file's critical aileron (this continuation, and
    :mod:`pss.core.appendix_b.predictor` as a cross-check); the file with each of :data:`INGREDIENTS` alone; Mach and
    thrust, which are no ingredients of their own here (the row says why, with the measured propulsive
    change); the interaction of the ingredients; the full model's critical aileron (its basic fold, or
    where the basic branch loses stability); the rule-free departure onset of gravity-free step runs of
    the full model (the step's transient), and of the same with the weight terms; the original model's
    rule-free onset (its change from the row above is the unexplained remainder) and its jump-rule onset;
    and the error of each native test against the full model's prediction.

    Parameters
    ----------
    model : the full model (:class:`~pss.jsbsim_bridge.full_model.FullModel`) of ``ap``.
    ap : the imported (extracted) airplane file of the same aircraft and condition.
    de_deg : elevator, deg from trim.
    da_max_deg : the predictions trace the basic branch over aileron 0 .. this, deg.
    native_jump_deg : the original model's jump-rule onset when known (a campaign's onset search); None:
        searched here with the full model's references (``predictor``'s).
    native : run the original model (False: the native rows are NaN).
    predictor : the full model's predictor for the jump rule's references (default: built from ``model``
        with the file's seeds and the multi-start).
    window_deg : the rule-free searches scan from this far below the full model's critical aileron (the
        jump rule's to ``da_max_deg``); the step runs' up to this far above it.
    late_s : s, the rule-free test's late window (mean roll rate over the last ``late_s`` of each run).
    t_end : s, each run's length (the jump rule's window).
    step_deg, jump_step_deg, tol_deg : the rule-free and the jump-rule searches' scan steps, and the
        tolerance of both, deg.
    progress : called with a line of text at each stage (None: silent).

    Returns
    -------
    ErrorBudget
    """
    say = progress or (lambda _msg: None)
    de = math.radians(de_deg)
    rng = (0.0, math.radians(da_max_deg))
    rows = []
    nan = math.nan
    with model.session():
        say(f"de = {de_deg:g}: extracted file")
        c_file = _critical(IngredientModel(model, ap, ()), de, rng)
        f_file = math.degrees(c_file.da_critical)
        rows.append((ROW_FILE, f_file, nan, _what(c_file)))
        cc = next(r for r in appendix_b.critical_controls(ap, de, 0.0, rng, 9) if r["side"] == 1)
        rows.append((ROW_FILE_CORE, math.degrees(cc["basic_fold_da"]), nan, "basic fold (cross-check of the row above)"))
        alone = 0.0
        for ing in INGREDIENTS:
            say(f"de = {de_deg:g}: file + {ing}")
            c = _critical(IngredientModel(model, ap, (ing,)), de, rng)
            v = math.degrees(c.da_critical)
            alone += v - f_file
            what = f"{_what(c)}: {_INGREDIENT_WHAT[ing]}"
            if ing == "rates_controls" and getattr(model.adapter, "patches", None):
                what += ("; the adapter's patches act in the full model and the native run alike, so they are not "
                         f"among these terms ({', '.join(sorted(model.adapter.patches))})")
            rows.append((INGREDIENT_ROWS[ing], v, v - f_file, what))
        rows.append((ROW_MACH, nan, nan,
                     f"not separable here: the PSS and every run of this table hold the speed, so all are at the "
                     f"trim Mach {model.mach:g}; the file's Mach terms would act only through a change of speed"))
        say(f"de = {de_deg:g}: full model")
        c_full = _critical(model, de, rng)
        f_full = math.degrees(c_full.da_critical)
        xc = c_full.x_critical if len(c_full.x_critical) else np.zeros(5)
        u_c = (c_full.da_critical if math.isfinite(c_full.da_critical) else rng[1], de, 0.0)
        dF, dM = propulsion_change(model, [0.5 * xc, xc, np.zeros(5)], [u_c, u_c, (0.0, de, 0.0)])
        rows.append((ROW_THRUST, nan, nan,
                     f"not separable here: JSBSim's propulsive force and moment change by at most {dF:.3g} lb and "
                     f"{dM:.3g} lb ft from trim to the full model's critical state (thrust at its trim setting, "
                     "speed held), so the file holds them in its trim; their projection on the wind axes is in "
                     "the alpha-table and beta rows"))
        rows.append((ROW_INTERACTION, nan, f_full - f_file - alone,
                     "full model minus file minus the sum of the ingredients alone"))
        rows.append((ROW_FULL, f_full, f_full - f_file, f"{_what(c_full)}: every ingredient together"))
        thr = c_full.p_critical + 1.0
        lo = max(0.0, f_full - window_deg) if math.isfinite(f_full) else 0.0
        hi = min(da_max_deg, f_full + window_deg) if math.isfinite(f_full) else da_max_deg
        prev = f_full
        for grav, name, meaning in ((False, ROW_STEP, "the step's transient"),
                                    (True, ROW_WEIGHT, "the weight terms")):
            say(f"de = {de_deg:g}: {name} runs, rule-free departure over {lo:.1f}..{hi:.1f} deg")
            on = departure_onset_deg(lambda d: simulate_full_model(model, math.radians(d), de, t_end=t_end,
                                                                    gravity=grav).late_p(late_s),
                                     thr, lo, hi, step_deg, tol_deg)
            rows.append((name, on, on - prev, f"{meaning}: late roll rate above {thr:.3f} rad/s, scanned "
                                              f"{lo:.2f}..{hi:.2f} deg"))
            prev = on
    n_free = n_jump = nan
    if native:
        refs = None
        if native_jump_deg is None:
            refs = full_model_references(ap, predictor or FullModelPredictor(model, extracted=ap))
        runs = NativeRuns(ap, de_deg, t_end, refs)
        say(f"de = {de_deg:g}: native runs, rule-free departure over {lo:.1f}..{da_max_deg:g} deg")
        n_free = first_onset_deg(lambda d: not runs.late_p(d, late_s) <= thr, lo, da_max_deg, step_deg, tol_deg)[0]
        if native_jump_deg is None:
            say(f"de = {de_deg:g}: native runs, jump rule over {lo:.1f}..{da_max_deg:g} deg")
            n_jump = first_onset_deg(runs.jumps, lo, da_max_deg, jump_step_deg, tol_deg)[0]
            how = f"the jump rule with the full model's references, scanned {lo:.2f}..{da_max_deg:g} deg"
        else:
            n_jump, how = float(native_jump_deg), "the campaign's onset search (the jump rule, full model's references)"
        rows.append((ROW_NATIVE_FREE, n_free, n_free - prev,
                     f"unexplained: what the full model's step runs with the weight terms leave; late roll rate "
                     f"above {thr:.3f} rad/s, scanned {lo:.2f}..{da_max_deg:g} deg"))
        rows.append((ROW_NATIVE_JUMP, n_jump, n_jump - n_free, f"jump rule minus the rule-free test: {how}"))
    else:
        rows.append((ROW_NATIVE_FREE, nan, nan, "not run"))
        rows.append((ROW_NATIVE_JUMP, nan, nan, "not run"))
    rows.append((ROW_ERROR, nan, n_jump - f_full, "the native onset by the jump rule minus the full model's prediction"))
    rows.append((ROW_ERROR_FREE, nan, n_free - f_full, "the native onset by the rule-free test minus the full model's "
                                                       "prediction"))
    return ErrorBudget(float(de_deg), tuple(rows), thr)


# --- the command's entry --------------------------------------------------------------------------------
def budget_text(df) -> str:
    """An error-budget table as console text: one block per elevator, aileron and change in deg to 0.001
    (blank where there is none).

    Parameters
    ----------
    df : :meth:`ErrorBudget.to_frame` of one or several elevators (stacked).

    Returns
    -------
    str
    """
    lines = []
    f = lambda v: "" if not (isinstance(v, float) and math.isfinite(v)) else f"{v:+.3f}"
    g = lambda v: "" if not (isinstance(v, float) and math.isfinite(v)) else f"{v:.3f}"
    for de, sub in df.groupby("de_deg", sort=False):
        lines += [f"de = {de:g} deg", f"  {'row':<40} {'da_deg':>8} {'change':>8}  what"]
        for _, r in sub.iterrows():
            lines.append(f"  {r['row']:<40} {g(r['da_deg']):>8} {f(r['change_deg']):>8}  {r['what']}")
        lines.append("")
    return "\n".join(lines).rstrip()


def run_error_budget(ap, de_deg, da_max_deg: float = 45.0, *, native: bool = True, t_end: float = 10.0,
                     progress: Callable[[str], None] | None = None, **kw):
    """The error budget (:func:`error_budget`) of an imported airplane file at each elevator, as one table.

    Parameters
    ----------
    ap : an airplane file imported from JSBSim (its provenance names the aircraft and condition).
    de_deg : elevator values, deg from trim.
    da_max_deg : the aileron range 0 .. this, deg.
    native : run the original model (its rule-free and jump-rule onsets).
    t_end : s, each run's length and the jump rule's window.
    progress : called with a line of text at each stage.
    **kw : further options of :func:`error_budget`.

    Returns
    -------
    pandas.DataFrame
        :meth:`ErrorBudget.to_frame` of each elevator, stacked.

    Raises
    ------
    NotSupported
        ``ap`` was not imported from JSBSim.
    """
    import pandas as pd

    from ..core.errors import NotSupported

    if "jsbsim-source: " not in (getattr(ap, "provenance", "") or ""):
        raise NotSupported(f"{getattr(ap, 'name', ap)}: the error budget needs an airplane imported from JSBSim "
                           "(pss import-jsbsim); this file has no 'jsbsim-source:' line in its provenance")
    model = FullModel.from_airplane(ap)
    pr = FullModelPredictor(model, extracted=ap) if native else None
    try:
        frames = [error_budget(model, ap, float(de), float(da_max_deg), native=native, predictor=pr, t_end=t_end,
                               progress=progress, **kw).to_frame() for de in np.atleast_1d(de_deg)]
    finally:
        model.close()
    return pd.concat(frames, ignore_index=True)

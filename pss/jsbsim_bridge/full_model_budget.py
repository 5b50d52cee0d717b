"""What separates a PSS prediction from the original JSBSim model's onset: step simulations of the full
model, the rule-free departure test, and the error budget built from them.

- :func:`simulate_full_model`: the full model's equations (:class:`~pss.jsbsim_bridge.full_model.FullModel`,
  JSBSim as the evaluator) integrated in time under a step of the controls at t = 0, speed held; either
  gravity-free (the weight held at its trim value, as in the PSS equations, whose equilibria are then
  exactly the PSS states) or with the weight terms of the wind-axis equations and the Euler angles
  (A6), (A7) of the principal frame. The alpha-dot the aerodynamics see is the previous step's, the
  one-step lag JSBSim itself has (:mod:`pss.jsbsim_bridge.run`).
- :func:`departure_onset_deg`: the rule-free departure test: the smallest aileron at which the late roll
  rate (mean over the last ``late_s`` of the run) exceeds a threshold (the fold's roll rate + 1 rad/s),
  on a scan refined by bisection. It needs no PSS destinations, so it judges a run the jump rule cannot
  (the f15, whose upper branch the extracted file calls unstable).

Units: rad, rad/s, s inside; the onset functions take and return degrees (named ``_deg``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..core import appendix_b
from ..core.appendix_a import rates5
from ..core.inputs import Schedule
from .full_model import FORWARD_STEPS, FullModel
from .full_model_predictor import FullModelPredictor
from .native import NativeModel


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


def departure_onset_deg(late_p: Callable[[float], float], p_threshold: float, lo_deg: float, hi_deg: float,
                        step_deg: float = 0.5, tol_deg: float = 0.05) -> float:
    """Smallest aileron (deg) in [lo_deg, hi_deg] whose run's late roll rate exceeds ``p_threshold`` (rad/s).

    ``late_p(da_deg)`` runs one case. A scan every ``step_deg`` from ``lo_deg`` finds the first departing
    aileron; the bracket below it is bisected to ``tol_deg``; the upper end is returned (NaN if none
    departs). A late p that is NaN (a run that left the tables) counts as departed.
    """
    prev = lo_deg
    for da in np.arange(lo_deg, hi_deg + 1e-9, step_deg):
        v = late_p(float(da))
        if not v <= p_threshold:
            a, b = prev, float(da)
            while b - a > tol_deg:
                m = 0.5 * (a + b)
                if not late_p(m) <= p_threshold:
                    b = m
                else:
                    a = m
            return b
        prev = float(da)
    return math.nan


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


# --- the budget -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ErrorBudget:
    """Predictions and onsets for one aircraft, condition and elevator (deg), and the steps between them.

    ``rows`` is a tuple of (name, da_deg, what) for: the extracted file's critical aileron (traced by the
    same continuation, and by :mod:`pss.core.appendix_b` as a cross-check), the file with each ingredient
    of :data:`INGREDIENTS` added alone, the full model (all four; its critical aileron: fold or loss of
    stability), the gravity-free step simulation of the full model (rule-free departure test), the same
    with the weight terms, and the original model's onset by the rule-free test and by the jump rule
    (if given). ``p_threshold`` is the departure test's roll rate (the full model's at its critical
    aileron + 1 rad/s).
    """

    de_deg: float
    rows: tuple
    p_threshold: float

    def value(self, name: str) -> float:
        return next(v for n, v, _ in self.rows if n == name)

    def to_frame(self):
        import pandas as pd

        df = pd.DataFrame(list(self.rows), columns=["step", "da_deg", "what"])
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


def error_budget(model: FullModel, ap, de_deg: float, da_max_deg: float, native_jump_deg: float | None = None,
                 sim_window_deg: float = 6.0, late_s: float = 2.0, t_end: float = 10.0) -> ErrorBudget:
    """The error budget of ``model`` (the full model) and ``ap`` (its extracted file) at one elevator: where
    each ingredient, the step's transient and the weight terms move the prediction toward the onset.

    Predictions trace the basic branch only (seeded from the trim), over da 0 .. ``da_max_deg``. Onsets:
    the rule-free departure test (:func:`departure_onset_deg`, late roll rate above the full model's
    critical roll rate + 1 rad/s) on step runs of ``t_end`` s, scanned from ``sim_window_deg`` below the
    full model's critical aileron.
    """
    de = math.radians(de_deg)
    rng = (0.0, math.radians(da_max_deg))
    rows = []
    with model.session():
        c_file = _critical(IngredientModel(model, ap, ()), de, rng)
        rows.append(("extracted file", math.degrees(c_file.da_critical), _what(c_file)))
        cc = next(r for r in appendix_b.critical_controls(ap, de, 0.0, rng, 9) if r["side"] == 1)
        rows.append(("extracted file (pss.core.appendix_b)", math.degrees(cc["basic_fold_da"]), "basic fold"))
        for ing in INGREDIENTS:
            c = _critical(IngredientModel(model, ap, (ing,)), de, rng)
            rows.append((f"file + {ing}", math.degrees(c.da_critical), _what(c)))
        c_full = _critical(model, de, rng)
        rows.append(("full model", math.degrees(c_full.da_critical), _what(c_full)))
        thr = c_full.p_critical + 1.0
        lo = max(0.0, math.degrees(c_full.da_critical) - sim_window_deg)
        hi = min(da_max_deg, math.degrees(c_full.da_critical) + sim_window_deg)
        for grav, name in ((False, "step, gravity-free"), (True, "step, with weight terms")):
            on = departure_onset_deg(lambda d: simulate_full_model(model, math.radians(d), de, t_end=t_end,
                                                                    gravity=grav).late_p(late_s), thr, lo, hi)
            rows.append((f"full model {name}", on, "rule-free departure"))
    native = NativeModel.from_airplane(ap)

    def late_native(d):
        df = native.simulate(Schedule.from_deg(d, de_deg, 0.0, None), t_end)
        return float(df[df["t"] >= t_end - late_s + 1e-9]["p"].mean())
    rows.append(("native, rule-free departure", departure_onset_deg(late_native, thr, lo, hi), "rule-free departure"))
    if native_jump_deg is not None:
        rows.append(("native, jump rule", float(native_jump_deg), "given"))
    return ErrorBudget(float(de_deg), tuple(rows), thr)

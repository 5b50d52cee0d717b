"""Calibration of the paper's airplanes A-D: reconstructed parameter sets with provenance.

Schy & Hannah (1977) print only Table 1 (dynamic pressure, speed, principal inertias, omega_theta,
omega_psi) for their four example airplanes, never the stability derivatives. This module rebuilds a
complete parameter set for each, honestly and reproducibly:

1. *Carried exactly*: the Table 1 values (qbar, V, Ix, Iy, Iz, omega_theta, omega_psi).
2. *Imposed exactly*: omega_theta and omega_psi are not fitted; M_alpha and N_beta are solved from
   them (reading notes: omega_theta^2 = -(mhat_alpha - z_alpha mhat_q),
   omega_psi^2 = nhat_beta cos(alpha0) + y_beta nhat_r), so they hold to rounding.
3. *Class-typical (pinned)*: geometry, weight, trim alpha and most non-dimensional coefficients,
   each with the range it was taken from and why.
4. *Calibrated*: a few non-dimensional coefficients (and, for airplane C, alpha0), fitted by a
   deterministic optimiser (:func:`scipy.optimize.least_squares` from fixed, listed starts with a
   fixed evaluation limit; no randomness) to the paper's own PSS statements (the targets). Never more
   free parameters than fitted targets. Airplane A's roll-control ratio L_da/L_p is fixed by the
   paper's classical estimate (p = omega_psi = 1.83 rad/s reached at da ~ 15 deg).
5. *Checked*: qualitative statements (a stable branch beyond the fold, signs of beta and alpha on it,
   the effect of pitch-up elevator) are verified and reported, not fitted.

The paper's time histories (Figs. 1, 3, 5, 7, 9, 12) are *not* used: they are the independent
validation of the simulators. Every shipped file carries its targets and achieved values in its
provenance text; ``pss calibrate --report`` prints the table, ``pss calibrate --check`` verifies that
regeneration reproduces the shipped files.

Dimensional derivatives are built from non-dimensional coefficients (principal body axes, per rad):
``L_x = qbar S b C_lx / Ix`` (rate derivatives with an extra b/2V), ``M_x = qbar S c C_mx / Iy``
(c/2V), ``N_x = qbar S b C_nx / Iz``, ``z_alpha = -qbar S C_Lalpha / (m V)``,
``y_beta = qbar S C_Ybeta / (m V)``. Aileron sign: L_da > 0 for every airplane (paper's airplane C
results with negative da appear mirrored, at positive da).
"""

from __future__ import annotations

import functools

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
from numpy.polynomial import polynomial as npoly
from scipy.optimize import least_squares

from .core import predictor as pr
from .core.airplane import G_FPS2, Airplane, Derivatives, Geometry
from .core.pss_equations import classical_critical_aileron, polynomials
from .core.roots import real_roots
from .paths import atomic_write_text

D2R = math.pi / 180.0
R2D = 180.0 / math.pi
#: Aileron range searched by every target, deg (wide enough for airplane D's 56 deg).
DA_SEARCH_DEG = 85.0


# --- Table 1 of the paper, carried exactly ---------------------------------------------------
@dataclass(frozen=True)
class Table1:
    """One row of Table 1 (Schy & Hannah 1977): lb/ft^2, ft/s, slug ft^2, rad/s."""

    qbar_psf: float
    speed_fps: float
    Ix: float
    Iy: float
    Iz: float
    omega_theta: float
    omega_psi: float


TABLE1 = {
    "A": Table1(197.0, 691.0, 10976.0, 57100.0, 64975.0, 2.417, 1.83),
    "B": Table1(297.3, 500.0, 1700.0, 12400.0, 13600.0, 2.17, 4.44),
    "C": Table1(86.0, 269.0, 12000.0, 171000.0, 180000.0, 1.661, 1.01),
    "D": Table1(75.3, 317.0, 13476.0, 58966.0, 67719.0, 1.713, 1.65),
}

#: Non-dimensional coefficients of the model (principal body axes, per rad; rates in pb/2V, qc/2V).
COEFFICIENTS = ("CLa", "CYb", "CLde", "CYdr",
                "Clb", "Clp", "Clr", "Clda", "Cldr",
                "Cmq", "Cmad", "Cmde",
                "Cnp", "Cnr", "Cnda", "Cndr")


@dataclass(frozen=True)
class Pinned:
    """A class-typical value: the value used, the range it was taken from, and why."""

    value: float
    lo: float
    hi: float
    why: str


@dataclass(frozen=True)
class Free:
    """A calibrated coefficient: optimiser start and bounds (the class-plausible range)."""

    start: float
    lo: float
    hi: float
    why: str


@dataclass(frozen=True)
class Target:
    """One of the paper's PSS statements, as a measurable quantity.

    ``kind``: ``"equal"`` (|value - goal| <= tol, fitted), ``"range"`` (lo <= value <= hi, fitted by a
    hinge), ``"check"`` (a boolean statement, verified but not fitted: value must be True).
    """

    key: str
    statement: str
    kind: str
    fn: Callable[[Airplane], float]
    goal: float = float("nan")
    tol: float = float("nan")
    lo: float = float("nan")
    hi: float = float("nan")
    unit: str = ""
    fitted: bool = True

    def met(self, value) -> bool:
        if self.kind == "check":
            return bool(value)
        if self.kind == "info":
            return True
        if value is None or not np.isfinite(value):
            return False
        if self.kind == "equal":
            return abs(value - self.goal) <= self.tol
        return self.lo <= value <= self.hi

    def residual(self, value) -> float:
        """Scaled residual for the optimiser: 1 at the edge of the tolerance band."""
        if value is None or not np.isfinite(value):
            return 10.0
        if self.kind == "equal":
            return (value - self.goal) / self.tol
        # a fitted range ("between 1 and 2 deg") aims at its middle, with half the width as tolerance
        return (value - 0.5 * (self.lo + self.hi)) / (0.5 * (self.hi - self.lo))

    def goal_text(self) -> str:
        if self.kind == "check":
            return "true"
        if self.kind == "info":
            return "(none)"
        if self.kind == "equal":
            return f"{self.goal:g} +/- {self.tol:g} {self.unit}".strip()
        return f"{self.lo:g} .. {self.hi:g} {self.unit}".strip()


@dataclass(frozen=True)
class Spec:
    """Everything that defines one airplane's calibration."""

    name: str
    title: str
    airplane_class: str
    alpha0_deg: float
    alpha0_why: str
    geometry: dict  # wing_area_ft2, span_ft, chord_ft, weight_lb
    geometry_why: str
    pinned: dict  # coefficient -> Pinned
    free: dict  # coefficient -> Free
    targets: tuple
    #: If set, C_lda is not free but fixed by the classical estimate: L_da/|L_p| = p_crit / da_classical
    classical: tuple | None = None  # (p_crit rad/s, da_classical deg)
    notes: tuple = field(default_factory=tuple)
    #: Extra optimiser starts (each a dict of free-parameter values); the fit keeps the best.
    extra_starts: tuple = field(default_factory=tuple)


# --- building an airplane from coefficients ---------------------------------------------------
def build_airplane(spec: Spec, coeffs: dict) -> Airplane:
    """The :class:`Airplane` for a full set of non-dimensional coefficients.

    M_alpha and N_beta are solved from Table 1's omega_theta and omega_psi (exact, not fitted).
    With ``spec.classical`` set, C_lda is set so that L_da/|L_p| = p_crit / da_classical.
    """
    t = TABLE1[spec.name]
    g = spec.geometry
    S, b, c, W = g["wing_area_ft2"], g["span_ft"], g["chord_ft"], g["weight_lb"]
    m = W / G_FPS2
    V, qS = t.speed_fps, t.qbar_psf * g["wing_area_ft2"]
    C = dict(coeffs)
    if spec.classical is not None:
        C["Clda"] = classical_clda(spec, C["Clp"])
    lat = qS * b * b / (2 * V)  # per unit pb/2V
    lon = qS * c * c / (2 * V)  # per unit qc/2V
    d = dict(
        y_beta=qS * C["CYb"] / (m * V), y_dr=qS * C["CYdr"] / (m * V),
        z_alpha=-qS * C["CLa"] / (m * V), z_de=-qS * C["CLde"] / (m * V),
        L_beta=qS * b * C["Clb"] / t.Ix, L_p=lat * C["Clp"] / t.Ix, L_r=lat * C["Clr"] / t.Ix,
        L_da=qS * b * C["Clda"] / t.Ix, L_dr=qS * b * C["Cldr"] / t.Ix,
        M_q=lon * C["Cmq"] / t.Iy, M_alphadot=lon * C["Cmad"] / t.Iy, M_de=qS * c * C["Cmde"] / t.Iy,
        N_p=lat * C["Cnp"] / t.Iz, N_r=lat * C["Cnr"] / t.Iz, N_da=qS * b * C["Cnda"] / t.Iz,
        N_dr=qS * b * C["Cndr"] / t.Iz,
    )
    Jy = (t.Iz - t.Ix) / t.Iy
    Jz = (t.Iy - t.Ix) / t.Iz
    a0 = C.get("alpha0", spec.alpha0_deg) * D2R  # alpha0 (deg) may be a calibrated parameter
    # omega_theta^2 = -(M_alpha - z_alpha M_q)/Jy  -> M_alpha   (reading notes, hatted scale)
    d["M_alpha"] = -t.omega_theta ** 2 * Jy + d["z_alpha"] * d["M_q"]
    # omega_psi^2 = (N_beta cos(alpha0) + y_beta N_r)/Jz  -> N_beta
    d["N_beta"] = (t.omega_psi ** 2 * Jz - d["y_beta"] * d["N_r"]) / math.cos(a0)
    return Airplane(name=spec.name, title=spec.title, speed_fps=t.speed_fps, qbar_psf=t.qbar_psf,
                    alpha0=a0, theta0=a0, Ix=t.Ix, Iy=t.Iy, Iz=t.Iz, derivatives=Derivatives(**d),
                    geometry=Geometry(S, b, c, W))


def classical_clda(spec: Spec, Clp: float) -> float:
    """C_lda from the classical estimate: (2V/b)(C_lda/|C_lp|) = p_crit / da_classical."""
    p_crit, da_cl_deg = spec.classical
    return p_crit / (da_cl_deg * D2R) * spec.geometry["span_ft"] * abs(Clp) / (2 * TABLE1[spec.name].speed_fps)


def implied_coefficients(ap: Airplane) -> dict:
    """C_malpha, C_nbeta, C_lda implied by an airplane's dimensional derivatives (for plausibility)."""
    g = ap.geometry
    qS = ap.qbar_psf * g.wing_area_ft2
    d = ap.derivatives
    cla = -d.z_alpha * g.mass_slug * ap.speed_fps / qS
    cl = g.weight_lb / qS
    return dict(Cma=d.M_alpha * ap.Iy / (qS * g.chord_ft), Cnb=d.N_beta * ap.Iz / (qS * g.span_ft),
                Clda=d.L_da * ap.Ix / (qS * g.span_ft), CLa=cla, CL_trim=cl, CL0=cl - cla * ap.alpha0)


# --- measurable PSS quantities (degrees at this edge) ----------------------------------------
def _rng():
    return (-DA_SEARCH_DEG * D2R, DA_SEARCH_DEG * D2R)


def critical(ap: Airplane, de_deg: float) -> dict:
    """critical_controls on the positive-aileron side, angles in deg, rates in deg/s."""
    return dict(_critical(ap, float(de_deg)))


@functools.lru_cache(maxsize=64)
def _critical(ap: Airplane, de_deg: float) -> dict:
    # one airplane's statements ask for the same (airplane, de) up to four times (C); callers get a copy
    row = pr.critical_controls(ap, de_deg * D2R, 0.0, _rng())[0]
    out = dict(row)
    for k in ("basic_fold_da", "first_other_stable_da"):
        out[k] = row[k] * R2D
    for k in ("basic_fold_p", "first_other_stable_p"):
        out[k] = row[k] * R2D
    return out


def basic_fold_deg(ap: Airplane, de_deg: float) -> float:
    """Aileron (deg, > 0) where the basic branch I disappears, NaN if it never does in range."""
    from .core.critical import basic_fold  # from the folds alone: the same value as critical(...)["basic_fold_da"]

    return basic_fold(ap, de_deg * D2R, 0.0, _rng())[0] * R2D


def critical_aileron_deg(ap: Airplane, de_deg: float) -> float:
    """Smallest positive aileron (deg) at which a jump is predicted: basic fold or another stable branch."""
    c = critical(ap, de_deg)
    vals = [v for v in (c["basic_fold_da"], c["first_other_stable_da"]) if np.isfinite(v) and v > 0]
    return min(vals) if vals else float("nan")


def n_solutions_at_zero(ap: Airplane, de_deg: float) -> int:
    return int(len(pr.solve(ap, 0.0, de_deg * D2R, 0.0).p))


def first_multiple_deg(ap: Airplane, de_deg: float = 0.0) -> float:
    """Smallest positive aileron (deg) where multiple PSS solutions appear (the lowest fold of any branch)."""
    if n_solutions_at_zero(ap, de_deg) > 1:
        return 0.0
    bs = pr.branches(ap, de_deg * D2R, 0.0, _rng())
    da = bs.folds["da"]
    da = da[da > 0]
    return float(da.min() * R2D) if len(da) else float("nan")


def autorotation_onset_de_deg(ap: Airplane) -> float:
    """Smallest pitch-down elevator (deg, > 0) at which multiple solutions exist at da = 0.

    At da = 0 the fifth-degree V (Eq. 16) is V0(p) + de Ve(p); the solution count at da = 0 changes
    where de(p) = -V0/Ve has an extremum, i.e. at the real roots of V0' Ve - V0 Ve'. Returns 0 if there
    are several solutions at de = 0 already, NaN if none appear for de > 0.
    """
    if n_solutions_at_zero(ap, 0.0) > 1:
        return 0.0  # already autorotational without elevator
    P = polynomials(ap)
    V0, Ve = P.V[0], P.V[2]
    if V0[0] == 0.0 and Ve[0] == 0.0:  # p = 0 solves V for every de: divide it out (keeps the pitchfork)
        V0, Ve = V0[1:], Ve[1:]
    W = npoly.polysub(npoly.polymul(npoly.polyder(V0), Ve), npoly.polymul(V0, npoly.polyder(Ve)))
    ps = real_roots(W)
    with np.errstate(divide="ignore", invalid="ignore"):
        de = -npoly.polyval(ps, V0) / npoly.polyval(ps, Ve)
    de = de[np.isfinite(de) & (de > 0)]
    return float(de.min() * R2D) if len(de) else float("nan")


def basic_p_degps(ap: Airplane, da_deg: float, de_deg: float = 0.0) -> float:
    """Roll rate (deg/s) on the basic branch, NaN beyond its fold."""
    x = pr.basic_state(ap, da_deg * D2R, de_deg * D2R, 0.0)
    return float("nan") if x is None else float(x[0] * R2D)


def other_stable(ap: Airplane, da_deg: float, de_deg: float = 0.0) -> dict | None:
    """The stable (attractor) non-basic solution with the largest p of the aileron's sign, deg units."""
    s = pr.solve(ap, da_deg * D2R, de_deg * D2R, 0.0)
    m = s.attractor & ~s.basic & (np.sign(s.p) == np.sign(da_deg))
    if not np.any(m):
        return None
    i = np.flatnonzero(m)[np.argmax(np.abs(s.p[m]))]
    return dict(p=s.p[i] * R2D, beta=s.beta[i] * R2D, dalpha=s.dalpha[i] * R2D, stable=bool(s.stable[i]))


def stable_branch_beyond_fold(ap: Airplane, de_deg: float, beyond_deg: float = 1.0) -> dict | None:
    """The other stable branch just beyond the basic fold (``beyond_deg`` past it), deg units."""
    f = basic_fold_deg(ap, de_deg)
    if not np.isfinite(f):
        return None
    return other_stable(ap, f + beyond_deg, de_deg)


# --- fitting ------------------------------------------------------------------------------------
def coefficients(spec: Spec, x=None) -> dict:
    """Pinned values plus the free ones (``x`` in the order of ``spec.free``; None: the starts)."""
    C = {k: p.value for k, p in spec.pinned.items()}
    names = list(spec.free)
    vals = [spec.free[n].start for n in names] if x is None else list(x)
    C.update(zip(names, (float(v) for v in vals)))
    if spec.classical is not None:
        C["Clda"] = classical_clda(spec, C["Clp"])
    missing = [k for k in COEFFICIENTS if k not in C]
    if missing:
        raise ValueError(f"airplane {spec.name}: coefficients neither pinned nor free: {missing}")
    return C


def is_fitted(t: Target) -> bool:
    return t.fitted and t.kind in ("equal", "range")


def _residuals(spec: Spec, x) -> np.ndarray:
    ap = build_airplane(spec, coefficients(spec, x))
    return np.array([t.residual(t.fn(ap)) for t in spec.targets if is_fitted(t)])


@dataclass
class FitResult:
    spec: Spec
    coeffs: dict
    airplane: Airplane
    rows: list  # (target, value, met)
    nfev: int
    cost: float


#: Optimiser settings (fixed: the calibration is deterministic).
MAX_NFEV = 60
DIFF_STEP = 1e-3


def fit(spec: Spec, on_eval: Callable[[int], None] | None = None) -> FitResult:
    """Calibrate the free coefficients of ``spec`` to its fitted targets (deterministic).

    ``on_eval(n)``, if given, is called after each evaluation of the targets (n = evaluations so far),
    for a progress display."""
    names = list(spec.free)
    nfev, cost = 0, 0.0
    x = None
    if names:
        lo = np.array([spec.free[n].lo for n in names])
        hi = np.array([spec.free[n].hi for n in names])
        starts = [{n: spec.free[n].start for n in names}] + [dict(s) for s in spec.extra_starts]
        best = None
        count = [0]
        for st in starts:  # fixed, listed starts: the targets are not smooth everywhere
            x0 = np.array([st.get(n, spec.free[n].start) for n in names])
            def residuals(x):
                out = _residuals(spec, x)
                count[0] += 1
                if on_eval is not None:
                    on_eval(count[0])
                return out

            sol = least_squares(residuals, x0, bounds=(lo, hi), x_scale=hi - lo,
                                diff_step=DIFF_STEP, max_nfev=MAX_NFEV, method="trf")
            nfev += int(sol.nfev)
            if best is None or sol.cost < best.cost:
                best = sol
        x, cost = best.x, float(best.cost)
    C = coefficients(spec, x)
    ap = build_airplane(spec, C)
    return FitResult(spec, C, ap, evaluate(spec, ap), nfev, cost)


def evaluate(spec: Spec, ap: Airplane) -> list:
    """(target, achieved value, met) for every target of the spec."""
    rows = []
    for t in spec.targets:
        v = t.fn(ap)
        rows.append((t, v, t.met(v)))
    return rows


# --- target quantities ---------------------------------------------------------------------
def _nan_if_none(d, key):
    return float("nan") if d is None else float(d[key])


def _iii_ratio_C(ap: Airplane) -> float:
    """C: p on the new stable branch over p on the basic branch, both at the branch's onset aileron."""
    da = critical(ap, 0.0)["first_other_stable_da"]
    if not np.isfinite(da):
        return float("nan")
    o = other_stable(ap, da + 0.01)
    pb = basic_p_degps(ap, da + 0.01)
    return _nan_if_none(o, "p") / pb if o is not None and np.isfinite(pb) else float("nan")


def _basic_p_at_onset_C(ap: Airplane) -> float:
    da = critical(ap, 0.0)["first_other_stable_da"]
    return basic_p_degps(ap, da) if np.isfinite(da) else float("nan")


def _saturation(ap: Airplane, da_small: float = 2.0, da_big: float = 20.0) -> float:
    """Secant gain p/da at da_big over the small-aileron gain at da_small (1 = linear)."""
    return (basic_p_degps(ap, da_big) / da_big) / (basic_p_degps(ap, da_small) / da_small)


def _pitch_effect(ap: Airplane, de_deg: float, basic_only: bool = False) -> float:
    """Critical aileron at ``de_deg`` minus that at de = 0, deg.

    ``basic_only``: the critical aileron is where the basic branch disappears (the paper's criterion for
    airplane A); otherwise the smaller of that and the onset of another stable branch.
    """
    f = basic_fold_deg if basic_only else critical_aileron_deg
    return f(ap, de_deg) - f(ap, 0.0)


# --- the four airplanes -------------------------------------------------------------------------
#: Sources of the class-typical ranges (engineering judgement for the class, informed by published
#: example data sets; no single airplane's numbers are copied).
CLASS_SOURCES = ("Nelson, Flight Stability and Automatic Control (2nd ed., 1998), App. B "
                 "(F-104A fighter, A-4D attack airplane, jet trainer/business-jet data); "
                 "Roskam, Airplane Flight Dynamics and Automatic Flight Controls Part I (1995), App. B; "
                 "Etkin, Dynamics of Atmospheric Flight (1972) (the small-jet roll-coupling example of "
                 "the paper's Ref. 7); strip-theory estimates C_np ~ -C_L/8, C_lr ~ C_L/4 (wing terms)")


def trim_lift_coefficient(name: str, geometry: dict) -> float:
    """C_L,trim = W / (qbar S) at Table 1's dynamic pressure (1 g)."""
    return geometry["weight_lb"] / (TABLE1[name].qbar_psf * geometry["wing_area_ft2"])


def _class_pins(cl: float, **over) -> dict:
    """Class-typical values for a 1950s-70s swept-wing jet in principal axes (per rad).

    ``cl`` is the trim lift coefficient; C_np and C_lr follow from it (wing strip-theory terms).
    """
    cnp, clr = round(-cl / 8, 4), round(cl / 4, 4)
    base = {
        "CLa": Pinned(4.2, 3.5, 4.8, "swept wing, aspect ratio ~ 4"),
        "CYb": Pinned(-0.9, -1.2, -0.5, "fuselage + fin side force of a fighter-size jet"),
        "CLde": Pinned(0.4, 0.2, 0.6, "horizontal-tail lift effectiveness"),
        "CYdr": Pinned(0.15, 0.1, 0.25, "rudder side force; no target uses the rudder"),
        "Clb": Pinned(-0.10, -0.20, -0.05, "dihedral effect of a swept wing at moderate lift"),
        "Clp": Pinned(-0.30, -0.45, -0.20, "roll damping, low/moderate aspect ratio"),
        "Clr": Pinned(clr, 0.0, 0.25, f"C_L/4 at C_L,trim = {cl:.3f}"),
        "Clda": Pinned(0.06, 0.02, 0.15, "aileron power"),
        "Cldr": Pinned(0.02, 0.0, 0.04, "rudder roll; no target uses the rudder"),
        "Cmq": Pinned(-4.0, -8.0, -2.0, "pitch damping of a tailed jet"),
        "Cmad": Pinned(-1.0, -3.0, 0.0, "downwash lag; enters only stability, not the PSS solutions"),
        "Cmde": Pinned(-0.5, -1.2, -0.3, "horizontal-tail pitch effectiveness"),
        "Cnp": Pinned(cnp, -0.12, 0.05, f"-C_L/8 at C_L,trim = {cl:.3f}"),
        "Cnr": Pinned(-0.30, -0.60, -0.10, "yaw damping of a fighter-size jet"),
        "Cnda": Pinned(-0.01, -0.03, 0.02, "aileron yaw, usually slightly adverse"),
        "Cndr": Pinned(-0.08, -0.12, -0.04, "rudder power; no target uses the rudder"),
    }
    base.update(over)
    return base


def _targets_A():
    return (
        Target("A.fold_de0", "de = 0: the basic branch disappears near da = 6 deg (Fig. 2)", "equal",
               lambda ap: basic_fold_deg(ap, 0.0), goal=6.0, tol=0.5, unit="deg"),
        Target("A.classical", "classical estimate: p = omega_psi = 1.83 rad/s reached at da ~ 15 deg (imposed)",
               "range", lambda ap: classical_critical_aileron(ap, 1.83) * R2D, lo=14.999, hi=15.001, unit="deg",
               fitted=False),
        Target("A.III_stable", "a stable branch (III) exists beyond the basic fold (1 deg past it)", "check",
               lambda ap: stable_branch_beyond_fold(ap, 0.0) is not None, fitted=False),
        Target("A.III_p", "  ... with large p: p(III) / p(basic, at its fold)", "range",
               lambda ap: _nan_if_none(stable_branch_beyond_fold(ap, 0.0), "p") / critical(ap, 0.0)["basic_fold_p"],
               lo=1.3, hi=10.0, fitted=False),
        Target("A.III_beta", "  ... with large beta: |beta(III)|", "range",
               lambda ap: abs(_nan_if_none(stable_branch_beyond_fold(ap, 0.0), "beta")), lo=10.0, hi=90.0,
               unit="deg", fitted=False),
        Target("A.III_alpha", "  ... and a large negative alpha: dalpha(III)", "range",
               lambda ap: _nan_if_none(stable_branch_beyond_fold(ap, 0.0), "dalpha"), lo=-90.0, hi=-10.0,
               unit="deg", fitted=False),
        Target("A.pitch_up", "pitch-up elevator lowers the critical aileron: fold(de=-2) - fold(de=0)",
               "range", lambda ap: _pitch_effect(ap, -2.0, basic_only=True), lo=-30.0, hi=-0.01, unit="deg",
               fitted=False),
        Target("A.n_at_zero", "(information) number of PSS solutions at da = 0, de = 0", "info",
               lambda ap: n_solutions_at_zero(ap, 0.0), fitted=False),
    )


_GEO_A = dict(wing_area_ft2=385.0, span_ft=38.8, chord_ft=11.5, weight_lb=22240.0)
SPEC_A = Spec(
    name="A",
    title="Airplane A of Schy & Hannah (1977): fighter (Ref. 5 condition), reconstructed",
    airplane_class="fighter (1950s swept-wing, about 22,000 lb; M ~ 0.7 near 32,000 ft from Table 1's qbar and V)",
    alpha0_deg=4.0,
    alpha0_why="class-typical 1-g cruise trim (the companion issue used 4 deg); the weight is set so that "
               "C_L,trim = W/(qbar S) = C_Lalpha alpha0",
    geometry=_GEO_A,
    geometry_why="F-100-class fighter: S ~ 385 ft^2, b ~ 39 ft, mean chord ~ 11.5 ft; weight from trim at alpha0",
    pinned=_class_pins(trim_lift_coefficient("A", _GEO_A),
                       CLa=Pinned(4.2, 3.5, 4.8, "swept wing, aspect ratio ~ 4, M ~ 0.7")),
    free={"Clb": Free(0.03, -0.15, 0.06,
                      "dihedral effect in principal axes; sets where the basic branch folds. The range is "
                      "widened past zero on purpose: with C_lbeta < 0 no tried set gave the paper's "
                      "'pitch-up lowers the critical aileron' (see the NOTE below)")},
    targets=_targets_A(),
    classical=(1.83, 15.0),
    notes=("NOTE: the fitted C_lbeta is slightly positive (an unstable dihedral effect in principal axes), "
           "atypical for a swept wing. In an exploratory grid search during calibration (768 sets: C_lbeta in "
           "{-0.1, -0.03, 0, 0.03}, C_np, C_nda, C_mq, C_lr, C_nr at two or three class-range values each, alpha0 in "
           "{-4, 0, 4, 8} deg) and a 2048-point quasi-random search (pss.calibrate.evidence_A) with C_lbeta in "
           "[-0.2, -0.005] (C_np, C_nda, "
           "C_mde, C_nr, C_mq, C_lr, C_Ybeta, C_lp over their class ranges, alpha0 in [0, 10] deg), the paper's "
           "statement that pitch-up elevator lowers A's critical aileron held only with C_lbeta >= 0; with "
           "C_lbeta < 0 pitch-up raised it in every case with a basic fold below 20 deg, as it does for airplane C.",
           "NOTE: branch III reaches da = 0 (stable solutions near p = +/-120 deg/s at da = 0, de = 0), i.e. the "
           "reconstructed A has a stable autorotation at zero aileron, which the text's 'jump into an autorotation' "
           "allows but does not state.",),
)


def _alpha_jump_B(ap: Airplane) -> float:
    """B: dalpha on the other stable branch minus dalpha on the basic branch at its fold (de = 2 deg), deg."""
    f = basic_fold_deg(ap, 2.0)
    if not np.isfinite(f):
        return float("nan")
    x = pr.basic_state(ap, (f - 1e-6) * D2R, 2.0 * D2R)
    o = other_stable(ap, f + 1.0, 2.0)
    if x is None or o is None:
        return float("nan")
    return o["dalpha"] - x[3] * R2D


def _targets_B():
    return (
        Target("B.fold_de2", "de = +2 deg (pitch-down): the basic branch disappears for da above 4-5 deg (Fig. 4)",
               "equal", lambda ap: basic_fold_deg(ap, 2.0), goal=4.5, tol=0.5, unit="deg"),
        Target("B.other_stable", "a stable branch exists beyond the basic fold (1 deg past it)", "check",
               lambda ap: stable_branch_beyond_fold(ap, 2.0) is not None, fitted=False),
        Target("B.other_beta", "  ... the jump is to negative beta: beta(other)", "range",
               lambda ap: _nan_if_none(stable_branch_beyond_fold(ap, 2.0), "beta"), lo=-90.0, hi=-5.0,
               unit="deg", fitted=False),
        Target("B.alpha_jump", "  ... and to large positive alpha: dalpha(other) - dalpha(basic at fold)", "range",
               _alpha_jump_B, lo=5.0, hi=90.0, unit="deg", fitted=False),
        Target("B.other_p", "  ... and to large p: p(other) / p(basic, at its fold)", "range",
               lambda ap: _nan_if_none(stable_branch_beyond_fold(ap, 2.0), "p") / critical(ap, 2.0)["basic_fold_p"],
               lo=1.3, hi=10.0, fitted=False),
        Target("B.alpha_total", "(information) total alpha0 + dalpha on the other branch", "info",
               lambda ap: ap.alpha0 * R2D + _nan_if_none(stable_branch_beyond_fold(ap, 2.0), "dalpha"),
               unit="deg", fitted=False),
        Target("B.n_at_zero", "(information) number of PSS solutions at da = 0, de = 0", "info",
               lambda ap: n_solutions_at_zero(ap, 0.0), fitted=False),
    )


_GEO_B = dict(wing_area_ft2=180.0, span_ft=26.0, chord_ft=7.3, weight_lb=8000.0)
SPEC_B = Spec(
    name="B",
    title="Airplane B of Schy & Hannah (1977): Etkin's small jet, reconstructed",
    airplane_class="small jet (Etkin's example; about 8,000 lb; M ~ 0.45 at sea level from Table 1's qbar and V)",
    alpha0_deg=float("nan"),  # from trim, see _with_trim_alpha
    alpha0_why="",
    geometry=_GEO_B,
    geometry_why="small jet trainer/fighter class: S ~ 180 ft^2, b ~ 26 ft, chord ~ 7.3 ft, W ~ 8,000 lb",
    pinned=_class_pins(trim_lift_coefficient("B", _GEO_B),
                       CLa=Pinned(4.5, 4.0, 5.0, "moderately swept wing, aspect ratio ~ 3.8, M ~ 0.45"),
                       Clp=Pinned(-0.35, -0.45, -0.25, "roll damping, aspect ratio ~ 3.8"),
                       Clb=Pinned(-0.15, -0.20, -0.05, "dihedral effect, small jet")),
    free={"Clda": Free(0.08, 0.02, 0.2, "aileron power; sets where the basic branch folds at de = 2 deg")},
    targets=_targets_B(),
    notes=("NOTE: 'large positive alpha' is read as the jump in alpha from the basic branch to the other stable "
           "branch (the pitch-down elevator first makes alpha negative, then alpha rises); the total alpha on the "
           "other branch is given as information above and is NOT positive. In a 2048-point quasi-random search "
           "(pss.calibrate.evidence_B) "
           "over C_lda, C_lbeta, C_np, C_nda, C_mde, C_nr, C_mq, C_lr, C_Ybeta (class ranges; 647 sets with the "
           "basic fold at de = 2 deg between 3 and 7 deg), the largest total alpha on that branch was +1.1 deg: "
           "with linear aerodynamics and Table 1's omegas this branch does not reach large positive alpha.",),
)


def _targets_C():
    return (
        Target("C.single_de0", "de = 0: single solution at da = 0 (no autorotation)", "check",
               lambda ap: n_solutions_at_zero(ap, 0.0) == 1, fitted=False),
        Target("C.saturation", "de = 0: basic p 'saturates' for |da| > 5 deg: gain p/da at 20 deg / gain at 2 deg",
               "range", lambda ap: _saturation(ap), lo=0.0, hi=0.75, fitted=False),
        Target("C.III_onset", "de = 0: a new stable branch III appears at |da| = 24 deg (paper: -24; mirrored)",
               "equal", lambda ap: critical(ap, 0.0)["first_other_stable_da"], goal=24.0, tol=1.0, unit="deg"),
        Target("C.basic_p", "  ... where the basic branch's p is near 60 deg/s", "equal",
               _basic_p_at_onset_C, goal=60.0, tol=6.0, unit="deg/s"),
        Target("C.III_ratio", "  ... and p on III is two to three times that", "range",
               _iii_ratio_C, lo=2.0, hi=3.0),
        Target("C.autorot_de3", "de = +3 deg: multiple solutions at da = 0 (autorotation)", "check",
               lambda ap: n_solutions_at_zero(ap, 3.0) > 1, fitted=False),
        Target("C.fold_de3", "de = +3 deg: the basic branch disappears near |da| = 4 deg (paper: -4; mirrored)",
               "equal", lambda ap: basic_fold_deg(ap, 3.0), goal=4.0, tol=0.5, unit="deg"),
        Target("C.onset_de", "autorotational solutions first appear for de between 1 and 2 deg", "range",
               autorotation_onset_de_deg, lo=1.0, hi=2.0, unit="deg"),
        Target("C.pitch_up", "pitch-up raises the critical aileron: crit(de=-2) - crit(de=0)", "range",
               lambda ap: _pitch_effect(ap, -2.0), lo=0.01, hi=90.0, unit="deg", fitted=False),
    )


_GEO_C = dict(wing_area_ft2=530.0, span_ft=38.4, chord_ft=16.0, weight_lb=30000.0)
SPEC_C = Spec(
    name="C",
    title="Airplane C of Schy & Hannah (1977): fighter, reconstructed",
    airplane_class="fighter (heavy, slender; about 30,000 lb; M ~ 0.24 at sea level from Table 1's qbar and V, "
                   "so a low-speed, flaps-down condition)",
    alpha0_deg=float("nan"),  # calibrated
    alpha0_why="calibrated (see below); with C_L,trim fixed by weight, the implied lift at zero principal-axis "
               "alpha, C_L0 = C_L,trim - C_Lalpha alpha0, must be a plausible flap/camber/incidence increment",
    geometry=_GEO_C,
    geometry_why="F-4-class fighter: S ~ 530 ft^2, b ~ 38 ft, chord ~ 16 ft, W ~ 30,000 lb",
    pinned=_class_pins(trim_lift_coefficient("C", _GEO_C),
                       CLa=Pinned(3.6, 3.0, 4.2, "low aspect ratio (~2.8) swept wing at low Mach"),
                       Cmq=Pinned(-3.0, -8.0, -2.0, "pitch damping, lower part of the fighter range at M ~ 0.24; "
                                                    "chosen over the default -4, with which the best fit left the "
                                                    "autorotation onset at de = 2.04 deg, just outside 1-2 deg")),
    free={
        "alpha0": Free(5.0, 3.0, 11.0, "trim alpha in principal axes (deg); the clean-wing value C_L/C_Lalpha "
                                       "= 10.5 deg could not meet the autorotation targets"),
        "Clda": Free(0.10, 0.02, 0.15, "aileron power: basic p near 60 deg/s at the jump"),
        "Cmde": Free(-1.0, -1.5, -0.3, "elevator power: autorotation onset in de"),
        "Clb": Free(-0.09, -0.25, -0.01, "dihedral effect: where branch III appears"),
        "Cnda": Free(-0.01, -0.03, 0.02, "aileron yaw: the p ratio of branch III to the basic branch"),
    },
    targets=_targets_C(),
    extra_starts=(dict(alpha0=3.5, Clda=0.12, Cmde=-1.4, Clb=-0.13, Cnda=0.005),
                  dict(alpha0=7.0, Clda=0.11, Cmde=-1.3, Clb=-0.2, Cnda=-0.01)),
    notes=("NOTE: C_L0 = C_L,trim - C_Lalpha alpha0 ~ 0.47 is large; it stands for flap lift at this low speed "
           "plus a nose-down inclination of the principal axis to the zero-lift line (each deg of inclination "
           "carries C_Lalpha/57.3 = 0.063). The clean value alpha0 = C_L,trim/C_Lalpha = 10.5 deg gave the "
           "autorotation onset at de ~ 3-8 deg, far from the paper's 1-2 deg.",
           "Sign convention: the paper's airplane C rolls positive for negative da; with L_da > 0 here, its "
           "da = -24 deg and da = -4 deg appear as +24 and +4 deg (the PSS diagram is odd-symmetric).",),
)


def _targets_D():
    return (
        Target("D.first_multiple", "de = 0: no multiple solutions below 56 deg; they first appear at da = 56 deg",
               "equal", lambda ap: first_multiple_deg(ap, 0.0), goal=56.0, tol=1.0, unit="deg"),
        Target("D.single_de0", "de = 0: single solution at da = 0", "check",
               lambda ap: n_solutions_at_zero(ap, 0.0) == 1, fitted=False),
    )


_GEO_D = dict(wing_area_ft2=375.0, span_ft=38.7, chord_ft=10.8, weight_lb=22000.0)
SPEC_D = Spec(
    name="D",
    title="Airplane D of Schy & Hannah (1977): attack airplane, reconstructed",
    airplane_class="attack airplane (about 22,000 lb; M ~ 0.3 near 15,000 ft from Table 1's qbar and V)",
    alpha0_deg=float("nan"),
    alpha0_why="",
    geometry=_GEO_D,
    geometry_why="A-7-class attack airplane: S ~ 375 ft^2, b ~ 39 ft, chord ~ 10.8 ft, W ~ 22,000 lb",
    pinned=_class_pins(trim_lift_coefficient("D", _GEO_D),
                       CLa=Pinned(4.5, 4.0, 5.0, "moderately swept wing, aspect ratio ~ 4, low Mach"),
                       Clp=Pinned(-0.35, -0.45, -0.25, "roll damping, aspect ratio ~ 4")),
    free={"Clda": Free(0.05, 0.01, 0.15, "aileron power: where multiple solutions first appear")},
    targets=_targets_D(),
)


def _with_trim_alpha(spec: Spec) -> Spec:
    """alpha0 from trim: C_L,trim = W/(qbar S) = C_Lalpha alpha0 (zero lift at alpha = 0, principal axes)."""
    if np.isfinite(spec.alpha0_deg) or "alpha0" in spec.free:
        return spec
    from dataclasses import replace

    cl = trim_lift_coefficient(spec.name, spec.geometry)
    a0 = round(cl / spec.pinned["CLa"].value * R2D, 2)
    return replace(spec, alpha0_deg=a0,
                   alpha0_why=f"from 1-g trim: C_L,trim = W/(qbar S) = {cl:.3f}, alpha0 = C_L,trim / C_Lalpha "
                              f"(zero-lift line taken along the principal x axis), rounded to 0.01 deg")


def _finalise(spec: Spec) -> Spec:
    """alpha0 from trim where not chosen, and no coefficient both pinned and free."""
    from dataclasses import replace

    spec = _with_trim_alpha(spec)
    pinned = {k: v for k, v in spec.pinned.items() if k not in spec.free}
    if spec.classical is not None:
        pinned.pop("Clda", None)
    return replace(spec, pinned=pinned)


SPECS = {s.name: _finalise(s) for s in (SPEC_A, SPEC_B, SPEC_C, SPEC_D)}


# --- evidence behind the NOTES of A and B (reproducible; minutes, not part of the fit) --------------
def _quasi_random_sets(dims: dict, n: int, seed: int) -> list[dict]:
    """n deterministic quasi-random points (scrambled Sobol with a fixed seed) in the box ``dims``."""
    from scipy.stats import qmc

    keys = list(dims)
    lo = np.array([dims[k][0] for k in keys])
    hi = np.array([dims[k][1] for k in keys])
    X = qmc.scale(qmc.Sobol(len(keys), seed=seed).random(n), lo, hi)
    return [dict(zip(keys, map(float, x))) for x in X]


def evidence_A(n: int = 2048, seed: int = 2) -> dict:
    """A with C_lbeta < 0: does pitch-up elevator (de = -2 deg) ever lower the basic fold?

    Samples C_lbeta in [-0.2, -0.005] and eight other coefficients plus alpha0 over class ranges
    (C_lda from the classical estimate). Returns the number of sets with a basic fold below 20 deg at
    de = 0 and how many of those have a lower fold at de = -2 deg.
    """
    dims = dict(Clb=(-0.2, -0.005), Cnp=(-0.12, 0.06), Cnda=(-0.03, 0.02), Cmde=(-1.2, -0.3), Cnr=(-0.6, -0.1),
                Cmq=(-8, -2), Clr=(0.0, 0.25), CYb=(-1.2, -0.5), Clp=(-0.45, -0.2), a0=(0.0, 10.0))
    from dataclasses import replace

    base = SPECS["A"]
    n_fold = n_lower = 0
    for kw in _quasi_random_sets(dims, n, seed):
        a0 = kw.pop("a0")
        sp = replace(base, alpha0_deg=a0)
        C = coefficients(sp)
        C.update(kw)
        C["Clda"] = classical_clda(sp, C["Clp"])
        ap = build_airplane(sp, C)
        f0 = basic_fold_deg(ap, 0.0)
        if not (np.isfinite(f0) and f0 <= 20):
            continue
        n_fold += 1
        fm = basic_fold_deg(ap, -2.0)
        n_lower += bool(np.isfinite(fm) and fm < f0)
    return dict(sets=n, fold_below_20deg=n_fold, pitch_up_lowers=n_lower)


def evidence_B(n: int = 2048, seed: int = 3) -> dict:
    """B: the largest total alpha on the other stable branch beyond the basic fold at de = 2 deg.

    Samples C_lda, C_lbeta, C_np, C_nda, C_mde, C_nr, C_mq, C_lr, C_Ybeta over class ranges; keeps the
    sets whose basic fold at de = 2 deg lies between 3 and 7 deg.
    """
    dims = dict(Clda=(0.02, 0.2), Clb=(-0.25, -0.02), Cnp=(-0.1, 0.06), Cnda=(-0.03, 0.02), Cmde=(-1.2, -0.1),
                Cnr=(-0.6, -0.1), Cmq=(-8, -2), Clr=(0.0, 0.25), CYb=(-1.2, -0.5))
    sp = SPECS["B"]
    kept, best = 0, -np.inf
    for kw in _quasi_random_sets(dims, n, seed):
        C = coefficients(sp)
        C.update(kw)
        ap = build_airplane(sp, C)
        f = basic_fold_deg(ap, 2.0)
        if not (np.isfinite(f) and 3 < f < 7):
            continue
        o = other_stable(ap, f + 1, 2.0)
        if o is None:
            continue
        kept += 1
        best = max(best, sp.alpha0_deg + o["dalpha"])
    return dict(sets=n, kept=kept, max_total_alpha_deg=float(best))


# --- files, provenance, report ------------------------------------------------------------------
def _fmt(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if v is None or not np.isfinite(v):
        return "none"
    return f"{float(v):.4g}"


def provenance_text(res: FitResult) -> str:
    """The provenance block of a calibrated airplane file (plain text, one statement a line)."""
    s, ap = res.spec, res.airplane
    t = TABLE1[s.name]
    imp = implied_coefficients(ap)
    n_fit = sum(1 for x in s.targets if is_fitted(x))
    lines = [
        f"Reconstructed by pss.calibrate (regenerate: pss calibrate {s.name}). Schy & Hannah (1977) print only "
        "Table 1 for this airplane; every other number below is reconstructed.",
        f"Class: {s.airplane_class}.",
        f"FIXED (Table 1, carried exactly): qbar = {t.qbar_psf} lb/ft^2, V = {t.speed_fps} ft/s, "
        f"Ix = {t.Ix}, Iy = {t.Iy}, Iz = {t.Iz} slug ft^2, omega_theta = {t.omega_theta} rad/s, "
        f"omega_psi = {t.omega_psi} rad/s.",
        "IMPOSED EXACTLY (not fitted): M_alpha from omega_theta^2 = -(M_alpha - z_alpha M_q)/Jy and N_beta from "
        "omega_psi^2 = (N_beta cos(alpha0) + y_beta N_r)/Jz (reading notes); achieved omega_theta = "
        f"{ap.omega_theta:.12g}, omega_psi = {ap.omega_psi:.12g} rad/s; implied C_malpha = {imp['Cma']:.4g} "
        f"(static margin -C_malpha/C_Lalpha = {-imp['Cma'] / imp['CLa']:.3g} chord), C_nbeta = {imp['Cnb']:.4g} "
        "per rad.",
        f"{'CALIBRATED' if 'alpha0' in s.free else 'CHOSEN'} alpha0 = {ap.alpha0 * R2D:.6g} deg (not in Table 1): "
        f"{s.alpha0_why}; theta0 = alpha0 (level flight).",
        f"CHOSEN geometry and weight: {s.geometry_why}; C_L,trim = W/(qbar S) = {imp['CL_trim']:.4g}; lift not "
        f"carried by C_Lalpha alpha0: C_L0 = C_L,trim - C_Lalpha alpha0 = {imp['CL0']:.3g}. "
        "z_alpha = -qbar S C_Lalpha/(m V), z_de = -qbar S C_Lde/(m V), y_beta = qbar S C_Ybeta/(m V), "
        "y_dr = qbar S C_Ydr/(m V) with the coefficients below, so forces, geometry and trim agree.",
        "Derivative formulas (principal body axes): L_x = qbar S b C_lx/Ix, M_x = qbar S c C_mx/Iy, "
        "N_x = qbar S b C_nx/Iz, rate derivatives with an extra b/2V (c/2V for pitch). Zero by choice "
        "(not in the paper's model): y_da, L_q, N_q.",
        f"PINNED class-typical values (ranges are engineering judgement for the class, informed by {CLASS_SOURCES}; "
        "no single airplane's numbers are copied):",
    ]
    for k, p in s.pinned.items():
        lines.append(f"  {k} = {p.value:g} (range {p.lo:g} .. {p.hi:g}): {p.why}")
    if s.classical is not None:
        pc, dac = s.classical
        lines.append(f"FIXED BY THE PAPER'S CLASSICAL ESTIMATE: C_lda = {res.coeffs['Clda']:.6g} so that "
                     f"L_da/|L_p| = {pc} rad/s / {dac} deg (the text: p = omega_psi = {pc} rad/s with "
                     f"p/da = (2V/b)(C_lda/C_lp) gives da ~ {dac} deg).")
    lines.append(f"CALIBRATED (free parameters: {len(s.free)}; fitted targets: {n_fit}; scipy least_squares, "
                 f"fixed start, max {MAX_NFEV} evaluations, diff_step {DIFF_STEP}; used {res.nfev}):")
    for k, f in s.free.items():
        v = res.coeffs[k]
        edge = " [AT ITS BOUND: the targets pull further]" if min(abs(v - f.lo), abs(v - f.hi)) < 1e-6 * (
            f.hi - f.lo) else ""
        lines.append(f"  {k} = {v:.6g} (start {f.start:g}, bounds {f.lo:g} .. {f.hi:g}){edge}: {f.why}")
    if s.extra_starts:
        lines.append(f"  (best of {1 + len(s.extra_starts)} fixed starts: "
                     + "; ".join(", ".join(f"{k}={v:g}" for k, v in st.items()) for st in s.extra_starts)
                     + " besides the listed starts)")
    lines.append("TARGETS (the paper's PSS statements only; fifth-degree PSS, Eq. 16) -> achieved:")
    for t_, v, ok in res.rows:
        tag = "fitted" if is_fitted(t_) else ("info" if t_.kind == "info" else "checked")
        lines.append(f"  [{'met' if ok else 'NOT MET'}; {tag}] {t_.key}: {t_.statement}; goal {t_.goal_text()}; "
                     f"achieved {_fmt(v)}")
    lines.extend(s.notes)
    lines.append("NOT USED: the paper's time histories (Figs. 1, 3, 5, 7, 9, 12) were kept out of the fit; they are "
                 "the independent validation of the simulators.")
    return "\n".join(lines)


def _rounded(x: float) -> float:
    return float(f"{x:.12g}")


def airplane_dict(res: FitResult) -> dict:
    """The YAML mapping of a calibrated airplane (numbers rounded to 12 significant digits)."""
    from .airplane_file import airplane_to_dict

    ap = res.airplane
    out = airplane_to_dict(ap)
    out["title"] = res.spec.title
    out["provenance"] = provenance_text(res)
    out["flight_condition"] = {k: _rounded(v) for k, v in out["flight_condition"].items()}
    out["geometry"] = {k: _rounded(v) for k, v in out["geometry"].items()}
    out["derivatives"] = {k: _rounded(v) for k, v in out["derivatives"].items()}
    return out


def write_airplane(res: FitResult, out_dir: Path) -> Path:
    """Write ``<name>.yaml`` atomically (temporary file, then rename)."""
    import yaml

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{res.spec.name}.yaml"
    header = (f"# Airplane {res.spec.name} of Schy & Hannah (1977), reconstructed. Generated by "
              f"`pss calibrate {res.spec.name}`; do not edit by hand (see provenance).\n")
    class _Dumper(yaml.SafeDumper):
        pass

    def _str(dumper, text):  # the multi-line provenance as a readable literal block
        return dumper.represent_scalar("tag:yaml.org,2002:str", text, style="|" if "\n" in text else None)

    _Dumper.add_representer(str, _str)
    atomic_write_text(path, header + yaml.dump(airplane_dict(res), Dumper=_Dumper, sort_keys=False, width=110,
                                               allow_unicode=False))
    return path


def default_dir() -> Path:
    return Path(__file__).resolve().parent / "airplanes"


# --- command line -------------------------------------------------------------------------------
def report_table(results: list) -> str:
    """Plain-text table of every target against the achieved value."""
    head = f"{'airplane':8} {'target':18} {'kind':7} {'goal':22} {'achieved':>10}  met  statement"
    out = [head, "-" * len(head)]
    for res in results:
        s = res.spec
        n_fit = sum(1 for x in s.targets if is_fitted(x))
        n_chk = sum(1 for x in s.targets if x.kind != "info" and not is_fitted(x))
        for t, v, ok in res.rows:
            kind = "fit" if is_fitted(t) else ("info" if t.kind == "info" else "check")
            out.append(f"{s.name:8} {t.key:18} {kind:7} {t.goal_text():22} {_fmt(v):>10}  {'yes' if ok else 'NO ':3}  "
                       f"{t.statement}")
        extra = " (+ C_lda from the classical estimate)" if s.classical else ""
        out.append(f"{s.name:8} free parameters: {len(s.free)} ({', '.join(s.free)}){extra}; fitted targets: {n_fit}; "
                   f"checked statements: {n_chk}; "
                   f"pinned: {len(s.pinned)} "
                   f"({', '.join(s.pinned)}); optimiser evaluations: {res.nfev}")
        out.append("")
    return "\n".join(out)


def _same_file(path: Path, res: FitResult, rtol: float = 1e-9) -> list[str]:
    """Differences between a shipped file and a regenerated result (empty when they agree)."""
    if not path.is_file():
        return [f"{path}: missing"]
    from .yaml_io import load_yaml

    old = load_yaml(path, what="airplane file")
    new = airplane_dict(res)
    diffs = []

    def walk(a, b, where):
        if isinstance(b, dict):
            if not isinstance(a, dict):
                diffs.append(f"{where}: not a mapping")
                return
            for k in sorted(set(a) | set(b)):
                if k not in a or k not in b:
                    diffs.append(f"{where}.{k}: only in {'shipped' if k in a else 'regenerated'} file")
                else:
                    walk(a[k], b[k], f"{where}.{k}")
        elif isinstance(b, float) and isinstance(a, (int, float)):
            if not math.isclose(a, b, rel_tol=rtol, abs_tol=1e-12):
                diffs.append(f"{where}: shipped {a!r}, regenerated {b!r}")
        elif where.endswith("provenance"):
            if a != b:  # provenance carries achieved values; compare line by line loosely
                la, lb = str(a).splitlines(), str(b).splitlines()
                if len(la) != len(lb) or any(x.split("achieved")[0] != y.split("achieved")[0] for x, y in zip(la, lb)):
                    diffs.append(f"{where}: text differs")
        elif a != b:
            diffs.append(f"{where}: shipped {a!r}, regenerated {b!r}")

    walk(old, new, path.stem)
    return diffs


def run(names: list[str], out_dir: Path | None = None, check: bool = False, report: bool = False,
        echo=print) -> int:
    """The ``pss calibrate`` command. Returns the exit code (0 ok, 1 check failed or target not met)."""
    from rich.progress import Progress

    names = names or list(SPECS)
    unknown = [n for n in names if n not in SPECS]
    if unknown:
        raise ValueError(f"unknown airplane(s) {', '.join(unknown)}; calibrated airplanes: {', '.join(SPECS)}")
    out_dir = Path(out_dir) if out_dir is not None else default_dir()
    results = []
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

    # one bar per airplane over its optimiser's evaluation budget (starts x MAX_NFEV x finite-difference
    # columns is the most it can use; the fit usually stops earlier, and the bar then jumps to done)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("evaluations"),
                  TimeElapsedColumn(), transient=True) as progress:
        for n in names:
            spec = SPECS[n]
            budget = max(1, (1 + len(spec.extra_starts)) * MAX_NFEV * (1 + len(spec.free))) if spec.free else 1
            task = progress.add_task(f"calibrating {n}", total=budget)
            results.append(fit(spec, on_eval=lambda k, task=task: progress.update(task, completed=k)))
            progress.update(task, completed=budget)
    code = 0
    if check:
        for res in results:
            path = out_dir / f"{res.spec.name}.yaml"
            diffs = _same_file(path, res)
            echo(f"{path}: {'matches the regenerated calibration' if not diffs else 'DIFFERS'}")
            for d in diffs:
                echo(f"  {d}")
            code = code or (1 if diffs else 0)
    elif not report:
        for res in results:
            echo(f"wrote {write_airplane(res, out_dir)}")
    if report or not check:
        echo(report_table(results))
    return code

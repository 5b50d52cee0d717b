"""The pseudosteady equations of a JSBSim aircraft with its own forces and moments (the full model).

The imported airplane file (:mod:`pss.jsbsim_bridge.importer`) is a derivative extraction: tables
in alpha, everything else linear, one Mach number. Here JSBSim itself evaluates the equations, so
every table in alpha, beta, Mach, rates and surfaces counts as JSBSim evaluates it (no XML is
interpreted). One evaluation at a principal-axis state (alpha, beta, p, q, r) and controls
(da, de, dr, rad from trim) is:

1. the state rotated to JSBSim body axes (``T``, rows = principal axes in body coordinates, from
   ``get_mass_balance().get_J()``) and set through ``ic/u,v,w-fps`` and ``ic/p,q,r-rad_sec``, with
   the altitude, attitude, engine commands (thrust at its trim setting) and trim status of the
   trim, the controls through the open-loop variant's ``pss/d?-rad``, and alpha-dot through the
   variant's ``pss/alphadot-rad_sec`` (gain 0, bias = the alpha-dot wanted: 0 for the residual);
2. ``run_ic`` (it runs every model once with the trim status set: the FCS actuators sit at their
   commands, the open-loop channels hold the surfaces, hysteresis and filters start at the state);
3. the aerodynamic plus propulsive forces ``forces/fb?-{aero,prop}-lbs`` and moments
   ``moments/?-{aero,prop}-lbsft`` read (plus the turboprops' torque held by the native trim, where it
   has one) and rotated back to principal axes.

The equations (speed V and altitude held, gravity dropped as in the paper: the weight is held at
its trim value, which balances the trim lift, and its change with attitude is left out) are
Euler's rigid-body equations in principal axes and the exact wind-axis kinematics at constant V:

    p-dot = (L + (Iy - Iz) q r) / Ix,  q-dot = (M + (Iz - Ix) p r) / Iy,  r-dot = (N + (Ix - Iy) p q) / Iz
    alpha-dot = q - (p cos a + r sin a) tan b + (F_z cos a - F_x sin a) / (m V cos b) + g cos(gamma0) / V
    beta-dot  = p sin a - r cos a + (-F_x cos a sin b + F_y cos b - F_z sin a sin b) / (m V)

(the speed-hold force of the native runs acts along the velocity and so enters neither). The
alpha-dot terms of the aerodynamics vanish at a pseudosteady state (alpha-dot = 0 there) and enter
only its stability: the Jacobian of :meth:`FullModel.jacobian` solves the implicit system
``x-dot = f(x, alpha-dot)`` to first order. Neither the f16 nor the f15 reads
``aero/betadot-rad_sec``; a model that does is refused (:class:`BetaDotNotHeld`), since the variant
has no hook to hold it.

Units: rad, rad/s, s inside; forces lb, moments lb ft, inertias slug ft^2.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.model.appendix_a import STATE5
from ..core.errors import NotSupported
from . import native as nv
from .importer import principal_axes
from .run import quiet_jsbsim

#: State order of the full model (principal axes), that of :data:`pss.core.model.appendix_a.STATE5`:
#: dalpha = alpha - alpha0 from the trim.
STATE = STATE5
#: Finite-difference steps of :meth:`FullModel.jacobian`: alpha, beta in rad; rates as the
#: non-dimensional rates p b/2V (p, r) and q c/2V (q). A table breakpoint inside a step averages
#: the two slopes; these steps (0.06 deg, 1e-4 of the rate scale) keep that averaging local.
JAC_STEPS = {"angle": 1e-3, "rate_hat": 1e-4}
#: Steps of :meth:`FullModel.forward_jacobian` (same units): JSBSim evaluates in double precision, so
#: the roundoff of a difference of 1e-6 is ~1e-10 relative.
FORWARD_STEPS = {"angle": 1e-6, "rate_hat": 1e-7}

_FORCE_PROPS = ("forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs",
                "forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs",
                "moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft",
                "moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft")
_STATE_PROPS = ("ic/u-fps", "ic/v-fps", "ic/w-fps", "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec")


class BetaDotNotHeld(NotSupported):
    """The aircraft's aerodynamics read beta-dot, which the open-loop variant cannot hold at 0."""


def _inertia_tensor(fdm) -> np.ndarray:
    """The inertia tensor (slug ft^2, JSBSim body axes) as a plain array (jsbsim returns np.matrix)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        return np.array(np.asarray(fdm.get_mass_balance().get_J()).tolist(), dtype=float)


@dataclass(frozen=True)
class Trim:
    """The trim state of the full model (principal axes), the point every branch set starts from.

    Attributes
    ----------
    alpha0, theta0 : principal-axis angle of attack and pitch attitude at trim, rad.
    V_fps, qbar_psf, mass_slug : airspeed ft/s, dynamic pressure psf, mass slug.
    g_fps2 : JSBSim's gravity at the trim altitude, ft/s^2.
    I : principal inertias (Ix, Iy, Iz), slug ft^2.
    T : body-to-principal rotation (3, 3); ``eps_rad`` the principal x axis below body x.
    span_ft, chord_ft : reference lengths (the rate scales of the finite differences).
    """

    alpha0: float
    theta0: float
    V_fps: float
    qbar_psf: float
    mass_slug: float
    g_fps2: float
    I: np.ndarray
    T: np.ndarray
    eps_rad: float
    span_ft: float
    chord_ft: float


class FullModel:
    """JSBSim as the evaluator of the pseudosteady equations of one aircraft at one flight condition.

    One ``FGFDMExec`` per instance, loaded and trimmed once, reused for every evaluation (it cannot
    be pickled: build one per process). Build it with :meth:`from_airplane` (an imported airplane
    file) or :meth:`from_import` (an :class:`~pss.jsbsim_bridge.importer.ImportResult`).
    """

    def __init__(self, adapter: nv.Adapter, root: str | Path, altitude_ft: float, mach: float,
                 trim_options: nv.TrimOptions | None = None):
        self.adapter, self.root = adapter, Path(root)
        self.altitude_ft, self.mach = float(altitude_ft), float(mach)
        self.trim_options = trim_options
        self.n_evaluations = 0
        with quiet_jsbsim() as log:
            fdm = nv.build_native_fdm(adapter, self.root, log=log)
            # the import's trim options (flight-path angle, throttle, fuel and payload): the same trim
            self.native_trim = nv.trim_native(fdm, adapter, self.altitude_ft, self.mach, trim_options)
            fdm.set_trim_status(True)
            nv.restore_trim(fdm, self.native_trim)
        self._fdm = fdm
        self._check_betadot()
        I, T, eps = principal_axes(_inertia_tensor(fdm))
        tr = self.native_trim
        self.trim = Trim(alpha0=tr.alpha_body_rad - eps, theta0=tr.theta_rad - eps, V_fps=tr.vt_fps,
                         qbar_psf=tr.qbar_psf, mass_slug=fdm["inertia/mass-slugs"],
                         g_fps2=fdm["accelerations/gravity-ft_sec2"], I=I, T=T, eps_rad=eps,
                         span_ft=fdm["metrics/bw-ft"], chord_ft=fdm["metrics/cbarw-ft"])
        # the weight normal to the velocity at trim, held (gravity dropped as in the paper)
        gamma0 = tr.theta_rad - tr.alpha_body_rad
        self.weight_alpha = self.trim.g_fps2 * math.cos(gamma0) / tr.vt_fps
        pm = fdm.get_property_manager()
        self._set_state = [pm.get_node(p).set_double_value for p in _STATE_PROPS]
        self._set_ctl = [pm.get_node(p).set_double_value for p in nv.NATIVE_CONTROL_PROPS.values()]
        self._set_alphadot = pm.get_node(nv.ALPHADOT_BIAS_PROP).set_double_value
        pm.get_node(nv.ALPHADOT_GAIN_PROP).set_double_value(0.0)
        self._get = [pm.get_node(p).get_double_value for p in _FORCE_PROPS]
        self._T = tuple(tuple(float(v) for v in row) for row in self.trim.T)
        self._alpha0, self._I = self.trim.alpha0, tuple(float(v) for v in self.trim.I)
        self._mV = self.trim.mass_slug * self.trim.V_fps
        self._run_ic = fdm.run_ic
        # a turboprop's torque reaction is computed by JSBSim only when it steps: the native trim holds it
        # as a body moment (the variant applies it as an external moment, which the sums below do not
        # read), so it is added here for the trim to stay a root; absent (zeros) for other engines
        tq = getattr(self.native_trim, "engine_torque_lbsft", None)
        self._torque = tuple(float(v) for v in tq) if tq is not None else (0.0, 0.0, 0.0)
        self._quiet = 0
        self.reads_alphadot = self._aero_reads_alphadot()

    @contextlib.contextmanager
    def session(self):
        """A block of evaluations with JSBSim's console output collected, not printed (re-entrant).

        Every ``run_ic`` prints a mass report at JSBSim's default debug level; the evaluation
        methods open a session themselves when called outside one, which costs a little per call.
        """
        if self._quiet:
            self._quiet += 1
            try:
                yield
            finally:
                self._quiet -= 1
            return
        with quiet_jsbsim():
            self._quiet = 1
            try:
                yield
            finally:
                self._quiet = 0

    @classmethod
    def from_import(cls, res) -> "FullModel":
        """The full model of an :class:`~pss.jsbsim_bridge.importer.ImportResult`."""
        return cls(res.adapter, res.root, res.trim.altitude_ft, res.trim.mach, res.trim.options)

    @classmethod
    def from_airplane(cls, ap, root_dir: str | Path | None = None) -> "FullModel":
        """The full model of an imported airplane (its provenance names aircraft, condition, adapter)."""
        m = nv.NativeModel.from_airplane(ap, root_dir)
        return cls(m.adapter, m.root, m.altitude_ft, m.mach, m.trim_options)

    def _variant_text(self) -> str:
        name = self.adapter.aircraft + nv.VARIANT_SUFFIX
        return (self.root / "aircraft" / name / f"{name}.xml").read_text(encoding="utf-8", errors="replace")

    def _aero_reads_alphadot(self) -> bool:
        """Whether any aerodynamic function reads alpha-dot (the variant's hook defines it once)."""
        return self._variant_text().count(nv.ALPHADOT_PROP) > 1

    def _check_betadot(self) -> None:
        if "aero/betadot" in self._variant_text():
            raise BetaDotNotHeld(f"{self.adapter.source}: the aerodynamics of {self.adapter.aircraft!r} read "
                                 "aero/betadot-*, which the open-loop variant cannot hold at 0; the full-model "
                                 "PSS would mix beta-dot terms into the steady state")

    # --- one evaluation ------------------------------------------------------------------------
    def forces_moments(self, alpha, beta, p, q, r, da, de, dr, alphadot=0.0):
        """(F, M) (3-tuples): aerodynamic plus propulsive force (lb) and moment (lb ft), principal axes.

        Parameters: principal-axis alpha, beta (rad), rates p, q, r (rad/s), controls da, de, dr
        (rad from trim), and the alpha-dot the aerodynamics see (rad/s; 0 at a pseudosteady state).
        """
        V = self.trim.V_fps
        (t00, t01, t02), (t10, t11, t12), (t20, t21, t22) = self._T
        ca, cb = math.cos(alpha), math.cos(beta)
        vx, vy, vz = V * ca * cb, V * math.sin(beta), V * math.sin(alpha) * cb
        s = self._set_state  # body = T^T principal
        s[0](t00 * vx + t10 * vy + t20 * vz)
        s[1](t01 * vx + t11 * vy + t21 * vz)
        s[2](t02 * vx + t12 * vy + t22 * vz)
        s[3](t00 * p + t10 * q + t20 * r)
        s[4](t01 * p + t11 * q + t21 * r)
        s[5](t02 * p + t12 * q + t22 * r)
        c = self._set_ctl
        c[0](da)
        c[1](de)
        c[2](dr)
        self._set_alphadot(alphadot)
        if self._quiet:
            self._run_ic()
        else:
            with self.session():
                self._run_ic()
        self.n_evaluations += 1
        x = [g() for g in self._get]
        fx, fy, fz = x[0] + x[3], x[1] + x[4], x[2] + x[5]
        tl, tm, tn = self._torque
        mx, my, mz = x[6] + x[9] + tl, x[7] + x[10] + tm, x[8] + x[11] + tn
        F = (t00 * fx + t01 * fy + t02 * fz, t10 * fx + t11 * fy + t12 * fz, t20 * fx + t21 * fy + t22 * fz)
        M = (t00 * mx + t01 * my + t02 * mz, t10 * mx + t11 * my + t12 * mz, t20 * mx + t21 * my + t22 * mz)
        return F, M

    def rates(self, x, u, alphadot: float = 0.0) -> np.ndarray:
        """The five rates (p-dot, q-dot, r-dot, alpha-dot, beta-dot) of the module docstring.

        ``x`` = (p, q, r, dalpha, beta) (rad/s, rad; principal axes), ``u`` = (da, de, dr)
        rad from trim. ``alphadot`` is the alpha-dot the aerodynamics see (0 for the pseudosteady
        residual; :meth:`jacobian` varies it).
        """
        return np.array(self._rates(float(x[0]), float(x[1]), float(x[2]), float(x[3]), float(x[4]),
                                    float(u[0]), float(u[1]), float(u[2]), alphadot))

    def _rates(self, p, q, r, dal, b, da, de, dr, alphadot=0.0):
        """:meth:`rates` on floats, as a tuple (the inner loop of the differences)."""
        a = self._alpha0 + dal
        F, M = self.forces_moments(a, b, p, q, r, da, de, dr, alphadot)
        Ix, Iy, Iz = self._I
        mV = self._mV
        ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
        return ((M[0] + (Iy - Iz) * q * r) / Ix,
                (M[1] + (Iz - Ix) * p * r) / Iy,
                (M[2] + (Ix - Iy) * p * q) / Iz,
                q - (p * ca + r * sa) * sb / cb + (F[2] * ca - F[0] * sa) / (mV * cb) + self.weight_alpha,
                p * sa - r * ca + (-F[0] * ca * sb + F[1] * cb - F[2] * sa * sb) / mV)

    def residual_scale(self) -> np.ndarray:
        """Scales of the five rates (rad/s^2, rad/s): qbar S b / I and g / V, to make residuals scale-free."""
        tr = self.trim
        S = self._fdm["metrics/Sw-sqft"]
        return np.array([tr.qbar_psf * S * tr.span_ft / tr.I[0], tr.qbar_psf * S * tr.chord_ft / tr.I[1],
                         tr.qbar_psf * S * tr.span_ft / tr.I[2], tr.g_fps2 / tr.V_fps, tr.g_fps2 / tr.V_fps])

    # --- derivatives ---------------------------------------------------------------------------
    def steps(self) -> np.ndarray:
        """Finite-difference steps of the five states (rad/s for p, q, r; rad for dalpha, beta)."""
        tr = self.trim
        hp = JAC_STEPS["rate_hat"] * 2 * tr.V_fps / tr.span_ft
        hq = JAC_STEPS["rate_hat"] * 2 * tr.V_fps / tr.chord_ft
        return np.array([hp, hq, hp, JAC_STEPS["angle"], JAC_STEPS["angle"]])

    def jacobian_parts(self, x, u, controls: bool = False):
        """Central differences at (x, u): (A, b_alphadot[, B]).

        ``A`` (5, 5) = d rates / d x at alpha-dot = 0; ``b_alphadot`` (5,) = d rates / d(alpha-dot seen
        by the aerodynamics); with ``controls``, ``B`` (5, 3) = d rates / d(da, de, dr).
        """
        with self.session():
            return self._jacobian_parts(np.asarray(x, float), np.asarray(u, float), controls)

    def _jacobian_parts(self, x, u, controls):
        h = self.steps()
        A = np.empty((5, 5))
        for k in range(5):
            e = np.zeros(5)
            e[k] = h[k]
            A[:, k] = (self.rates(x + e, u) - self.rates(x - e, u)) / (2 * h[k])
        if self.reads_alphadot:
            had = JAC_STEPS["rate_hat"] * 2 * self.trim.V_fps / self.trim.chord_ft
            bad = (self.rates(x, u, had) - self.rates(x, u, -had)) / (2 * had)
        else:  # no aerodynamic function reads alpha-dot: its column is exactly zero
            bad = np.zeros(5)
        if not controls:
            return A, bad
        B = np.empty((5, 3))
        for k in range(3):
            e = np.zeros(3)
            e[k] = JAC_STEPS["angle"]
            B[:, k] = (self.rates(x, u + e) - self.rates(x, u - e)) / (2 * JAC_STEPS["angle"])
        return A, bad, B

    def forward_jacobian(self, x, u, f0=None):
        """Forward differences with the small steps :data:`FORWARD_STEPS`: (A (5, 5), b_alphadot (5,),
        d rates / d da (5,)), 6 evaluations (7 without ``f0``, the rates at (x, u)).

        For the continuation: the truncation error (~1e-6 relative) is far below what a tangent or an
        eigenvalue needs, and the steps are small enough that only points within ~1e-6 rad of a table
        breakpoint mix the slopes of its two sides.
        """
        x = np.asarray(x, float)
        u = np.asarray(u, float)
        with self.session():
            f0 = self.rates(x, u) if f0 is None else np.asarray(f0, float)
            tr = self.trim
            hp = FORWARD_STEPS["rate_hat"] * 2 * tr.V_fps / tr.span_ft
            hq = FORWARD_STEPS["rate_hat"] * 2 * tr.V_fps / tr.chord_ft
            ha = FORWARD_STEPS["angle"]
            p, q, r, dal, b = (float(v) for v in x)
            da, de, dr = (float(v) for v in u)
            f = self._rates
            cols = [f(p + hp, q, r, dal, b, da, de, dr), f(p, q + hq, r, dal, b, da, de, dr),
                    f(p, q, r + hp, dal, b, da, de, dr), f(p, q, r, dal + ha, b, da, de, dr),
                    f(p, q, r, dal, b + ha, da, de, dr)]
            A = (np.array(cols).T - f0[:, None]) / np.array([hp, hq, hp, ha, ha])[None, :]
            if self.reads_alphadot:
                bad = (np.array(f(p, q, r, dal, b, da, de, dr, hq)) - f0) / hq
            else:
                bad = np.zeros(5)
            dda = (np.array(f(p, q, r, dal, b, da + ha, de, dr)) - f0) / ha
        return A, bad, dda

    @staticmethod
    def stability_matrix(A: np.ndarray, b_alphadot: np.ndarray) -> np.ndarray:
        """The Jacobian of x-dot = f(x, alpha-dot) with alpha-dot = x-dot[3]: (I - b e_4^T)^-1 A.

        To first order x-dot = A x + b alpha-dot, and alpha-dot is the fourth component of x-dot,
        so (I - b e_4^T) x-dot = A x (the alpha-dot analogue of M_alphadot and z_alphadot in (A2), (A4)).
        """
        E = np.eye(5)
        E[:, 3] -= b_alphadot
        return np.linalg.solve(E, A)

    def jacobian(self, x, u) -> np.ndarray:
        """The stability matrix (5, 5) at (x, u): :meth:`stability_matrix` of :meth:`jacobian_parts`."""
        return self.stability_matrix(*self.jacobian_parts(x, u))

    def trim_state(self) -> np.ndarray:
        """(p, q, r, dalpha, beta) of the trim: zeros."""
        return np.zeros(5)

    def close(self) -> None:
        self._fdm = None


# --- checks of a construction ----------------------------------------------------------------------
#: The file's derivatives as entries of the full model's Jacobian parts at beta = 0 and zero rates:
#: name -> (matrix, row, column, kinematic part). ``matrix`` is "A" (states p, q, r, dalpha, beta),
#: "b" (alpha-dot seen by the aerodynamics) or "B" (da, de, dr); the kinematic part (a function of
#: alpha) is what the file's equations add to the derivative in that entry ((A4), (A5)).
DERIVATIVE_ENTRIES = {
    "L_beta": ("A", 0, 4, None), "L_p": ("A", 0, 0, None), "L_q": ("A", 0, 1, None), "L_r": ("A", 0, 2, None),
    "M_alpha": ("A", 1, 3, None), "M_q": ("A", 1, 1, None), "M_alphadot": ("b", 1, 0, None),
    "N_beta": ("A", 2, 4, None), "N_p": ("A", 2, 0, None), "N_q": ("A", 2, 1, None), "N_r": ("A", 2, 2, None),
    "z_alpha": ("A", 3, 3, None), "z_q": ("A", 3, 1, lambda a: 1.0), "z_alphadot": ("b", 3, 0, None),
    "y_beta": ("A", 4, 4, None), "y_p": ("A", 4, 0, math.sin), "y_r": ("A", 4, 2, lambda a: -math.cos(a)),
    "L_da": ("B", 0, 0, None), "N_da": ("B", 2, 0, None), "y_da": ("B", 4, 0, None),
    "M_de": ("B", 1, 1, None), "z_de": ("B", 3, 1, None),
    "L_dr": ("B", 0, 2, None), "N_dr": ("B", 2, 2, None), "y_dr": ("B", 4, 2, None),
}


@dataclass(frozen=True)
class DerivativeTable:
    """The full model's derivatives beside an airplane file's, at one principal-axis alpha.

    Attributes
    ----------
    alpha : principal-axis alpha, rad (beta = 0, zero rates and controls).
    names : derivative names of the airplane file (:data:`DERIVATIVE_ENTRIES`).
    full, file : (n,) the full model's central difference (steps :data:`JAC_STEPS`) and the file's value.
    relative : (n,) (full - file) / |file| (NaN where the file's value is 0).
    """

    alpha: float
    names: tuple
    full: np.ndarray
    file: np.ndarray
    relative: np.ndarray

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame({"derivative": self.names, "full_model": self.full, "file": self.file,
                             "relative": self.relative})


def derivative_table(model: FullModel, ap, alpha: float | None = None) -> DerivativeTable:
    """The Jacobian of ``model`` at ``alpha`` (default: trim), beta = 0 and zero rates, beside the
    derivatives of the airplane file ``ap`` there (its tables interpolated at that alpha)."""
    alpha = model.trim.alpha0 if alpha is None else float(alpha)
    A, b, B = model.jacobian_parts([0.0, 0.0, 0.0, alpha - model.trim.alpha0, 0.0], [0.0, 0.0, 0.0],
                                   controls=True)
    mats = {"A": A, "b": b[:, None], "B": B}
    d = ap.derivatives_at(alpha - ap.alpha0)
    names, full, fil = [], [], []
    for n, (m, i, j, kin) in DERIVATIVE_ENTRIES.items():
        names.append(n)
        full.append(mats[m][i, j] - (kin(alpha) if kin else 0.0))
        fil.append(float(getattr(d, n)))
    full, fil = np.array(full), np.array(fil)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(fil != 0.0, (full - fil) / np.abs(fil), np.nan)
    return DerivativeTable(alpha, tuple(names), full, fil, rel)


@dataclass(frozen=True)
class TrimCheck:
    """The trim state as a root of the full model's equations.

    Attributes
    ----------
    state : (5,) the trim (p, q, r, dalpha, beta) = 0, rad/s and rad.
    residual : (5,) the five rates there (rad/s^2, rad/s).
    scaled : (5,) ``residual`` over :meth:`FullModel.residual_scale` (dimensionless).
    jsbsim_accelerations : (3,) JSBSim's own angular accelerations of its trim, rotated to principal
        axes (rad/s^2): the first three residuals equal them (same moments, zero rates) when the
        aerodynamics read no alpha-dot; otherwise they differ by the alpha-dot terms of the trim's own
        tiny alpha-dot (do_trim leaves |w-dot| ~ 1e-4 ft/s^2), which the residual holds at 0.
    """

    state: np.ndarray
    residual: np.ndarray
    scaled: np.ndarray
    jsbsim_accelerations: np.ndarray


def trim_check(model: FullModel) -> TrimCheck:
    """The residual of the full model at its trim state, with JSBSim's trim accelerations beside it."""
    x0 = model.trim_state()
    res = model.rates(x0, (0.0, 0.0, 0.0))
    tr = model.native_trim
    acc = model.trim.T @ np.array([tr.pdot, tr.qdot, tr.rdot])
    return TrimCheck(x0, res, res / model.residual_scale(), acc)


@dataclass(frozen=True)
class ConstructionChecks:
    """What each construction of a full model reports: its trim as a root, and its Jacobian at trim beside
    the extracted file's derivatives (``derivatives`` is None without a file)."""

    trim: TrimCheck
    derivatives: DerivativeTable | None

    def to_text(self) -> str:
        t = self.trim
        lines = [f"trim residual (scaled by qbar S l / I, g / V): max {np.max(np.abs(t.scaled)):.2e}; "
                 f"p-, q-, r-dot {np.array2string(t.residual[:3], precision=3)} rad/s^2 against JSBSim's trim "
                 f"{np.array2string(t.jsbsim_accelerations, precision=3)}"]
        d = self.derivatives
        if d is not None:
            lines.append(f"{'derivative':<12} {'full model':>12} {'file':>12} {'relative':>9}   "
                         f"(alpha {math.degrees(d.alpha):.3f} deg)")
            for n, a, b, r in zip(d.names, d.full, d.file, d.relative):
                lines.append(f"{n:<12} {a:>12.5g} {b:>12.5g} {r:>+9.2%}" if np.isfinite(r) else
                             f"{n:<12} {a:>12.5g} {b:>12.5g} {'':>9}")
        return "\n".join(lines)


def construction_checks(model: FullModel, ap=None) -> ConstructionChecks:
    """:func:`trim_check` and, with the extracted airplane file ``ap``, :func:`derivative_table` at trim."""
    return ConstructionChecks(trim_check(model), derivative_table(model, ap) if ap is not None else None)

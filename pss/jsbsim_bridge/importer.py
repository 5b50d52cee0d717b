"""Extract a pss airplane file from a JSBSim aircraft (the wheel's or a user's own) at one flight condition.

Recipe (each step recorded in the file's provenance):

1. The open-loop variant of the model (:mod:`pss.jsbsim_bridge.native`, through its adapter:
   the shipped one of the f16, f104, F4N, f15, a given one, or else the generic adapter that
   :mod:`pss.jsbsim_bridge.surfaces` writes from the surfaces the aerodynamics read) is trimmed
   (``do_trim(1)``) at the altitude and Mach number, in level flight unless the trim options say
   otherwise (:class:`~pss.jsbsim_bridge.native.TrimOptions`: flight-path angle, a fixed throttle
   or full afterburner with the speed hold on, fuel, point masses; recorded in the provenance).
   Before JSBSim reads any of it, the aircraft's XML is checked (:mod:`pss.jsbsim_bridge.xml_safety`).
2. Inertia: ``get_mass_balance().get_J()`` after the trim (it includes fuel and pilot), rotated
   to principal axes. ``T`` (rows: the principal axes in JSBSim body coordinates, each pointing
   along the body axis it is closest to) maps body vectors to principal ones, ``v_p = T v_b``.
   The recorded angle ``eps`` is that of the principal x axis below the body x axis (toward +z
   body), so alpha_principal = alpha_body - eps and theta_principal = theta_body - eps at phi = 0.
3. Every force and moment comes from the model itself: a principal-axis state (alpha, beta,
   p, q, r) and controls are converted to body axes, set through ``ic/u,v,w-fps`` and
   ``ic/p,q,r-rad_sec`` with the trim status set, ``run_ic``, and the aerodynamic plus propulsive
   forces (``forces/fb{x,y,z}-{aero,prop}-lbs``) and moments (``moments/{l,m,n}-{aero,prop}-lbsft``)
   are read and rotated back with ``T``. The alpha-dot terms are held at zero through
   ``pss/alphadot-rad_sec`` (they would otherwise leak into M_q, M_alpha and M_de, because
   ``run_ic`` evaluates alpha-dot from the state) and differenced on their own (M_alphadot).
4. Per alpha of the grid (principal, absolute): z_alpha and M_alpha are secant slopes about trim
   (the Appendix-B convention of :mod:`pss.core.model.appendix_a`); every other derivative is a central
   difference at that alpha and beta = 0. The force terms are those of (A4) and (A5):
   Z = (F_z cos a - F_x sin a)/(m V) and Y = (-F_x cos a sin b + F_y cos b - F_z sin a sin b)/(m V).
5. A derivative whose values over the grid vary by more than :data:`VARIES` of its largest
   magnitude is written as an Appendix-B table (``{alpha_deg: [...], value: [...]}``); otherwise
   as its trim value. This includes the optional force rate terms of (A4), (A5):
   z_q = dZ/dq and z_alphadot = dZ/d(alpha-dot) of the alpha-dot force term, y_p = dY/dp and
   y_r = dY/dr of the beta-dot one (dimensionless); ``rate_terms=False`` zeroes them (for
   comparison), and they are then reported among the missing terms as before.

The checks (trim residual, inertia triangle inequality, step-size agreement, a 1 deg aileron and
elevator step against the original model, and the terms the equations cannot hold) are returned
in :class:`ImportResult` and summarised in the provenance.
"""

from __future__ import annotations

import hashlib
import json
import math
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..airplane_file import airplane_to_dict, parse_airplane, write_airplane_file
from ..core.model.airplane import G_FPS2, Airplane, AlphaTable, Derivatives, Geometry, check_inertia
from ..core.errors import PssError
from ..core.model.inputs import Schedule
from ..core.simulate.integrate import integrate_batch
from ..time_history import frame
from . import native as nv
from .common import quiet_jsbsim
from .surfaces import generic_adapter

#: Relative variation over the alpha grid above which a derivative becomes a table.
VARIES = 0.02
#: Steps of the central differences (principal axes): beta, controls, alpha-dot in rad; rates as
#: non-dimensional rates (p b/2V, q c/2V, r b/2V).
STEPS = {"beta": math.radians(1.0), "control": math.radians(0.5), "rate_hat": 0.005,
         "alphadot_hat": 0.005, "alpha_secant_min": math.radians(0.25)}
#: Products of inertia out of the plane of symmetry, relative to Iy, above which the import warns.
ASYMMETRY = 0.01
#: A missing term is reported as significant above this relative size.
SIGNIFICANT = 0.05


class ImportCheckError(PssError, ValueError):
    """The shipped model cannot be imported (e.g. non-physical inertia); the message says why."""


class ImportRefused(PssError, ValueError):
    """JSBSim cannot load or initialise the aircraft; the message carries JSBSim's reason."""


@dataclass
class Check:
    name: str
    value: float
    limit: float
    ok: bool
    detail: str = ""


@dataclass
class ImportResult:
    airplane: Airplane
    data: dict
    checks: list[Check]
    missing_terms: dict[str, dict]
    warnings: list[str]
    root: Path
    adapter: nv.Adapter
    trim: nv.NativeTrim
    T: np.ndarray
    eps_rad: float
    seconds: float
    rate_terms: dict = field(default_factory=dict)  # the held z_q, y_p, y_r, z_alphadot at trim, with sizes
    grid_values: dict = field(default_factory=dict)

    @property
    def source(self) -> dict:
        return json.loads(self.data["provenance"].split("jsbsim-source: ", 1)[1].splitlines()[0])


def principal_axes(J: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(I (3,), T (3, 3), eps): principal inertias, body-to-principal rotation, x-axis angle (rad).

    The axes are those of the airplane's plane of symmetry, as the equations of Appendix A assume:
    the products Ixy and Iyz that break the symmetry (a pilot or a tank off the centre line) are
    dropped (:func:`asymmetric_products` gives their size), so the principal y axis is the body y
    axis and T is a rotation about it by ``eps``. Rows of T point along the body axis each is
    closest to (positive diagonal), det T = +1.

    Parameters
    ----------
    J : inertia tensor in JSBSim body axes, slug ft^2 (``get_mass_balance().get_J()``).

    Returns
    -------
    I : principal inertias (Ix, Iy, Iz), slug ft^2.
    T : body-to-principal rotation, ``v_p = T v_b``.
    eps : angle of the principal x axis below the body x axis (toward +z body), rad.
    """
    J = np.asarray(J, float)
    Jsym = J.copy()
    Jsym[0, 1] = Jsym[1, 0] = Jsym[1, 2] = Jsym[2, 1] = 0.0
    w, V = np.linalg.eigh(Jsym)
    order = [int(np.argmax(np.abs(V[k, :]))) for k in range(3)]
    if sorted(order) != [0, 1, 2]:
        raise ImportCheckError(f"the principal axes of the inertia tensor {J.tolist()} are not near the body axes")
    T = np.array([V[:, order[k]] * np.sign(V[k, order[k]]) for k in range(3)])
    if np.linalg.det(T) < 0:  # cannot happen with positive diagonal for a near-identity rotation
        raise ImportCheckError("principal-axis rotation is improper")
    I = np.array([w[order[k]] for k in range(3)])
    eps = math.atan2(T[0, 2], T[0, 0])  # principal x = (cos eps, 0, sin eps) in body axes
    return I, T, eps


def asymmetric_products(J: np.ndarray) -> float:
    """max(|Ixy|, |Iyz|) / Iy of the inertia tensor ``J``: the asymmetry :func:`principal_axes` drops."""
    J = np.asarray(J, float)
    return float(max(abs(J[0, 1]), abs(J[1, 2])) / J[1, 1])


class _Probe:
    """Forces and moments of the trimmed open-loop variant at a principal-axis state."""

    def __init__(self, fdm, trim: nv.NativeTrim, T: np.ndarray, V: float, mass: float):
        self.fdm, self.trim, self.T, self.V, self.m = fdm, trim, T, V, mass
        self.n = 0
        pm = fdm.get_property_manager()
        # a model without engines (a glider) has no forces/*-prop-* nodes: those read as 0
        self._get = [pm.get_node(p).get_double_value if pm.hasNode(p) else (lambda: 0.0) for p in (
            "forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs",
            "forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs",
            "moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft",
            "moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft")]

    def __call__(self, alpha, beta=0.0, p=0.0, q=0.0, r=0.0, da=0.0, de=0.0, dr=0.0, alphadot=0.0, V=None):
        """(F_p (3,), M_p (3,)) in principal axes, lb and lb ft."""
        V = self.V if V is None else V
        v_p = V * np.array([math.cos(alpha) * math.cos(beta), math.sin(beta), math.sin(alpha) * math.cos(beta)])
        u, v, w = self.T.T @ v_p
        pb, qb, rb = self.T.T @ np.array([p, q, r])
        fdm = self.fdm
        fdm[nv.ALPHADOT_GAIN_PROP] = 0.0
        fdm[nv.ALPHADOT_BIAS_PROP] = alphadot
        nv.restore_trim(fdm, self.trim, (da, de, dr), {
            "ic/u-fps": u, "ic/v-fps": v, "ic/w-fps": w, "ic/p-rad_sec": pb, "ic/q-rad_sec": qb,
            "ic/r-rad_sec": rb})
        self.n += 1
        x = [g() for g in self._get]
        F = np.array(x[0:3]) + np.array(x[3:6])
        # the turboprops' torque, which JSBSim computes only when it steps (constant, at its trim value)
        M = np.array(x[6:9]) + np.array(x[9:12]) + np.array(self.trim.engine_torque_lbsft)
        return self.T @ F, self.T @ M

    def ZY(self, alpha, beta, F):
        """(A4)/(A5) force terms, 1/s: Z = alpha-dot part, Y = beta-dot part (divided by m V)."""
        Fx, Fy, Fz = F
        mv = self.m * self.V
        Z = (Fz * math.cos(alpha) - Fx * math.sin(alpha)) / (mv * math.cos(beta))
        Y = (-Fx * math.cos(alpha) * math.sin(beta) + Fy * math.cos(beta) - Fz * math.sin(alpha) * math.sin(beta)) / mv
        return Z, Y


def _parse_grid(alpha_deg) -> np.ndarray:
    if isinstance(alpha_deg, str):
        parts = alpha_deg.split(":")
        if len(parts) != 3:
            raise ImportRefused(f"--alpha-deg must be LO:HI:STEP in degrees, got {alpha_deg!r}")
        try:
            lo, hi, st = (float(x) for x in parts)
        except ValueError:
            raise ImportRefused(f"--alpha-deg must be LO:HI:STEP in degrees, got {alpha_deg!r}") from None
    else:
        lo, hi, st = (float(x) for x in alpha_deg)
    if not (st > 0 and hi > lo and math.isfinite(lo) and math.isfinite(hi)):
        raise ImportRefused(f"alpha grid must have LO < HI and STEP > 0, got {alpha_deg!r}")
    n = int(math.floor((hi - lo) / st + 1e-9)) + 1
    if n < 2 or n > 400:
        raise ImportRefused(f"alpha grid {alpha_deg!r} gives {n} points (2 .. 400 allowed)")
    return lo + st * np.arange(n)


def _local(probe: _Probe, a: float, I: np.ndarray, h: dict, b: float, c: float, a0: float, F0, M0, Z0):
    """Every derivative at principal alpha ``a`` (dict name -> value), plus diagnostics."""
    V = probe.V
    Ix, Iy, Iz = I
    out = {}
    Fa, Ma = probe(a)
    Za, Ya = probe.ZY(a, 0.0, Fa)

    def diff(key, hstep, **kw):
        Fp, Mp = probe(a, **{key: hstep}, **kw)
        Fm, Mm = probe(a, **{key: -hstep}, **kw)
        bb = kw.get("beta", 0.0)
        Zp, Yp = probe.ZY(a, hstep if key == "beta" else bb, Fp)
        Zm, Ym = probe.ZY(a, -hstep if key == "beta" else bb, Fm)
        return ((Mp - Mm) / (2 * hstep), (Zp - Zm) / (2 * hstep), (Yp - Ym) / (2 * hstep),
                (Mp + Mm - 2 * Ma) / hstep ** 2, (Zp + Zm - 2 * Za) / hstep ** 2)

    # secant slopes about trim (z_alpha, M_alpha); the local slope where alpha is close to alpha0
    if abs(a - a0) >= h["alpha_secant_min"]:
        out["M_alpha"] = (Ma[1] - M0[1]) / (a - a0) / Iy
        out["z_alpha"] = (Za - Z0) / (a - a0)
    else:
        ha = h["alpha_secant_min"]
        Fp, Mp = probe(a + ha)
        Fm, Mm = probe(a - ha)
        out["M_alpha"] = (Mp[1] - Mm[1]) / (2 * ha) / Iy
        out["z_alpha"] = (probe.ZY(a + ha, 0, Fp)[0] - probe.ZY(a - ha, 0, Fm)[0]) / (2 * ha)
    dM, dZ, dY, d2M, d2Z = diff("beta", h["beta"])
    out.update(L_beta=dM[0] / Ix, N_beta=dM[2] / Iz, y_beta=dY, _M_beta2=d2M[1] / Iy, _z_beta2=d2Z)
    hp, hq = h["rate_hat"] * 2 * V / b, h["rate_hat"] * 2 * V / c
    dM, dZ, dY, _, _ = diff("p", hp)
    out.update(L_p=dM[0] / Ix, N_p=dM[2] / Iz, y_p=dY, _M_p=dM[1] / Iy)
    dM, dZ, dY, _, _ = diff("q", hq)
    out.update(L_q=dM[0] / Ix, M_q=dM[1] / Iy, N_q=dM[2] / Iz, z_q=dZ)
    dM, dZ, dY, _, _ = diff("r", hp)
    out.update(L_r=dM[0] / Ix, N_r=dM[2] / Iz, y_r=dY, _M_r=dM[1] / Iy)
    hc = h["control"]
    dM, dZ, dY, d2M, d2Z = diff("da", hc)
    out.update(L_da=dM[0] / Ix, N_da=dM[2] / Iz, y_da=dY, z_da=dZ, M_da=dM[1] / Iy, _z_da2=d2Z, _M_da2=d2M[1] / Iy)
    dM, dZ, dY, _, _ = diff("de", hc)
    out.update(M_de=dM[1] / Iy, z_de=dZ, _L_de=dM[0] / Ix)
    dM, dZ, dY, _, _ = diff("dr", hc)
    out.update(L_dr=dM[0] / Ix, N_dr=dM[2] / Iz, y_dr=dY, _M_dr=dM[1] / Iy)
    had = h["alphadot_hat"] * 2 * V / c
    dM, dZ, _, _, _ = diff("alphadot", had)
    out.update(M_alphadot=dM[1] / Iy, z_alphadot=dZ)
    return out


#: The equations' derivatives, and the extra terms measured for the report.
EXTRA_TERMS = ("z_q", "y_p", "y_r", "z_alphadot", "z_da", "M_da")
#: The optional force rate terms of (A4), (A5) that the equations hold beyond the paper's.
RATE_TERMS = ("z_q", "y_p", "y_r", "z_alphadot")


def import_jsbsim(aircraft: str, altitude_ft: float, mach: float, *, adapter=None, alpha_deg="-10:40:2",
                  out: str | Path | None = None, root_dir: str | Path | None = None, step_checks: bool = True,
                  name: str | None = None, linear: bool = False, rate_terms: bool = True,
                  jsbsim_root: str | Path | None = None, generic: bool = False, surface_deg: dict | None = None,
                  set_props: dict | None = None, trim: nv.TrimOptions | None = None,
                  glide: bool = False) -> ImportResult:
    """Trim a JSBSim aircraft and extract its pss airplane file (see the module docstring).

    Parameters
    ----------
    aircraft : JSBSim aircraft name (``f16``); the adapter of that name is used unless ``adapter``;
        an aircraft without a shipped adapter (or ``generic``, or one of ``jsbsim_root``) goes
        through its generic adapter (:mod:`pss.jsbsim_bridge.surfaces`).
    altitude_ft, mach : the flight condition (level flight unless ``trim`` says otherwise).
    adapter : adapter name or YAML path (default: the shipped adapter named ``aircraft``).
    alpha_deg : "LO:HI:STEP" (deg, principal-axis alpha) or a 3-tuple: the Appendix-B grid.
    out : airplane YAML to write (nothing is written when None). The private JSBSim root goes
        to ``root_dir`` (default: ``jsbsim_root`` beside ``out``, or a temporary folder).
    step_checks : run the 1 deg aileron and elevator steps against the original model.
    linear : write every derivative at its trim value (no tables), for comparison.
    rate_terms : write the measured z_q, y_p, y_r, z_alphadot (default); ``False`` writes them as 0
        (the equations of the paper, for comparison) and warns about them as missing terms.
    jsbsim_root : a user's own JSBSim root (``aircraft/``, ``engine/``, ``systems/``); default the wheel's.
    generic : use the generic adapter even where a shipped one exists.
    surface_deg : generic adapter: property -> (min, max) deg, for surfaces whose range no FCS states.
    set_props : generic adapter: property -> value set after loading (inputs FlightGear provides).
    trim : :class:`~pss.jsbsim_bridge.native.TrimOptions` (flight-path angle, throttle, fuel, payload).
    root_dir : folder for the private JSBSim root the import writes (the adapter's open-loop
        variant); default ``jsbsim_root`` beside ``out``, or a temporary folder.
    name : name of the airplane in the written file (default ``jsbsim_<aircraft>_h<ft>_M<mach>``).
    glide : trim descending at the flight-path angle where the speed hold carries nothing
        (:func:`glide_trim`; gliders), starting from ``trim.gamma_deg``; the angle found is recorded
        as the trim's ``gamma_deg``.

    Returns
    -------
    ImportResult
        ``airplane`` (the extracted :class:`~pss.core.model.airplane.Airplane`: principal axes, radians,
        Appendix-B tables in alpha), ``data`` (the file's contents as written), ``checks`` (trim
        residual, rigid-body and step checks, each with its measured value and limit), ``missing_terms``
        (what the equations cannot hold, with its size against its reference), ``warnings``, ``root``
        (the private JSBSim root), ``adapter``, ``trim`` (the native trim state), ``T`` (body-to-principal
        rotation), ``eps_rad`` (the principal x axis' angle), ``seconds`` (wall time of the import),
        ``rate_terms`` and ``grid_values``.

    Raises
    ------
    ImportRefused
        A :class:`~pss.core.errors.PssError`: the aircraft, its condition or its options cannot be
        imported (the message says why and what would help); ``TrimError`` names the axis that failed.
    """
    import jsbsim

    t_start = time.perf_counter()
    if not (isinstance(altitude_ft, (int, float)) and math.isfinite(altitude_ft) and -1000 <= altitude_ft <= 100000):
        raise ImportRefused(f"altitude_ft must be a number of feet between -1000 and 100000, got {altitude_ft!r}")
    if not (isinstance(mach, (int, float)) and 0.01 <= mach < 5):
        raise ImportRefused(f"mach must be from 0.01 to below 5, got {mach!r}")
    grid_deg = _parse_grid(alpha_deg)
    options = trim if trim is not None else nv.TrimOptions()
    if root_dir is None:
        root_dir = Path(out).resolve().parent if out is not None else Path(tempfile.mkdtemp(prefix="pss-import-"))
    ad, root, warns = open_loop_root(aircraft, float(altitude_ft), float(mach), root_dir, adapter=adapter,
                                     jsbsim_root=jsbsim_root, generic=generic, surface_deg=surface_deg,
                                     set_props=set_props)
    checks: list[Check] = []
    with quiet_jsbsim() as log:
        fdm = nv.build_native_fdm(ad, root, log=log)
        if glide:
            trim, options, held = glide_trim(fdm, ad, float(altitude_ft), float(mach), options)
            warns.append(f"glide: trimmed at the flight-path angle {options.gamma_deg:.3f} deg, where the speed hold "
                         f"carries {held:.3g} lb (throttle fixed at {options.throttle:g})")
        else:
            trim = nv.trim_native(fdm, ad, float(altitude_ft), float(mach), options)
        fdm.set_trim_status(True)
        J = nv.inertia_tensor(fdm)
        I, T, eps = principal_axes(J)
        why = check_inertia(*I)
        if why:
            raise ImportCheckError(f"{aircraft}: principal inertias Ix={I[0]:.1f}, Iy={I[1]:.1f}, Iz={I[2]:.1f} "
                                   f"slug ft^2: {why}; the shipped model is not a rigid body")
        mass = fdm["inertia/mass-slugs"]
        S, b, c = fdm["metrics/Sw-sqft"], fdm["metrics/bw-ft"], fdm["metrics/cbarw-ft"]
        V = trim.vt_fps
        probe = _Probe(fdm, trim, T, V, mass)
        a0 = trim.alpha_body_rad - eps
        th0 = trim.theta_rad - eps
        F0, M0 = probe(a0)
        Z0, Y0 = probe.ZY(a0, 0.0, F0)
        g_h = fdm["accelerations/gravity-ft_sec2"]
        # trim residuals of the pss model at q = 0: alpha-dot force+gravity, pitch moment; the weight
        # term of the exact wind-axis alpha-dot at phi = beta = 0 is (g/V)(cos theta cos alpha +
        # sin theta sin alpha) = (g/V) cos(theta0 - alpha0), the cosine of the flight-path angle
        res_z = Z0 + g_h / V * math.cos(th0 - a0)
        res_m = M0[1] / I[1]
        res_l, res_n = M0[0] / I[0], M0[2] / I[2]
        checks.append(Check("trim: JSBSim accelerations (max |udot|,|wdot| ft/s^2)",
                            max(abs(trim.udot), abs(trim.wdot)), 0.01, max(abs(trim.udot), abs(trim.wdot)) <= 0.01,
                            f"pdot {trim.pdot:.2e}, qdot {trim.qdot:.2e}, rdot {trim.rdot:.2e} rad/s^2"))
        rmax = max(abs(res_z), abs(res_m), abs(res_l), abs(res_n))
        checks.append(Check("trim: pss residual at q = 0 (max of alpha-dot 1/s, moments/I rad/s^2)", rmax, 1e-3,
                            rmax <= 1e-3, f"alpha-dot {res_z:.2e}, M/Iy {res_m:.2e}, L/Ix {res_l:.2e}, N/Iz {res_n:.2e}"))
        if trim.engines_settled:
            # turboprops: the thrust the trim holds against the engine's own steady state at the
            # trimmed state (nv.settle_engines: airframe frozen, engines stepped); JSBSim's trim
            # spins them to a steady state with 0.5 s steps, which a governed propeller can miss
            rel = max(abs(c - b) / max(abs(b), 1.0) for a, b, c in trim.engines_settled.values())
            tq = trim.engine_torque_lbsft
            checks.append(Check("trim: turboprop thrust at trim vs its own steady state there (relative)", rel, 0.01,
                                rel <= 0.01, "; ".join(
                                    f"engine {i}: {c:.1f} lb at trim, {b:.1f} lb settled {nv.SETTLE_S:g} s (first "
                                    f"trim {a:.1f} lb)" for i, (a, b, c) in trim.engines_settled.items())
                                + f"; torque held at a zero time step l {tq[0]:.1f}, m {tq[1]:.1f}, n {tq[2]:.1f} lb ft"))
        asym = asymmetric_products(J)
        if asym > ASYMMETRY:
            warns.append(f"inertia: products Ixy {-J[0, 1]:.1f}, Iyz {-J[1, 2]:.1f} slug ft^2 ({asym:.1%} of Iy) break "
                         "the plane of symmetry that the equations assume; they are dropped")
        tri = min(I[0] + I[1] - I[2], I[1] + I[2] - I[0], I[2] + I[0] - I[1]) / max(I)
        checks.append(Check("inertia: triangle margin min(Ix+Iy-Iz, ...)/max(I)", tri, 0.0, tri > 0,
                            f"Ix {I[0]:.1f}, Iy {I[1]:.1f}, Iz {I[2]:.1f} slug ft^2 (XML/J: Ixx {J[0, 0]:.1f}, "
                            f"Ixz {-J[0, 2]:.1f}); eps {math.degrees(eps):+.4f} deg; dropped products max(|Ixy|, "
                            f"|Iyz|)/Iy {asym:.2%}"))
        grid = np.radians(grid_deg)
        rows = [_local(probe, float(a), I, STEPS, b, c, a0, F0, M0, Z0) for a in grid]
        at0 = _local(probe, a0, I, STEPS, b, c, a0, F0, M0, Z0)
        # step-size agreement at trim: halve every step
        half = {k: (v / 2 if k != "alpha_secant_min" else v) for k, v in STEPS.items()}
        at0h = _local(probe, a0, I, half, b, c, a0, F0, M0, Z0)
        key = [n for n in Derivatives.__dataclass_fields__ if n not in ("L_q", "N_q")]
        scale = {n: max(abs(at0[n]), 1e-12) for n in key}
        worst = max(key, key=lambda n: abs(at0[n] - at0h[n]) / scale[n] if abs(at0[n]) > 1e-9 else 0.0)
        agree = abs(at0[worst] - at0h[worst]) / scale[worst]
        checks.append(Check("steps: worst relative change when every step is halved", agree, 0.01, agree <= 0.01,
                            f"{worst}: {at0[worst]:.6g} vs {at0h[worst]:.6g}"))
        # beta nonlinearity: 5 deg secant vs slope, at trim
        b5 = math.radians(5.0)
        Fb, Mb = probe(a0, beta=b5)
        Fbm, Mbm = probe(a0, beta=-b5)
        Zb, Yb = probe.ZY(a0, b5, Fb)
        Zbm, Ybm = probe.ZY(a0, -b5, Fbm)
        beta_nl = {
            "L_beta": ((Mb[0] - Mbm[0]) / (2 * b5) / I[0]) / at0["L_beta"] - 1,
            "N_beta": ((Mb[2] - Mbm[2]) / (2 * b5) / I[2]) / at0["N_beta"] - 1,
            "y_beta": ((Yb - Ybm) / (2 * b5)) / at0["y_beta"] - 1,
            "M(beta)": ((Mb[1] + Mbm[1]) / 2 - M0[1]) / I[1] / (at0["M_de"] * math.radians(1.0)),
            "z(beta)": ((Zb + Zbm) / 2 - Z0) / (at0["z_alpha"] * math.radians(1.0)),
        }
        # Mach dependence: derivatives at V (1 +- 5%), same air, scaled to the trim qbar
        mach_dep = {}
        for sgn in (+1, -1):
            Vx = V * (1 + sgn * 0.05)
            pr = _Probe(fdm, trim, T, Vx, mass)
            pr.V = Vx
            dl = _local(pr, a0, I, STEPS, b, c, a0, *pr(a0), pr.ZY(a0, 0, pr(a0)[0])[0])
            for n in ("L_da", "L_beta", "N_beta", "M_alpha", "M_de"):  # all proportional to qbar
                q_ratio = (Vx / V) ** 2
                mach_dep.setdefault(n, []).append(dl[n] / q_ratio)
        mach_rel = {n: (v[0] - v[1]) / (2 * 0.05 * mach) / at0[n] * 0.1 if abs(at0[n]) > 1e-12 else 0.0
                    for n, v in mach_dep.items()}  # relative change per 0.1 Mach (qbar held)
        n_probe = probe.n
        version = jsbsim.__version__
    # assemble
    names = list(Derivatives.__dataclass_fields__)
    derivs: dict = {}
    tables = []
    vals = {n: np.array([r[n] for r in rows]) for n in list(rows[0])}
    for n in names:
        v = vals[n]
        if n in RATE_TERMS and not rate_terms:
            derivs[n] = 0.0
            continue
        big = float(np.max(np.abs(v)))
        if big < 1e-9:  # numerical zero (e.g. L_q of a symmetric model, M_alphadot of the f16)
            derivs[n] = 0.0
            continue
        if not linear and big > 0 and (v.max() - v.min()) > VARIES * big:
            derivs[n] = AlphaTable(tuple(grid), tuple(float(x) for x in v))
            tables.append(n)
        else:
            derivs[n] = float(at0[n])
    if not at0["L_da"] > 0:
        raise nv.AdapterError(f"{ad.source}: L_da = {at0['L_da']:.4g} at trim; pss needs L_da > 0 for da > 0: "
                              "flip the sign of the aileron gain")
    if not at0["M_de"] < 0:
        raise nv.AdapterError(f"{ad.source}: M_de = {at0['M_de']:.4g} at trim; pss needs M_de < 0 (de > 0 "
                              "pitch-down): flip the sign of the elevator gain")
    # missing terms: sizes relative to the term of the equations they would join
    sa, ca = math.sin(a0), math.cos(a0)
    # the rate terms, sized against the kinematic term of the equation they join; held in the file
    # unless rate_terms is False
    rate_sizes = {
        "z_q": dict(value=at0["z_q"], relative=abs(at0["z_q"]), against="the q of alpha-dot = q + ... (1)"),
        "y_p": dict(value=at0["y_p"], relative=abs(at0["y_p"]) / max(abs(sa), 0.05),
                    against="the kinematic p sin(alpha0) of (A5)"),
        "y_r": dict(value=at0["y_r"], relative=abs(at0["y_r"]) / ca, against="the kinematic -r cos(alpha0) of (A5)"),
        "z_alphadot": dict(value=at0["z_alphadot"], relative=abs(at0["z_alphadot"]),
                           against="alpha-dot itself (1 - z_alphadot scales it)"),
    }
    missing = {
        **({} if rate_terms else rate_sizes),
        "aileron-to-lift z_da": dict(value=at0["z_da"], relative=abs(at0["z_da"]) / max(abs(at0["z_de"]), 1e-9),
                                     against="z_de"),
        "aileron-to-pitch M_da": dict(value=at0["M_da"], relative=abs(at0["M_da"]) / abs(at0["M_de"]), against="M_de"),
        # pitch from roll and yaw rates (a rotary engine's or propeller's gyroscopic moment): the
        # pitch equation of (A2) holds only M_q and the inertial coupling
        "roll-rate-to-pitch M_p": dict(value=at0["_M_p"], relative=abs(at0["_M_p"]) / max(abs(at0["M_q"]), 1e-12),
                                       against="M_q"),
        "yaw-rate-to-pitch M_r": dict(value=at0["_M_r"], relative=abs(at0["_M_r"]) / max(abs(at0["M_q"]), 1e-12),
                                      against="M_q"),
    }
    for k, v in beta_nl.items():
        missing[f"beta nonlinearity {k}"] = dict(
            value=v, relative=abs(v),
            against=("5 deg secant / slope - 1" if not k.endswith(")") else
                     "the even part at 5 deg of sideslip, in units of 1 deg of elevator (M) or alpha (z)"))
    for k, v in mach_rel.items():
        missing[f"Mach dependence {k}"] = dict(value=v, relative=abs(v),
                                               against="relative change per 0.1 Mach at the trim qbar")
    sig = {k: v for k, v in missing.items() if v["relative"] > SIGNIFICANT}
    if sig:
        warns.append("terms the equations cannot hold (relative size > "
                     f"{SIGNIFICANT:g}): " + "; ".join(f"{k} = {v['value']:.4g} ({v['relative']:.1%} of {v['against']})"
                                                       for k, v in sig.items()))
    if ad.is_experiment:
        warns.append(experiment_warning(ad, altitude_ft, mach))
    airplane_name = name or f"jsbsim_{aircraft}_h{int(round(altitude_ft))}_M{mach:g}".replace(".", "p")
    src = dict(aircraft=aircraft, altitude_ft=float(altitude_ft), mach=float(mach), adapter=str(Path(ad.source).resolve()),
               adapter_sha256=hashlib.sha256(Path(ad.source).read_bytes()).hexdigest()[:16],
               jsbsim=version, eps_rad=eps, T=T.tolist())
    if not options.is_default:
        src["trim"] = options.to_dict()
    ap = Airplane(
        name=airplane_name,
        title=f"JSBSim {aircraft} at {altitude_ft:g} ft, Mach {mach:g} (imported from the shipped model)",
        provenance="",
        speed_fps=V, qbar_psf=trim.qbar_psf, alpha0=a0, theta0=th0, Ix=float(I[0]), Iy=float(I[1]), Iz=float(I[2]),
        derivatives=Derivatives(**derivs),
        geometry=Geometry(wing_area_ft2=S, span_ft=b, chord_ft=c, weight_lb=mass * G_FPS2))
    result = ImportResult(airplane=ap, data={}, checks=checks, missing_terms=missing, warnings=warns, root=root,
                          adapter=ad, trim=trim, T=T, eps_rad=eps, seconds=0.0, rate_terms=rate_sizes if rate_terms else {},
                          grid_values={"alpha_deg": grid_deg.tolist(), **{k: v.tolist() for k, v in vals.items()}})
    if step_checks:
        for row in step_check(result):
            checks.append(row)
    seconds = time.perf_counter() - t_start
    result.seconds = seconds
    prov = _provenance(result, src, grid_deg, tables, n_probe, linear)

    result.airplane = replace(ap, provenance=prov)

    result.data = airplane_to_dict(result.airplane)
    parse_airplane(result.data, f"<import of {aircraft}>")  # the schema accepts what we write
    if out is not None:
        write_airplane_yaml(result.data, out, header=f"Imported from JSBSim's {aircraft} by `pss import-jsbsim "
                                                     f"{aircraft} --altitude-ft {altitude_ft:g} --mach {mach:g}`; "
                                                     "do not edit by hand (see provenance).")
    return result


def open_loop_root(aircraft: str, altitude_ft: float, mach: float, root_dir: str | Path, *, adapter=None,
                   jsbsim_root: str | Path | None = None, generic: bool = False, surface_deg: dict | None = None,
                   set_props: dict | None = None) -> tuple[nv.Adapter, Path, list[str]]:
    """The adapter of ``aircraft`` (shipped, given, or generic) and its open-loop JSBSim root.

    The first step of :func:`import_jsbsim`, as a plain function for whoever evaluates the original
    model (``nv.build_native_fdm(adapter, root)`` then ``nv.trim_native(fdm, adapter, h, M, options)``
    gives the trimmed open-loop model). Parameters as in :func:`import_jsbsim`; ``root_dir`` is the
    folder that receives ``jsbsim_root/``. Returns (adapter, root, warnings of the generic adapter).
    """
    warns: list[str] = []
    if adapter is None and (generic or jsbsim_root is not None or aircraft not in nv.adapter_names()):
        # the six axes and the XML first, then the surfaces; the probe's model gives the inertia,
        # checked before anything is trimmed (a clear error for the A4)
        path, gen_warns, J = generic_adapter(aircraft, float(altitude_ft), float(mach), root_dir, root=jsbsim_root,
                                             surface_deg=surface_deg, set_props=set_props)
        require_rigid_body(aircraft, J)
        warns += gen_warns
        adapter = path
    elif surface_deg or set_props:
        raise nv.AdapterError(f"{aircraft}: --surface-deg and --set belong to the generic adapter; with an adapter "
                              "file, state surfaces and init_properties in it")
    ad = nv.load_adapter(adapter if adapter is not None else aircraft)
    if ad.aircraft != aircraft:
        raise nv.AdapterError(f"{ad.source}: the adapter is for {ad.aircraft!r}, not {aircraft!r}")
    return ad, nv.write_private_root(ad, root_dir), warns


#: A reset file is a flight condition when it starts this high above its terrain (ft) and this fast (ft/s).
AIRBORNE_AGL_FT = 100.0
AIRBORNE_SPEED_FPS = 10.0
_SPEED_UNITS = {"FT/SEC": 1.0, "FT/S": 1.0, "KTS": 1.6878098571, "M/SEC": 3.280839895, "M/S": 3.280839895}
_LENGTH_UNITS = {"FT": 1.0, "M": 3.280839895, "IN": 1.0 / 12.0}


def isa(h_ft: float) -> tuple[float, float]:
    """(temperature R, pressure psf) of the 1976 standard atmosphere up to 104,987 ft (its first three
    layers), at the geometric altitude ``h_ft`` (converted to geopotential, as JSBSim does)."""
    r_earth = 20855531.5  # ft, the US 1976 standard's Earth radius
    h = r_earth * h_ft / (r_earth + h_ft)
    if h <= 36089.24:
        T = 518.67 - 0.00356616 * h
        return T, 2116.22 * (T / 518.67) ** 5.2559
    if h <= 65616.8:
        return 389.97, 472.68 * math.exp(-(h - 36089.24) / 20805.8)
    T = 389.97 + 0.000548640 * (h - 65616.8)
    return T, 114.345 * (T / 389.97) ** -34.1632


def _mach_of(v_fps: float, h_ft: float, calibrated: bool = False) -> float:
    T, p = isa(h_ft)
    a = math.sqrt(1.4 * 1716.49 * T)
    if not calibrated:
        return v_fps / a
    a0, p0 = math.sqrt(1.4 * 1716.49 * 518.67), 2116.22
    qc = p0 * ((1 + 0.2 * (v_fps / a0) ** 2) ** 3.5 - 1)  # subsonic pitot relation
    return math.sqrt(5 * ((qc / p + 1) ** (2 / 7) - 1))


def reset_conditions(aircraft: str, root: str | Path | None = None) -> list[tuple[str, float, float]]:
    """The flight conditions of the aircraft's own reset files (``reset*.xml`` in its folder).

    Each file is read with the XML check of :mod:`pss.jsbsim_bridge.xml_safety`; JSBSim's version-1
    keys are taken as JSBSim takes them: ``altitude`` (or ``altitudeAGL``) above the terrain
    ``elevation``, or ``altitudeMSL``; the speed from ``ubody``/``vbody``/``wbody``, ``vt``, ``vc``
    (calibrated, through the standard atmosphere) or ``mach``. A file is kept when it starts
    :data:`AIRBORNE_AGL_FT` above the terrain and faster than :data:`AIRBORNE_SPEED_FPS`.

    Parameters
    ----------
    aircraft : the aircraft folder name.
    root : the JSBSim root (default: the wheel's).

    Returns
    -------
    [(file name, altitude ft above sea level, Mach number), ...] in file-name order.
    """
    from .xml_safety import parse_safely

    jroot = Path(root).resolve() if root is not None else nv.shipped_root()
    folder = jroot / "aircraft" / aircraft
    out = []
    for f in sorted(folder.glob("reset*.xml")):
        tree = parse_safely(f, what=str(f.relative_to(jroot)))

        def val(tag, units, default_unit):
            el = tree.find(tag)
            if el is None or not (el.text or "").strip():
                return None
            try:
                x = float(el.text.strip())
            except ValueError:
                return None
            return x * units.get((el.get("unit") or default_unit).upper(), float("nan"))

        elev = val("elevation", _LENGTH_UNITS, "FT") or 0.0
        msl = val("altitudeMSL", _LENGTH_UNITS, "FT")
        agl = val("altitude", _LENGTH_UNITS, "FT")
        agl = val("altitudeAGL", _LENGTH_UNITS, "FT") if agl is None else agl
        if msl is not None:
            h, agl = msl, msl - elev
        elif agl is not None:
            h = agl + elev
        else:
            continue
        uvw = [val(k, _SPEED_UNITS, "FT/SEC") for k in ("ubody", "vbody", "wbody")]
        mach = val("mach", {"": 1.0}, "")
        if mach is None:
            vc, vt = val("vc", _SPEED_UNITS, "KTS"), val("vt", _SPEED_UNITS, "KTS")
            if vc is not None:
                mach = _mach_of(vc, h, calibrated=True)
            elif vt is not None:
                mach = _mach_of(vt, h)
            elif uvw[0] is not None:
                mach = _mach_of(math.sqrt(sum((x or 0.0) ** 2 for x in uvw)), h)
        if mach is None or not math.isfinite(mach) or not math.isfinite(h):
            continue
        if agl >= AIRBORNE_AGL_FT and mach * math.sqrt(1.4 * 1716.49 * isa(h)[0]) > AIRBORNE_SPEED_FPS \
                and 0.01 <= mach < 5 and -1000 <= h <= 100000:
            out.append((f.name, float(h), float(mach)))
    return out


def default_condition(aircraft: str, root: str | Path | None = None) -> tuple[float, float, str]:
    """(altitude ft, Mach, where from): the first flight condition of :func:`reset_conditions`.

    Raises :class:`ImportRefused` naming the reset files when none of them is in flight.
    """
    conds = reset_conditions(aircraft, root)
    if not conds:
        raise ImportRefused(f"{aircraft}: give --altitude-ft and --mach (none of its reset files starts in flight "
                            f"above {AIRBORNE_AGL_FT:g} ft, so there is no condition of its own to default to)")
    name, h, m = conds[0]
    return h, m, f"aircraft/{aircraft}/{name}"


#: The glide trim stops when the speed hold's force is below this fraction of the weight.
GLIDE_TOL = 1e-4
GLIDE_ITERATIONS = 6


def hold_force(fdm) -> float:
    """The speed hold's force along the velocity, lb (positive forward): the external reactions on the
    wind x axis after a trim with the hold on."""
    a, b = fdm["aero/alpha-rad"], fdm["aero/beta-rad"]
    v = (math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b))
    f = (fdm["forces/fbx-external-lbs"], fdm["forces/fby-external-lbs"], fdm["forces/fbz-external-lbs"])
    return float(sum(x * y for x, y in zip(f, v)))


def glide_trim(fdm, ad: nv.Adapter, altitude_ft: float, mach: float, options: nv.TrimOptions):
    """The descending trim at which the speed hold carries nothing: thrust (at the fixed throttle) plus
    the weight's component along the path balance the drag.

    Along the velocity, ``T - D - W sin(gamma) + H = 0`` with ``H`` the hold's force
    (:func:`hold_force`); each trim at ``gamma`` gives ``H``, and ``sin(gamma) - H/W`` is the next
    flight-path angle (exact for a drag that does not change with it), until ``|H|`` is below
    :data:`GLIDE_TOL` of the weight.

    Parameters
    ----------
    fdm : the open-loop variant, loaded.
    ad : its adapter.
    altitude_ft, mach : the condition.
    options : the trim options (``throttle`` fixed, 0 when None; ``gamma_deg`` the first guess).

    Returns
    -------
    (NativeTrim, TrimOptions with the glide's gamma_deg, the hold's remaining force in lb).

    Raises
    ------
    TrimError if the glide is steeper than the trim allows (30 deg) or does not converge.
    """
    opts = replace(options, throttle=0.0 if options.throttle is None else options.throttle)
    for _ in range(GLIDE_ITERATIONS):
        tr = nv.trim_native(fdm, ad, altitude_ft, mach, opts)
        H, W = hold_force(fdm), fdm["inertia/weight-lbs"]
        if abs(H) <= GLIDE_TOL * W:
            return tr, opts, H
        s = math.sin(math.radians(opts.gamma_deg)) - H / W
        if not abs(s) <= math.sin(math.radians(30.0)):
            raise nv.TrimError(f"{ad.aircraft}: the glide at {altitude_ft:g} ft, Mach {mach:g} (throttle {opts.throttle:g}) "
                               f"would need a flight-path angle of {math.degrees(math.asin(max(-1, min(1, s)))):.1f} "
                               "deg, beyond the 30 deg the trim allows: try a lower Mach number or --throttle")
        opts = replace(opts, gamma_deg=math.degrees(math.asin(s)))
    raise nv.TrimError(f"{ad.aircraft}: the glide trim at {altitude_ft:g} ft, Mach {mach:g} did not settle in "
                       f"{GLIDE_ITERATIONS} trims (speed hold force {H:.4g} lb of a weight of {W:.4g} lb)")


def experiment_warning(ad: nv.Adapter, altitude_ft: float, mach: float) -> str:
    """The warning of an import whose adapter removes a stop (an authority extension), at its condition.

    Parameters
    ----------
    ad : the adapter (``ad.is_experiment``).
    altitude_ft, mach : the condition of the import.

    Returns
    -------
    One line: the condition, each surface whose stop is removed with that stop in deg, and the
    adapter's reason.
    """
    stops = []
    for s in ad.surfaces:
        if s.prop in ad.extend_authority:
            stop = (f"stop {math.degrees(s.clip[0]):.4g} .. {math.degrees(s.clip[1]):.4g} deg removed" if s.clip
                    else "no stop stated")
            stops.append(f"{s.prop} ({stop})")
    return (f"EXPERIMENT at {altitude_ft:g} ft, Mach {mach:g}: authority extended for {', '.join(stops)}: "
            f"{ad.experiment}")


def write_airplane_yaml(data: dict, out: str | Path, header: str = "") -> Path:
    """Write an imported airplane's mapping to ``out`` (the one airplane-file writer, in PyYAML's plain style)."""
    return write_airplane_file(data, out, header, literal_blocks=False, width=120, allow_unicode=True)


def _provenance(res: ImportResult, src: dict, grid_deg, tables, n_probe, linear) -> str:
    tr, ad = res.trim, res.adapter
    lines = [
        f"Imported by pss.import_jsbsim from JSBSim {src['jsbsim']}'s shipped aircraft {src['aircraft']!r} "
        f"(open-loop variant through the adapter {ad.source}, sha256 {src['adapter_sha256']}).",
        "jsbsim-source: " + json.dumps(src, separators=(",", ":")),
        f"TRIM (do_trim(1), {'level flight, speed hold off' if tr.options.is_default else tr.options.describe()}): h {tr.altitude_ft:g} ft, Mach {tr.mach:g}, V {tr.vt_fps:.3f} ft/s, "
        f"qbar {tr.qbar_psf:.3f} psf, weight {tr.weight_lb:.1f} lb, alpha_body {math.degrees(tr.alpha_body_rad):.4f} deg, "
        f"theta_body {math.degrees(tr.theta_rad):.4f} deg; commands " +
        ", ".join(f"{k} {v:.5f}" for k, v in tr.commands.items()) + "; surfaces " +
        ", ".join(f"{k} {v:.5f}" for k, v in tr.surfaces.items()) + ".",
        f"PRINCIPAL AXES: inertia from get_mass_balance().get_J() after the trim; body-to-principal rotation T = "
        f"{np.array2string(res.T, precision=6, separator=', ')}; eps = {math.degrees(res.eps_rad):+.5f} deg "
        "(principal x below body x; alpha_p = alpha_body - eps).",
        "SIGN MAPPING (pss control -> JSBSim surface, rad/rad): " + "; ".join(
            f"{s.prop} = " + " + ".join(f"{g:g} {k}" for k, g in s.gains.items())
            for s in ad.surfaces if s.gains) + "; patches: " +
        ("; ".join(f"{k}: {v}" for k, v in ad.patches.items()) or "none") + ".",
        "NEUTRALISED (outputs overwritten): " + ("; ".join(f"{k}: {v}" for k, v in ad.neutralised.items()) or "none") + ".",
        f"STEPS: central differences with beta {math.degrees(STEPS['beta']):g} deg, controls "
        f"{math.degrees(STEPS['control']):g} deg, rates p b/2V = q c/2V = r b/2V = {STEPS['rate_hat']:g}, alpha-dot "
        f"c/2V {STEPS['alphadot_hat']:g}; alpha-dot terms held at 0 in every other difference; z_alpha, M_alpha are "
        f"secants about trim (local slope within {math.degrees(STEPS['alpha_secant_min']):g} deg of alpha0). "
        f"Alpha grid (principal) {grid_deg[0]:g} .. {grid_deg[-1]:g} deg, {len(grid_deg)} points; "
        f"{n_probe} model evaluations; {res.seconds:.2f} s.",
        ("LINEAR: every derivative at its trim value (--linear)." if linear else
         f"TABLES (variation over the grid > {VARIES:.0%}): {', '.join(tables) or 'none'}; the others at their trim value."),
        ("RATE TERMS (issue 13, held in the equations (A4), (A5)): " + "; ".join(
            f"{k} = {v['value']:.4g} at trim ({v['relative']:.1%} of {v['against']})" for k, v in res.rate_terms.items())
         + "." if res.rate_terms else
         "RATE TERMS: z_q, y_p, y_r, z_alphadot written as 0 (--without-rate-terms); their sizes are among the warnings."),
        "CHECKS: " + "; ".join(f"[{'ok' if c.ok else 'FAIL'}] {c.name} = {c.value:.4g} (limit {c.limit:g}; {c.detail})"
                               for c in res.checks),
    ]
    for w in res.warnings:
        lines.append("WARNING: " + w)
    return "\n".join(lines)


def require_rigid_body(aircraft: str, J: np.ndarray) -> None:
    """Raise ImportCheckError if the inertia tensor ``J`` (after ``run_ic``, with fuel) is non-physical."""
    I, _, _ = principal_axes(J)
    why = check_inertia(*I)
    if why:
        raise ImportCheckError(f"{aircraft}: principal inertias Ix={I[0]:.1f}, Iy={I[1]:.1f}, Iz={I[2]:.1f} slug ft^2 "
                               f"(after run_ic, with fuel): {why} (Ix + Iz - Iy = {I[0] + I[2] - I[1]:.1f}); the shipped "
                               "model is not a rigid body, so no airplane file is written")


# --- step responses against the original model -----------------------------------------------------
def step_check(res: ImportResult, t_end: float = 3.0) -> list[Check]:
    """1 deg aileron step and 1 deg elevator step: imported file (Appendix A) vs the original model.

    The original model runs with its fuel frozen (the file's mass is the trim's), and the peaks are
    compared while alpha stays inside the imported grid (beyond it the file holds its end values).
    """
    rows = []
    # the file's mass is the trim's: the original model runs with its fuel frozen (a rocket at full
    # thrust, the X15's, burns 3 % of its mass in 3 s)
    model = nv.NativeModel.from_import(res)
    model = replace(model, adapter=replace(model.adapter, init_properties={**model.adapter.init_properties,
                                                                          "propulsion/fuel_freeze": 1.0}))
    specs = (("da", ("p", "r", "beta_deg"), Schedule.from_deg(1.0, 0.0, 0.0, None)),
             ("de", ("q", "alpha_deg"), Schedule.from_deg(0.0, 1.0, 0.0, None)))
    batch = integrate_batch(res.airplane, [s for _, _, s in specs], t_end, "appendix_a", 0.01)
    grid = res.grid_values.get("alpha_deg")
    # the original model's own drift from its trim without any input (engines settling from the
    # trim's steady state: the pc7's rolls at 0.1 rad/s in 3 s), reported beside the checks; the
    # file's is 0
    j0 = model.simulate(Schedule.from_deg(0.0, 0.0, 0.0, None), t_end)
    drift = max(float(np.max(np.abs(j0[c].to_numpy() - j0[c].iloc[0]))) for c in ("p", "q", "r"))
    for i, (ctl, cols, sched) in enumerate(specs):
        tr = batch.case(i)
        a = frame(res.airplane, tr.t, tr.x)
        j = model.simulate(sched, t_end)
        n = min(len(a), len(j), len(j0))
        a_js, a_pss = j["alpha_deg"].to_numpy()[:n], a["alpha_deg"].to_numpy()[:n]
        window = ""
        if grid:
            # beyond the grid the file holds its end values: compare only while both stay inside it
            out = (np.minimum(a_js, a_pss) < grid[0]) | (np.maximum(a_js, a_pss) > grid[-1])
            if out.any():
                k = int(np.argmax(out))
                n = max(k, 2)
                window = (f"; compared over 0 .. {float(j['t'].iloc[n - 1]):.2f} s, until alpha leaves the "
                          f"imported alpha grid {grid[0]:g} .. {grid[-1]:g} deg")
        errs = []
        for col in cols:
            ya, yj = a[col].to_numpy()[:n], j[col].to_numpy()[:n]
            if col == "alpha_deg":
                ya, yj = ya - ya[0], yj - yj[0]
            pa, pj = np.max(np.abs(ya)), np.max(np.abs(yj))
            errs.append((col, pa, pj, abs(pa - pj) / max(pj, 1e-12)))
        worst = max(e[3] for e in errs)
        detail = ", ".join(f"{c} {pa:.4g} vs JSBSim {pj:.4g} ({e:.1%})" for c, pa, pj, e in errs) + window
        detail += f"; JSBSim's fuel frozen; its drift without input: max |p|, |q|, |r| {drift:.2g} rad/s"
        rows.append(Check(f"step: 1 deg {ctl}, {t_end:g} s, worst relative error of peak " + "/".join(cols),
                          worst, 0.10, worst <= 0.10, detail))
    return rows


def check_table(res: ImportResult) -> str:
    """The import checks as a plain-text table."""
    lines = [f"{'check':<78} {'value':>10} {'limit':>8}  ok", "-" * 102]
    for c in res.checks:
        lines.append(f"{c.name[:78]:<78} {c.value:>10.4g} {c.limit:>8g}  {'yes' if c.ok else 'NO'}")
        if c.detail:
            lines.append(f"    {c.detail}")
    return "\n".join(lines)

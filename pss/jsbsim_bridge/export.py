"""Write a JSBSim model of an airplane from its parameter file.

The model is the airplane file's linear derivatives, non-dimensionalised with the file's
geometry at the file's flight condition (speed V0, dynamic pressure qbar0), in principal body
axes with Ixz = 0. Every force and moment term is written as a JSBSim ``<function>`` that
multiplies ``aero/qbar-psf``, ``metrics/Sw-sqft``, a reference length and a state, so that at
qbar = qbar0 and V = V0 the JSBSim force or moment equals exactly the Appendix A term it comes
from (see :func:`coefficients` for the mapping and :func:`dimensional_from_coefficients` for
its inverse).

Mapping (m = W/g0 slugs, S wing area, b span, c chord, qS = qbar0*S; rates non-dimensional
with JSBSim's ``aero/bi2vel`` = b/(2V) and ``aero/ci2vel`` = c/(2V))::

    Cl_beta = L_beta Ix/(qS b)        Cl_p = L_p Ix 2V0/(qS b^2)    Cl_r = L_r Ix 2V0/(qS b^2)
    Cl_q    = L_q Ix 2V0/(qS b c)     Cl_da = L_da Ix/(qS b)        Cl_dr = L_dr Ix/(qS b)
    Cm_alpha = M_alpha Iy/(qS c)      Cm_q = M_q Iy 2V0/(qS c^2)    Cm_de = M_de Iy/(qS c)
    Cm_alphadot = M_alphadot Iy 2V0/(qS c^2)    (multiplies aero/alphadot-rad_sec * c/(2V))
    Cn_* as Cl_* with N_*, Iz          CY_beta = y_beta m V0/qS, CY_da, CY_dr likewise
    CL_alpha = -z_alpha m V0/qS        CL_de = -z_de m V0/qS
    CY_p = y_p m V0 2V0/(qS b)         CY_r = y_r m V0 2V0/(qS b)     (times aero/bi2vel p, r)
    CL_q = -z_q m V0 2V0/(qS c)        CL_alphadot = -z_alphadot m V0 2V0/(qS c)
                                       (times aero/ci2vel q and aero/ci2vel aero/alphadot-rad_sec)

The last four are the optional force rate terms of (A4), (A5); each is written into
the model only where the airplane has it (a derivative that is not zero), so the models of
airplanes without them are byte-identical to before.

Why these reproduce (A1)-(A5): JSBSim integrates Euler's equations with the inertia tensor
diag(Ix, Iy, Iz), i.e. p-dot = (Iy-Iz)/Ix q r + L/Ix = -Jx q r + L/Ix, and likewise for q and
r, which are (A1)-(A3) with L/Ix = L_beta beta + L_p p + ... exactly. The lift increment
qbar S CL_alpha dalpha enters alpha-dot as -qbar S CL_alpha dalpha/(m V cos beta), which is
z_alpha dalpha of (A4) at beta = 0; the side force enters beta-dot as Y/(m V), which is
y_beta beta of (A5); likewise qbar S CY_p (b/2V) p / (m V) = y_p p and the lift terms
qbar S CL_q (c/2V) q and qbar S CL_alphadot (c/2V) alpha-dot give z_q q and z_alphadot alpha-dot
of (A4) (JSBSim's ``aero/alphadot-rad_sec`` is its alpha-dot of the previous time step, as for
Cm_alphadot). The kinematic terms (-p beta, p sin alpha, -r cos alpha, gravity) are
JSBSim's exact ones, of which (A4)-(A7) are the small-angle form.

Lift and pitching moment are increments about trim: CL = CL_trim + CL_alpha (alpha - alpha0)
+ CL_de de, Cm = Cm_alpha (alpha - alpha0) + ..., where CL_trim balances the weight in level
flight at alpha0, V0 and the standard-atmosphere altitude h0 where 0.5 rho V0^2 = qbar0.

Alpha-dependent derivatives (Appendix B; :class:`~pss.core.model.airplane.AlphaTable`,
:class:`~pss.core.model.airplane.AlphaPoly`) are non-dimensionalised with the same factors as above,
applied to every table value or polynomial coefficient (the factors hold V0 and qbar0 fixed;
only alpha varies). A table becomes a JSBSim ``<table>`` with ``aero/alpha-rad`` as the row
variable (JSBSim holds the end values outside, as the core does); a polynomial becomes the exact
expression c0 + c1 alpha + c2 alpha^2 + ... in ``aero/alpha-rad`` (a table would only approximate
it). ``aero/alpha-rad`` is the absolute angle of attack alpha0 + dalpha of the core (principal
axes). Constant derivatives are written exactly as before, as ``<value>``.

Other modelling choices, all written into the XML:

- Planet: a non-rotating sphere of the WGS84 equatorial radius with GM = g0 R^2 (g0 = 32.174
  ft/s^2 at sea level, as in Appendix A). Appendix A has no Earth rotation; JSBSim's default
  rotating Earth would add a Coriolis acceleration of 2 Omega V ~ 0.1 ft/s^2 (0.3 % of g) that
  spoils the trim. Gravity still falls off with altitude and the Earth is still round, so
  CL_trim balances m (g(h0) - V0^2/(R + h0)): level flight along a great circle.
- Drag (only felt with the speed hold off): CD = CD0 + CL^2/(pi e AR), CD0 = 0.020, e = 0.80,
  AR = b^2/S, typical of the fighter/attack class of airplanes A-D; not from the paper, which
  assumes constant speed.
- Speed hold: an external force along the velocity (JSBSim external force, frame WIND) of
  magnitude D - m (g . v_hat), i.e. it cancels the drag and the weight component along the
  flight path, so V-dot = 0 in continuous time. It is multiplied by the property
  ``pss/speed-hold`` (1 by default, 0 = off, the airplane then slows down on its own).
- Controls: declared properties ``fcs/pss-da-rad``, ``fcs/pss-de-rad``, ``fcs/pss-dr-rad``
  (rad, measured from trim; signs as in :mod:`pss.core.model.appendix_a`). No actuator dynamics.
- Mass: ``emptywt`` is written as m * 32.174049 lb because JSBSim converts pounds to slugs with
  its own constant 32.174049; so JSBSim's mass equals the file's weight / 32.174 exactly.
- No engine (the speed hold replaces thrust) and no landing gear (an empty ground_reactions
  element, which JSBSim requires).
- The trim condition is stored in the model as declared properties ``pss/trim/*`` so that the
  harness (:mod:`pss.jsbsim_bridge.run`) starts every run from it.

The XML is deterministic: floats are written with Python's shortest round-trip ``repr``,
except the trim altitude, rounded to 1e-4 ft, and there is no date or time stamp.
"""

from __future__ import annotations

import math
import os
import tempfile
from functools import lru_cache
from pathlib import Path
from xml.sax.saxutils import escape

from ..core.errors import PssError
from scipy.optimize import brentq

from ..core.model.airplane import G_FPS2, Airplane, AlphaPoly, AlphaTable
from .common import (CONTROL_PROPS, PLANET_GM_FT3_S2, PLANET_RADIUS_FT, SPEED_HOLD_PROP, TRIM_PROPS,  # noqa: F401
                     WIND_FORWARD_X, quiet_jsbsim)
from .common import fmt_float as _f
from ..airplane_file import builtin_names, load_airplane, safe_name
from ..paths import atomic_write, inside, output_folder

#: Drag model used when the speed hold is off (documented above; not from the paper).
CD0 = 0.020
OSWALD_E = 0.80
#: JSBSim's pounds-to-slugs constant (FGJSBBase::slugtolb).
JSBSIM_SLUGTOLB = 32.174049


class ExportError(PssError, ValueError):
    """An airplane that cannot be turned into a JSBSim model (message names the airplane)."""


def _need_geometry(ap: Airplane):
    if ap.geometry is None:
        raise ExportError(
            f"airplane {ap.name!r} ({ap.source or 'no file'}): a JSBSim model needs the 'geometry' "
            "key (wing_area_ft2, span_ft, chord_ft, weight_lb), which this airplane file lacks")
    return ap.geometry


def coefficients(ap: Airplane) -> dict[str, float]:
    """Non-dimensional coefficients of the JSBSim model (per rad; rates per unit b/2V or c/2V).

    The mapping is written out in the module docstring; ``CL_trim`` is not included here
    because it depends on the trim altitude (see :func:`trim_condition`).
    """
    g = _need_geometry(ap)
    d = ap.derivatives
    V = ap.speed_fps
    qS = ap.qbar_psf * g.wing_area_ft2
    b, c, m = g.span_ft, g.chord_ft, g.mass_slug
    Ix, Iy, Iz = ap.Ix, ap.Iy, ap.Iz
    return {
        # rolling moment, body x
        "Cl_beta": d.L_beta * Ix / (qS * b),
        "Cl_p": d.L_p * Ix * 2 * V / (qS * b * b),
        "Cl_q": d.L_q * Ix * 2 * V / (qS * b * c),
        "Cl_r": d.L_r * Ix * 2 * V / (qS * b * b),
        "Cl_da": d.L_da * Ix / (qS * b),
        "Cl_dr": d.L_dr * Ix / (qS * b),
        # pitching moment, body y
        "Cm_alpha": d.M_alpha * Iy / (qS * c),
        "Cm_alphadot": d.M_alphadot * Iy * 2 * V / (qS * c * c),
        "Cm_q": d.M_q * Iy * 2 * V / (qS * c * c),
        "Cm_de": d.M_de * Iy / (qS * c),
        # yawing moment, body z
        "Cn_beta": d.N_beta * Iz / (qS * b),
        "Cn_p": d.N_p * Iz * 2 * V / (qS * b * b),
        "Cn_q": d.N_q * Iz * 2 * V / (qS * b * c),
        "Cn_r": d.N_r * Iz * 2 * V / (qS * b * b),
        "Cn_da": d.N_da * Iz / (qS * b),
        "Cn_dr": d.N_dr * Iz / (qS * b),
        # side force (wind y) and lift (wind -z)
        "CY_beta": d.y_beta * m * V / qS,
        "CY_da": d.y_da * m * V / qS,
        "CY_dr": d.y_dr * m * V / qS,
        "CL_alpha": -d.z_alpha * m * V / qS,
        "CL_de": -d.z_de * m * V / qS,
        # force rate terms of (A5) and (A4), per unit b/2V or c/2V of the rate
        "CY_p": d.y_p * m * V * 2 * V / (qS * b),
        "CY_r": d.y_r * m * V * 2 * V / (qS * b),
        "CL_q": -d.z_q * m * V * 2 * V / (qS * c),
        "CL_alphadot": -d.z_alphadot * m * V * 2 * V / (qS * c),
    }


def dimensional_from_coefficients(coefs: dict[str, float], ap: Airplane) -> dict[str, float]:
    """Inverse of :func:`coefficients`: the Appendix A derivatives the coefficients stand for."""
    g = _need_geometry(ap)
    V = ap.speed_fps
    qS = ap.qbar_psf * g.wing_area_ft2
    b, c, m = g.span_ft, g.chord_ft, g.mass_slug
    out = {}
    for axis, inertia in (("l", ap.Ix), ("n", ap.Iz)):
        big = "L" if axis == "l" else "N"
        C = "Cl" if axis == "l" else "Cn"
        out[f"{big}_beta"] = coefs[f"{C}_beta"] * qS * b / inertia
        out[f"{big}_p"] = coefs[f"{C}_p"] * qS * b * b / (2 * V * inertia)
        out[f"{big}_q"] = coefs[f"{C}_q"] * qS * b * c / (2 * V * inertia)
        out[f"{big}_r"] = coefs[f"{C}_r"] * qS * b * b / (2 * V * inertia)
        out[f"{big}_da"] = coefs[f"{C}_da"] * qS * b / inertia
        out[f"{big}_dr"] = coefs[f"{C}_dr"] * qS * b / inertia
    out["M_alpha"] = coefs["Cm_alpha"] * qS * c / ap.Iy
    out["M_alphadot"] = coefs["Cm_alphadot"] * qS * c * c / (2 * V * ap.Iy)
    out["M_q"] = coefs["Cm_q"] * qS * c * c / (2 * V * ap.Iy)
    out["M_de"] = coefs["Cm_de"] * qS * c / ap.Iy
    out["y_beta"] = coefs["CY_beta"] * qS / (m * V)
    out["y_da"] = coefs["CY_da"] * qS / (m * V)
    out["y_dr"] = coefs["CY_dr"] * qS / (m * V)
    out["z_alpha"] = -coefs["CL_alpha"] * qS / (m * V)
    out["z_de"] = -coefs["CL_de"] * qS / (m * V)
    # force rate terms; absent from a coefficient set means zero
    out["y_p"] = coefs.get("CY_p", 0.0) * qS * b / (2 * V * m * V)
    out["y_r"] = coefs.get("CY_r", 0.0) * qS * b / (2 * V * m * V)
    out["z_q"] = -coefs.get("CL_q", 0.0) * qS * c / (2 * V * m * V)
    out["z_alphadot"] = -coefs.get("CL_alphadot", 0.0) * qS * c / (2 * V * m * V)
    return out


# --- trim condition -----------------------------------------------------------------------------
def planet_gravity(h_ft: float) -> float:
    """Gravity of the model's planet at altitude ``h_ft``, ft/s^2 (inverse square, g0 at sea level)."""
    r = PLANET_RADIUS_FT + h_ft
    return PLANET_GM_FT3_S2 / (r * r)


_PROBE_XML = """<?xml version="1.0"?>
<fdm_config name="pss-atmosphere-probe" version="2.0" release="BETA">
  <metrics>
    <wingarea unit="FT2">1.0</wingarea><wingspan unit="FT">1.0</wingspan><chord unit="FT">1.0</chord>
    <location name="AERORP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">1.0</ixx><iyy unit="SLUG*FT2">1.0</iyy><izz unit="SLUG*FT2">1.0</izz>
    <emptywt unit="LBS">1.0</emptywt>
    <location name="CG" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </mass_balance>
  <ground_reactions/>
  <aerodynamics><axis name="DRAG"/><axis name="ROLL"/></aerodynamics>
</fdm_config>
"""


@lru_cache(maxsize=64)
def density_altitude_ft(rho_slug_ft3: float) -> float:
    """Altitude (ft, rounded to 1e-4) where JSBSim's 1976 standard atmosphere has this density.

    JSBSim's own atmosphere is used (not a re-typed table), so the model's qbar at the trim
    altitude matches the file's qbar to the rounding of the altitude (~1e-8 relative).
    """
    with tempfile.TemporaryDirectory(prefix="pss-probe-") as root, quiet_jsbsim():
        import jsbsim

        path = Path(root, "aircraft", "probe")
        path.mkdir(parents=True)
        (path / "probe.xml").write_text(_PROBE_XML)
        fdm = jsbsim.FGFDMExec(root)
        fdm.set_debug_level(0)
        if not fdm.load_model("probe"):
            raise RuntimeError("JSBSim could not load its atmosphere probe model")

        def rho(h):
            fdm["ic/h-sl-ft"] = h
            fdm.run_ic()
            return fdm["atmosphere/rho-slugs_ft3"]

        lo, hi = -5000.0, 150000.0
        if not rho(hi) < rho_slug_ft3 < rho(lo):
            raise ExportError(
                f"density {rho_slug_ft3!r} slug/ft^3 is outside the standard atmosphere between "
                f"{lo:g} and {hi:g} ft")
        h = brentq(lambda x: rho(x) - rho_slug_ft3, lo, hi, xtol=1e-7, rtol=1e-15, maxiter=200)
    return round(h, 4)


def trim_condition(ap: Airplane) -> dict[str, float]:
    """Level-flight trim of the JSBSim model, from the airplane file.

    Returns ``h-sl-ft`` (altitude where 0.5 rho V0^2 = qbar0), ``vt-fps``, ``alpha-rad``,
    ``theta-rad``, ``qbar-psf``, ``gravity-ft_sec2`` (planet gravity at h0) and ``CL_trim``
    (lift coefficient that balances m (g(h0) - V0^2/(R + h0)) cos(gamma0), gamma0 = theta0 - alpha0).
    """
    g = _need_geometry(ap)
    V = ap.speed_fps
    rho = 2.0 * ap.qbar_psf / (V * V)
    h0 = density_altitude_ft(rho)
    g_h = planet_gravity(h0)
    gamma0 = ap.theta0 - ap.alpha0
    lift = g.mass_slug * (g_h - (V * math.cos(gamma0)) ** 2 / (PLANET_RADIUS_FT + h0)) * math.cos(gamma0)
    return {
        "h-sl-ft": h0,
        "vt-fps": V,
        "alpha-rad": ap.alpha0,
        "theta-rad": ap.theta0,
        "qbar-psf": ap.qbar_psf,
        "gravity-ft_sec2": g_h,
        "CL_trim": lift / (ap.qbar_psf * g.wing_area_ft2),
    }


# --- XML ------------------------------------------------------------------------------------------
def _coef_xml(value, indent: str) -> list[str]:
    """A coefficient as JSBSim function elements: ``<value>``, or a function of aero/alpha-rad."""
    if isinstance(value, AlphaTable):
        rows = [f"{indent}    {_f(a)} {_f(v)}" for a, v in zip(value.alpha, value.values)]
        return [f"{indent}<table>",
                f'{indent}  <independentVar lookup="row">aero/alpha-rad</independentVar>',
                f"{indent}  <tableData>", *rows, f"{indent}  </tableData>", f"{indent}</table>"]
    if isinstance(value, AlphaPoly):
        terms = [f"{indent}  <value>{_f(value.coeffs[0])}</value>"]
        for k, c in enumerate(value.coeffs[1:], start=1):
            x = ("<property>aero/alpha-rad</property>" if k == 1 else
                 f"<pow><property>aero/alpha-rad</property><value>{k}</value></pow>")
            terms.append(f"{indent}  <product><value>{_f(c)}</value>{x}</product>")
        return [f"{indent}<sum>", *terms, f"{indent}</sum>"]
    return [f"{indent}<value>{_f(value)}</value>"]


def _show(value) -> str:
    """A derivative in a description: the number, or what kind of function of alpha it is."""
    if isinstance(value, AlphaTable):
        return f"table in alpha ({len(value.alpha)} points)"
    if isinstance(value, AlphaPoly):
        return f"polynomial in alpha (degree {len(value.coeffs) - 1})"
    return _f(value)


def _term(name: str, description: str, props: list[str], value: float, indent: str) -> str:
    lines = [f'{indent}<function name="{name}">',
             f"{indent}  <description>{escape(description)}</description>",
             f"{indent}  <product>"]
    lines += [f"{indent}    <property>{p}</property>" for p in props]
    lines += _coef_xml(value, indent + "    ")
    lines += [f"{indent}  </product>", f"{indent}</function>"]
    return "\n".join(lines)


_QS = ["aero/qbar-psf", "metrics/Sw-sqft"]
_B = _QS + ["metrics/bw-ft"]
_C = _QS + ["metrics/cbarw-ft"]

# (axis, coefficient, description, state properties)
_MOMENT_TERMS = [
    ("ROLL", "Cl_beta", "rolling moment due to sideslip", _B + ["aero/beta-rad"]),
    ("ROLL", "Cl_p", "roll damping", _B + ["aero/bi2vel", "velocities/p-aero-rad_sec"]),
    ("ROLL", "Cl_q", "rolling moment due to pitch rate", _B + ["aero/ci2vel", "velocities/q-aero-rad_sec"]),
    ("ROLL", "Cl_r", "rolling moment due to yaw rate", _B + ["aero/bi2vel", "velocities/r-aero-rad_sec"]),
    ("ROLL", "Cl_da", "rolling moment due to aileron", _B + [CONTROL_PROPS["da"]]),
    ("ROLL", "Cl_dr", "rolling moment due to rudder", _B + [CONTROL_PROPS["dr"]]),
    ("PITCH", "Cm_alpha", "pitching moment due to alpha - alpha0", _C + ["aero/pss/dalpha-rad"]),
    ("PITCH", "Cm_alphadot", "pitching moment due to alpha-dot",
     _C + ["aero/ci2vel", "aero/alphadot-rad_sec"]),
    ("PITCH", "Cm_q", "pitch damping", _C + ["aero/ci2vel", "velocities/q-aero-rad_sec"]),
    ("PITCH", "Cm_de", "pitching moment due to elevator", _C + [CONTROL_PROPS["de"]]),
    ("YAW", "Cn_beta", "yawing moment due to sideslip", _B + ["aero/beta-rad"]),
    ("YAW", "Cn_p", "yawing moment due to roll rate", _B + ["aero/bi2vel", "velocities/p-aero-rad_sec"]),
    ("YAW", "Cn_q", "yawing moment due to pitch rate", _B + ["aero/ci2vel", "velocities/q-aero-rad_sec"]),
    ("YAW", "Cn_r", "yaw damping", _B + ["aero/bi2vel", "velocities/r-aero-rad_sec"]),
    ("YAW", "Cn_da", "yawing moment due to aileron", _B + [CONTROL_PROPS["da"]]),
    ("YAW", "Cn_dr", "yawing moment due to rudder", _B + [CONTROL_PROPS["dr"]]),
]
_SIDE_TERMS = [
    ("CY_beta", "side force due to sideslip", _QS + ["aero/beta-rad"]),
    ("CY_da", "side force due to aileron", _QS + [CONTROL_PROPS["da"]]),
    ("CY_dr", "side force due to rudder", _QS + [CONTROL_PROPS["dr"]]),
]
#: Optional side-force rate terms (A5), written only when the derivative is not zero.
_SIDE_RATE_TERMS = [
    ("CY_p", "side force due to roll rate", _QS + ["aero/bi2vel", "velocities/p-aero-rad_sec"]),
    ("CY_r", "side force due to yaw rate", _QS + ["aero/bi2vel", "velocities/r-aero-rad_sec"]),
]
#: Optional lift rate terms (A4) of aero/pss/CL, written only when the derivative is not zero.
_LIFT_RATE_TERMS = [
    ("CL_q", ["aero/ci2vel", "velocities/q-aero-rad_sec"]),
    ("CL_alphadot", ["aero/ci2vel", "aero/alphadot-rad_sec"]),
]
_DERIV_OF = {"Cl": "L", "Cm": "M", "Cn": "N", "CY": "y"}


def _source_of(coef: str) -> str:
    head, tail = coef.split("_", 1)
    if coef.startswith("CL_"):
        return f"z_{tail}"
    if coef.startswith("CY_"):
        return f"y_{tail}"
    return f"{_DERIV_OF[head]}_{tail}"


def _cl_term(prop, value) -> list[str]:
    """One product of the lift coefficient: a state (or a list of properties) times a constant or a
    function of alpha."""
    props = [prop] if isinstance(prop, str) else list(prop)
    if isinstance(value, (AlphaTable, AlphaPoly)):
        return ["        <product>", *[f"          <property>{p}</property>" for p in props],
                *_coef_xml(value, "          "), "        </product>"]
    return ["        <product>" + "".join(f"<property>{p}</property>" for p in props)
            + f"<value>{_f(value)}</value></product>"]


def _present(value) -> bool:
    """A derivative the airplane has: a function of alpha, or a number that is not zero."""
    return isinstance(value, (AlphaTable, AlphaPoly)) or value != 0.0


def aircraft_xml(ap: Airplane) -> str:
    """The JSBSim aircraft file of ``ap`` as text (deterministic)."""
    g = _need_geometry(ap)
    co = coefficients(ap)
    tr = trim_condition(ap)
    d = ap.derivatives.as_dict()
    ar = g.span_ft ** 2 / g.wing_area_ft2
    k_induced = 1.0 / (math.pi * OSWALD_E * ar)
    name = escape(ap.name)
    I = "    "
    out = [
        '<?xml version="1.0"?>',
        "<!-- Generated by pss export-jsbsim from the airplane file; do not edit by hand.",
        "     Regenerate with the command: pss export-jsbsim (option: out jsbsim_models) -->",
        f'<fdm_config name="{name}" version="2.0" release="BETA">',
        "  <fileheader>",
        "    <author>pss (generated)</author>",
        f"    <description>{escape(ap.title or ap.name)}: linear derivatives of the pss airplane file, "
        "non-dimensionalised at the file's flight condition</description>",
        f"    <note>{escape(ap.provenance or 'no provenance given')}</note>",
        f"    <note>flight condition: V0 = {_f(ap.speed_fps)} ft/s, qbar0 = {_f(ap.qbar_psf)} psf, "
        f"alpha0 = {_f(ap.alpha0)} rad, theta0 = {_f(ap.theta0)} rad, trim altitude "
        f"{tr['h-sl-ft']:.4f} ft (1976 standard atmosphere)</note>",
        f"    <note>drag (speed hold off only): CD = {_f(CD0)} + CL^2/(pi {_f(OSWALD_E)} AR), "
        f"AR = {_f(ar)}; class-typical, not from the paper</note>",
        "  </fileheader>",
        "",
        '  <planet name="pss-nonrotating-sphere">',
        "    <!-- Appendix A has no Earth rotation: a non-rotating sphere, g0 at sea level -->",
        f'    <equatorial_radius unit="FT">{_f(PLANET_RADIUS_FT)}</equatorial_radius>',
        f'    <polar_radius unit="FT">{_f(PLANET_RADIUS_FT)}</polar_radius>',
        '    <rotation_rate unit="RAD/SEC">0.0</rotation_rate>',
        f'    <GM unit="FT3/SEC2">{_f(PLANET_GM_FT3_S2)}</GM>',
        "    <J2>0.0</J2>",
        "  </planet>",
        "",
        "  <metrics>",
        f'    <wingarea unit="FT2">{_f(g.wing_area_ft2)}</wingarea>',
        f'    <wingspan unit="FT">{_f(g.span_ft)}</wingspan>',
        f'    <chord unit="FT">{_f(g.chord_ft)}</chord>',
        '    <location name="AERORP" unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>',
        '    <location name="EYEPOINT" unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>',
        '    <location name="VRP" unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>',
        "  </metrics>",
        "",
        "  <mass_balance>",
        "    <!-- principal body axes: the products of inertia are zero -->",
        f'    <ixx unit="SLUG*FT2">{_f(ap.Ix)}</ixx>',
        f'    <iyy unit="SLUG*FT2">{_f(ap.Iy)}</iyy>',
        f'    <izz unit="SLUG*FT2">{_f(ap.Iz)}</izz>',
        '    <ixy unit="SLUG*FT2">0.0</ixy>',
        '    <ixz unit="SLUG*FT2">0.0</ixz>',
        '    <iyz unit="SLUG*FT2">0.0</iyz>',
        f"    <!-- mass {_f(g.mass_slug)} slug = file weight / {_f(G_FPS2)}; written in JSBSim's "
        f"pounds ({_f(JSBSIM_SLUGTOLB)} lb/slug) -->",
        f'    <emptywt unit="LBS">{_f(g.mass_slug * JSBSIM_SLUGTOLB)}</emptywt>',
        '    <location name="CG" unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>',
        "  </mass_balance>",
        "",
        "  <!-- no landing gear; JSBSim requires the element -->",
        "  <ground_reactions/>",
        "",
        "  <external_reactions>",
        f'    <property value="1.0">{SPEED_HOLD_PROP}</property>',
        "    <!-- speed hold: along the velocity, magnitude = drag - m (g . v_hat), so V-dot = 0 -->",
        '    <force name="pss-speed-hold" frame="WIND">',
        "      <function>",
        "        <product>",
        f"          <property>{SPEED_HOLD_PROP}</property>",
        "          <difference>",
        "            <property>aero/pss/drag-lbs</property>",
        "            <product>",
        "              <property>inertia/mass-slugs</property>",
        "              <property>accelerations/gravity-ft_sec2</property>",
        "              <sum>",
        "                <!-- g_body . v_hat / g: -sin(theta) cos(alpha) cos(beta)"
        " + cos(theta) sin(phi) sin(beta) + cos(theta) cos(phi) sin(alpha) cos(beta) -->",
        "                <product><value>-1.0</value><sin><property>attitude/theta-rad</property></sin>"
        "<cos><property>aero/alpha-rad</property></cos><cos><property>aero/beta-rad</property></cos></product>",
        "                <product><cos><property>attitude/theta-rad</property></cos>"
        "<sin><property>attitude/phi-rad</property></sin><sin><property>aero/beta-rad</property></sin></product>",
        "                <product><cos><property>attitude/theta-rad</property></cos>"
        "<cos><property>attitude/phi-rad</property></cos><sin><property>aero/alpha-rad</property></sin>"
        "<cos><property>aero/beta-rad</property></cos></product>",
        "              </sum>",
        "            </product>",
        "          </difference>",
        "        </product>",
        "      </function>",
        '      <location unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>',
        "      <direction><x>DIRECTION_X</x><y>0.0</y><z>0.0</z></direction>",
        "    </force>",
        "  </external_reactions>",
        "",
        "  <aerodynamics>",
    ]
    out += [f'    <property value="0.0">{p}</property>' for p in CONTROL_PROPS.values()]
    out += [f'    <property value="{_f(tr[k]) if k != "h-sl-ft" else f"{tr[k]:.4f}"}">pss/trim/{k}</property>'
            for k in TRIM_PROPS]
    out += [
        '    <function name="aero/pss/dalpha-rad">',
        "      <description>alpha - alpha0, rad (principal-axis angle of attack)</description>",
        "      <difference>",
        "        <property>aero/alpha-rad</property>",
        f"        <value>{_f(ap.alpha0)}</value>",
        "      </difference>",
        "    </function>",
        '    <function name="aero/pss/CL">',
        f"      <description>CL = CL_trim + CL_alpha dalpha + CL_de de; CL_alpha = -z_alpha m V0/(qbar0 S) "
        f"from z_alpha = {_show(d['z_alpha'])} 1/s, CL_de from z_de = {_show(d['z_de'])} 1/s"
        + "".join(f"; + {coef} (c/2V) {'q' if coef == 'CL_q' else 'alpha-dot'}, {coef} = -{_source_of(coef)} m V0 2V0/"
                  f"(qbar0 S c) from {_source_of(coef)} = {_show(d[_source_of(coef)])}"
                  for coef, _ in _LIFT_RATE_TERMS if _present(d[_source_of(coef)]))
        + "</description>",
        "      <sum>",
        f"        <value>{_f(tr['CL_trim'])}</value>",
        *_cl_term("aero/pss/dalpha-rad", co["CL_alpha"]),
        *_cl_term(CONTROL_PROPS["de"], co["CL_de"]),
        *[line for coef, props in _LIFT_RATE_TERMS if _present(d[_source_of(coef)])
          for line in _cl_term(props, co[coef])],
        "      </sum>",
        "    </function>",
        '    <function name="aero/pss/drag-lbs">',
        "      <description>drag, lb: qbar S (CD0 + k CL^2), k = 1/(pi e AR)</description>",
        "      <product>",
        *[f"        <property>{p}</property>" for p in _QS],
        "        <sum>",
        f"          <value>{_f(CD0)}</value>",
        f"          <product><value>{_f(k_induced)}</value><property>aero/pss/CL</property>"
        "<property>aero/pss/CL</property></product>",
        "        </sum>",
        "      </product>",
        "    </function>",
        "",
        '    <axis name="DRAG">',
        '      <function name="aero/force/pss-drag">',
        "        <description>drag, lb (see aero/pss/drag-lbs)</description>",
        "        <property>aero/pss/drag-lbs</property>",
        "      </function>",
        "    </axis>",
        "",
        '    <axis name="SIDE">',
    ]
    for coef, desc, props in _SIDE_TERMS:
        src = _source_of(coef)
        out.append(_term(f"aero/force/{coef}", f"{desc}: {coef} = {src} m V0/(qbar0 S), "
                         f"{src} = {_show(d[src])} 1/s", props, co[coef], I + "  "))
    for coef, desc, props in _SIDE_RATE_TERMS:  # (A5) y_p p, y_r r, only where the airplane has them
        src = _source_of(coef)
        if _present(d[src]):
            out.append(_term(f"aero/force/{coef}", f"{desc}: {coef} = {src} m V0 2V0/(qbar0 S b), "
                             f"{src} = {_show(d[src])} (dimensionless)", props, co[coef], I + "  "))
    out += ["    </axis>", "", '    <axis name="LIFT">',
            '      <function name="aero/force/pss-lift">',
            "        <description>lift, lb: qbar S CL</description>",
            "        <product>",
            *[f"          <property>{p}</property>" for p in _QS],
            "          <property>aero/pss/CL</property>",
            "        </product>",
            "      </function>",
            "    </axis>"]
    for axis in ("ROLL", "PITCH", "YAW"):
        out += ["", f'    <axis name="{axis}">']
        inertia = {"ROLL": ("Ix", ap.Ix), "PITCH": ("Iy", ap.Iy), "YAW": ("Iz", ap.Iz)}[axis]
        for ax, coef, desc, props in _MOMENT_TERMS:
            if ax != axis:
                continue
            src = _source_of(coef)
            out.append(_term(f"aero/moment/{coef}",
                             f"{desc}: {coef} from {src} = {_show(d[src])} (moment/{inertia[0]}, "
                             f"{inertia[0]} = {_f(inertia[1])} slug ft^2)", props, co[coef], I + "  "))
        out.append("    </axis>")
    out += ["  </aerodynamics>", "</fdm_config>", ""]
    return "\n".join(out).replace("DIRECTION_X", _f(WIND_FORWARD_X))


def export_jsbsim(airplanes, out_dir: str | os.PathLike) -> list[Path]:
    """Write a JSBSim root ``out_dir/aircraft/<name>/<name>.xml`` for each airplane.

    Parameters
    ----------
    airplanes : iterable of :class:`~pss.core.model.airplane.Airplane`, built-in names or YAML paths.
    out_dir : directory of the JSBSim root (created if missing).

    Returns the written files. Each file is written to a temporary name and renamed, so no
    half-written model is ever left behind; all models are built before any is written.
    """
    aps = [ap if isinstance(ap, Airplane) else load_airplane(ap) for ap in airplanes]
    texts = [(safe_name(ap.name), aircraft_xml(ap)) for ap in aps]  # the file name is safe_name(name)
    output_folder(out_dir)
    paths = [inside(out_dir, Path("aircraft", name, f"{name}.xml")) for name, _ in texts]
    written = []
    for path, (_, text) in zip(paths, texts):
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, lambda tmp, t=text: tmp.write_bytes(t.encode("utf-8")))
        written.append(path)
    return written


def export_builtin_airplanes(out_dir: str | os.PathLike, names=None) -> list[Path]:
    """Load airplanes by name or path (default: every built-in) and export them to ``out_dir``.

    All airplanes are loaded and their models built before anything is written.
    """
    names = list(names) if names else builtin_names()
    if not names:
        raise ExportError("no airplane given, and there is no built-in airplane (pss/airplanes/*.yaml) "
                          "to export")
    return export_jsbsim([load_airplane(n) for n in names], out_dir)  # load all before writing

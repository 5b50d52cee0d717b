"""JSBSim export (issue 5): coefficient mapping, forces and moments, trim altitude, determinism.

Expected values come from the airplane file's derivatives through the definitions written out
below (independently of pss.jsbsim_bridge.export), from the 1976 US Standard Atmosphere
formulas, or from exact identities (byte equality of regenerated files).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.airplane_file import AirplaneFileError, builtin_names, load_airplane  # noqa: E402
from pss.core.model.airplane import G_FPS2  # noqa: E402
from pss.jsbsim_bridge import export as ex  # noqa: E402
from pss.jsbsim_bridge.run import build_fdm, quiet_jsbsim, set_trim_ic  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
T1 = REPO / "tests" / "data" / "fighter_test.yaml"
COMMITTED = REPO / "jsbsim_models"


def _airplanes():
    """T1 and the built-in airplanes A-D."""
    return [str(T1)] + builtin_names()


@pytest.fixture(scope="module")
def t1():
    return load_airplane(T1)


# --- coefficient mapping -------------------------------------------------------------------------
# (coefficient, derivative, inertia attribute or "m", reference length b or c, rate length or None)
# C = D * I / (qbar S len)            for a moment per rad of angle or control
# C = D * I * 2V / (qbar S len rlen)  for a moment per unit of rate * rlen/(2V)
# CY = y * m V/(qbar S);  CL = -z * m V/(qbar S)     (force derivatives of (A4), (A5) are 1/s)
MAPPING = [
    ("Cl_beta", "L_beta", "Ix", "b", None), ("Cl_p", "L_p", "Ix", "b", "b"),
    ("Cl_q", "L_q", "Ix", "b", "c"), ("Cl_r", "L_r", "Ix", "b", "b"),
    ("Cl_da", "L_da", "Ix", "b", None), ("Cl_dr", "L_dr", "Ix", "b", None),
    ("Cm_alpha", "M_alpha", "Iy", "c", None), ("Cm_alphadot", "M_alphadot", "Iy", "c", "c"),
    ("Cm_q", "M_q", "Iy", "c", "c"), ("Cm_de", "M_de", "Iy", "c", None),
    ("Cn_beta", "N_beta", "Iz", "b", None), ("Cn_p", "N_p", "Iz", "b", "b"),
    ("Cn_q", "N_q", "Iz", "b", "c"), ("Cn_r", "N_r", "Iz", "b", "b"),
    ("Cn_da", "N_da", "Iz", "b", None), ("Cn_dr", "N_dr", "Iz", "b", None),
]


def _xml_coefficients(text: str) -> dict[str, float]:
    """Coefficient values as JSBSim will read them from the generated file."""
    root = ET.fromstring(text)
    out = {}
    for fn in root.iter("function"):
        name = fn.get("name", "")
        leaf = name.rsplit("/", 1)[-1]
        if name.startswith(("aero/moment/", "aero/force/C")):
            out[leaf] = float(fn.find("product/value").text)
        if name == "aero/pss/CL":
            terms = fn.find("sum")
            out["CL_trim"] = float(terms.find("value").text)
            for prod in terms.findall("product"):
                key = {("aero/pss/dalpha-rad",): "CL_alpha", ("fcs/pss-de-rad",): "CL_de",
                       ("aero/ci2vel", "velocities/q-aero-rad_sec"): "CL_q",
                       ("aero/ci2vel", "aero/alphadot-rad_sec"): "CL_alphadot"}[
                    tuple(e.text for e in prod.findall("property"))]
                out[key] = float(prod.find("value").text)
    return out


def _rate_terms(ap):
    """``ap`` with every optional force rate term of issue 13 non-zero (f16-like sizes, see
    tests/core/model/test_rate_terms.py)."""
    return ap.with_derivatives(z_q=-0.06, z_alphadot=-0.03, y_p=0.02, y_r=0.05)


@pytest.mark.parametrize("name", _airplanes() + ["T1+rate terms"])
def test_coefficient_round_trip_reproduces_file_derivatives(name):
    """Non-dimensional -> dimensional, from the values written in the XML, gives the file's derivatives.

    Source: the definitions of MAPPING (issue 5), and for the force rate terms of issue 13
    CY_p = y_p m V 2V/(qS b), CL_q = -z_q m V 2V/(qS c) (a term the XML does not carry is zero).
    Tolerance 1e-13 relative: floats are written with round-trip repr, so only a few roundings of
    the arithmetic remain.
    """
    ap = _rate_terms(load_airplane(T1)) if name == "T1+rate terms" else load_airplane(name)
    g = ap.geometry
    co = _xml_coefficients(ex.aircraft_xml(ap))
    qS, V, m = ap.qbar_psf * g.wing_area_ft2, ap.speed_fps, g.weight_lb / G_FPS2
    length = {"b": g.span_ft, "c": g.chord_ft}
    d = ap.derivatives.as_dict()
    back = {}
    for coef, deriv, inertia, ref, rate in MAPPING:
        scale = qS * length[ref] / getattr(ap, inertia)
        if rate is not None:
            scale *= length[rate] / (2 * V)
        back[deriv] = co[coef] * scale
    for coef, deriv in (("CY_beta", "y_beta"), ("CY_da", "y_da"), ("CY_dr", "y_dr")):
        back[deriv] = co[coef] * qS / (m * V)
    back["z_alpha"] = -co["CL_alpha"] * qS / (m * V)
    back["z_de"] = -co["CL_de"] * qS / (m * V)
    for coef, deriv, ref in (("CY_p", "y_p", "b"), ("CY_r", "y_r", "b"), ("CL_q", "z_q", "c"),
                             ("CL_alphadot", "z_alphadot", "c")):
        sign = -1.0 if coef.startswith("CL") else 1.0
        back[deriv] = sign * co.get(coef, 0.0) * qS * length[ref] / (2 * V * m * V)
    if name == "T1+rate terms":
        assert {"CY_p", "CY_r", "CL_q", "CL_alphadot"} <= set(co)
    assert set(back) == set(d)
    for k, want in d.items():
        assert back[k] == pytest.approx(want, rel=1e-13, abs=1e-300), k
    # the module's own inverse agrees with this one
    mod = ex.dimensional_from_coefficients(ex.coefficients(ap), ap)
    for k, want in d.items():
        assert mod[k] == pytest.approx(want, rel=1e-13, abs=1e-300), k


def test_geometry_missing_is_a_clear_error(t1):
    from dataclasses import replace

    with pytest.raises(ex.ExportError, match="T1.*geometry"):
        ex.aircraft_xml(replace(t1, geometry=None))


# --- JSBSim's forces and moments are the Appendix A terms ----------------------------------------
def _perturbed_fdm(ap, state=None):
    """JSBSim at the trim IC, or at trim altitude and speed with ``state`` (absolute rates)."""
    with quiet_jsbsim() as log:
        fdm = build_fdm(ap, log=log)
        set_trim_ic(fdm)
        if state is None:
            return fdm
        tr = {k: fdm[f"pss/trim/{k}"] for k in ("vt-fps", "alpha-rad", "h-sl-ft")}
        V = tr["vt-fps"]
        a, b = tr["alpha-rad"] + state["dalpha"], state["beta"]
        fdm["ic/u-fps"] = V * math.cos(a) * math.cos(b)
        fdm["ic/v-fps"] = V * math.sin(b)
        fdm["ic/w-fps"] = V * math.sin(a) * math.cos(b)
        for k in ("p", "q", "r"):
            fdm[f"ic/{k}-rad_sec"] = state[k]
        for k in ("da", "de", "dr"):
            fdm[f"fcs/pss-{k}-rad"] = state[k]
        fdm.run_ic()
        assert not log.errors(), log.errors()
    return fdm


@pytest.mark.parametrize("name", _airplanes() + ["T1+rate terms"])
def test_jsbsim_moments_are_appendix_a_terms(name):
    """At a perturbed state, JSBSim's aerodynamic moments equal I x (the derivative sums of (A1)-(A3)).

    Source: (A1)-(A3) multiplied out, L = Ix (L_beta beta + L_p p + L_q q + L_r r + L_da da +
    L_dr dr), M = Iy (M_alpha dalpha + M_alphadot alphadot + M_q q + M_de de), N likewise, with
    beta, dalpha and alpha-dot read back from JSBSim. The side force is m V (y_beta beta + ...),
    (A5), and the lift increment over trim is -m V (z_alpha dalpha + z_de de), (A4); with the
    issue-13 terms, + y_p p + y_r r and + z_q q + z_alphadot alpha-dot (alpha-dot read back).
    Tolerance 1e-7 relative: JSBSim's qbar at the trim altitude matches the file's to ~3e-10
    and V is the file's to round-off; the rest is float arithmetic.
    """
    ap = _rate_terms(load_airplane(T1)) if name == "T1+rate terms" else load_airplane(name)
    st = dict(p=0.3, q=-0.05, r=0.08, dalpha=0.03, beta=0.02, da=0.05, de=-0.02, dr=0.03)
    fdm = _perturbed_fdm(ap, st)
    d = ap.derivatives
    beta = fdm["aero/beta-rad"]
    dalpha = fdm["aero/alpha-rad"] - ap.alpha0
    adot = fdm["aero/alphadot-rad_sec"]
    assert fdm["velocities/vt-fps"] == pytest.approx(ap.speed_fps, rel=1e-12)
    assert dalpha == pytest.approx(st["dalpha"], rel=1e-9)
    p, q, r, da, de, dr = (st[k] for k in ("p", "q", "r", "da", "de", "dr"))
    want_l = ap.Ix * (d.L_beta * beta + d.L_p * p + d.L_q * q + d.L_r * r + d.L_da * da + d.L_dr * dr)
    want_m = ap.Iy * (d.M_alpha * dalpha + d.M_alphadot * adot + d.M_q * q + d.M_de * de)
    want_n = ap.Iz * (d.N_beta * beta + d.N_p * p + d.N_q * q + d.N_r * r + d.N_da * da + d.N_dr * dr)
    scale = max(abs(want_l), abs(want_m), abs(want_n))
    assert fdm["moments/l-aero-lbsft"] == pytest.approx(want_l, rel=1e-7, abs=1e-9 * scale)
    assert fdm["moments/m-aero-lbsft"] == pytest.approx(want_m, rel=1e-7, abs=1e-9 * scale)
    assert fdm["moments/n-aero-lbsft"] == pytest.approx(want_n, rel=1e-7, abs=1e-9 * scale)
    m, V = ap.geometry.weight_lb / G_FPS2, ap.speed_fps
    want_y = m * V * (d.y_beta * beta + d.y_da * da + d.y_dr * dr + d.y_p * p + d.y_r * r)
    assert fdm["forces/fwy-aero-lbs"] == pytest.approx(want_y, rel=1e-7, abs=1e-6)
    fdm0 = _perturbed_fdm(ap, dict.fromkeys(st, 0.0))
    lift_increment = fdm["forces/fwz-aero-lbs"] - fdm0["forces/fwz-aero-lbs"]
    adot0 = fdm0["aero/alphadot-rad_sec"]
    want_lift = -m * V * (d.z_alpha * dalpha + d.z_de * de + d.z_q * q + d.z_alphadot * (adot - adot0))
    assert lift_increment == pytest.approx(want_lift, rel=1e-7)
    if name == "T1+rate terms":  # the rate terms are a visible part of what was checked
        assert abs(m * V * d.z_q * q) > 1e-3 * abs(want_lift) and abs(d.y_r * r) > 0.1 * abs(d.y_beta * beta)


@pytest.mark.parametrize("name", _airplanes())
def test_trim_lift_balances_weight_on_the_round_planet(name):
    """At trim the lift is m (g(h0) - V^2/(R + h0)): level flight along a great circle.

    Source: Newton's law normal to the path for level flight on a sphere; g(h0) and R are read
    from JSBSim's own properties, the mass from the file. Tolerance 1e-8 relative on the lift:
    JSBSim's qbar at the trim altitude (rounded to 1e-4 ft) differs from the file's by up to
    ~1e-9; 1e-6 on the pitching moment (a residual of the order of the round-off of its terms).
    """
    ap = load_airplane(name)
    fdm = _perturbed_fdm(ap)
    m, V = ap.geometry.weight_lb / G_FPS2, ap.speed_fps
    assert fdm["inertia/mass-slugs"] == pytest.approx(m, rel=1e-12)
    radius = fdm["inertial/sea-level-radius_ft"] + fdm["position/h-sl-ft"]
    gamma0 = ap.theta0 - ap.alpha0
    want = m * (fdm["accelerations/gravity-ft_sec2"] - (V * math.cos(gamma0)) ** 2 / radius) * math.cos(gamma0)
    assert fdm["forces/fwz-aero-lbs"] == pytest.approx(want, rel=1e-8)
    # the IC pitches at q0 = -V/r, so alpha stays put: the pitching moment is M_q q0 plus the
    # M_alphadot term of JSBSim's (finite-difference, ~1e-10 rad/s) alpha-dot
    q0 = fdm["velocities/q-rad_sec"]
    assert q0 == pytest.approx(-V * math.cos(gamma0) / radius, rel=1e-9)
    adot = fdm["aero/alphadot-rad_sec"]
    assert abs(adot) < 1e-9
    d = ap.derivatives
    assert fdm["moments/m-aero-lbsft"] == pytest.approx(ap.Iy * (d.M_q * q0 + d.M_alphadot * adot), rel=1e-6)


def _isa_troposphere_density(h_ft: float) -> float:
    """1976 US Standard Atmosphere below 36 089 ft (geopotential), slug/ft^3 (NOAA-S/T 76-1562)."""
    r0 = 6356766.0 / 0.3048  # ft, the standard's effective Earth radius
    H = r0 * h_ft / (r0 + h_ft)  # geopotential altitude
    T = 518.67 - 0.00356616 * H  # deg R (6.5 K/km)
    p = 2116.2166 * (T / 518.67) ** 5.2558797
    return p / (1716.5619 * T)  # R = 287.053 J/(kg K) in ft lbf/(slug R)


@pytest.mark.parametrize("name", _airplanes())
def test_trim_altitude_is_standard_atmosphere_altitude_of_qbar(name):
    """0.5 rho(h0) V^2 = qbar: JSBSim at h0 gives the file's qbar; rho(h0) matches the 1976 standard.

    Sources: the file's V and qbar; the 1976 standard atmosphere formulas above (troposphere).
    Tolerances: 1e-7 on qbar (altitude rounded to 1e-4 ft, ~3e-9 of density); 1e-4 on the
    standard's density (its constants are printed to 5-6 digits).
    """
    ap = load_airplane(name)
    tr = ex.trim_condition(ap)
    with quiet_jsbsim() as log:
        fdm = build_fdm(ap, log=log)
        set_trim_ic(fdm)
    assert fdm["aero/qbar-psf"] == pytest.approx(ap.qbar_psf, rel=1e-7)
    assert fdm["position/h-sl-ft"] == pytest.approx(tr["h-sl-ft"], abs=1e-6)
    if tr["h-sl-ft"] < 36000:
        rho = 2 * ap.qbar_psf / ap.speed_fps ** 2
        assert _isa_troposphere_density(tr["h-sl-ft"]) == pytest.approx(rho, rel=1e-4)


# --- determinism and the committed models ----------------------------------------------------------
def test_export_is_byte_identical_when_repeated(tmp_path, t1):
    """Two exports of the same airplane give the same bytes (exact identity), and the file is XML."""
    a = ex.export_jsbsim([t1], tmp_path / "a")[0].read_bytes()
    ex.density_altitude_ft.cache_clear()  # recompute the trim altitude from scratch
    b = ex.export_jsbsim([t1], tmp_path / "b")[0].read_bytes()
    assert a == b
    assert ET.fromstring(a).get("name") == "T1"
    assert b"date" not in a.lower() and b"time stamp" not in a.lower()
    assert not list((tmp_path / "a").rglob("*.part")) and not list((tmp_path / "a").rglob("*.tmp"))


def test_committed_models_regenerate_byte_for_byte(tmp_path):
    """Fresh export of every built-in airplane == jsbsim_models/ (exact identity, issue 5)."""
    names = builtin_names()
    assert {"A", "B", "C", "D"} <= set(names)
    ex.export_builtin_airplanes(tmp_path, names)
    for n in names:
        fresh = tmp_path / "aircraft" / n / f"{n}.xml"
        committed = COMMITTED / "aircraft" / n / f"{n}.xml"
        assert committed.is_file(), f"{committed} is missing: run `pss export-jsbsim --out jsbsim_models`"
        assert fresh.read_bytes() == committed.read_bytes(), (
            f"{committed} differs from a fresh export: regenerate with `pss export-jsbsim --out jsbsim_models`")


def test_cli_export_writes_model_and_rejects_bad_input(tmp_path, capsys):
    """`pss export-jsbsim PATH --out DIR` writes DIR/aircraft/T1/T1.xml; a bad name exits 2 naming it."""
    from pss.cli import main

    assert main(["export-jsbsim", str(T1), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "aircraft" / "T1" / "T1.xml").is_file()
    assert main(["export-jsbsim", "no-such-airplane", "--out", str(tmp_path)]) == 2
    assert "no-such-airplane" in capsys.readouterr().err


def test_bad_airplane_name_raises_file_error(tmp_path):
    with pytest.raises(AirplaneFileError, match="nope"):
        ex.export_builtin_airplanes(tmp_path, ["nope"])

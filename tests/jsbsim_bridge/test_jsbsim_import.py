"""Import of JSBSim's own aircraft (issue 13): extraction, adapters, the jsbsim_native simulator.

The expected values are independent of the extraction code: exact identities of the rotation,
the shipped XML's own numbers, and the original JSBSim model itself (run through JSBSim's
integrators, not through the pss equations).
"""

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss.core.model.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge import native as nv  # noqa: E402


def test_principal_axes_is_an_exact_rotation():
    # J of a body rotated by a known angle about y: the rotation recovered must be that angle
    eps = math.radians(3.0)
    Ip = np.diag([10000.0, 50000.0, 58000.0])
    # rows of R: the principal axes in body coordinates; principal x = (cos eps, 0, sin eps)
    R = np.array([[math.cos(eps), 0, math.sin(eps)], [0, 1, 0], [-math.sin(eps), 0, math.cos(eps)]])
    J = R.T @ Ip @ R
    I, T, e = imp.principal_axes(J)
    assert np.allclose(I, np.diag(Ip), rtol=1e-12)
    assert e == pytest.approx(eps, abs=1e-12)
    assert np.allclose(T @ J @ T.T, Ip, atol=1e-6)  # exact diagonalisation
    # the documented sign: alpha_principal = alpha_body - eps
    a = math.radians(7.0)
    v = T @ np.array([math.cos(a), 0.0, math.sin(a)])
    assert math.atan2(v[2], v[0]) == pytest.approx(a - eps, abs=1e-12)


def test_a4_inertia_breaks_the_triangle_inequality():
    # the shipped A4.xml: ixx 5778, iyy 25900, izz 20082 (Ix + Iz < Iy)
    with pytest.raises(imp.ImportCheckError, match=r"Iz \+ Ix < Iy"):
        imp.import_jsbsim("A4", 20000, 0.7)


def test_bad_adapter_names_key(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("aircraft: f16\nsurfaces:\n  fcs/aileron-pos-rad: {da: 1.0, wobble: 2}\n")
    with pytest.raises(nv.AdapterError, match=r"bad.yaml: key 'surfaces.fcs/aileron-pos-rad'.wobble: unknown key"):
        nv.load_adapter(p)


@pytest.fixture(scope="module")
def f15(tmp_path_factory):
    out = tmp_path_factory.mktemp("imp") / "f15.yaml"
    return imp.import_jsbsim("f15", 20000, 0.8, alpha_deg="-4:16:4", out=out), out


def test_import_writes_a_valid_file_and_checks_pass(f15):
    import pss

    res, out = f15
    ap = pss.load_airplane(out)
    assert ap.name == res.airplane.name
    assert "jsbsim-source:" in ap.provenance and "sign mapping" in ap.provenance.lower()
    assert len(res.checks) == 6 and all(c.ok for c in res.checks), imp.check_table(res)
    # shipped f15.xml: ixx 28700 + fuel/pilot; the principal Ix must lie near it and Iy, Iz order kept
    assert 28000 < ap.Ix < 30000 and ap.Ix < ap.Iy < ap.Iz


def test_trim_derivative_matches_the_original_model(f15):
    # independent of the central differences: a finite aileron step in the original model,
    # evaluated at the first JSBSim step (rates still zero), gives p-dot = L_da da (+ Ixz cross terms,
    # which rotate with the principal axes: compare in principal axes)
    res, _ = f15
    model = nv.NativeModel.from_import(res)
    da = math.radians(0.5)
    df = model.simulate(Schedule.from_deg(0.5, 0.0, 0.0, None), 0.05, dt_out=0.005)
    pdot = (df["p"].iloc[1] - df["p"].iloc[0]) / 0.005
    L_da = res.airplane.derivatives.at(res.airplane.alpha0).L_da if not res.airplane.is_linear else \
        res.airplane.derivatives.L_da
    # one 5 ms step of AB3 from rest: p-dot changes by L_p p ~ 1e-2 relative over the step
    assert pdot == pytest.approx(float(L_da) * da, rel=0.03)


def test_native_run_has_the_simulator_columns(f15):
    # the same columns as the other simulators (principal axes), and the pss aileron sign
    from pss.simulation import simulate

    res, out = f15
    model = nv.NativeModel.from_import(res)
    df = simulate(res.airplane, da_deg=2.0, t_end=2.0, model="jsbsim_native", native=model)
    assert list(df.columns[:8]) == ["t", "p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg"]
    assert df.attrs["model"] == "jsbsim_native" and df.attrs["success"]
    assert df["p"].iloc[-1] > 0  # positive aileron rolls right (pss sign convention held by the adapter)


def test_native_onset_search_on_the_f16(tmp_path):
    # one onset search end to end on the original f16 (open loop, 20,000 ft, Mach 1.2): the onset
    # scan of critical_da_deg on JSBSim runs of the shipped model, judged by the detector against the
    # imported file with its alpha tables (a jump is an arrival at another PSS state: the linear,
    # constant-derivative file has no PSS state where the f16 goes, so it cannot be the judge).
    # Checked independently on the JSBSim output itself: above the onset the shipped model ends at
    # high alpha (the jump of issue 13: p 4.6 -> 7 rad/s, alpha 1 -> 11 deg), at 25 deg it stays
    # near trim alpha.
    from pss.simulation import critical_da_deg, simulate

    res = imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:16:4", step_checks=False, root_dir=tmp_path)
    model = nv.NativeModel.from_import(res)
    r = critical_da_deg(res.airplane, 20.0, 40.0, model="jsbsim_native", t_end=6.0, tol_deg=1.0, step_deg=4.0,
                        native=model)
    assert r["converged"], r["message"]
    assert 20.0 < r["da_critical_deg"] < 40.0
    a0 = math.degrees(res.airplane.alpha0)
    above = simulate(res.airplane, da_deg=r["da_above_deg"] + 1.0, t_end=6.0, model="jsbsim_native", native=model)
    below = simulate(res.airplane, da_deg=25.0, t_end=6.0, model="jsbsim_native", native=model)
    assert above["alpha_deg"].iloc[-100:].mean() > a0 + 5.0
    assert abs(below["alpha_deg"].iloc[-100:].mean() - a0) < 3.0


def _shipped_lift_coefficient(aircraft, name):
    """The <value> of a lift function of the shipped model's XML (read here, not by the importer)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(nv.shipped_root() / "aircraft" / aircraft / f"{aircraft}.xml").getroot()
    for fn in root.iter("function"):
        if fn.get("name") == name:
            return float(fn.find("product/value").text)
    raise KeyError(name)


def test_rate_terms_are_the_shipped_lift_terms(f15):
    """Issue 13: the f15's shipped lift has CLq and CLadot terms (qbar S c/2V times q, alpha-dot;
    note their signs: CLq = -17.2 is negative in the shipped file). The imported z_q, z_alphadot must
    be -L_q/(m V) and -L_alphadot/(m V) from those numbers: lift is normal to the velocity, so the
    alpha-dot force term Z = -lift/(m V) at beta = 0, and q is the same in body and principal axes.
    The terms are linear in q and alpha-dot, so the central difference is exact to rounding:
    tolerance 1e-6 relative. The f15 shipped no side force due to p or r: y_p = y_r = 0."""
    res, out = f15
    import pss

    ap = pss.load_airplane(out)
    g, d = ap.geometry, ap.derivatives
    from pss.core.model.airplane import G_FPS2

    mV = g.weight_lb / G_FPS2 * ap.speed_fps  # the file's weight is JSBSim's mass times G_FPS2
    k = ap.qbar_psf * g.wing_area_ft2 * g.chord_ft / (2 * ap.speed_fps) / mV
    assert d.z_q == pytest.approx(-_shipped_lift_coefficient("f15", "aero/coefficient/CLq") * k, rel=1e-6)
    assert d.z_alphadot == pytest.approx(-_shipped_lift_coefficient("f15", "aero/coefficient/CLadot") * k, rel=1e-6)
    assert d.y_p == 0.0 and d.y_r == 0.0
    assert "RATE TERMS (issue 13" in ap.provenance
    assert not any(n in res.missing_terms for n in ("z_q", "y_p", "y_r", "z_alphadot"))

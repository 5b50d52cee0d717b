"""What the wheel of JSBSim aircraft needed from the generic import (pss/jsbsim_bridge/).

Each case is the smallest aircraft that shows the capability. Expected values come from outside
the code under test: JSBSim's own properties after its trim (the throttle position, the engine's
thrust against the engine file's ``maxthrust`` times its own AugThrust lookup), an exact rotation
built here, the shipped XML, and the original JSBSim model run by JSBSim (the import's step checks
compare the written file with it). Refusals go through the command line: exit 2, one line.
"""

import math

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss import cli  # noqa: E402
from pss.core.model.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge import native as nv  # noqa: E402
from pss.jsbsim_bridge import surfaces as sf  # noqa: E402
from pss.jsbsim_bridge.common import quiet_jsbsim  # noqa: E402

SMALL_GRID = "-4:12:4"


def test_principal_axes_drop_the_products_out_of_the_plane_of_symmetry():
    # a body rotated by eps about y, plus Ixy and Iyz (a pilot off the centre line): the axes must
    # be the rotation about y alone (principal y = body y), with the xz block diagonalised exactly
    eps = math.radians(2.0)
    R = np.array([[math.cos(eps), 0, math.sin(eps)], [0, 1, 0], [-math.sin(eps), 0, math.cos(eps)]])
    J = R.T @ np.diag([1500.0, 1400.0, 2500.0]) @ R
    J[0, 1] = J[1, 0] = -3.3
    J[1, 2] = J[2, 1] = -7.5
    I, T, e = imp.principal_axes(J)
    assert np.allclose(T[1], [0.0, 1.0, 0.0], atol=0.0)
    assert e == pytest.approx(eps, abs=1e-12)
    assert I == pytest.approx([1500.0, 1400.0, 2500.0], rel=1e-12)
    assert imp.asymmetric_products(J) == pytest.approx(7.5 / 1400.0, rel=1e-12)


def test_c172p_with_its_pilot_off_the_centre_line_imports_and_passes_every_check(tmp_path):
    # the c172p's pilot and tanks give Ixy, Iyz != 0; a full eigen-rotation turned the axes 1.4 deg
    # about z, so the trim had a principal sideslip and the check of L, N at trim failed (L/Ix
    # 0.32 rad/s^2). The step checks compare the written file with JSBSim's own model.
    res = imp.import_jsbsim("c172p", 5000, 0.15, alpha_deg=SMALL_GRID, root_dir=tmp_path)
    assert all(c.ok for c in res.checks), imp.check_table(res)
    assert res.T[1] == pytest.approx([0.0, 1.0, 0.0], abs=0.0)


def test_glider_trim_residual_takes_the_flight_path_angle(tmp_path):
    # SGS descending at -3 deg: the weight term of alpha-dot at trim is (g/V) cos(theta0 - alpha0).
    # JSBSim's trim leaves |wdot| <= 0.01 ft/s^2, i.e. an alpha-dot residual of about 0.01/V; the
    # bound is twice that. With cos(theta0) instead the residual is (g/V)(cos(theta0) -
    # cos(theta0 - alpha0)), computed here from the file's own angles, and well above it.
    res = imp.import_jsbsim("SGS", 3000, 0.08, alpha_deg=SMALL_GRID, root_dir=tmp_path, step_checks=False,
                            trim=nv.TrimOptions(gamma_deg=-3.0, throttle=1.0))
    ap = res.airplane
    resid = next(c for c in res.checks if c.name.startswith("trim: pss residual"))
    bound = 2 * 0.01 / ap.speed_fps
    assert resid.value <= bound, resid.detail
    g = 32.17
    old_form = g / ap.speed_fps * abs(math.cos(ap.theta0) - math.cos(ap.theta0 - ap.alpha0))
    assert old_form > 3 * bound


@pytest.mark.parametrize("throttle", [0.3, 1.0])
def test_a_fixed_throttle_stays_where_it_was_fixed(tmp_path, throttle):
    # do_trim moves the throttle commands on its udot axis whatever was asked (the c172p's
    # 'throttle 1' trimmed at 0.685 before); JSBSim's own throttle position must be the fixed one
    ad, root, _ = imp.open_loop_root("c172p", 5000, 0.15, tmp_path)
    with quiet_jsbsim() as log:
        fdm = nv.build_native_fdm(ad, root, log=log)
        tr = nv.trim_native(fdm, ad, 5000, 0.15, nv.TrimOptions(throttle=throttle))
        assert fdm["fcs/throttle-pos-norm[0]"] == pytest.approx(throttle, abs=1e-12)
        assert tr.commands[nv.THROTTLE_FIXED_PROP] == throttle


def test_the_f4n_afterburner_is_lit_at_its_throttle(tmp_path):
    # J79-GE-11A: augmethod 1, maxthrust 15800 lb; lit, each engine gives maxthrust times its
    # AugThrust lookup (JSBSim's own property), and more than military power at throttle 0.99
    thr = sf.afterburner_throttle("F4N")
    assert thr == 1.0
    ad, root, _ = imp.open_loop_root("F4N", 20000, 1.2, tmp_path, generic=True)
    with quiet_jsbsim() as log:
        fdm = nv.build_native_fdm(ad, root, log=log)
        nv.trim_native(fdm, ad, 20000, 1.2, nv.TrimOptions(throttle=thr))
        lit = fdm["propulsion/engine[0]/thrust-lbs"]
        assert lit == pytest.approx(15800.0 * fdm["propulsion/engine/AugThrust"], rel=1e-9)
        nv.trim_native(fdm, ad, 20000, 1.2, nv.TrimOptions(throttle=0.99))
        assert fdm["propulsion/engine[0]/thrust-lbs"] < 0.7 * lit


def test_an_afterburner_no_throttle_lights_is_refused(tmp_path, capsys):
    # Concorde's Olympus 593 uses augmethod 0 (engine/Olympus593Mrk610.xml)
    code = cli.main(["import-jsbsim", "Concorde", "--altitude-ft", "40000", "--mach", "1.5", "--afterburner",
                     "--out", str(tmp_path / "c.yaml")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "augmethod 0" in err and "--throttle 1" in err and "Traceback" not in err
    assert len(err.splitlines()) == 1 and not (tmp_path / "c.yaml").exists()


def test_c172x_aileron_read_through_an_fcs_component_is_driven(tmp_path):
    # c172x's aerodynamics read fcs/effective-aileron-pos, a pure_gain of the aileron difference;
    # driven itself, the import passes its checks against the original model
    res = imp.import_jsbsim("c172x", 5000, 0.15, alpha_deg=SMALL_GRID, root_dir=tmp_path)
    assert res.adapter.primary("da").prop == "fcs/effective-aileron-pos"
    assert all(c.ok for c in res.checks), imp.check_table(res)


def test_the_experiment_warning_names_the_condition_and_the_stop():
    # the f16 adapter's aileron stop is 0.375 rad (adapters/f16.yaml)
    w = imp.experiment_warning(nv.load_adapter("f16"), 30000, 0.9)
    assert "30000 ft, Mach 0.9" in w and "Mach 1.2" not in w
    assert f"{math.degrees(0.375):.4g} deg removed" in w


def test_an_unstable_pitch_step_is_compared_inside_the_grid(tmp_path):
    # the open-loop f16 diverges in pitch at Mach 0.8; beyond the alpha grid the file holds its end
    # values, so the elevator step is compared until alpha leaves the grid, and agrees there
    res = imp.import_jsbsim("f16", 20000, 0.8, alpha_deg="-8:16:4", root_dir=tmp_path)
    de = next(c for c in res.checks if c.name.startswith("step: 1 deg de"))
    assert "until alpha leaves the imported alpha grid -8 .. 16 deg" in de.detail
    assert de.ok, de.detail


@pytest.mark.parametrize("aircraft, reset", [("x24b", "reset00"), ("Short_S23", "reset02"), ("X15", "reset00")])
def test_the_default_condition_is_the_reset_file_as_jsbsim_reads_it(tmp_path, aircraft, reset):
    # ubody/wbody at 45,000 ft (x24b), a calibrated 172 kt at 5,500 ft (Short_S23), 2,000 ft/s at
    # 79,000 ft (X15, above the isothermal layer): JSBSim's own initial condition from the same file
    # gives the altitude and Mach; 1e-4 covers the gas constants (the two differ by 2e-5)
    conds = {name: (h, m) for name, h, m in imp.reset_conditions(aircraft)}
    h, m = conds[reset + ".xml"]
    ad, root, _ = imp.open_loop_root(aircraft, 10000, 0.3, tmp_path)
    with quiet_jsbsim() as log:
        fdm = nv.build_native_fdm(ad, root, log=log)
        fdm.load_ic(reset, True)
        assert h == pytest.approx(fdm["ic/h-sl-ft"], rel=1e-9)
        assert m == pytest.approx(fdm["ic/mach"], rel=1e-4)


def test_without_a_condition_the_cli_takes_the_reset_file_or_says_what_to_give(tmp_path, capsys):
    # F80C ships no reset file; one of the two options alone is refused
    for argv, words in ((["F80C"], "give --altitude-ft and --mach"), (["F80C", "--mach", "0.5"], "give both")):
        code = cli.main(["import-jsbsim", *argv, "--out", str(tmp_path / "f.yaml")])
        err = capsys.readouterr().err.strip()
        assert code == 2 and words in err and len(err.splitlines()) == 1
    assert imp.default_condition("x24b")[2] == "aircraft/x24b/reset00.xml"


def test_a_glider_trims_at_its_glide_angle_with_nothing_held(tmp_path):
    # sgs126 has no engine: in the glide the weight's component along the path balances the drag,
    # sin(gamma) = (F_aero . v_hat) / W, read here from JSBSim's own aerodynamic forces at the trim;
    # the speed hold's force left is below 1e-4 of the weight (GLIDE_TOL), hence the 1e-4 rad bound
    res = imp.import_jsbsim("sgs126", 3000, 0.08, alpha_deg=SMALL_GRID, root_dir=tmp_path, step_checks=False,
                            glide=True)
    gamma = math.radians(res.trim.options.gamma_deg)
    assert gamma < 0 and res.source["trim"]["gamma_deg"] == res.trim.options.gamma_deg
    model = nv.NativeModel.from_import(res)
    with quiet_jsbsim() as log:
        fdm, tr = model._fdm(nv.DEFAULT_RATE_HZ, nv.DEFAULT_INTEGRATOR, log)
        a, b = fdm["aero/alpha-rad"], fdm["aero/beta-rad"]
        v = (math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b))
        along = sum(fdm[f"forces/fb{ax}-aero-lbs"] * c for ax, c in zip("xyz", v))
        assert math.asin(along / fdm["inertia/weight-lbs"]) == pytest.approx(gamma, abs=1e-4)
        assert abs(imp.hold_force(fdm)) <= imp.GLIDE_TOL * fdm["inertia/weight-lbs"]
    assert all(c.ok for c in res.checks), imp.check_table(res)
    assert not any("forces/fbx-prop-lbs" in w for w in res.warnings)


def test_the_step_checks_run_the_original_model_at_the_files_mass(tmp_path):
    # the X15's rocket at full thrust burns about 3 % of its mass in the 3 s of a step; the file's
    # mass is the trim's, so JSBSim's fuel is frozen (the aileron step's small sideslip was 10.5 %
    # off with the fuel burning)
    res = imp.import_jsbsim("X15", 40000, 2.0, alpha_deg=SMALL_GRID, root_dir=tmp_path,
                            trim=nv.TrimOptions(fuel_pct=50.0, throttle=1.0))
    steps = [c for c in res.checks if c.name.startswith("step:")]
    assert len(steps) == 2 and all(c.ok for c in steps), imp.check_table(res)
    assert all("fuel frozen" in c.detail for c in steps)


def test_a_turboprop_leaves_its_trim_at_its_trimmed_thrust_and_the_native_model_stays_at_rest(tmp_path):
    # the DHC6's PT6A-27s at throttle 1. Without the settle, JSBSim's FGTurboProp resets N1 to idle
    # at the first step after the trim (thrust 840 -> 295 lb within 1.2 s, measured) and its torque
    # (-3258 ft lb of roll, absent at the trim's zero time step) rolls the airplane at 0.02 rad/s.
    # Expected: JSBSim's own thrust while stepping stays that of its trim (1 %: the settled engine
    # differs from the trim's by 0.2 %), and the free run keeps |p|, |q|, |r| below 1e-3 rad/s
    # (a twentieth of the unsettled drift; measured 3.4e-5 rad/s over 3 s)
    ad, root, _ = imp.open_loop_root("DHC6", 8000.0, 0.25, tmp_path)
    with quiet_jsbsim() as log:
        fdm = nv.build_native_fdm(ad, root, log=log)
        tr = nv.trim_native(fdm, ad, 8000.0, 0.25, nv.TrimOptions(throttle=1.0))
        assert nv.turboprop_engines(fdm) == [0, 1]
        assert tr.engine_torque_lbsft[0] < -1000.0  # the propellers' torque reaction, held at zero steps
        thrust = [fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in (0, 1)]
        nv.restore_trim(fdm, tr)
        fdm.set_trim_status(False)
        for p in nv.ENGINE_TORQUE_PROPS:
            fdm[p] = 0.0
        fdm.run_ic()
        nv.settle_engines(fdm)
        low = [min(thrust)]
        for _ in range(int(1.2 / fdm.get_delta_t())):
            fdm.run()
            low.append(min(fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in (0, 1)))
        assert min(low) == pytest.approx(min(thrust), rel=0.01)
    model = nv.NativeModel(ad, root, 8000.0, 0.25, np.eye(3), trim_options=nv.TrimOptions(throttle=1.0))
    data, t_div = model.run(Schedule.from_deg(0.0, 0.0, 0.0, None), 1.5, dt_out=0.05)
    assert math.isnan(t_div)
    assert np.max(np.abs(data[:, 1:4])) < 1e-3

"""The generic import (pss/jsbsim_bridge/surfaces.py): any JSBSim aircraft without a hand-written adapter.

Expected values come from outside the code under test: the hand-written f16 adapter (gains and
stops chosen by reading the f16's FCS by hand), the shipped XML read here with ElementTree, and
the original JSBSim model run through JSBSim's own integrator (the sign of the roll rate after an
aileron step). Refusals go through the command line, which must exit 2 with one line of reason.
"""

import math
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

jsbsim = pytest.importorskip("jsbsim")

from pss import cli  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge import native as nv  # noqa: E402
from pss.jsbsim_bridge import surfaces as sf  # noqa: E402

WHEEL = Path(jsbsim.get_default_root_dir())


def test_generic_f16_adapter_finds_the_hand_written_gains_and_stops(tmp_path):
    # the hand-written adapter of the f16 (pss/jsbsim_bridge/adapters/f16.yaml) drives
    # aileron-pos-rad, elevator-pos-rad and rudder-pos-rad with gain +1, trim gains 0.375 / 0.436 /
    # 0.524 and stops of the same size; the generic adapter must find the same from the XML alone
    path, _, _ = sf.generic_adapter("f16", 20000.0, 1.2, tmp_path)
    gen, hand = nv.load_adapter(path), nv.load_adapter("f16")
    for ctl in ("da", "de", "dr"):
        g, h = gen.primary(ctl), hand.primary(ctl)
        assert g.prop == h.prop
        assert g.gains == h.gains
        assert g.trim_props == h.trim_props
        assert g.trim_gain == pytest.approx(h.trim_gain, abs=1e-12)
        assert g.clip == pytest.approx(h.clip, abs=1e-12)
    # the f16's leading-edge flap and speed brake are read by its aerodynamics but not driven
    assert "fcs/lef-pos-rad" in gen.neutralised["(not driven)"]


def _fcs_range(aircraft, output):
    """The <range> of the aerosurface_scale writing ``output`` in the shipped XML (read here)."""
    root = ET.parse(WHEEL / "aircraft" / aircraft / f"{aircraft}.xml").getroot()
    for el in root.iter("aerosurface_scale"):
        if (el.findtext("output") or "").strip() == output:
            r = el.find("range")
            return float(r.findtext("min")), float(r.findtext("max"))
    raise KeyError(output)


@pytest.fixture(scope="module")
def f80c(tmp_path_factory):
    out = tmp_path_factory.mktemp("f80c") / "F80C.yaml"
    return imp.import_jsbsim("F80C", 20000, 0.6, alpha_deg="-4:12:4", out=out), out


def test_f80c_imports_without_an_adapter_and_passes_its_checks(f80c):
    res, out = f80c
    assert len(res.checks) == 6 and all(c.ok for c in res.checks), imp.check_table(res)
    assert res.adapter.source.endswith("jsbsim_root/adapters/F80C.yaml")
    ail = res.adapter.primary("da")
    assert ail.prop == "fcs/left-aileron-pos-rad"
    assert ail.clip == pytest.approx(_fcs_range("F80C", "fcs/left-aileron-pos-rad"), abs=1e-12)
    assert res.airplane.derivatives.at(res.airplane.alpha0).L_da > 0


def test_f80c_native_model_reloads_from_its_file_and_rolls_the_pss_way(f80c):
    # the original model, rebuilt from the written file alone (provenance -> generated adapter),
    # run by JSBSim: +2 deg of aileron must roll right (p > 0), the pss convention
    import pss
    from pss.simulation import simulate

    res, out = f80c
    ap = pss.load_airplane(out)
    df = simulate(ap, da_deg=2.0, t_end=1.0, model="jsbsim_native")
    assert df.attrs["success"] and df["p"].iloc[-1] > 0.0


def _run_cli(argv, capsys):
    code = cli.main(argv)
    err = capsys.readouterr().err.strip()
    return code, err


def test_a_surface_without_a_stated_range_is_refused_with_what_to_give(tmp_path, capsys):
    code, err = _run_cli(["import-jsbsim", "T38", "--altitude-ft", "20000", "--mach", "0.8",
                          "--out", str(tmp_path / "t38.yaml")], capsys)
    assert code == 2
    assert "fcs/elevator-pos-norm" in err and "--surface-deg" in err and "Traceback" not in err
    assert len(err.splitlines()) == 1


def test_aircraft_without_a_rudder_or_axes_is_refused(tmp_path, capsys):
    code, err = _run_cli(["import-jsbsim", "paraglider", "--altitude-ft", "3000", "--mach", "0.03",
                          "--out", str(tmp_path / "p.yaml")], capsys)
    assert code == 2 and "no rudder position" in err
    code, err = _run_cli(["import-jsbsim", "weather-balloon", "--altitude-ft", "3000", "--mach", "0.06",
                          "--out", str(tmp_path / "w.yaml")], capsys)
    assert code == 2 and "define no" in err and "LIFT" in err


def test_trim_failure_names_the_axis_and_the_afterburner_helps(tmp_path):
    # the F4N cannot reach Mach 1.2 on military thrust (issue 23); the failure must say the thrust
    # axis failed and what helps, and with the afterburner throttle (the speed hold carrying the
    # rest) it trims
    with pytest.raises(nv.TrimError, match=r"thrust \(throttle\) axis failed.*--afterburner"):
        imp.import_jsbsim("F4N", 20000, 1.2, generic=True, alpha_deg="-4:8:4", step_checks=False,
                          root_dir=tmp_path / "a")
    thr = sf.afterburner_throttle("F4N")
    res = imp.import_jsbsim("F4N", 20000, 1.2, generic=True, alpha_deg="-4:8:4", step_checks=False,
                            root_dir=tmp_path / "b", trim=nv.TrimOptions(throttle=thr))
    assert res.trim.options.throttle == thr and res.source["trim"] == {"throttle": thr}
    assert all(c.ok for c in res.checks[:2]), imp.check_table(res)


def test_a_flightgear_input_is_filled_in_and_named(tmp_path):
    # L17's FCS reads fcs/flaps-pos-deg, which none of its files defines (JSBSim's run_ic throws)
    res = imp.import_jsbsim("L17", 3000, 0.15, alpha_deg="-4:8:4", step_checks=False, root_dir=tmp_path)
    assert any("fcs/flaps-pos-deg" in w for w in res.warnings)
    assert res.adapter.init_properties == {"fcs/flaps-pos-deg": 0.0}


def _user_root(tmp_path, aircraft="F80C"):
    root = tmp_path / "myroot"
    shutil.copytree(WHEEL / "aircraft" / aircraft, root / "aircraft" / aircraft)
    shutil.copytree(WHEEL / "engine", root / "engine")
    shutil.copytree(WHEEL / "systems", root / "systems")
    return root


def test_user_root_imports_and_a_hostile_one_is_refused_before_jsbsim(tmp_path, capsys):
    root = _user_root(tmp_path)
    # an output directive naming a file anywhere: JSBSim would create it when loading the model
    planted = tmp_path / "elsewhere" / "written-by-jsbsim.csv"
    planted.parent.mkdir()
    f = root / "aircraft" / "F80C" / "F80C.xml"
    f.write_text(f.read_text().replace("</fdm_config>", f'<output name="{planted}" type="CSV" rate="10">'
                                       "<velocities>ON</velocities></output>\n</fdm_config>"))
    res = imp.import_jsbsim("F80C", 20000, 0.6, jsbsim_root=root, alpha_deg="-4:8:4", step_checks=False,
                            root_dir=tmp_path / "out")
    assert res.adapter.root == root.resolve()
    assert all(c.ok for c in res.checks), imp.check_table(res)
    assert not planted.exists()
    # the same aircraft with a billion-laughs DOCTYPE: refused by the XML check, exit 2, naming the file
    text = f.read_text()
    f.write_text(text.replace("<fdm_config", '<!DOCTYPE x [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>\n<fdm_config', 1))
    code, err = _run_cli(["import-jsbsim", "F80C", "--root", str(root), "--altitude-ft", "20000", "--mach", "0.6",
                          "--out", str(tmp_path / "bad.yaml")], capsys)
    assert code == 2 and "aircraft/F80C/F80C.xml" in err and "<!ENTITY b>" in err
    assert not (tmp_path / "bad.yaml").exists()
    # an engine include that escapes the root
    f.write_text(text.replace('file="J33-A-35"', 'file="../../../../etc/passwd"', 1))
    code, err = _run_cli(["import-jsbsim", "F80C", "--root", str(root), "--altitude-ft", "20000", "--mach", "0.6",
                          "--out", str(tmp_path / "bad.yaml")], capsys)
    assert code == 2 and "parent folder" in err and "engine" in err

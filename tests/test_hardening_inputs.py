"""Regression tests of issue 16, items 1-3 and 7-10: names, YAML, ranges, sizes, CLI numbers, API parameters."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest
import yaml

import pss
from pss.airplane_file import AirplaneFileError, load_airplane, safe_name
from pss.campaign.schema import CampaignError, load_campaign, parse_campaign
from pss.cli import main
from pss.paths import UnsafePathError, inside
from pss.yaml_io import YamlError, excerpt, load_yaml, loads_yaml

REPO = Path(__file__).resolve().parents[1]
A_TEXT = (REPO / "pss" / "airplanes" / "A.yaml").read_text()
A = yaml.safe_load(A_TEXT)
T1 = str(REPO / "tests" / "data" / "fighter_test.yaml")
BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n" for p, c in zip("abcdefgh", "bcdefghi"))


def _write(path: Path, data) -> Path:
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def _airplane(**changes):
    d = yaml.safe_load(A_TEXT)
    for dotted, v in changes.items():
        cur = d
        *head, last = dotted.split("__")
        for k in head:
            cur = cur[k]
        cur[last] = v
    return d


# --- 1. names are names -------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["../../../../elsewhere/PWN", "F/A-18", "..", ".hidden", "a\\b", "ä ö", "x" * 300])
def test_safe_name_is_one_plain_path_component(name):
    s = safe_name(name)
    assert s and len(s) <= 80 and "/" not in s and "\\" not in s and not s.startswith(".")
    assert Path(s).name == s


def test_safe_name_keeps_plain_names_and_separates_mapped_ones():
    assert safe_name("A") == "A" and safe_name("fighter_T1-2.b") == "fighter_T1-2.b"
    assert safe_name("F/A-18") != safe_name("F_A-18")  # the hash keeps distinct names distinct


def test_inside_refuses_paths_that_leave_the_root(tmp_path):
    assert inside(tmp_path, "a/b.xml") == tmp_path / "a" / "b.xml"
    for bad in ("../x", "/etc/passwd", "a/../../x", "."):
        with pytest.raises(UnsafePathError):
            inside(tmp_path, bad)


def test_export_with_a_path_as_name_writes_inside_out(tmp_path):
    ap = pss.airplane_file.parse_airplane(_airplane(name="../../../../elsewhere/PWN"))
    from pss.jsbsim_bridge.export import export_jsbsim

    (written,) = export_jsbsim([ap], tmp_path / "m")
    assert (tmp_path / "m").resolve() in written.resolve().parents
    assert {p.name for p in tmp_path.iterdir()} == {"m"}


def test_jsbsim_runs_an_airplane_named_with_a_slash():
    pytest.importorskip("jsbsim")
    ap = pss.airplane_file.parse_airplane(_airplane(name="F/A-18"))
    df = pss.simulate(ap, 5.0, t_end=0.5, model="jsbsim", dt_out=0.05)
    assert df.attrs["success"] and len(df) == 11  # a real run, not a failure recorded as "diverged"


def test_a_file_that_is_not_an_airplane_is_never_quoted(tmp_path):
    f = _write(tmp_path / "secrets.yaml", {"db_password": "hunter2", "user": "root"})
    with pytest.raises(AirplaneFileError) as e:
        load_airplane(f)
    assert "not an airplane file" in str(e.value) and "hunter2" not in str(e.value)
    g = _write(tmp_path / "a.yaml", {**A, "L_bta": "x" * 10_000})  # an airplane file: key and value named
    with pytest.raises(AirplaneFileError) as e:
        load_airplane(g)
    assert "'L_bta': unknown key" in str(e.value) and len(str(e.value)) < 300  # the value is cut short


def test_campaign_airplane_path_is_relative_to_the_campaign_file(tmp_path, monkeypatch):
    (tmp_path / "camp" / "planes").mkdir(parents=True)
    (tmp_path / "camp" / "planes" / "a.yaml").write_text(A_TEXT)
    c = _write(tmp_path / "camp" / "c.yaml", {"name": "c", "studies": [
        {"name": "s", "airplane": "planes/a.yaml", "cases_da_deg": [5]}]})
    monkeypatch.chdir(tmp_path)  # not the campaign's folder
    assert load_campaign(c).airplanes["planes/a.yaml"].name == "A"
    (tmp_path / "camp" / "s.yaml").write_text("db_password: hunter2\n")
    _write(c, {"name": "c", "studies": [{"name": "s", "airplane": "s.yaml"}]})
    with pytest.raises(CampaignError) as e:
        load_campaign(c)
    assert "not an airplane file" in str(e.value) and "hunter2" not in str(e.value)


@pytest.mark.parametrize("output", ["../x", "/tmp/x", "a/../../x", ".."])
def test_campaign_output_must_stay_below_the_current_folder(output):
    with pytest.raises(CampaignError, match="output"):
        parse_campaign({"name": "c", "output": output, "studies": [{"name": "s", "airplane": T1}]})


# --- 2. YAML: aliases, duplicates, encodings, nesting, size, syntax -------------------------------------
def test_alias_bomb_is_refused_at_once_with_a_short_message(tmp_path):
    f = _write(tmp_path / "bomb.yaml", BOMB + A_TEXT)
    t0 = time.perf_counter()
    with pytest.raises(AirplaneFileError) as e:
        load_airplane(f)
    assert time.perf_counter() - t0 < 5  # not a timing test: the unfixed code took 45 s and 1.5 GB
    assert "aliases" in str(e.value) and str(f) in str(e.value) and len(str(e.value)) < 300


@pytest.mark.parametrize("text,what", [
    ("a: 1\nb: 2\na: 3\n", "duplicate key 'a'"),
    ("x:\n  y: 1\n  y: 2\n", "duplicate key 'y'"),
    ("<<: {a: 1}\n", "merge keys"),
    ("a: [" * 40 + "]" * 40, "nested deeper"),
    ("a: [1, 2\n", "not valid YAML at line"),
    ("a: !!python/object/apply:os.system ['true']\n", "not valid YAML"),
])
def test_yaml_defects_name_the_file(text, what):
    with pytest.raises(YamlError) as e:
        loads_yaml(text, "f.yaml")
    assert str(e.value).startswith("f.yaml: ") and what in str(e.value)


def test_encodings_and_size(tmp_path):
    (tmp_path / "u16.yaml").write_bytes(A_TEXT.encode("utf-16"))
    (tmp_path / "l1.yaml").write_bytes("name: Avi\xf3n\n".encode("latin-1"))
    (tmp_path / "big.yaml").write_bytes(b"#" * 1_100_000)
    (tmp_path / "bom.yaml").write_bytes(b"\xef\xbb\xbfa: 1\n")
    with pytest.raises(YamlError, match="UTF-16"):
        load_yaml(tmp_path / "u16.yaml")
    with pytest.raises(YamlError, match="not UTF-8 .*line 1"):
        load_yaml(tmp_path / "l1.yaml")
    with pytest.raises(YamlError, match="larger than"):
        load_yaml(tmp_path / "big.yaml")
    assert load_yaml(tmp_path / "bom.yaml") == {"a": 1}


def test_yaml_12_exponents_are_numbers():
    assert loads_yaml("[1e3, 6.91e2, -2E-4, e5]") == [1000.0, 691.0, -0.0002, "e5"]


def test_excerpt_is_bounded():
    assert len(excerpt("x" * 10**6)) <= 80 and len(excerpt([[1] * 1000] * 1000)) <= 80


def test_campaign_syntax_error_names_the_file_and_drops_pydantic_prefixes(tmp_path):
    f = _write(tmp_path / "c.yaml", "name: c\nstudies: [\n")
    with pytest.raises(CampaignError) as e:
        load_campaign(f)
    assert str(e.value).startswith(f"{f}: not valid YAML at line") and "<unicode string>" not in str(e.value)
    with pytest.raises(CampaignError) as e:
        parse_campaign({"name": "c", "studies": [{"name": "s", "airplane": T1, "da_range_deg": [5, 1]}]})
    assert "Value error" not in str(e.value)


# --- 3. loops that cannot end; 8. silent acceptance; 9. sizes -------------------------------------------
def _study(**kw):
    return {"name": "c", "studies": [{"name": "s", "airplane": T1, "cases_da_deg": [5], **kw}]}


@pytest.mark.parametrize("study,key", [
    ({"bisection_tol_deg": 1e-12}, "bisection_tol_deg must be at least 0.001"),
    ({"t_end_s": "2"}, "t_end_s: must be a number, got '2'"),
    ({"degree": 5.0}, "degree: must be a whole number, got 5.0"),
    ({"critical": "no"}, "critical: must be true or false, got 'no'"),
    ({"de_deg": []}, "de_deg and dr_deg must each hold at least one value"),
    ({"de_deg": 1e308}, "beyond the physical range"),
    ({"dt_out_s": 1e-9}, "dt_out_s must be at least 0.001"),
    ({"de_deg": list(range(-40, 40)), "dr_deg": list(range(-40, 40)), "cases_da_deg": list(range(10))},
     "declares 230400 runs"),  # 80 x 80 settings x (10 cases + 2 onset sides) x 3 checks
])
def test_campaign_values_are_checked(study, key):
    with pytest.raises(CampaignError) as e:
        parse_campaign(_study(**study))
    assert key in str(e.value)


def test_duplicate_key_in_a_campaign_file(tmp_path):
    f = _write(tmp_path / "c.yaml", f"name: c\nsettings: {{t_end_s: 2.0, t_end_s: 600.0}}\n"
                                    f"studies: [{{name: s, airplane: {T1}}}]\n")
    with pytest.raises(CampaignError, match="duplicate key 't_end_s'"):
        load_campaign(f)


def test_size_limit_can_be_raised_and_schema_version_is_checked():
    big = _study(de_deg=list(range(-40, 40)), dr_deg=list(range(-40, 40)), cases_da_deg=list(range(10)))
    assert parse_campaign({**big, "max_runs": 230400}).campaign.max_runs == 230400
    assert parse_campaign({**_study(), "schema_version": 1}).campaign.schema_version == 1
    with pytest.raises(CampaignError, match="schema version 1, got 2"):
        parse_campaign({**_study(), "schema_version": 2})


def test_onset_search_refuses_a_tolerance_that_rounds_to_zero():
    from pss.campaign import jobs

    spec = jobs.onset_spec(side=1, da_max_deg=10.0, step_deg=1.0, tol_deg=1e-12, airplane="x", fingerprint="f",
                           model="gravity_free", de_deg=0.0, dr_deg=0.0, pulse_s=None, t_end_s=1.0,
                           window_s=1.0, dt_out_s=0.05)
    with pytest.raises(ValueError, match="tol_deg"):
        next(jobs.onset_steps(spec))
    with pytest.raises(ValueError, match="tol_deg"):
        pss.simulation.critical_da_deg(T1, 0.0, 10.0, tol_deg=1e-12)


@pytest.mark.parametrize("change,key", [
    ({"derivatives__L_p": None}, "derivatives.L_p"),
    ({"derivatives__L_p": 1e308}, "derivatives.L_p"),
    ({"derivatives__L_p": "2"}, "derivatives.L_p"),
    ({"derivatives": {}}, "aileron has no effect"),
    ({"flight_condition__alpha0_deg": 90}, "alpha0_deg"),
    ({"flight_condition__alpha0_deg": 1e308}, "alpha0_deg"),
    ({"flight_condition__speed_fps": "691"}, "speed_fps"),
    ({"inertia_slug_ft2__Ix": 1e308}, "Ix"),
    ({"name": 5}, "name"),
    ({"derivatives__N_r": {"poly_alpha": [0.0] * 2000}}, "at most 16"),
])
def test_airplane_values_are_checked(tmp_path, change, key):
    f = _write(tmp_path / "p.yaml", _airplane(**change))
    with pytest.raises(AirplaneFileError) as e:
        load_airplane(f)
    assert key in str(e.value) and str(f) in str(e.value) and len(str(e.value)) < 1000


# --- 7. command line ----------------------------------------------------------------------------------
@pytest.mark.parametrize("argv,msg", [
    (["solve", "A", "--da", "nan"], "--da: must be a finite number"),
    (["critical", "A", "--de", "inf"], "--de: must be a finite number"),
    (["folds", "A", "--da=-1e308:5"], "--da: must be in [-90, 90]"),
    (["simulate", "A", "--t-end", "1e9"], "--t-end: must be in (0, 3600]"),
    (["simulate", "A", "--dt-out", "1e-9"], "--dt-out: must be in [0.0001, 1]"),
    (["simulate", "A", "--t-end", "3600", "--dt-out", "0.001"], "samples; at most"),
])
def test_cli_numbers(argv, msg, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"pss {argv[0]}: ") and msg in err


def test_cli_out_naming_a_file(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f").write_text("x")
    _write(tmp_path / "c.yaml", _study())
    for argv in (["export-jsbsim", "A", "--out", "f"], ["run", "c.yaml", "--out", "f"],
                 ["run", "c.yaml", "--out", "f/sub"], ["solve", "A", "--csv", "."]):
        try:
            rc = main(argv)
        except SystemExit as e:  # `pss run` exits by itself
            rc = e.code
        assert rc == 2, argv
        assert "Traceback" not in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml", "f"]


# --- 10. API parameters ---------------------------------------------------------------------------------
@pytest.mark.parametrize("call,msg", [
    (lambda: pss.simulate(T1, 5, t_end=1, rtol=math.nan), "rtol"),
    (lambda: pss.simulate_batch(T1, [], t_end=1), "empty"),
    (lambda: pss.simulate_batch(T1, [{"da_deg": 5}], t_end=1, atol=-1.0), "atol"),
    (lambda: pss.solve(T1, 5, jacobian="bogus"), "jacobian"),
    (lambda: pss.solve(T1, 5, growth=math.nan), "growth"),
    (lambda: pss.solve(T1, math.nan), "da_deg"),
    (lambda: pss.branches(T1, points_per_branch=-5), "points_per_branch"),
    (lambda: pss.critical_controls(T1, de_deg=math.nan), "de_deg"),
    (lambda: pss.folds(T1, da_deg=(0, math.inf)), "da_high"),
    (lambda: pss.simulate(T1, 5, t_end=1e9), "output samples"),  # was a MemoryError
    (lambda: pss.simulate_batch(T1, [{"da_deg": 5}] * 1000, t_end=600, dt_out=0.01), "too large"),
])
def test_api_parameters_are_checked(call, msg):
    """Each is refused by name, as a pss.ArgumentError: a PssError (one ``except pss.PssError``
    catches every refusal) and a ValueError (callers that caught that keep working)."""
    with pytest.raises(pss.ArgumentError, match=msg) as e:
        call()
    assert isinstance(e.value, pss.PssError) and isinstance(e.value, ValueError)


# --- 6. divergence before the first output sample --------------------------------------------------------
def test_divergence_before_the_first_output_sample():
    """L_p = +500 /s: p grows like exp(500 t) and crosses the divergence bound near t = 0.03 s, before
    the first output sample at 1 s. Both integrators must report it, not raise."""
    from pss.core.simulate import integrate as I
    from pss.core.model.inputs import Schedule

    ap = pss.airplane_file.parse_airplane(_airplane(derivatives__L_p=500.0))
    s = Schedule.from_deg(5.0, 0.0, 0.0, None)
    tr = I.integrate(ap, s, 10.0, "appendix_a", 1.0)
    bt = I.integrate_batch(ap, [s, s], 10.0, "appendix_a", 1.0)
    assert not tr.success and 0 < tr.t_diverged < 1.0 and tr.t.tolist() == [0.0]
    assert not bt.success.any() and (bt.t_diverged < 1.0).all()
    # a divergence inside the window is a departure (the documented campaign rule), not "no verdict"
    from pss.campaign.jobs import run_simulation, sim_spec

    spec = sim_spec(airplane="x", fingerprint="f", model="appendix_a", da_deg=5.0, de_deg=0.0, dr_deg=0.0,
                    pulse_s=None, t_end_s=10.0, window_s=10.0, dt_out_s=1.0)
    res, _ = run_simulation(spec, ap)
    assert res["status"] == "diverged" and res["jumped"] is True and res["t_fail_s"] < 1.0


@pytest.mark.parametrize("kw, msg", [
    ({"da_deg": float("nan")}, "da_deg must be a finite number"),
    ({"da_deg": (float("nan"), 1.0)}, "da_deg low must be a finite number"),
    ({"de_deg": (0.0, float("inf"))}, "de_deg high must be a finite number"),
    ({"dr_deg": "x"}, "dr_deg must be a finite number"),
    ({"da_deg": (1.0, 2.0, 3.0)}, "da_deg must be a number of degrees or a (low, high) range"),
])
def test_certify_refuses_a_non_finite_box_by_name(kw, msg):
    """A NaN box used to reach the core's polynomial check ("coefficients must be finite") instead of
    naming the argument."""
    with pytest.raises(pss.ArgumentError) as e:
        pss.certify("A", **kw)
    assert msg in str(e.value)

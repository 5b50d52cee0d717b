"""Airplane files: a wrong file is an error that names the file, the key and the value."""

from __future__ import annotations

import math

import pytest
import yaml

from pss.airplane_file import AirplaneFileError, airplane_to_dict, builtin_names, load_airplane, parse_airplane
from tests.conftest import DATA


def _base():
    return yaml.safe_load((DATA / "fighter_test.yaml").read_text())


def _error(tmp_path, mutate) -> str:
    d = _base()
    mutate(d)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(AirplaneFileError) as ei:
        load_airplane(path)
    msg = str(ei.value)
    assert str(path) in msg  # the file
    return msg


def test_unknown_key_is_named(tmp_path):
    msg = _error(tmp_path, lambda d: d["derivatives"].update(L_bta=-3.0))
    assert "derivatives.L_bta" in msg and "unknown key" in msg and "-3.0" in msg


def test_missing_flight_condition_is_named(tmp_path):
    msg = _error(tmp_path, lambda d: d.pop("flight_condition"))
    assert "flight_condition" in msg and "missing" in msg
    msg = _error(tmp_path, lambda d: d["flight_condition"].pop("speed_fps"))
    assert "flight_condition.speed_fps" in msg


def test_non_physical_inertia_is_named(tmp_path):
    msg = _error(tmp_path, lambda d: d["inertia_slug_ft2"].update(Iz=1.0e6))
    assert "inertia_slug_ft2" in msg and "Ix + Iy < Iz" in msg and "1000000" in msg


def test_non_number_is_named(tmp_path):
    msg = _error(tmp_path, lambda d: d["derivatives"].update(L_p="fast"))
    assert "derivatives.L_p" in msg and "'fast'" in msg
    msg = _error(tmp_path, lambda d: d["flight_condition"].update(alpha0_deg=True))
    assert "flight_condition.alpha0_deg" in msg


def test_not_a_file_or_builtin(tmp_path):
    with pytest.raises(AirplaneFileError, match="no such airplane file"):
        load_airplane(tmp_path / "nope.yaml")


def test_degrees_become_radians_and_theta0_defaults_to_alpha0():
    ap = load_airplane(DATA / "fighter_test.yaml")
    assert ap.alpha0 == pytest.approx(math.radians(4.0), rel=1e-15)
    assert ap.theta0 == ap.alpha0
    assert ap.derivatives.L_q == 0.0  # a missing derivative is 0, as the format says


def test_round_trip_and_builtins_load():
    assert {"A", "B", "C", "D"} <= set(builtin_names())
    for name in ("A", "B", "C", "D"):
        ap = load_airplane(name)
        again = parse_airplane(airplane_to_dict(ap), "round-trip")
        assert again.derivatives == ap.derivatives and again.Ix == ap.Ix and again.alpha0 == pytest.approx(ap.alpha0)


# --- the optional force rate terms of issue 13 -----------------------------------------------------
def test_rate_terms_round_trip_and_default_to_zero():
    from pss.airplane_file import airplane_to_dict, parse_airplane

    base = load_airplane("A")
    assert (base.derivatives.z_q, base.derivatives.z_alphadot, base.derivatives.y_p, base.derivatives.y_r) == (0.0,) * 4
    d = airplane_to_dict(base)
    d["derivatives"].update(z_q=-0.05, z_alphadot=-0.02, y_p=0.01, y_r={"alpha_deg": [0.0, 20.0], "value": [0.02, 0.04]})
    ap = parse_airplane(d, "<rate terms>")
    assert (ap.derivatives.z_q, ap.derivatives.z_alphadot, ap.derivatives.y_p) == (-0.05, -0.02, 0.01)
    assert ap.derivatives.y_r(math.radians(10.0)) == pytest.approx(0.03, rel=1e-15)
    assert parse_airplane(airplane_to_dict(ap), "<again>").derivatives == ap.derivatives


@pytest.mark.parametrize("value, shown", [(1.0, "got 1.0"), (2.5, "got 2.5"),
                                          ({"alpha_deg": [0, 10, 20], "value": [0.1, 0.5, 1.2]}, "1.2 at alpha 20.0 deg"),
                                          ({"poly_alpha": [0.5, 1.0]}, "at alpha")])
def test_z_alphadot_of_one_or_more_is_a_clear_error(tmp_path, capsys, value, shown):
    """alpha-dot (1 - z_alphadot) = ... (A4): z_alphadot >= 1 anywhere is refused, naming the file,
    the key and the value; the CLI exits 2 and writes nothing."""
    import yaml

    from pss.airplane_file import airplane_to_dict
    from pss.cli import main

    d = airplane_to_dict(load_airplane("A"))
    d["derivatives"]["z_alphadot"] = value
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(AirplaneFileError) as err:
        load_airplane(path)
    msg = str(err.value)
    assert str(path) in msg and "derivatives.z_alphadot" in msg and shown in msg and "below 1" in msg
    out = tmp_path / "out"
    assert main(["export-jsbsim", str(path), "--out", str(out)]) == 2
    assert "derivatives.z_alphadot" in capsys.readouterr().err
    assert not out.exists() or not any(out.rglob("*.xml"))


def test_write_airplane_file_round_trip_and_style(tmp_path):
    """The one airplane-file writer: what it writes loads back to the same airplane, with the header
    line first and the multi-line provenance as a literal block (or PyYAML's plain style if asked)."""
    from pss.airplane_file import airplane_to_dict, load_airplane, write_airplane_file

    ap = load_airplane("A")
    p = write_airplane_file(airplane_to_dict(ap), tmp_path / "sub" / "A.yaml", "a header")
    text = p.read_text()
    assert text.startswith("# a header\nname: A\n")
    assert "provenance: |" in text
    back = load_airplane(p)
    assert back.derivatives == ap.derivatives and back.provenance == ap.provenance
    q = write_airplane_file(airplane_to_dict(ap), tmp_path / "B.yaml", literal_blocks=False)
    assert "provenance: |" not in q.read_text() and load_airplane(q).provenance == ap.provenance


def test_write_airplane_file_reproduces_every_shipped_file():
    """Every shipped airplane file (the calibrated A-D and the ensemble picks) was written by the style
    this writer keeps: reading one and writing it again with its own header line gives the same bytes."""
    import yaml

    from pss.airplane_file import builtin_path, builtin_names, write_airplane_file

    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as d:
        for name in builtin_names():
            text = builtin_path(name).read_text()
            header, _, body = text.partition("\n")
            assert header.startswith("# ")
            again = write_airplane_file(yaml.safe_load(body), Path(d) / f"{name}.yaml", header[2:]).read_text()
            assert again == text, name

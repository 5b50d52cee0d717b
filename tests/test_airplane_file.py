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

"""Airplane files with alpha-dependent derivatives (Appendix B): format, values and errors.

Expected values are exact by construction (polynomial evaluation, linear interpolation of the
file's own table); errors must name the file, the key and the value.
"""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml

from pss.airplane_file import AirplaneFileError, airplane_to_dict, builtin_names, load_airplane, parse_airplane
from pss.core.model.airplane import AlphaPoly, AlphaTable

DATA = Path(__file__).resolve().parent / "data"


def _base() -> dict:
    return yaml.safe_load((DATA / "fighter_test.yaml").read_text())


def _with(key, value) -> dict:
    d = _base()
    d["derivatives"][key] = value
    return d


def test_poly_alpha_is_a_polynomial_in_absolute_alpha_rad():
    ap = parse_airplane(_with("N_beta", {"poly_alpha": [2.3, 1.5, -4.0]}), "t.yaml")
    f = ap.derivatives.N_beta
    assert isinstance(f, AlphaPoly) and not ap.is_linear
    a = np.array([-0.3, 0.0, ap.alpha0, 0.5])
    assert np.allclose(f(a), 2.3 + 1.5 * a - 4.0 * a ** 2, rtol=1e-15, atol=1e-15)
    assert np.allclose(f.derivative(a), 1.5 - 8.0 * a, rtol=1e-15, atol=1e-15)
    # the equations see it at alpha = alpha0 + dalpha
    assert ap.derivatives_at(0.1).N_beta == pytest.approx(f(ap.alpha0 + 0.1), rel=1e-15)


def test_alpha_table_interpolates_linearly_in_degrees_and_holds_its_ends():
    ap = parse_airplane(_with("L_beta", {"alpha_deg": [-10, 0, 20], "value": [-20.0, -15.0, 5.0]}), "t.yaml")
    f = ap.derivatives.L_beta
    assert isinstance(f, AlphaTable)
    r = math.radians
    assert f(r(10.0)) == pytest.approx(-5.0, abs=1e-12)       # half way between 0 and 20 deg
    assert f(r(-5.0)) == pytest.approx(-17.5, abs=1e-12)
    assert f(r(-30.0)) == -20.0 and f(r(45.0)) == 5.0           # end values held
    assert f.derivative(r(10.0)) == pytest.approx(20.0 / r(20.0), rel=1e-12)
    assert f.derivative(r(50.0)) == 0.0
    # complex argument (complex-step): the imaginary part carries the slope
    assert (f(r(10.0) + 1e-30j).imag / 1e-30) == pytest.approx(20.0 / r(20.0), rel=1e-12)


def test_constant_files_are_unchanged_and_linear():
    for name in builtin_names():
        ap = load_airplane(name)
        assert ap.is_linear
        assert all(type(v) is float for v in ap.derivatives.as_dict().values())


def test_nonlinear_airplane_round_trips_and_pickles():
    ap = load_airplane(DATA / "nonlinear_fighter.yaml")
    again = parse_airplane(airplane_to_dict(ap), ap.source)
    for k, v in ap.derivatives.as_dict().items():
        w = getattr(again.derivatives, k)
        if isinstance(v, AlphaTable):
            assert np.allclose(v.alpha, w.alpha, rtol=1e-13) and v.values == w.values
        else:
            assert v == w
    back = pickle.loads(pickle.dumps(ap))
    assert back == ap and hash(back) == hash(ap)


@pytest.mark.parametrize("value, words", [
    ({"alpha_deg": [0, 10, 5], "value": [1, 2, 3]}, ["strictly increasing", "5.0"]),
    ({"alpha_deg": [0, 10], "value": [1.0]}, ["2 entries", "value has 1"]),
    ({"alpha_deg": [0], "value": [1.0]}, ["at least two"]),
    ({"alpha_deg": [0, "ten"], "value": [1, 2]}, ["alpha_deg[1]", "'ten'"]),
    ({"alpha_deg": [0, 10], "value": [1, float("nan")]}, ["value[1]", "nan"]),
    ({"poly_alpha": []}, ["poly_alpha", "non-empty"]),
    ({"poly_alpha": [1.0, None]}, ["poly_alpha[1]", "None"]),
    ({"poly": [1.0]}, ["poly_alpha", "'poly'"]),
    ({"poly_alpha": [1.0], "alpha_deg": [0, 1]}, ["keys"]),
])
def test_malformed_alpha_derivatives_name_file_key_and_value(value, words):
    with pytest.raises(AirplaneFileError) as err:
        parse_airplane(_with("L_beta", value), "my_plane.yaml")
    msg = str(err.value)
    assert "my_plane.yaml" in msg and "derivatives.L_beta" in msg
    for w in words:
        assert w in msg, msg


def test_linear_predictor_refuses_alpha_dependent_derivatives_clearly():
    ap = load_airplane(DATA / "nonlinear_fighter.yaml")
    with pytest.raises(TypeError, match="L_beta depends on alpha"):
        ap.hat("L_beta")
    assert ap.linearised().is_linear
    assert ap.linearised().derivatives.L_beta == pytest.approx(10.108437023, rel=1e-12)  # table value at 4 deg

"""The predictor interface (pss.core.interface): one dispatch, the same defaults, typed refusals.

Expected values are the module functions each predictor wraps (called directly, with the degree
spelled out), so a wrapper that dropped or changed an argument would show as a difference.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pss
from pss.core.appendix_b import predictor as appendix_b
from pss.core.polynomial import critical
from pss.core.polynomial import solutions
from pss.core.errors import NotSupported, PssError
from pss.core.interface import CAPABILITIES, Predictor, predictor_for
from pss.core.predictor import PolynomialPredictor

DATA = Path(__file__).parents[1] / "data"
ROOT = Path(__file__).parents[2]


@pytest.fixture(scope="module")
def nl():
    return pss.load_airplane(DATA / "nonlinear_fighter.yaml")


def _same_solutions(a, b):
    for k in ("p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic", "segment"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k


def test_predictor_for_picks_the_implementation_by_aerodynamics(nl):
    a = predictor_for(pss.load_airplane("A"))
    b = predictor_for(nl)
    assert isinstance(a, PolynomialPredictor) and isinstance(b, appendix_b.AppendixBPredictor)
    assert isinstance(a, Predictor) and isinstance(b, Predictor)
    assert b.trim_linear.is_linear and a.trim_linear is a.airplane


def test_the_default_degree_is_5_for_both_and_the_module_functions_keep_theirs(nl):
    A = pss.load_airplane("A")
    da, de = math.radians(6.0), math.radians(1.0)
    _same_solutions(predictor_for(A).solve(da, de), solutions.solve(A, da, de, 0.0, 5))
    _same_solutions(predictor_for(nl).solve(da, de), appendix_b.solve(nl, da, de, 0.0, 5))
    assert predictor_for(nl).solve(da, de).degree == 5
    assert appendix_b.solve(nl, da, de).degree == 9  # the Appendix-B module's own default is unchanged


def test_the_wrappers_pass_every_argument(nl):
    A = pss.load_airplane("A")
    rng = (math.radians(-30.0), math.radians(30.0))
    assert predictor_for(A).critical_controls(0.0, 0.0, rng, degree=9, use_attractors=False) == \
        critical.critical_controls(A, 0.0, 0.0, rng, 9, use_attractors=False)
    got = predictor_for(nl).critical_controls(0.0, 0.0, rng, degree=9)
    want = appendix_b.critical_controls(nl, 0.0, 0.0, rng, 9)
    assert [sorted(r.items()) for r in got] == [sorted(r.items()) for r in want]
    b = predictor_for(A).critical_boundary((-0.05, 0.05))
    c = critical.critical_boundary(A, (-0.05, 0.05))
    assert all(np.array_equal(b[k], c[k], equal_nan=True) for k in ("p", "da", "de"))


def test_appendix_b_refuses_the_optional_capabilities_with_a_typed_error(nl):
    pred = predictor_for(nl)
    assert not any(pred.supports(c) for c in CAPABILITIES)
    assert all(predictor_for(pss.load_airplane("B")).supports(c) for c in CAPABILITIES)
    for call in (lambda: pred.critical_boundary((-0.05, 0.05)), pred.phillips_rates,
                 lambda: pred.certify((-0.1, 0.1), 0.0, 0.0),
                 lambda: pred.solve(0.1, 0.0, jacobian_kind="eq17")):
        with pytest.raises(NotSupported, match=nl.name) as err:
            call()
        assert isinstance(err.value, PssError) and isinstance(err.value, NotImplementedError)
    assert pss.api.LinearOnlyError is NotSupported  # the former name, for one release


def test_the_linear_path_imports_neither_appendix_b_nor_scipy_optimize():
    """Checked in a fresh interpreter: what a linear airplane's predictions load."""
    code = ("import sys, pss; ap = pss.load_airplane('A');"
            "pss.bifurcations(ap, [0, 2], da_deg=(-30, 30)); pss.critical_controls(ap);"
            "pss.solve(ap, 6.0, label=True); pss.branches(ap, degree=9);"
            "print('pss.core.appendix_b.predictor' in sys.modules, 'scipy.optimize' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert out.stdout.split() == ["False", "False"]

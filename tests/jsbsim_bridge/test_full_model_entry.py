"""The public ways to the full model: ``pss.predictor(ap, model="full")`` and :func:`run_full_model` (the
entry of ``pss full-model``), on the f16 at 20,000 ft, Mach 1.2 (open loop, aileron stop removed)."""

from __future__ import annotations

import io
import math

import pytest

jsbsim = pytest.importorskip("jsbsim")

import pss  # noqa: E402
from pss.core.errors import NotSupported, PssError  # noqa: E402
from pss.core.interface import Predictor  # noqa: E402
from pss.core.predictor import PolynomialPredictor  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402
from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor  # noqa: E402
from pss.jsbsim_bridge.full_model_summary import run_full_model  # noqa: E402


@pytest.fixture(scope="module")
def f16_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("f16e") / "f16.yaml"
    imp.import_jsbsim("f16", 20000, 1.2, alpha_deg="-4:12:4", out=out, step_checks=False)
    return out


def test_predictor_picks_the_model_asked_for(f16_file):
    assert isinstance(pss.predictor("A"), PolynomialPredictor)
    with pytest.raises(NotSupported, match="imported from JSBSim"):
        pss.predictor("A", model="full")
    with pytest.raises(PssError, match="model must be one of"):
        pss.predictor("A", model="jsbsim")
    pr = pss.predictor(f16_file, model="full")
    assert isinstance(pr, FullModelPredictor) and isinstance(pr, Predictor)
    assert pss.predictor(pss.load_airplane(f16_file), model="full") is pr  # one per airplane and process
    # the file's own predictor for the same airplane is Appendix B's (tables in alpha)
    assert pss.predictor(f16_file).kind == "appendix_b"


def test_run_full_model_prints_checks_branches_and_the_basic_fold(f16_file):
    buf = io.StringIO()
    s = run_full_model(f16_file, 0.0, (0.0, 35.0), multistart=False, out=buf)
    text = buf.getvalue()
    assert text == s.text + "\n"
    for part in ("construction checks", "trim residual", "L_beta", "folds and Hopf points", "critical controls"):
        assert part in text
    row = s.critical.iloc[0]
    # the prototype: basic fold 32.54 deg at de 0 (printed to 0.01 deg)
    assert row["critical_kind"] == "fold" and row["da_critical_deg"] == pytest.approx(32.54, abs=0.02)
    assert (s.bifurcations["type"] == "fold").any() and s.branches["basic"].sum() == 1
    with pytest.raises(NotSupported):
        run_full_model("A", 0.0, (0.0, 10.0), out=None)
    with pytest.raises(PssError, match="low < high"):
        run_full_model(f16_file, 0.0, (10.0, 0.0), out=None)

"""The no-jump certificate (pss.core.certify.certificate): its ball enclosures, and its verdicts checked
against the predictor's floating-point solutions on dense grids (an independent computation)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from flint import arb
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import polynomial as npoly
from scipy.optimize import brentq

import pss
from pss.cli import main
from pss.core import predictor
from pss.core.certify.certificate import NotCertifiable, certify, failure_at
from pss.core.certify.polynomial_balls import BoxPolynomial, ball, fujiwara_bound
from pss.core.certify.stability_balls import StabilityBalls
from pss.core.model.pss_equations import polynomials

from tests.conftest import airplanes

r = math.radians


@pytest.fixture(scope="module")
def planes():
    return {n: pss.load_airplane(n) for n in "ABCD"}


@pytest.mark.parametrize("degree", [5, 9])
def test_ball_polynomial_contains_the_float_polynomial(planes, degree):
    # Same polynomial, two evaluations: the float one (pss_equations) differs from the exact value by
    # rounding only, ~1e-13 of the size of its terms; the ball must contain it up to that.
    P = polynomials(planes["D"])
    fam = BoxPolynomial(planes["D"], degree)
    for p, da, de, dr in [(0.3, 0.2, -0.03, 0.05), (-1.7, -0.6, 0.02, -0.08), (2.5, 0.9, 0.0, 0.0)]:
        c = P.V5(da, de, dr) if degree == 5 else P.N9(da, de, dr)
        f = npoly.polyval(p, c)
        scale = npoly.polyval(abs(p), np.abs(c))
        b = fam.value(p, da, de, dr)
        assert abs(float(b.mid()) - f) <= 1e-12 * scale
        assert float(b.rad()) <= 1e-12 * scale


def test_root_bound_holds_at_random_points_of_the_box(planes):
    ap = planes["A"]
    box = [(-0.3, 0.3), (-0.05, 0.05), (-0.1, 0.1)]
    for degree in (5, 9):
        fam = BoxPolynomial(ap, degree)
        R = fujiwara_bound(fam.coefficients([ball(*b) for b in box]))
        rng = np.random.default_rng(1)
        P = polynomials(ap)
        for _ in range(50):
            u = [rng.uniform(*b) for b in box]
            c = P.V5(*u) if degree == 5 else P.N9(*u)
            assert np.max(np.abs(np.roots(c[::-1]))) < R


def test_ball_charpoly_encloses_the_predictors(planes):
    # Independent code paths: certify_stability's principal minors in balls vs predictor.charpoly.
    ap = planes["D"]
    for degree in (5, 9):
        st = StabilityBalls(ap, degree, predictor.DEFAULT_ATTRACTOR_GROWTH)
        s = predictor.solve(ap, -0.7, -0.02, 0.01, degree)
        i = int(np.flatnonzero(s.basic)[0])
        J = predictor.jacobian(ap, s.p[i], s.q[i], s.r[i], s.dalpha[i], s.beta[i], degree)
        ch = predictor.charpoly(J)[::-1]  # low to high
        enc = st.enclose(s.p[i], s.p[i], [arb(-0.7), arb(-0.02), arb(0.01)])[0]
        for e, v in zip(enc, ch):
            # p is a float root (error ~1e-15 relative), so the coefficients agree to ~1e-12
            assert abs(float(e.mid()) - v) <= 1e-9 * (1 + abs(v))


def _basic_fold_A(ap):
    """The basic branch's fold of A at de = dr = 0, explicitly: W = A'B - AB' = 0, da = -A/B."""
    A, B = polynomials(ap).V5_affine(0.0, 0.0)
    W = npoly.polysub(npoly.polymul(npoly.polyder(A), B), npoly.polymul(A, npoly.polyder(B)))
    pf = brentq(lambda p: npoly.polyval(p, W), 1.2, 1.35, xtol=1e-15)
    return -npoly.polyval(pf, A) / npoly.polyval(pf, B)


@pytest.mark.parametrize("prescan", [True, False])
def test_refuses_a_box_touching_the_fold_and_certifies_one_missing_it(planes, prescan):
    ap = planes["A"]
    daf = _basic_fold_A(ap)
    assert abs(math.degrees(daf) - 6.0) < 1e-6  # A is calibrated to a 6 deg basic fold
    miss = certify(ap, (0.0, daf - 1e-6), 0.0, 0.0, 5, "basic", prescan=prescan)
    touch = certify(ap, (0.0, daf + 1e-6), 0.0, 0.0, 5, "basic", prescan=prescan)
    assert miss.status == "certified"
    assert touch.status == "refuted"  # found by the proof's own branch-and-bound when prescan=False
    w = touch.witness
    assert daf < w["da"] <= daf + 1e-6
    sol = predictor.solve(ap, w["da"], w["de"], w["dr"], 5)
    assert not sol.basic.any()


def test_certified_basic_box_of_A_holds_on_a_dense_grid(planes):
    ap = planes["A"]
    res = pss.certify(ap, da_deg=(-5, 5), de_deg=(-1, 1))
    assert res.status == "certified"
    assert (res.pieces["status"] == "proved").all()
    for de in np.linspace(-1, 1, 5):
        for da in np.linspace(-5, 5, 41):
            sol = predictor.solve(ap, r(da), r(de), 0.0, 5)
            i = np.flatnonzero(sol.basic)
            assert len(i) == 1 and sol.attractor[i[0]], (da, de)
    # A has other branches in the box (a stable autorotation at da = 0): not unique
    assert pss.certify(ap, da_deg=(-0.5, 0.5), level="unique").status == "refuted"


def test_D_unique_up_to_its_other_branch_fold(planes):
    ap = planes["D"]
    folds = pss.folds(ap, 0.0, 0.0, (0, 70))
    other = float(folds[~folds["basic"]]["da_deg"].min())  # where the other solutions appear
    assert 55 < other < 58
    ok = pss.certify(ap, da_deg=(-(other - 0.5), other - 0.5), level="unique")
    bad = pss.certify(ap, da_deg=(-(other + 0.5), other + 0.5), level="unique")
    assert ok.status == "certified" and bad.status == "refuted"
    for da in np.linspace(-(other - 0.5), other - 0.5, 61):
        assert len(predictor.solve(ap, r(da), 0.0, 0.0, 5).p) == 1
    w = bad.witness
    assert len(pss.solve(ap, w["da_deg"], w["de_deg"], w["dr_deg"])) > 1
    # a box away from da = 0: the basic branch is followed from da = 0 (the examined box grows)
    away = certify(ap, (r(20), r(30)), 0.0, 0.0, 5, "unique")
    assert away.status == "certified" and away.box_examined[0] == (0.0, r(30))


def test_box_in_all_three_controls_degree_9(planes):
    ap = planes["C"]
    res = pss.certify(ap, da_deg=(-10, 10), de_deg=(-0.5, 0.5), dr_deg=(-0.5, 0.5), degree=9, level="unique")
    assert res.status == "certified"
    for de in (-0.5, 0, 0.5):
        for dr in (-0.5, 0.5):
            for da in np.linspace(-10, 10, 11):
                s = predictor.solve(ap, r(da), r(de), r(dr), 9)
                assert (~s.near_q0).sum() == 1


def test_appendix_b_and_bad_input_are_refused(planes):
    nl = pss.load_airplane("tests/data/nonlinear_fighter.yaml")
    with pytest.raises(NotImplementedError):
        pss.certify(nl, da_deg=(-5, 5))
    with pytest.raises(NotCertifiable):
        certify(nl, (-0.1, 0.1))
    with pytest.raises(ValueError):
        certify(planes["A"], (-0.1, 0.1), level="strong")
    with pytest.raises(ValueError):
        certify(planes["A"], (0.1, -0.1))


def test_cli_certify(capsys):
    assert main(["certify", "D", "--da=-30:30", "--de=-1:1", "--level", "unique"]) == 0
    assert "CERTIFIED" in capsys.readouterr().out
    assert main(["certify", "A", "--da=-10:10"]) == 0
    out = capsys.readouterr().out
    assert "REFUTED" in out and "witness" in out
    assert main(["certify", "A", "--da=-5:5", "--de=x"]) == 2
    assert "--de" in capsys.readouterr().err


def test_certified_envelope_of_D(planes):
    ap = planes["D"]
    env = pss.certified_envelope(ap, [0.0], da_max_deg=60.0, level="unique", tol_deg=1.0)
    assert list(env.columns) == ["de_deg", "da_max_certified_deg", "status"]
    folds = pss.folds(ap, 0.0, 0.0, (0, 70))
    other = float(folds[~folds["basic"]]["da_deg"].min())
    a = env["da_max_certified_deg"].iloc[0]
    assert other - 1.0 <= a <= other and env["status"].iloc[0] == "refuted"


@settings(max_examples=8)
@given(ap=airplanes(), da_hi=st.floats(1.0, 45.0), de_half=st.floats(0.0, 1.0),
       degree=st.sampled_from([5, 9]), level=st.sampled_from(["basic", "unique"]))
def test_random_airplanes_verdicts_agree_with_sampling(ap, da_hi, de_half, degree, level):
    # Soundness on random physical airplanes: a certified box shows no failure on a grid of the
    # predictor's solutions, a refuted box's witness fails when solved directly.
    box_da, box_de = (-da_hi, da_hi), (-de_half, de_half)
    res = certify(ap, tuple(map(r, box_da)), tuple(map(r, box_de)), 0.0, degree, level, max_cells=300)
    if res.status == "certified":
        for de in np.linspace(*box_de, 3):
            for da in np.linspace(*box_da, 21):
                assert failure_at(ap, r(da), r(de), 0.0, degree, level) == "", (da, de)
    elif res.status == "refuted":
        w = res.witness
        assert failure_at(ap, w["da"], w["de"], w["dr"], degree, level) != ""

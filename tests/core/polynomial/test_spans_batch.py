"""The batched span and safety-net functions give each curve exactly what it gets alone.

``_spans_many`` / ``_split_nonmonotone_many`` batch the linear predictor's per-curve work across the
curves of one airplane (one root-finding call for every crossing target, one sampling pass). The
rule is bit-identity: batching may change how many numbers one numpy call processes, never a
result. So these tests compare with ``==`` (no tolerance) against the batch of one, and the safety
net is also checked against an independent fact: a fold taken out of the curve is found again.
"""

import math

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.polynomial import curve as C
from pss.core.polynomial import safety_net as NET
from pss.core.polynomial import spans as S
from pss.core.polynomial.bifurcations import prepared_curve
from pss.core.labels import LABEL_DA

DES_DEG = (-3.0, 0.0, 2.0, 3.0)
RANGES = ((-LABEL_DA, LABEL_DA), (math.radians(-40.0), math.radians(40.0)))


@pytest.fixture(scope="module")
def airplanes():
    return {n: load_airplane(n) for n in "ABCD"}


def _fresh_memo(curves):
    for c in curves:
        c.__dict__.pop("_span_ends_memo", None)  # so that the batch computes the span ends itself


def _key(spans):
    return [((pc.p_lo, pc.p_hi, pc.sheet, pc.segment), ab) for pc, ab in spans]


@pytest.mark.parametrize("name", "ABCD")
@pytest.mark.parametrize("degree", (5, 9))
def test_spans_many_equals_spans_per_item(airplanes, name, degree):
    ap = airplanes[name]
    cases = [(math.radians(d), 0.0) for d in DES_DEG]
    if name in "AB":  # a rudder deflection too (dr enters N0, N1 through the controls)
        cases.append((math.radians(1.5), math.radians(2.0)))
    prepared = [prepared_curve(ap, de, dr, degree, LABEL_DA) for de, dr in cases]
    items = [(c, lo, hi, R) for lo, hi in RANGES for c, R, _ in prepared]
    _fresh_memo(c for c, _, _ in prepared)
    alone = [S._spans(*it) for it in items]
    _fresh_memo(c for c, _, _ in prepared)
    batch = S._spans_many(items)
    assert len(batch) == len(items)
    n_crossed = 0
    for (c, lo, hi, R), a, b in zip(items, alone, batch):
        assert [pc for pc, _ in a] == [pc for pc, _ in b]
        assert all(pa is pb for (pa, _), (pb, _) in zip(a, b))  # the curve's own pieces
        assert _key(a) == _key(b)  # exact floats
        n_crossed += sum(1 for pc, (pa, pb) in b if (pa, pb) != (pc.p_lo, pc.p_hi))
        for pc, (pa, pb) in b:  # and they are spans: inside the piece
            assert pc.p_lo <= pa <= pb <= pc.p_hi
    assert n_crossed > 0  # the crossing search (real_roots_many) was exercised


@pytest.mark.parametrize("name", "ABCD")
@pytest.mark.parametrize("degree", (5, 9))
def test_split_nonmonotone_many_equals_per_curve(airplanes, name, degree):
    ap = airplanes[name]
    cases = [(math.radians(d), 0.0) for d in DES_DEG]
    if name in "AB":
        cases.append((math.radians(-2.0), math.radians(-1.0)))
    one = [C.SolutionCurve(ap, de, dr, degree) for de, dr in cases]
    many = [C.SolutionCurve(ap, de, dr, degree) for de, dr in cases]
    Rs = [c.root_bound(LABEL_DA) for c in one]
    got_one = [NET._split_nonmonotone(c, R, da_max=LABEL_DA) for c, R in zip(one, Rs)]
    got_many = NET._split_nonmonotone_many(many, Rs, LABEL_DA)
    assert got_one == got_many
    for a, b in zip(one, many):
        assert (a.safety_splits, a.safety_rejected) == (b.safety_splits, b.safety_rejected)
        assert np.array_equal(a.breaks, b.breaks)
        assert [(p.p_lo, p.p_hi, p.sheet, p.segment) for p in a.pieces] == \
            [(p.p_lo, p.p_hi, p.sheet, p.segment) for p in b.pieces]
        for k in ("p", "da", "min_abs_eig"):
            assert np.array_equal(a.verified[k], b.verified[k])
        assert len(a.verified["rejected"]) == len(b.verified["rejected"])


def _drop_fold(curve, k):
    """The curve as if the polynomial roots had missed its k-th verified fold."""
    v = curve.verified
    pf = float(v["p"][k])
    keep = np.arange(len(v["p"])) != k
    curve.verified = {key: (val[keep] if isinstance(val, np.ndarray) and len(val) == len(keep) else val)
                      for key, val in v.items()}
    curve.breaks = curve.breaks[curve.breaks != pf]
    curve._build_pieces()
    return pf


@pytest.mark.parametrize("batched", (False, True))
def test_safety_net_finds_a_fold_the_roots_missed(airplanes, batched):
    # A at degree 5, de = 0: a fold inside the aileron range, removed from the breakpoints; the
    # sampled net must see da(p) reverse there and put the verified fold back. The fold's p from the
    # fold polynomial's roots is the independent value; the net's is polished from a sample 1/513 of
    # the piece away, so agreement to 1e-9 (relative) means it converged to the same fold.
    ap = airplanes["A"]
    curves = [C.SolutionCurve(ap, math.radians(d), 0.0, 5) for d in (0.0, 2.0)]
    c = curves[0]
    inside = np.flatnonzero(np.abs(c.verified["da"]) < 0.5)
    assert len(inside)
    n_before = len(c.verified["p"])
    pf = _drop_fold(c, int(inside[0]))
    assert not np.any(np.abs(c.verified["p"] - pf) <= 1e-9 * (1 + abs(pf)))
    Rs = [x.root_bound(LABEL_DA) for x in curves]
    if batched:
        added = NET._split_nonmonotone_many(curves, Rs, LABEL_DA)[0]
    else:
        added = NET._split_nonmonotone(c, Rs[0], da_max=LABEL_DA)
    assert added == 1 and c.safety_splits == 1
    assert len(c.verified["p"]) == n_before
    assert np.min(np.abs(c.verified["p"] - pf)) <= 1e-9 * (1 + abs(pf))
    assert np.min(np.abs(c.breaks - pf)) <= 1e-9 * (1 + abs(pf))



@pytest.mark.parametrize("force", ("bracket", "scalar"))
def test_spans_many_rare_paths_equal_per_item(airplanes, monkeypatch, force):
    # The crossings the roots miss (rounding at a near-double root) are bracketed (Illinois), and
    # those whose bracket lands where da is NaN are solved on samples; neither happens for A-D, so
    # force them: no polynomial roots at all, and (scalar) an Illinois that returns NaN.
    prepared = [prepared_curve(airplanes[n], math.radians(d), 0.0, 9, LABEL_DA) for n in "BD" for d in (0.0, 3.0)]
    items = [(c, lo, hi, R) for lo, hi in RANGES for c, R, _ in prepared]
    monkeypatch.setattr(S, "real_roots_many", lambda coefs, *a, **k: [np.zeros(0) for _ in coefs])
    if force == "scalar":
        monkeypatch.setattr(S, "illinois", lambda f, a, b, fa, fb, **k: np.full(len(a), np.nan))
    _fresh_memo(c for c, _, _ in prepared)
    alone = [S._spans(*it) for it in items]
    _fresh_memo(c for c, _, _ in prepared)
    batch = S._spans_many(items)
    _fresh_memo(c for c, _, _ in prepared)  # later users of the cached curves see the real spans
    assert [_key(a) for a in alone] == [_key(b) for b in batch]
    assert sum(len(a) for a in alone) > 0


@pytest.mark.parametrize("name", "AB")
def test_mixed_batches_equal_per_item(airplanes, name):
    # one batch of both degrees (affine and quadratic curves, N of different lengths), two de each
    ap = airplanes[name]
    cases = [(math.radians(d), 0.0, deg) for deg in (9, 5) for d in (0.0, 3.0)]
    prepared = [prepared_curve(ap, de, dr, deg, LABEL_DA) for de, dr, deg in cases]
    items = [(c, lo, hi, R) for c, R, _ in prepared for lo, hi in RANGES]
    _fresh_memo(c for c, _, _ in prepared)
    alone = [S._spans(*it) for it in items]
    _fresh_memo(c for c, _, _ in prepared)
    assert [_key(s) for s in S._spans_many(items)] == [_key(s) for s in alone]
    one = [C.SolutionCurve(ap, de, dr, deg) for de, dr, deg in cases]
    many = [C.SolutionCurve(ap, de, dr, deg) for de, dr, deg in cases]
    Rs = [c.root_bound(LABEL_DA) for c in one]
    assert [NET._split_nonmonotone(c, R, da_max=LABEL_DA) for c, R in zip(one, Rs)] == \
        NET._split_nonmonotone_many(many, Rs, LABEL_DA)
    for a, b in zip(one, many):
        assert (a.safety_splits, a.safety_rejected) == (b.safety_splits, b.safety_rejected)
        assert np.array_equal(a.breaks, b.breaks)

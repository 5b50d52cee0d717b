"""The batched predictor (several elevator values in one call) gives, bit for bit, what one call per
value gives: the same curves, folds, Hopf points, labels and tables.

The reference is the single call, computed first with every memo cleared; the batch is computed
after clearing them again, so neither side can read the other's results. Exact equality is the
right tolerance: the batch does the same floating-point operations on each curve (elementwise
arithmetic and per-matrix LAPACK calls over stacked inputs), only in fewer, larger calls.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pss
from pss.core.polynomial import bifurcations as bf
from pss.core.polynomial import roots as cv
from pss.core.memo import BatchMemo

R40 = (math.radians(-40.0), math.radians(40.0))
DES = tuple(math.radians(d) for d in (-3.0, 0.0, 2.0, 3.0))


def _clear():
    bf.bifurcations.cache_clear()
    bf.prepared_curve.cache_clear()
    bf.solution_labels.cache_clear()
    cv._real_roots_cached.cache_clear()
    cv._sign_changes_cached.cache_clear()


def _fingerprint(b) -> dict:
    """Everything a Bifurcations holds, as plain values and arrays."""
    c = b.curve
    return dict(
        breaks=c.breaks, pieces=[(p.p_lo, p.p_hi, p.sheet, p.segment) for p in c.pieces],
        verified={k: v for k, v in c.verified.items() if k != "rejected"},
        rejected=[(float(p), float(d), why) for p, d, why in c.verified["rejected"]],
        fold_points=list(c.fold_points), basic=c.basic_segment, labels=dict(b.labels), R=b.root_bound,
        folds=dict(b.folds), hopf=dict(b.hopf), spans=[((p.p_lo, p.p_hi, p.sheet), ab) for p, ab in b.spans],
    )


def _assert_same(a, b, path=""):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _assert_same(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, path
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), path
    else:
        assert a == b or (a != a and b != b), (path, a, b)


@pytest.mark.parametrize("name", "ABCD")
@pytest.mark.parametrize("degree", (5, 9))
def test_batch_equals_one_call_per_elevator_value(name, degree):
    ap = pss.load_airplane(name)
    _clear()
    single = [_fingerprint(bf.bifurcations(ap, de, 0.0, R40, degree)) for de in DES]
    _clear()
    batch = [_fingerprint(b) for b in bf.bifurcations_many(ap, DES, 0.0, R40, degree)]
    _clear()
    for de, s, b in zip(DES, single, batch):
        _assert_same(s, b, f"{name} degree {degree} de {math.degrees(de):g}")


def test_batch_with_rudder_and_repeated_and_cached_values():
    """dr != 0 (no odd symmetry), a value given twice, and a batch that is partly memoised already."""
    ap = pss.load_airplane("B")
    dr = math.radians(2.0)
    _clear()
    single = {de: _fingerprint(bf.bifurcations(ap, de, dr, R40, 9)) for de in DES[:3]}
    _clear()
    bf.bifurcations(ap, DES[1], dr, R40, 9)  # one value memoised (its Hopf points not yet computed)
    out = bf.bifurcations_many(ap, (DES[0], DES[1], DES[2], DES[0]), dr, R40, 9)
    assert out[0] is out[3]
    for de, b in zip((DES[0], DES[1], DES[2]), out):
        _assert_same(single[de], _fingerprint(b))
    _clear()


def test_api_tables_for_a_list_of_elevator_values_are_the_single_tables():
    ap = pss.load_airplane("C")
    many = pss.bifurcations(ap, [2.0, -3.0], 0.0, (-40.0, 40.0), 5)
    for kind in ("folds", "hopf"):
        t = many[kind]
        assert list(t.columns)[0] == "de_deg"
        present = [d for d in (2.0, -3.0) if (t["de_deg"] == d).any()]
        assert list(t["de_deg"].drop_duplicates()) == present  # in the order given
        for de in (2.0, -3.0):
            one = pss.bifurcations(ap, de, 0.0, (-40.0, 40.0), 5)[kind]
            part = t[t["de_deg"] == de].drop(columns="de_deg").reset_index(drop=True)
            if len(one):
                assert part.equals(one), (kind, de)
            else:  # an empty single table has object columns where the joint one has the others' dtypes
                assert len(part) == 0 and list(part.columns) == list(one.columns), (kind, de)
    assert (many["hopf"]["de_deg"] == 2.0).sum() == 0 < (many["hopf"]["de_deg"] == -3.0).sum()  # both cases met


@pytest.mark.parametrize("bad, match", [([], "non-empty"), ([1.0, float("nan")], r"de_deg\[1\]"),
                                        ("x", "de_deg must be a finite")])
def test_api_rejects_bad_elevator_values(bad, match):
    with pytest.raises(ValueError, match=match):
        pss.bifurcations("A", bad)


def test_batch_memo_evicts_least_recently_used_and_computes_each_missing_key_once():
    calls = []
    m = BatchMemo(3)

    def compute(keys):
        calls.append(list(keys))
        return [k * 10 for k in keys]

    assert m.get_many([1, 2, 1], compute) == [10, 20, 10]
    assert calls == [[1, 2]]
    assert m.get_many([3, 1], compute) == [30, 10]  # 1 used again: 2 is now the oldest
    assert calls[-1] == [3]
    m.get_many([4], compute)
    assert len(m) == 3
    m.get_many([2], compute)
    assert calls[-1] == [2]  # 2 was evicted, so it is computed again
    m.cache_clear()
    assert len(m) == 0

"""Hopf points and da(p) batched over several curves of one airplane equal the per-curve results, bit for bit.

The batch evaluates Delta_4 on the samples of every curve at once (per-point coefficient columns, per-point
de, dr and q r factor) and refines every bracket in one Illinois iteration; each element must still see
exactly the operations it sees alone. So the comparison is exact (np.array_equal, NaN positions included),
with no tolerance: any difference means the batch changed an operation or an iteration count.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pss
from pss.core.polynomial import bifurcations as bf
from pss.core.polynomial.bifurcations import prepared_curve
from pss.core.labels import LABEL_DA
from pss.core.polynomial.curve import da_of_p_many
from pss.core.polynomial.spans import _spans

LO, HI = math.radians(-40.0), math.radians(40.0)
DA_MAX = max(LABEL_DA, math.radians(40.0))
DE_DEG = (-3.0, 0.0, 2.0, 3.0)


def _item(ap, de_deg, dr_deg, degree):
    curve, R, _ = prepared_curve(ap, math.radians(de_deg), math.radians(dr_deg), degree, DA_MAX)
    return curve, _spans(curve, LO, HI, R)


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(
        a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f") for k in a)


@pytest.fixture(scope="module")
def items():
    """(airplane, degree) -> the items of de in DE_DEG (dr = 0), plus one with dr != 0 under key 'dr'."""
    out = {}
    for name in "ABCD":
        ap = pss.load_airplane(name)
        for degree in (5, 9):
            out[name, degree] = [_item(ap, de, 0.0, degree) for de in DE_DEG]
            out[name, degree, "dr"] = [_item(ap, 1.5, 2.0, degree)]
    return out


@pytest.mark.parametrize("name", "ABCD")
@pytest.mark.parametrize("degree", (5, 9))
def test_hopf_points_of_four_curves_in_one_batch_equal_the_per_curve_results(items, name, degree):
    batch = items[name, degree] + items[name, degree, "dr"]
    alone = [bf.hopf_points(c, s, 0.1) for c, s in batch]
    together = bf.hopf_points_many(batch, 0.1)
    assert len(together) == len(batch)
    for a, t in zip(alone, together):
        assert _same(a, t)


def test_the_batches_have_hopf_points_to_compare(items):
    """The comparisons above are not between empty tables: most (airplane, degree) batches find some."""
    n = {k: sum(len(bf.hopf_points(c, s, 0.1)["p"]) for c, s in v) for k, v in items.items() if len(k) == 2}
    assert sum(v > 0 for v in n.values()) >= 4, n


@pytest.mark.parametrize("name", "AB")
def test_a_mixed_degree_batch_in_any_order_equals_the_per_curve_results(items, name):
    """Degrees 5 and 9 (affine and quadratic curves, q r factor 0 and 1 per point), dr != 0, shuffled,
    with a repeated item and one without spans."""
    batch = items[name, 9] + items[name, 5] + items[name, 9, "dr"] + items[name, 5, "dr"]
    batch = [batch[k] for k in np.random.default_rng(3).permutation(len(batch))]
    batch += [batch[0], (batch[1][0], [])]
    alone = [bf.hopf_points(c, s, 0.1) for c, s in batch]
    for a, t in zip(alone, bf.hopf_points_many(batch, 0.1)):
        assert _same(a, t)


def test_eq17_jacobian_batch_equals_the_per_curve_results(items):
    batch = items["C", 5] + items["C", 9]
    alone = [bf.hopf_points(c, s, 0.1, "eq17") for c, s in batch]
    for a, t in zip(alone, bf.hopf_points_many(batch, 0.1, "eq17")):
        assert _same(a, t)


def test_da_of_p_many_equals_each_curves_da_of_p():
    """Random points on eight curves of one airplane, among them an affine ninth-degree curve (N_da = 0
    with y_da = 0 makes N2 vanish): three coefficient lengths and both kinds in one call."""
    ap = pss.load_airplane("B")
    ap9a = ap.with_derivatives(N_da=0.0)
    from pss.core.polynomial.curve import SolutionCurve

    curves = [SolutionCurve(ap, math.radians(de), 0.0, deg) for deg in (5, 9) for de in (-3.0, 2.0)]
    curves += [SolutionCurve(ap, math.radians(1.5), math.radians(2.0), 9)]
    rng = np.random.default_rng(0)
    m = 3000
    own = rng.integers(0, len(curves), m)
    p = rng.uniform(-8.0, 8.0, m)
    sheet = rng.choice([-1.0, 1.0], m)
    ref = np.array([curves[o].da_of_p(p[i], 0 if curves[o].affine else sheet[i]) for i, o in enumerate(own)])
    assert np.isnan(ref).any() and np.isfinite(ref).any()  # both outcomes are compared
    assert np.array_equal(da_of_p_many(curves, own, p, sheet), ref, equal_nan=True)
    # the affine ninth-degree curve (another airplane object: da_of_p_many only evaluates polynomials)
    c9a = SolutionCurve(ap9a, math.radians(2.0), 0.0, 9)
    assert c9a.affine and len(c9a.N0) == 10
    mixed = [curves[0], c9a, curves[2]]
    own = rng.integers(0, 3, m)
    ref = np.array([mixed[o].da_of_p(p[i], 0 if mixed[o].affine else sheet[i]) for i, o in enumerate(own)])
    assert np.array_equal(da_of_p_many(mixed, own, p, sheet), ref, equal_nan=True)


def test_a_batch_is_one_airplane():
    """Curves of equal airplane objects (loaded twice: the caches key by value) batch; others do not."""
    a1, a2, b = pss.load_airplane("A"), pss.load_airplane("A"), pss.load_airplane("B")
    from pss.core.polynomial.curve import SolutionCurve

    c1, c2 = SolutionCurve(a1, 0.0, 0.0, 5), SolutionCurve(a2, 0.03, 0.0, 5)
    assert len(bf.hopf_points_many([(c1, []), (c2, [])], 0.1)) == 2
    assert bf.hopf_points_many([], 0.1) == []
    with pytest.raises(ValueError, match="one airplane"):
        bf.hopf_points_many([(c1, []), (SolutionCurve(b, 0.0, 0.0, 5), [])], 0.1)


def _charpoly_einsum(ent, shape):
    """Faddeev-LeVerrier with every product formed (the operations charpoly_sparse must reproduce)."""
    n = len(ent)
    m = math.prod(shape)
    flat = [e for row in ent for e in row]
    dt = np.result_type(float, *flat)
    Jt = np.empty((n * n, m), dtype=dt)
    for k, e in enumerate(flat):
        Jt[k] = np.ravel(e) if np.ndim(e) else e
    Jt = Jt.reshape(n, n, m)
    c = np.empty((n + 1, m), dtype=dt)
    c[0] = 1.0
    M = np.zeros((n, n, m), dtype=dt)
    M.reshape(n * n, m)[:: n + 1] = 1.0
    for k in range(1, n + 1):
        JM = np.einsum("ijb,jkb->ikb", Jt, M)
        c[k] = -np.einsum("iib->b", JM) / k
        M = JM
        M.reshape(n * n, m)[:: n + 1] += c[k]
    return c.T.reshape(tuple(shape) + (n + 1,))


def test_charpoly_sparse_gives_the_bytes_of_every_product_formed():
    """charpoly_sparse skips J I and all but the diagonal of the last product: the same bytes, also for
    signed zeros, constants, infinities, NaNs and overflow (where it forms the products), any batch size."""
    from pss.core.model.stability import charpoly_sparse

    rng = np.random.default_rng(20261216)
    for t in range(1500):
        n = int(rng.choice([1, 2, 3, 5, 5, 6]))
        shape = [(), (1,), (int(rng.integers(2, 40)),), (3, 4)][t % 4]

        def entry():
            if rng.random() < 0.4:
                return float(rng.choice([0.0, -0.0, 1.5, -2.0]))
            e = np.asarray(rng.standard_normal(shape) * 10.0 ** float(rng.integers(-5, 5)))
            e[rng.random(e.shape) < 0.1] = -0.0
            if rng.random() < 0.03:
                e[rng.random(e.shape) < 0.2] = rng.choice([np.inf, -np.inf, np.nan])
            return e * 1e200 if rng.random() < 0.05 else e  # overflow inside the products

        ent = [[entry() for _ in range(n)] for _ in range(n)]
        if t % 97 == 0:
            ent[0][0] = ent[0][0] + 1j
        with np.errstate(all="ignore"):
            x, y = charpoly_sparse(ent, shape), _charpoly_einsum(ent, shape)
        assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes(), t

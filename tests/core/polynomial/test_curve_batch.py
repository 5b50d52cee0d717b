"""SolutionCurve.many and verified_folds_many: the batch gives, bit for bit, what one-by-one gives.

The batched construction shares the root finding and the fold verification across curves; every
operation on an item is meant to be the one it gets alone (elementwise arithmetic, per-matrix LAPACK,
per-group matrix products, per-item stopping). The check is exact equality of every field against
``SolutionCurve(ap, de, dr, degree)`` built alone, so any change of an operation's order or of an
iteration count shows up as a failed comparison, not as a tolerance.
"""

import math

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.polynomial import curve as C
from pss.core.polynomial.folds import verified_folds, verified_folds_many
from pss.core.polynomial.curve import SolutionCurve
from pss.core.polynomial.roots import _real_roots, _sign_changes_many, _sign_changes_of, real_roots_many

DES = tuple(math.radians(d) for d in (-3.0, 0.0, 2.0, 3.0))


@pytest.fixture(scope="module")
def aps():
    return {n: load_airplane(n) for n in "ABCD"}


def _same(a, b, path=""):
    """Exact equality of nested dicts/lists/tuples/arrays (NaN equal to NaN, dtypes and shapes too)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        for k in a:
            _same(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        assert a.shape == b.shape and a.dtype == b.dtype, path
        assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), path
    elif isinstance(a, float) and isinstance(b, float):
        assert a == b or (math.isnan(a) and math.isnan(b)), path
    else:
        assert type(a) is type(b) and a == b, path


def _fields(c: SolutionCurve) -> dict:
    return dict(breaks=c.breaks, fold_roots=c.fold_roots, affine=c.affine,
                pieces=[(p.p_lo, p.p_hi, p.sheet, p.segment) for p in c.pieces],
                verified=c.verified, fold_points=[tuple(fp) for fp in c.fold_points],
                basic=c.basic_segment, nseg=c.n_segments, N=(c.N0, c.N1, c.N2))


def _check(ap, cases):
    alone = [SolutionCurve(ap, de, dr, deg) for de, dr, deg in cases]
    batch = SolutionCurve.many(ap, cases)
    assert len(batch) == len(cases)
    for a, b, case in zip(alone, batch, cases):
        assert (b.de, b.dr, b.degree) == case
        _same(_fields(a), _fields(b), f"{ap.name} {case}")
    return alone, batch


@pytest.mark.parametrize("degree", (5, 9))
@pytest.mark.parametrize("name", "ABCD")
def test_many_equals_one_by_one(aps, name, degree):
    ap = aps[name]
    alone, batch = _check(ap, [(de, 0.0, degree) for de in DES])
    # the fold verification of the batch is each curve's own, whatever curves it is batched with
    fresh = [SolutionCurve(ap, de, 0.0, degree) for de in DES]
    for c in fresh:
        del c.verified  # as in construction: nothing verified yet
    many = verified_folds_many(fresh)
    for c, v in zip(fresh, many):
        _same(verified_folds(c), v)
    _same(many[::-1], verified_folds_many(fresh[::-1]))


def test_mixed_batch_and_rudder(aps):
    """Degrees 5 and 9 and rudder values in one batch (different polynomial lengths in each stage)."""
    dr = math.radians(2.0)
    _check(aps["B"], [(DES[0], 0.0, 9), (DES[2], dr, 5), (DES[1], -dr, 9), (DES[3], 0.0, 5), (DES[3], dr, 9)])
    _check(aps["A"], [(DES[1], dr, 5)])  # a batch of one
    # verified_folds_many across airplanes and degrees too
    cs = SolutionCurve.many(aps["A"], [(DES[0], 0.0, 5), (DES[1], dr, 9)]) + [SolutionCurve(aps["D"], DES[2], 0.0, 9)]
    for c in cs:
        del c.verified
    _same(verified_folds_many(cs), [verified_folds(c) for c in cs])


def test_verified_folds_with_extra_candidates(aps):
    """The safety net's call (extra candidates, curve already verified) is the batch of one too."""
    cs = SolutionCurve.many(aps["C"], [(de, 0.0, 9) for de in DES])
    extras = []
    for c in cs:
        v = c.verified
        # each known fold nudged off (Newton brings it back: a duplicate) and a point on no fold
        extras.append([(p + 1e-4, d) for p, d in zip(v["p"], v["da"])] + [(0.3, 0.1)])
    many = verified_folds_many(cs, "exact", extras)
    for c, e, v in zip(cs, extras, many):
        _same(verified_folds(c, e), v)


def test_real_roots_many_and_sign_changes_many(aps):
    """The stacked root finders give the one-by-one results on the curves' own polynomials."""
    fold, disc, at0 = [], [], []
    for name in "ABCD":
        for de in DES:
            for deg in (5, 9):
                c = SolutionCurve(aps[name], de, 0.0, deg)
                fold.append(C.fold_polynomial(c.N0, c.N1, c.N2, c.affine))
                at0.append(c.N0)  # N at da = 0: p = 0 is a root (N0[0] == 0 when dr = 0)
                if not c.affine:
                    disc.append(c.D)
    assert sum(c[0] == 0.0 for c in at0) >= 16  # the stripped-zero path is exercised
    # roots at 0 of several multiplicities, a linear and a constant polynomial, beside the others
    odd = [np.array([0.0, 0.0, 2.0, -3.0, 1.0]), np.array([0.0, 1.0, -1.0]), np.array([0.0, 0.0, 5.0]),
           np.array([2.0, -1.0]), np.array([3.0]), np.zeros(2)]
    for tol in ((1e-3, np.inf), (1e-5, 1e-11)):
        polys = fold + at0 + odd
        for got, c in zip(real_roots_many(polys, *tol), polys):
            _same(got, _real_roots(c, *tol))
    for got, c in zip(_sign_changes_many(disc + [np.zeros(3)]), disc + [np.zeros(3)]):
        _same(got, _sign_changes_of(c))


def _finite_ends_stepping(curve, pieces, lo_end, bound):
    """finite_ends by its definition: step in one doubling at a time (at most 40), stop at the first
    finite da or once past the piece's other end."""
    out = []
    for pc, lo, b in zip(pieces, lo_end, bound):
        p_end = max(pc.p_lo, -b) if lo else min(pc.p_hi, b)
        other = min(pc.p_hi, b) if lo else max(pc.p_lo, -b)
        x = p_end
        if np.isfinite(p_end) and np.isfinite(other):
            step, sgn = 1e-13 * (1 + abs(p_end)), 1.0 if lo else -1.0
            for _ in range(40):
                with np.errstate(all="ignore"):
                    if np.isfinite(curve.da_of_p(np.array([x]), np.array([pc.sheet]))[0]):
                        break
                x = p_end + sgn * step
                step *= 2
                if (x - other) * (p_end - other) <= 0:
                    break
        out.append(x)
    return np.array(out)


def test_finite_ends_is_stepping_in(aps):
    """The one-evaluation finite_ends equals stepping in one doubling at a time, on every end of every
    piece of B at degree 9 (ends at discriminant roots, poles and folds) and of A at degree 5."""
    n_stepped = 0
    for ap, deg in ((aps["B"], 9), (aps["A"], 5)):
        for c in SolutionCurve.many(ap, [(de, 0.0, deg) for de in DES]):
            pcs = [pc for pc in c.pieces for _ in (0, 1)]
            lo = np.tile([True, False], len(c.pieces))
            for bound in (np.inf, 2.0):
                b = np.full(len(pcs), bound)
                got = c.finite_ends(pcs, lo, b)
                ref = _finite_ends_stepping(c, pcs, lo, b)
                _same(got, ref)
                ends = np.array([max(pc.p_lo, -bound) if l_ else min(pc.p_hi, bound) for pc, l_ in zip(pcs, lo)])
                n_stepped += int(np.sum(np.isfinite(ends) & (got != ends)))
    assert n_stepped >= 10  # ends that needed stepping in were among them


def test_many_with_an_affine_ninth_degree_curve():
    """N_da = 0 (and y_da = 0) makes the ninth-degree N affine in da: those curves take the affine
    route (pole roots of N1, no discriminant) inside a batch with quadratic ones."""
    from pathlib import Path

    t1 = load_airplane(Path(__file__).resolve().parents[2] / "data" / "fighter_test.yaml")
    ap = t1.with_derivatives(N_da=0.0)
    de = math.radians(2.0)
    alone, batch = _check(ap, [(de, 0.0, 9), (0.0, 0.0, 5), (-de, math.radians(1.0), 9)])
    assert batch[0].affine and batch[2].affine and len(batch[0].verified["p"])
    _check(t1, [(de, 0.0, 9), (0.0, 0.0, 5)])
    assert not SolutionCurve(t1, de, 0.0, 9).affine

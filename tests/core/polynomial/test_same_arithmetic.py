"""The predictor's fast replacements for numpy.polynomial / numpy calls do the same operations.

The fold polynomial's near-multiple roots at the nodes are rounding-sensitive (a changed last bit can
move a breakpoint, hence the pieces), so these helpers must give *the same bytes* as the numpy
functions they replace, not merely close values. Each is compared with the numpy original on random
inputs that include signed zeros and trailing zeros (where trimming and the sign of zero differ if an
operation is not the same).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.polynomial import polynomial as npoly

from pss.airplane_file import load_airplane
from pss.core.model import pss_equations as pe
from pss.core.polynomial.roots import _polyadd, _polyder, _polymul, _polysub
from pss.core.model.stability import charpoly_sparse


def _random_coefs(rng, n_max=12):
    c = rng.standard_normal(int(rng.integers(1, n_max))) * 10.0 ** float(rng.integers(-4, 4))
    m = rng.random(len(c)) < 0.3
    c[m] = rng.choice([0.0, -0.0], int(m.sum()))
    return c


def test_polynomial_helpers_give_numpy_polynomial_bytes():
    rng = np.random.default_rng(20261216)
    for _ in range(3000):
        a, b = _random_coefs(rng), _random_coefs(rng)
        for fast, ref in ((_polyadd, npoly.polyadd), (_polysub, npoly.polysub), (_polymul, npoly.polymul)):
            x, y = fast(a, b), ref(a, b)
            assert x.shape == y.shape and x.tobytes() == y.tobytes(), (fast.__name__, a, b)
        x, y = _polyder(a), npoly.polyder(a)
        assert x.shape == y.shape and x.tobytes() == y.tobytes(), a


def _pdet_plain(mat):
    """Laplace expansion without the memo (the pre-memo implementation's operations)."""
    n = len(mat)
    if n == 1:
        return mat[0][0]
    total = np.zeros(1)
    for j in range(n):
        if not np.any(mat[0][j]):
            continue
        minor = [row[:j] + row[j + 1:] for row in mat[1:]]
        term = pe._pmul(mat[0][j], _pdet_plain(minor))
        total = pe._add2(total, term if j % 2 == 0 else -term)
    return total


@pytest.mark.parametrize("name", ["A", "B", "C", "D"])
def test_memoised_minors_give_the_plain_determinants(name):
    ap = load_airplane(name)
    # the issue-13 rate terms and the cross derivatives on, so that every entry of M is non-zero
    d = dataclasses.replace(ap.derivatives, z_q=0.31, y_p=-0.07, y_r=0.11, z_alphadot=0.05, N_q=0.02, L_q=-0.03)
    for a in (ap, dataclasses.replace(ap, derivatives=d)):
        P = pe.Polynomials(a)
        M, b, C = pe.system_matrix(a), pe.roll_rate_vector(a), pe.control_matrix(a)
        pim = [[np.array([-M[i, j], 1.0 if i == j else 0.0]) for j in range(4)] for i in range(4)]
        assert P.Q.tobytes() == pe._trim(_pdet_plain(pim), 5).tobytes()
        rhs = [[np.array([0.0, b[i]]) for i in range(4)]] + [[np.array([C[i, k]]) for i in range(4)]
                                                              for k in range(3)]
        for k in range(4):
            for i in range(4):
                m = [[rhs[k][r] if j == i else pim[r][j] for j in range(4)] for r in range(4)]
                assert P.numer[k, i].tobytes() == pe._trim(_pdet_plain(m), 5).tobytes(), (k, i)


def _charpoly_plain(ent, shape):
    """Faddeev-LeVerrier as written before (np.result_type, np.ravel per entry, M[d, d] indexing)."""
    n = len(ent)
    m = int(np.prod(shape)) if shape else 1
    dt = np.result_type(float, *[e for row in ent for e in row])
    Jt = np.empty((n, n, m), dtype=dt)
    for i, row in enumerate(ent):
        for j, e in enumerate(row):
            Jt[i, j] = np.ravel(e) if np.ndim(e) else e
    c = np.empty((n + 1, m), dtype=dt)
    c[0] = 1.0
    M = np.zeros((n, n, m), dtype=dt)
    d = np.arange(n)
    M[d, d] = 1.0
    for k in range(1, n + 1):
        JM = np.einsum("ijb,jkb->ikb", Jt, M)
        c[k] = -np.einsum("iib->b", JM) / k
        M = JM
        M[d, d] += c[k]
    return c.T.reshape(tuple(shape) + (n + 1,))


def test_charpoly_sparse_gives_the_plain_bytes():
    rng = np.random.default_rng(7)
    for t in range(400):
        shape = [(), (1,), (7,), (3, 4)][t % 4]
        ent = [[rng.standard_normal(shape) if rng.random() < 0.6 else float(rng.choice([0.0, -0.0, 1.5]))
                for _ in range(5)] for _ in range(5)]
        if t % 40 == 0:
            ent[0][1] = ent[0][1] + 1j  # a complex entry: complex polynomial
        x, y = charpoly_sparse(ent, shape), _charpoly_plain(ent, shape)
        assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


def _real_roots_np(c, imag_tol, res_tol):
    """The one-polynomial root finder as it was before the batched one replaced it (52f2569):
    numpy.roots, the real candidates, four guarded Newton steps on c and c' evaluated separately by
    Horner, the residual test, sorting and de-duplication. The batch must give these bits."""
    c = np.asarray(c, dtype=float)
    big = np.max(np.abs(c)) if len(c) else 0.0
    if big == 0.0:
        return np.zeros(0)
    c = c[: np.flatnonzero(np.abs(c) > 1e-13 * big)[-1] + 1]
    if len(c) < 2:
        return np.zeros(0)
    roots = np.roots(c[::-1])
    cand = roots[np.abs(roots.imag) <= imag_tol * (1 + np.abs(roots))].real
    if not len(cand):
        return cand
    d = c[1:] * np.arange(1, len(c))

    def horner(a, x):
        y = a[-1] + 0.0 * x
        for k in range(len(a) - 2, -1, -1):
            y = y * x + a[k]
        return y

    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(4):
            f, fp = horner(c, cand), horner(np.concatenate([d, [0.0]]), cand)
            step = np.where(fp != 0, f / np.where(fp == 0, 1, fp), 0.0)
            new = np.where(np.abs(step) < 1e-6 * (1 + np.abs(cand)), cand - step, cand)
            if np.array_equal(new, cand):
                break
            cand = new
        if np.isfinite(res_tol):
            cand = cand[np.abs(horner(c, cand)) <= res_tol * horner(np.abs(c), np.abs(cand))]
    cand = np.sort(cand)
    if len(cand) > 1:
        cand = cand[np.concatenate([[True], np.diff(cand) > 1e-7 * (1 + np.abs(cand[1:]))])]
    return cand


def test_real_roots_many_gives_the_numpy_roots_based_finder_bit_for_bit():
    from pss.core.polynomial.roots import real_roots_many

    _real_roots = _real_roots_np

    rng = np.random.default_rng(11)
    for _ in range(200):
        L = int(rng.integers(2, 12))
        polys = []
        for _ in range(int(rng.integers(1, 5))):
            c = rng.standard_normal(L) * 10.0 ** rng.integers(-3, 3, L).astype(float)
            if rng.random() < 0.2:
                c[0] = 0.0  # a root at 0: the one-by-one path
            if rng.random() < 0.3:  # a near-double root: the residual test decides
                r = rng.standard_normal()
                c = np.convolve(c[: max(1, L - 2)], [r * r, -2 * r, 1.0])
            polys.append(c)
        for tol in ((1e-5, 1e-11), (1e-3, np.inf)):
            for c, got in zip(polys, real_roots_many(polys, *tol)):
                ref = _real_roots(c, *tol)
                assert ref.shape == got.shape and ref.tobytes() == got.tobytes()


def test_real_roots_refuses_non_finite_coefficients():
    """A NaN or infinite coefficient has no roots to report: a clear error (before: an IndexError)."""
    from pss.core.polynomial.roots import real_roots_many

    for bad in ([1.0, np.nan, 2.0], [np.inf, 1.0]):
        with pytest.raises(ValueError, match="finite"):
            real_roots_many([np.array([1.0, -1.0]), np.array(bad)])

"""The small-batch fast paths of the Appendix-B kernels are identities of their plain forms.

- ``jacobian``: up to ``_ONE_EVALUATION_MAX`` points its five complex steps take one evaluation of
  the equations, above it two; both give the same matrices (equal values: an alpha function at a
  complex alpha with imaginary part 0 has its real value), finite at the same points; the state
  order of ``_state5_jacobian`` is Eq. (17)'s permuted.
- ``_solve_batch``: regular batches are solved directly; the result is each matrix's own solve
  (LAPACK per matrix), bit for bit, and singular or non-finite matrices give NaN.
- ``_affine_system``: p and dalpha keep their own shapes in the evaluation; the result is the
  one of the broadcast arrays, bit for bit.
"""

import numpy as np
import pytest

import pss.core.appendix_b.predictor as B
from pss.airplane_file import load_airplane
from pss.core.appendix_b.equations import _UNKNOWNS, _affine_system

FILES = ["tests/data/nonlinear_fighter.yaml", "tests/data/table_fighter.yaml", "A"]


def _states(n, rng):
    st = [rng.uniform(-4, 4, n), rng.normal(0, 0.3, n), rng.normal(0, 1, n), rng.uniform(-0.6, 0.8, n),
          rng.normal(0, 0.1, n), rng.uniform(-0.4, 0.4, n)]
    st[1][::37] = np.nan  # undefined states (singular points of the reduction) give non-finite J
    return st


@pytest.mark.parametrize("file", FILES)
def test_jacobian_one_and_two_evaluations_agree(file):
    ap = load_airplane(file)
    rng = np.random.default_rng(5)
    n = 2 * B._ONE_EVALUATION_MAX + 30
    st = _states(n, rng)
    with np.errstate(all="ignore"):
        big = B.jacobian(ap, *st, 0.02, 0.01, 1.0)  # two evaluations
        chunks = np.concatenate([B.jacobian(ap, *(v[i:i + 100] for v in st), 0.02, 0.01, 1.0)
                                 for i in range(0, n, 100)])  # one evaluation each
    fin_big, fin_chunks = (np.all(np.isfinite(J), axis=(1, 2)) for J in (big, chunks))
    assert np.array_equal(fin_big, fin_chunks) and not fin_big.all() and fin_big.sum() > n // 2
    assert np.array_equal(big[fin_big], chunks[fin_big])
    # one point (0-d states) and the state order (p, q, r, dalpha, beta)
    perm = [2, 3, 4, 1, 0]
    for i in np.flatnonzero(fin_big)[:5]:
        x = np.array([v[i] for v in st[:5]])
        J1 = B.jacobian(ap, *x, st[5][i], 0.02, 0.01, 1.0)
        J5 = B._state5_jacobian(ap, x, st[5][i], 0.02, 0.01, 1.0)
        # a 0-d state evaluates the alpha functions at numpy scalars: rounding may differ there
        np.testing.assert_allclose(J1, big[i], rtol=1e-14, atol=1e-14 * np.abs(big[i]).max())
        assert np.array_equal(J5, J1[np.ix_(perm, perm)])


def test_solve_batch_is_each_matrix_own_solve():
    rng = np.random.default_rng(2)
    A = rng.normal(size=(30, 4, 4))
    b = rng.normal(size=(30, 4))
    x, det = B._solve_batch(A, b)  # all regular: the direct solve
    for i in range(30):
        assert np.linalg.solve(A[i], b[i]).tobytes() == x[i].tobytes()
        assert np.linalg.det(A[i]).tobytes() == det[i].tobytes()
    A[3] = 0.0
    A[5, 1] = A[5, 0]  # singular
    A[7, 2, 2] = np.nan
    A[9] *= 1e-90  # the determinant underflows to 0
    x2, det2 = B._solve_batch(A, b)
    bad = np.zeros(30, bool)
    bad[[3, 7, 9]] = True
    bad[5] = det2[5] == 0.0  # exactly singular in rounding or not
    assert np.all(np.isnan(x2[bad]))
    keep = ~bad & ~np.isin(np.arange(30), [5])
    assert x2[keep].tobytes() == x[keep].tobytes()


@pytest.mark.parametrize("file", FILES)
@pytest.mark.parametrize("unknowns", [_UNKNOWNS, ("q", "r", "beta")])
def test_affine_system_unbroadcast_inputs_are_the_broadcast_ones(file, unknowns):
    ap = load_airplane(file)
    rng = np.random.default_rng(8)
    ps = np.array([0.0, 1.0, -2.5])[:, None]
    als = rng.uniform(-0.7, 0.9, 23)[None, :]
    P, Al = np.broadcast_arrays(ps, als)
    for de, dr in ((0.0, 0.0), (0.03, -0.01)):
        got = _affine_system(ap, ps, als, de, dr, unknowns, with_qr=True)
        ref = _affine_system(ap, P.copy(), Al.copy(), de, dr, unknowns, with_qr=True)
        for g, r in zip(got, ref):
            assert g.shape == r.shape == (3, 23) + r.shape[2:]
            assert np.array_equal(g, r)


@pytest.mark.parametrize("file", FILES)
def test_chunked_batches_are_the_points_own(file):
    """Above _CHUNK points jacobian and reduce_pa work in chunks: each point's numbers are the
    ones of a smaller batch (the two-evaluation path of jacobian, 300 points at a time)."""
    ap = load_airplane(file)
    rng = np.random.default_rng(9)
    n = 2 * B._CHUNK + 700
    st = _states(n, rng)
    with np.errstate(all="ignore"):
        for qr in (1.0, 0.0):
            big = B.reduce_pa(ap, st[0], st[3], 0.02, 0.0, qr)
            small = [B.reduce_pa(ap, st[0][i:i + 300], st[3][i:i + 300], 0.02, 0.0, qr) for i in range(0, n, 300)]
            for k, v in big.items():
                assert v.shape == (n,)
                assert np.concatenate([s[k] for s in small]).tobytes() == v.tobytes(), k
        Jb = B.jacobian(ap, *st, 0.02, 0.01, 1.0)
        Js = np.concatenate([B.jacobian(ap, *(v[i:i + 300] for v in st), 0.02, 0.01, 1.0) for i in range(0, n, 300)])
    assert Jb.shape == (n, 5, 5) and Jb.tobytes() == Js.tobytes()
    # a batch of two dimensions keeps its shape
    P2, A2 = st[0][: 3 * 800].reshape(3, 800), st[3][: 3 * 800].reshape(3, 800)
    red2 = B.reduce_pa(ap, P2, A2, 0.02, 0.0, 1.0)
    assert red2["H"].shape == (3, 800)
    assert red2["H"].tobytes() == B.reduce_pa(ap, P2.reshape(-1), A2.reshape(-1), 0.02, 0.0, 1.0)["H"].tobytes()

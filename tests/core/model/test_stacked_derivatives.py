"""The fast paths of the equations are exact identities of the plain ones.

- ``Derivatives.at`` evaluates every AlphaPoly at once (a stacked Horner, shorter polynomials padded
  with leading zeros) and every group of AlphaTables with the same breakpoints at once (one
  ``searchsorted`` on the breakpoints with the last one moved up by one ulp): the same IEEE
  operations as each function's own ``__call__``, so the values are compared bit for bit.
- ``rates5`` skips, for an alpha-dependent airplane, the terms known to be zero (``ABSENT``); the
  reference is the same five equations with every term computed (each (A1)-(A5) function given
  the plain derivatives): x + 0 * y is x but for the sign of a zero, so the values are compared with
  ``==`` (NaN where both are NaN). For a linear airplane nothing is skipped: bit for bit.
"""

import math

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.model import appendix_a as AA
from pss.core.model.airplane import ABSENT, AlphaPoly, AlphaTable, Derivatives

BP1 = (-0.7, -0.35, -0.1, 0.0, 0.07, 0.2, 0.45, 0.7)
BP2 = (-0.2, 0.1, 0.6)


def _airplane_derivatives() -> Derivatives:
    """Polynomials of 1, 2, 3 and 5 coefficients (one with a top coefficient 0, one a constant),
    tables on two breakpoint grids, numbers (zero and not)."""
    rng = np.random.default_rng(11)
    return Derivatives(
        y_beta=-0.14, y_dr=0.02, z_alpha=AlphaPoly((-0.6, 0.3, -1.1, 0.0, 2.5)), z_de=-0.06,
        L_beta=AlphaTable(BP1, tuple(rng.normal(0, 10, len(BP1)))), L_p=AlphaPoly((-2.2,)),
        L_r=AlphaTable(BP2, (0.4, 0.6, 0.1)), L_da=AlphaPoly((16.0, 0.0, -30.0)),
        L_dr=5.3, M_alpha=AlphaTable(BP1, tuple(rng.normal(-5, 2, len(BP1)))), M_alphadot=-0.12,
        M_q=AlphaPoly((-0.5, 0.2)), M_de=-7.6, N_beta=AlphaPoly((2.4, 0.0, -3.0, 0.0)),
        N_p=AlphaTable(BP2, (-0.05, 0.01, 0.2)), N_r=-0.38, N_da=-0.45, N_dr=-3.6)


def _alphas(shape, rng):
    a = rng.uniform(-1.0, 1.0, shape)
    flat = a.reshape(-1)
    k = min(flat.size, len(BP1) + len(BP2) + 2)
    # every breakpoint exactly, and the next doubles about the last one
    special = np.array(BP1 + BP2 + (np.nextafter(BP1[-1], 2.0), np.nextafter(BP1[-1], -2.0)))
    flat[:k] = special[:k]
    return a


def _same_bits(x, y) -> bool:
    x, y = np.asarray(x), np.asarray(y)
    return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


@pytest.mark.parametrize("shape", [(), (1,), (40,), (3, 17), (1, 1, 9)])
@pytest.mark.parametrize("complex_step", [False, True])
def test_at_is_every_function_itself_bit_for_bit(shape, complex_step):
    d = _airplane_derivatives()
    rng = np.random.default_rng(len(shape) + 5 * complex_step)
    a = _alphas(shape, rng) if shape else np.asarray(0.3)
    alphas = [a, a + 1e-30j] if complex_step else [a]
    if not shape:
        alphas += [np.float64(0.3), 0.3, np.float64(BP1[-1])] + ([np.complex128(0.3 + 1e-30j)] if complex_step else [])
    for al in alphas:
        out = d.at(al)
        for k, f in d.as_dict().items():
            mine = getattr(out, k)
            if isinstance(f, (AlphaPoly, AlphaTable)):
                ref = f(al)
                assert type(mine) is type(ref), (k, type(mine), type(ref))
                assert _same_bits(mine, ref), (k, al, mine, ref)
            else:
                assert mine is f  # numbers are the same objects


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_at_beyond_the_tables_and_nan():
    d = _airplane_derivatives()
    a = np.array([-5.0, -0.7, 0.7, 5.0, math.inf, -math.inf, math.nan])
    out = d.at(a)
    for k in ("L_beta", "L_r", "M_alpha", "N_p", "z_alpha", "L_p", "M_q", "N_beta"):
        ref = getattr(d, k)(a)
        mine = getattr(out, k)
        assert _same_bits(mine[:4], ref[:4])
        assert np.array_equal(mine, ref, equal_nan=True)


def _plain_rates5(ap, p, q, r, dalpha, beta, da, de, dr, qr):
    """(A1)-(A5) with every term computed: each equation given the plain derivatives at alpha."""
    d = ap.derivatives_at(dalpha)
    ad = AA.alpha_dot(ap, p, q, beta, dalpha, de, 0.0, d=d)
    return (AA.p_dot(ap, p, q, r, beta, da, dr, qr, dalpha, d=d), AA.q_dot(ap, p, q, r, dalpha, ad, de, d=d),
            AA.r_dot(ap, p, q, r, beta, da, dr, dalpha, d=d), ad, AA.beta_dot(ap, p, r, beta, dalpha, da, dr, 0.0, d=d))


def _states(shape, rng, complex_alpha=False):
    g = lambda lo, hi: rng.uniform(lo, hi, shape) if shape else float(rng.uniform(lo, hi))
    a = g(-0.8, 0.9)
    if complex_alpha:
        a = np.asarray(a) + 1e-30j
    return g(-5, 5), g(-1, 1), g(-2, 2), a, g(-0.3, 0.3), g(-0.5, 0.5)


@pytest.mark.parametrize("file", ["tests/data/nonlinear_fighter.yaml", "tests/data/table_fighter.yaml", "A", "B"])
def test_rates5_equals_every_term_computed(file):
    ap = load_airplane(file)
    rng = np.random.default_rng(3)
    for shape in ((), (25,), (4, 6)):
        for complex_alpha in (False, True):
            for de, dr, qr in ((0.0, 0.0, 1.0), (0.03, 0.0, 0.0), (0.0, -0.02, 1.0), (0.02, 0.01, 1.0)):
                st = _states(shape, rng, complex_alpha)
                for da in (st[5], 0.0):
                    mine = AA.rates5(ap, *st[:5], da, de, dr, qr)
                    ref = _plain_rates5(ap, *st[:5], da, de, dr, qr)
                    for m, f in zip(mine, ref):
                        if ap.is_linear:  # the paper's arithmetic, bit for bit
                            assert type(m) is type(f) and _same_bits(m, f)
                        else:  # equal values (the sign of a zero may differ)
                            assert np.array_equal(m, f, equal_nan=True)


def test_absent_term():
    for x in (2.5, np.float64(2.5), np.arange(3.0), np.arange(3.0) + 1j, np.complex128(1j), 3):
        assert ABSENT * x is ABSENT and x * ABSENT is ABSENT
        assert (x + ABSENT) is x and (ABSENT + x) is x and (x - ABSENT) is x
    with pytest.raises(TypeError):
        ABSENT - 1.0
    with pytest.raises(TypeError):
        -ABSENT
    with pytest.raises(TypeError):
        float(ABSENT)
    with pytest.raises(TypeError):
        np.exp(ABSENT)


def test_derivatives_of_the_equations_keep_their_numbers():
    """``Airplane.derivatives_at`` (public) gives numbers, never the absent term."""
    ap = load_airplane("tests/data/nonlinear_fighter.yaml")
    d = ap.derivatives_at(np.linspace(-0.3, 0.3, 5))
    assert not any(v is ABSENT for v in d.as_dict().values())
    assert d.L_q == 0.0 and isinstance(d.L_q, float)


def test_absent_pickles_as_itself():
    import pickle

    ap = load_airplane("tests/data/nonlinear_fighter.yaml")
    AA.rates5(ap, 1.0, 0.1, 0.2, 0.05, 0.01, 0.0, 0.0, 0.0)  # the cached evaluation plan
    ap2 = pickle.loads(pickle.dumps(ap))
    assert pickle.loads(pickle.dumps(ABSENT)) is ABSENT
    assert ap2.derivatives._absent["L_q"] is ABSENT

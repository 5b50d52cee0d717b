"""Floquet multipliers without forming the monodromy product (pss.core.cycles.collocation.periodic_eig)
against a high-precision reference on the same double-precision factors.

The reference is python-flint's ball arithmetic: the product of the factors (each entry an exact
double) at 400-600 bits and its eigenvalues (``acb_mat.eig``), so it is the exact spectrum of the
product of exactly the matrices both methods are given: whatever differs from it is the method's
rounding, not the discretisation. Two sets of factors:

- random well-conditioned 5 x 5 factors M_j = S_{j+1} D_j S_j^{-1} (S_N = S_0) with D_j real
  diagonal or 2 x 2 rotation-scaling blocks, whose product is S_0 (prod D_j) S_0^{-1}: multipliers
  spanning 1e16 ... 1e-16 prescribed, including a pair on the unit circle, -1 and 1;
- the transition matrices of airplane C's orbits (degree 9, de = 0) near the homoclinic end of the
  family from +36.44 deg, where the largest multiplier reaches 1e6-1e11.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

flint = pytest.importorskip("flint")

import pss  # noqa: E402
from pss.core.cycles.collocation import _trivial_index, monodromy, periodic_eig, transition_matrices  # noqa: E402
from pss.core.cycles.families import airplane_field, continue_family  # noqa: E402
from pss.core.interface import predictor_for  # noqa: E402


def reference_eig(Mj: np.ndarray, prec: int = 600) -> np.ndarray:
    """The eigenvalues of M_{N-1} ... M_0 in ``prec``-bit ball arithmetic (the factors taken exactly)."""
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        P = flint.arb_mat(np.eye(Mj.shape[1]).tolist())
        for M in Mj:
            P = flint.arb_mat([[float(x) for x in row] for row in M]) * P
        return np.array([complex(e) for e in flint.acb_mat(P).eig()])
    finally:
        flint.ctx.prec = old


def nearest_err(mu: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """For each reference value, the distance to the nearest computed one."""
    return np.array([np.min(np.abs(mu - r)) for r in ref])


def factors(spec, N: int, seed: int):
    """Random factors whose product has the multipliers ``spec`` (list of (r, theta): theta None a
    real multiplier r, else the pair r exp(+-i theta)); also the exact eigenvector matrix S_0."""
    rng = np.random.default_rng(seed)
    n = sum(1 if th is None else 2 for _, th in spec)
    S = []
    for _ in range(N):
        Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
        S.append(Q @ np.diag(np.exp(rng.uniform(-0.5, 0.5, n))))  # condition <= e
    S.append(S[0])
    Ms = []
    for j in range(N):
        Dj = np.zeros((n, n))
        k = 0
        for r, th in spec:
            if th is None:
                Dj[k, k] = abs(r) ** (1 / N) * (np.sign(r) if j == 0 else 1.0)
                k += 1
            else:
                c, s = math.cos(th / N), math.sin(th / N)
                Dj[k:k + 2, k:k + 2] = r ** (1 / N) * np.array([[c, -s], [s, c]])
                k += 2
        Ms.append(S[j + 1] @ Dj @ np.linalg.inv(S[j]))
    return np.array(Ms), S[0]


SPECS = [
    [(1e16, None), (1e8, None), (1.0, None), (1e-8, None), (1e-16, None)],
    [(1e12, None), (1.0, None), (-1.0, None), (1e-16, 1.0)],
    [(1e14, None), (1.0, None), (1.0, 0.7), (1e-3, None)],  # a pair on the unit circle (torus)
]


@pytest.mark.parametrize("N", [60, 120])
@pytest.mark.parametrize("spec", SPECS)
def test_random_factors_against_high_precision(spec, N):
    """Multipliers of modulus 1e-3 ... 1e3 (those that decide stability, period doubling at -1, a
    torus pair, the trivial one): within 1e-12 of the reference. Each factor has condition <= e and
    spans 1/N of the growth, so the pencil's eigenvalues there have a condition of order one and
    the backward-stable reduction leaves a few eps (measured 4e-16 ... 6e-15); 1e-12 leaves two
    decades. The product's eigenvalues there are off by about eps times the largest multiplier
    (1e12 ... 1e16: measured 4e-5 ... 1.0): more than 1e-6 in every case, so the test shows the
    difference. The largest multiplier within 1e-12 relative (measured <= 8e-16: above 1e8 it is
    the product's dominant eigenvalue, relative eps times its condition, which is a few here). The
    trivial multiplier's eigenvector is S_0's column of multiplier 1 (to 1e-12 in angle)."""
    Mj, S0 = factors(spec, N, seed=N + len(spec))
    ref = reference_eig(Mj)
    mu, V = periodic_eig(Mj)
    prod = np.linalg.eigvals(monodromy(Mj))
    unit = (np.abs(ref) > 1e-3) & (np.abs(ref) < 1e3)
    assert np.all(nearest_err(mu, ref[unit]) < 1e-12)
    assert nearest_err(prod, ref[unit]).max() > 1e-6
    big = ref[np.argmax(np.abs(ref))]
    assert np.min(np.abs(mu - big)) / abs(big) < 1e-12
    # the trivial multiplier's eigenvector: S_0 e_k where spec puts the multiplier 1
    k = [i for i, (r, th) in enumerate(spec) if th is None and r == 1.0][0]
    col = sum(1 if th is None else 2 for _, th in spec[:k])
    x = S0[:, col] / np.linalg.norm(S0[:, col])
    kt = _trivial_index(mu, V, x)
    assert abs(mu[kt] - 1) < 1e-12
    assert abs(abs(np.vdot(V[:, kt], x)) - 1) < 1e-12


@pytest.fixture(scope="module")
def c_end():
    """The last orbits of C's family from +36.44 deg (degree 9, de = 0), toward its homoclinic end:
    their transition matrices and the flow at their first mesh point."""
    ap = pss.load_airplane("C")
    da_range = (math.radians(-40), math.radians(40))
    h = predictor_for(ap).bifurcations(0.0, 0.0, da_range, degree=9).hopf
    k = int(np.argmax(h["da"]))
    x = np.array([h[c][k] for c in ("p", "q", "r", "dalpha", "beta")])
    field = airplane_field(ap, 0.0, 0.0, 9)
    fam = continue_family(field, x, h["da"][k], h["omega"][k], da_range, list(h["da"]))
    out = []
    for o in fam.orbits:
        J = field.jac(o.mesh.at_gauss(o.X).reshape(-1, o.X.shape[1]).T, o.lam)[1]
        Mj = transition_matrices(o.mesh, J, o.T)
        out.append((o, Mj, field(o.X[0][:, None], o.lam)[:, 0]))
    return [t for t in out if t[0].floquet_max_abs > 1e6]


def test_c_homoclinic_orbits_against_high_precision(c_end):
    """On C's orbits with a largest multiplier above 1e6 (measured 1.6e6 ... 1.9e11, six of them):
    the multipliers of modulus 1e-3 ... 1e3 within 1e-3 of the reference on the same factors
    (measured 5e-10 ... 1e-4, growing with the largest multiplier) and within 10 times the change
    of the reference when every entry of every factor is perturbed by one rounding (relative 2.2e-16
    at random, two draws: measured 2e-9 ... 3e-5, the error the double-precision factors leave in
    any method; the reduction's error is 0.2 ... 3.5 times that). The product's eigenvalues there
    are off by 3e-3 ... 1.3: at least 100 times the reduction's error on each orbit with a largest
    multiplier above 1e7 (measured 1e4 ... 5e7 times). The trivial multiplier's distance from 1
    agrees with the reference's (within 1e-3 of it plus that error): it is the discretisation's,
    not rounding (the reference's own distance is 2e-5 ... 0.33), so near a homoclinic end the
    self-test still fails there (the flow residual is the figure without the amplification)."""
    rng = np.random.default_rng(0)
    assert len(c_end) >= 4
    for o, Mj, f0 in c_end:
        ref = reference_eig(Mj)
        mu, V = periodic_eig(Mj)
        prod = np.linalg.eigvals(monodromy(Mj))
        unit = (np.abs(ref) > 1e-3) & (np.abs(ref) < 1e3)
        e_new = nearest_err(mu, ref[unit]).max()
        e_prod = nearest_err(prod, ref[unit]).max()
        mmax = np.abs(ref).max()
        assert e_new < 1e-3, (o.T, mmax, e_new)
        sens = max(nearest_err(reference_eig(Mj * (1 + 2.2e-16 * rng.standard_normal(Mj.shape)), 400),
                               ref[unit]).max() for _ in range(2))
        assert e_new < 10 * sens, (o.T, mmax, e_new, sens)
        if mmax > 1e7:
            assert e_prod > 100 * e_new, (o.T, mmax, e_prod, e_new)
        kt = _trivial_index(mu, V, f0)
        dev_ref = float(np.min(np.abs(ref - 1)))
        assert abs(abs(mu[kt] - 1) - dev_ref) < 1e-3 * dev_ref + e_new

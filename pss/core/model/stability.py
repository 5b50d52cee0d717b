"""Stability of PSS solutions: exact Jacobian, eigenvalue labels, characteristic polynomial, Hurwitz tests.

Stability is from the exact Jacobian of the gravity-free equations (:func:`jacobian_exact`) of the
model whose equilibria the solutions are: without the q r term for degree 5 (so a fold has an exact
zero eigenvalue), with it for degree 9. ``kind="eq17"`` uses Eq. (17) as printed instead.

"""

from __future__ import annotations

import math
import numpy as np

from .airplane import Airplane
from .pss_equations import jacobian_eq17, jacobian_exact, pss_state


#: Largest growth rate (1/s) of an unstable *oscillation* for which a solution still counts as an
#: "attractor" (the paper: "stable except for a slightly unstable oscillation"). 0.1/s doubles an
#: amplitude in about 7 s, longer than the few seconds of a 360-degree roll.
DEFAULT_ATTRACTOR_GROWTH = 0.1


# --- stability -----------------------------------------------------------------------------
def classify(eig: np.ndarray, growth: float = DEFAULT_ATTRACTOR_GROWTH):
    """Stable / attractor labels from eigenvalues (..., 5).

    Stable: every eigenvalue has a negative real part. Attractor: stable, or the only eigenvalues
    with positive real part form complex pairs growing no faster than ``growth`` (1/s).

    Parameters
    ----------
    eig : numpy.ndarray
        Eigenvalues, shape (..., n), 1/s.
    growth : float, optional
        Largest growth rate (1/s) of an unstable oscillation that still counts as an attractor.

    Returns
    -------
    stable, attractor : numpy.ndarray of bool
        Shape (...).
    max_re : numpy.ndarray
        The largest real part (1/s), shape (...).
    """
    re = eig.real
    max_re = re.max(axis=-1)
    stable = max_re < 0
    oscill = np.abs(eig.imag) > 1e-9 * (1 + np.abs(eig))
    bad = (re >= 0) & (~oscill | (re > growth))
    attractor = stable | ~bad.any(axis=-1)
    return stable, attractor, max_re


def qr_factor(degree):
    """The factor of the q r term in the exact Jacobian: 0.0 for degree 5, 1.0 for degree 9 (see the
    module docstring).

    Parameters
    ----------
    degree : int or array of int
        5 or 9, or one per point.

    Returns
    -------
    float or numpy.ndarray
        0.0 or 1.0, or one per point.
    """
    if np.ndim(degree) == 0:
        return 0.0 if degree == 5 else 1.0
    return np.where(np.asarray(degree) == 5, 0.0, 1.0)


def jacobian(ap: Airplane, p, q, r, dalpha, beta, degree: int = 5, kind: str = "exact"):
    """The stability matrix used for a solution of the given degree (see module docstring).

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p, q, r, dalpha, beta : float or array
        The state, rad/s and rad; arrays broadcast.
    degree : int or array of int, optional
        5 (no q r term) or 9, or one per point.
    kind : {"exact", "eq17"}, optional
        The exact Jacobian of (A1)-(A5), or Eq. (17) as printed.

    Returns
    -------
    numpy.ndarray
        Shape (..., 5, 5), states ordered (beta, alpha, p, q, r).
    """
    if kind == "eq17":
        return jacobian_eq17(ap, p, q, r, dalpha, beta)
    return jacobian_exact(ap, p, q, r, dalpha, beta, qr=qr_factor(degree))


def _states_on(curve, ps: np.ndarray, das: np.ndarray):
    ap = curve.ap
    x = pss_state(ap, ps, das, curve.de, curve.dr)
    return x[:, 0], x[:, 1], x[:, 2], x[:, 3]  # q, r, beta, dalpha


def _stability(curve, ps, das, growth, kind):
    return _stability_at(curve.ap, ps, das, curve.de, curve.dr, curve.degree, growth, kind)


def _stability_at(ap: Airplane, ps, das, de, dr, degree, growth, kind):
    """State, eigenvalues and labels at points (p, da) of one airplane; de, dr and degree are numbers or
    arrays (one per point, e.g. points of several curves): each point's bits are the same either way."""
    x = pss_state(ap, ps, das, de, dr)
    q, r, beta, dalpha = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
    J = jacobian(ap, ps, q, r, dalpha, beta, degree, kind)
    bad = ~np.all(np.isfinite(J), axis=(-2, -1))
    J[bad] = 0.0
    eig = np.linalg.eigvals(J)
    eig[bad] = np.nan
    return (q, r, beta, dalpha, eig) + classify(eig, growth)


def charpoly(J: np.ndarray) -> np.ndarray:
    """Characteristic polynomial coefficients (high to low, monic) of stacked matrices (..., n, n).

    Faddeev-LeVerrier (:func:`charpoly_sparse`): polynomial in the matrix entries, hence smooth in
    the parameters, which a root finder on a Hurwitz determinant needs (eigenvalue-based np.poly is
    not smooth where eigenvalues collide).

    Parameters
    ----------
    J : numpy.ndarray
        Matrices, shape (..., n, n).

    Returns
    -------
    numpy.ndarray
        Coefficients, shape (..., n + 1), monic, high to low.
    """
    J = np.asarray(J, dtype=float)
    n = J.shape[-1]
    # the structural zeros, in one pass over the batch (not one reduction per entry)
    live = np.any(J != 0, axis=tuple(range(J.ndim - 2))) if J.ndim > 2 else J != 0
    ent = [[J[..., i, j] if live[i, j] else 0.0 for j in range(n)] for i in range(n)]
    return charpoly_sparse(ent, J.shape[:-2])


def hurwitz_det(c: np.ndarray, k: int) -> np.ndarray:
    """k-th Hurwitz determinant of polynomials.

    Parameters
    ----------
    c : numpy.ndarray
        Coefficients, shape (..., n + 1), high to low.
    k : int
        The order of the determinant, 1 <= k <= n.

    Returns
    -------
    numpy.ndarray
        Delta_k, shape (...).
    """
    n = c.shape[-1] - 1
    H = np.zeros(c.shape[:-1] + (k, k))
    for i in range(k):
        for j in range(k):
            idx = 2 * (j + 1) - (i + 1)
            if 0 <= idx <= n:
                H[..., i, j] = c[..., idx]
    return np.linalg.det(H)


def hopf_frequency(e: np.ndarray):
    """The frequency of the eigenvalue pair on the imaginary axis (a root of Delta_4 can also be a pair
    of real eigenvalues +-lambda, a neutral saddle).

    Parameters
    ----------
    e : numpy.ndarray
        The eigenvalues of one matrix, 1/s.

    Returns
    -------
    float or None
        The frequency, rad/s, or None if no pair lies on the imaginary axis.
    """
    k = np.argmin(np.abs(e.real))
    if abs(e[k].imag) > 1e-6 and abs(e[k].real) < 1e-6 * (1 + abs(e[k].imag)):
        return float(abs(e[k].imag))
    return None


def _shift(c: np.ndarray, sigma: float) -> np.ndarray:
    """Coefficients (high to low) of P(s + sigma) from those of P(s), batched over leading axes."""
    n = c.shape[-1] - 1
    T = np.zeros((n + 1, n + 1))
    for i in range(n + 1):  # term c_i s^(n-i) -> c_i (s + sigma)^(n-i)
        m = n - i
        for k in range(m + 1):
            T[n - k, i] = math.comb(m, k) * sigma ** (m - k)
    return c @ T.T


def hurwitz_stable(c: np.ndarray) -> np.ndarray:
    """All roots in the open left half-plane: the Lienard-Chipart criterion (monic, high to low).

    For degree n: every coefficient positive, and the Hurwitz determinants Delta_{n-1},
    Delta_{n-3}, ... positive. Degree 5 uses the closed forms of Delta_2 and Delta_4.

    Parameters
    ----------
    c : numpy.ndarray
        Monic coefficients, shape (..., n + 1), high to low.

    Returns
    -------
    numpy.ndarray of bool
        Shape (...).
    """
    n = c.shape[-1] - 1
    ok = np.all(c[..., 1:] > 0, axis=-1)
    if n == 5:
        a1, a2, a3, a4, a5 = (c[..., k] for k in range(1, 6))
        d2 = a1 * a2 - a3
        d4 = d2 * (a3 * a4 - a2 * a5) - (a1 * a4 - a5) ** 2
        return ok & (d2 > 0) & (d4 > 0)
    for k in range(n - 1, 0, -2):
        ok &= hurwitz_det(c, k) > 0
    return ok


_PLAIN_ENTRY_TYPES = {float, int, np.float64, np.ndarray}


def charpoly_sparse(ent: list[list], shape: tuple) -> np.ndarray:
    """Characteristic polynomial (high to low) of a batch of n x n matrices given by their entries.

    Faddeev-LeVerrier: M_1 = I, c_k = -tr(J M_k) / k, M_(k+1) = J M_k + c_k I, polynomial in the
    entries (smooth in the parameters), computed on an (n, n, batch) array so that every step is a
    few whole-batch products (einsum) rather than a Python loop over minors or a loop of tiny
    matrix products: 10x faster than sums of principal minors for a handful of matrices, 2x for
    thousands.

    Parameters
    ----------
    ent : list of list
        The n x n entries: flat arrays over the batch, or constants (structural zeros 0.0).
    shape : tuple
        The batch shape.

    Returns
    -------
    numpy.ndarray
        Coefficients, shape ``shape + (n + 1,)``, monic, high to low; complex if an entry is.
    """
    n = len(ent)
    shape = tuple(shape)
    m = math.prod(shape)  # 1 for ()
    flat = [e for row in ent for e in row]
    # complex entries make a complex polynomial; otherwise float (np.result_type's answer, for
    # float / float64 entries, without its per-call cost on 25 arguments)
    types = set(map(type, flat))
    if types <= _PLAIN_ENTRY_TYPES:  # the usual case, decided without a Python test per entry
        cplx = np.ndarray in types and any(e.dtype.kind == "c" for e in flat if type(e) is np.ndarray)
        dt = np.result_type(float, *flat) if cplx else np.dtype(float)
    else:
        cplx = any(isinstance(e, complex) or (isinstance(e, np.ndarray) and e.dtype.kind == "c") for e in flat)
        dt = np.result_type(float, *flat) if cplx or not all(
            isinstance(e, (float, int, np.floating, np.ndarray)) for e in flat) else np.dtype(float)
    Jt = np.empty((n * n, m), dtype=dt)
    for k, e in enumerate(flat):  # a flat array, a 0-d array or a constant per entry
        Jt[k] = e.reshape(-1) if isinstance(e, np.ndarray) and e.ndim > 1 else e
    Jt = Jt.reshape(n, n, m)
    c = np.empty((n + 1, m), dtype=dt)
    c[0] = 1.0
    diag = slice(None, None, n + 1)  # the diagonal of the (n * n, m) view: the same additions as M[d, d]
    # Two products are not formed, with the same bits (einsum sums 0 + the terms in order of j):
    # J M_1 = J I is J + 0.0 when J is real and finite (-0.0 becomes +0.0; 0 * inf would be NaN), and of
    # the last product only the diagonal is needed (the trace): the same sums for those entries.
    real = dt == np.float64
    M = None
    for k in range(1, n + 1):
        if k == 1 and real and np.isfinite(Jt).all():
            JM = Jt + 0.0
        elif k == 1:
            M = np.zeros((n, n, m), dtype=dt)
            M.reshape(n * n, m)[diag] = 1.0
            JM = np.einsum("ijb,jkb->ikb", Jt, M)
        elif k == n and real:
            # the diagonal laid out as in an (n, n, m) product, so that the trace sums in the same order
            D = np.empty((n, n + 1, m))[:, 0, :]
            np.einsum("ijb,jib->ib", Jt, M, out=D)
            c[k] = -np.einsum("ib->b", D) / k
            if not np.isnan(c[k]).any():  # (a NaN, from an overflow, may carry other bits: the product)
                break
            JM = np.einsum("ijb,jkb->ikb", Jt, M)
        else:
            JM = np.einsum("ijb,jkb->ikb", Jt, M)
        c[k] = -np.einsum("iib->b", JM) / k
        M = JM
        M.reshape(n * n, m)[diag] += c[k]
    return c.T.reshape(shape + (n + 1,))


def classify_hurwitz(ent: list[list], shape: tuple, growth: float = DEFAULT_ATTRACTOR_GROWTH):
    """Same labels as :func:`classify`, without computing every eigenvalue.

    Stable from the Lienard-Chipart test on the characteristic polynomial; a solution that is not
    stable but whose polynomial shifted by ``growth`` is Hurwitz has all its unstable eigenvalues
    in 0 <= Re <= growth, and only those few solutions get an eigenvalue check of whether the
    unstable ones are oscillations.

    Parameters
    ----------
    ent : list of list
        The n x n entries of :func:`charpoly_sparse`.
    shape : tuple
        The batch shape.
    growth : float, optional
        As for :func:`classify`, 1/s.

    Returns
    -------
    stable, attractor : numpy.ndarray of bool
        Shape ``shape``.
    """
    c = charpoly_sparse(ent, shape)
    stable = hurwitz_stable(c)
    near = ~stable & hurwitz_stable(_shift(c, growth))
    attractor = stable.copy()
    idx = np.flatnonzero(near)
    if len(idx):
        J = np.empty((len(idx), len(ent), len(ent)))
        for i, row in enumerate(ent):
            for j, e in enumerate(row):
                J[:, i, j] = e[idx] if np.ndim(e) else e
        attractor[idx] = classify(np.linalg.eigvals(J), growth)[1]
    return stable, attractor

"""Real roots of polynomials in p, and the arithmetic they are built from.

- numpy.polynomial's operations (add, multiply, subtract, differentiate) and Horner evaluation,
  operation for operation, without numpy's per-call series conversion (the predictor builds and
  evaluates thousands of small polynomials; the same operations give the same bits);
- :func:`real_roots_many`: every real root of each of several polynomials, from one stacked
  companion-matrix eigenvalue problem per size and one Newton polish, memoised one by one in
  :func:`real_roots`;
- :func:`fujiwara_bound`: the project's one bound on every root (real or complex);
- :func:`_sign_changes_many`: real roots where a (high-degree) polynomial changes sign, companion
  roots checked by a sampled scan over its own Fujiwara bound;
- :func:`illinois`: vectorised bracketing (regula falsi, Illinois variant) of many roots at once.

Coefficients are low to high (numpy.polynomial's order) unless a docstring says otherwise.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.pss_equations import _add2


def _hval(c: np.ndarray, x):
    """Polynomial values by Horner's rule: the project's one Horner.

    ``c`` holds the coefficients low to high along its first axis; its other axes broadcast against
    x: one polynomial for every x (c of shape (n,)), one per point (c (n, m), x (m,)), several per
    point (c (n, k, m)). Elementwise these are npoly.polyval's operations (``y = c[-1] + 0 x``, then
    ``y = y x + c[k]``), hence its bits, without its per-call overhead; on arrays the loop updates y
    in place (the same operations).
    """
    y = c[-1] + 0.0 * x
    if isinstance(y, np.ndarray) and y.ndim:
        for k in range(len(c) - 2, -1, -1):
            y *= x
            y += c[k]
        return y
    for k in range(len(c) - 2, -1, -1):
        y = y * x + c[k]
    return y


def _pder(c: np.ndarray) -> np.ndarray:
    """Derivative of a low-to-high coefficient array (numpy's polyder without its per-call overhead)."""
    c = np.asarray(c, dtype=float)
    return c[1:] * np.arange(1, len(c)) if len(c) > 1 else np.zeros(1)


def _trimz(c: np.ndarray) -> np.ndarray:
    """c without trailing zeros (at least one coefficient kept), as numpy.polynomial trims."""
    nz = np.flatnonzero(c)
    return c[: nz[-1] + 1] if len(nz) else c[:1]


def _polyadd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polyadd (inputs and result trimmed of trailing zeros, the same additions),
    without its per-call series conversion: the coefficients of N at a given da are built per target."""
    return _trimz(_add2(_trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))))


def _polymul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polymul: the convolution of the trimmed inputs, trimmed."""
    return _trimz(np.convolve(_trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))))


def _polysub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polysub, operation for operation (the shorter minuend adds to -b)."""
    a, b = _trimz(np.asarray(a, dtype=float)), _trimz(np.asarray(b, dtype=float))
    if len(a) > len(b):
        out = a.copy()
        out[: len(b)] -= b
    else:
        out = -b
        out[: len(a)] += a
    return _trimz(out)


def _polyder(c: np.ndarray) -> np.ndarray:
    """numpy.polynomial.polyder (first derivative): j c_j, or c[:1] * 0 for a constant."""
    c = np.asarray(c, dtype=float)
    return c[:1] * 0 if len(c) < 2 else _pder(c)


def _poly_scale(coef: np.ndarray, p) -> np.ndarray:
    """Sum of |c_k p^k|: the natural scale of a polynomial's value at p."""
    return npoly.polyval(np.abs(np.asarray(p)), np.abs(coef))


def real_roots(coef: np.ndarray, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> np.ndarray:
    """:func:`_real_roots`, memoised on the coefficients' bytes: polynomials that do not depend on the
    controls (Q, the aileron's V[1], the q r term's N2) recur in every curve of an airplane."""
    c = np.ascontiguousarray(coef, dtype=float)
    return _real_roots_cached(c.tobytes(), float(imag_tol), float(res_tol)).copy()


@functools.lru_cache(maxsize=4096)
def _real_roots_cached(key: bytes, imag_tol: float, res_tol: float) -> np.ndarray:
    return _real_roots(np.frombuffer(key, dtype=float), imag_tol, res_tol)


def _real_roots(coef: np.ndarray, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> np.ndarray:
    """Real roots of one polynomial (low-to-high coefficients): :func:`real_roots_many` of one."""
    return real_roots_many([coef], imag_tol, res_tol)[0]


def real_roots_many(coefs: list, imag_tol: float = 1e-5, res_tol: float = 1e-11) -> list:
    """Real roots of each polynomial (low-to-high coefficients), Newton-polished, sorted, de-duplicated.

    A companion-matrix root is accepted as real when its imaginary part is small *and* the
    polynomial vanishes at its real part to ``res_tol`` relative to the size of its terms. At a
    fold the two real roots merge into a near-double root whose computed imaginary parts are
    about sqrt(machine epsilon); the residual test is what decides, so a solution exactly at a
    fold is still returned (once). Leading coefficients below 1e-13 of the largest are dropped
    (lost to cancellation, they would give spurious roots beyond 1e13).

    Batched: polynomials whose companion matrices have one size share one stacked eigenvalue call,
    those of one length one polish loop. Per polynomial it is the matrix np.roots builds, the same
    LAPACK call and the same elementwise operations, so a polynomial's roots do not depend on the
    batch it is in (np.roots strips low-order zero coefficients and appends their roots at 0; so here).
    """
    out: list = [None] * len(coefs)
    trimmed: dict = {}  # i -> (c, number of zero low-order coefficients)
    eig_groups: dict = {}  # companion size -> [i]
    for i, coef in enumerate(coefs):
        c = np.asarray(coef, dtype=float)
        big = np.max(np.abs(c)) if len(c) else 0.0
        if not np.isfinite(big):
            raise ValueError(f"polynomial coefficients must be finite, got {c!r}")
        if big == 0.0:  # the zero polynomial (or none): no roots to report
            out[i] = np.zeros(0)
            continue
        c = c[: np.flatnonzero(np.abs(c) > 1e-13 * big)[-1] + 1]
        if len(c) < 2:
            out[i] = np.zeros(0)  # a non-zero constant
            continue
        z = int(np.flatnonzero(c)[0])
        trimmed[i] = (c, z)
        eig_groups.setdefault(len(c) - z - 1, []).append(i)
    roots: dict = {}
    for m, idx in eig_groups.items():
        if m == 0:  # c = c_z p^z: roots at 0 only
            for i in idx:
                roots[i] = np.zeros(0)
            continue
        Ph = np.array([trimmed[i][0][trimmed[i][1]:][::-1] for i in idx])  # high to low, as np.roots takes them
        A = np.zeros((len(idx), m, m))
        if m > 1:
            A[:, np.arange(1, m), np.arange(m - 1)] = 1.0  # np.roots' diag(ones(N - 2), -1)
        A[:, 0, :] = -Ph[:, 1:] / Ph[:, :1]
        ev = np.linalg.eigvals(A)
        for g, i in enumerate(idx):
            roots[i] = ev[g]
    pol_groups: dict = {}  # length -> [(i, candidates)]
    for i, (c, z) in trimmed.items():
        r = roots[i]
        if z:
            r = np.hstack((r, np.zeros(z, r.dtype)))
        pol_groups.setdefault(len(c), []).append((i, r[np.abs(r.imag) <= imag_tol * (1 + np.abs(r))].real))
    for L, items in pol_groups.items():
        Cg = np.array([trimmed[i][0] for i, _ in items])  # (g, L) low to high
        cand = np.concatenate([cg for _, cg in items])
        own = np.concatenate([np.full(len(cg), g) for g, (_, cg) in enumerate(items)])
        if len(cand):
            S = np.zeros((L, 2, len(cand)))
            S[:, 0, :] = Cg[own].T
            S[:-1, 1, :] = (Cg[:, 1:] * np.arange(1, L))[own].T
            with np.errstate(over="ignore", invalid="ignore"):
                for _ in range(4):  # the polish of _real_roots, each candidate with its own coefficients
                    y = S[-1] + 0.0 * cand
                    for k in range(L - 2, -1, -1):
                        y = y * cand + S[k]
                    f, fp = y
                    step = np.where(fp != 0, f / np.where(fp == 0, 1, fp), 0.0)
                    new = np.where(np.abs(step) < 1e-6 * (1 + np.abs(cand)), cand - step, cand)
                    if np.array_equal(new, cand):
                        break
                    cand = new
                if np.isfinite(res_tol):
                    Co, Ca = S[:, 0, :], np.abs(S[:, 0, :])
                    v = Co[-1] + 0.0 * cand
                    w = Ca[-1] + 0.0 * np.abs(cand)
                    for k in range(L - 2, -1, -1):
                        v = v * cand + Co[k]
                        w = w * np.abs(cand) + Ca[k]
                    keep = np.abs(v) <= res_tol * w
                    cand, own = cand[keep], own[keep]
        for g, (i, _) in enumerate(items):
            cg = np.sort(cand[own == g])
            if len(cg) > 1:
                cg = cg[np.concatenate([[True], np.diff(cg) > 1e-7 * (1 + np.abs(cg[1:]))])]
            out[i] = cg
    return out


def _horner_columns(C: np.ndarray, x: np.ndarray) -> tuple:
    """Rows of Horner's rule on coefficient columns: C is (n, rows) low to high, one set for every x,
    or (n, rows) + x.shape, a set per point. Per element the operations are the same either way
    (``y = c[-1] + 0 x``, then ``y = y x + c[k]``), hence the same bits."""
    Ct = C.reshape(C.shape + (1,) * x.ndim) if C.ndim == 2 else C  # long inner loops over the points
    return tuple(_hval(Ct, x))


def fujiwara_bound(N0: np.ndarray, N1: np.ndarray, N2: np.ndarray, da_max: float) -> float:
    """Fujiwara bound on |p| for every root of N0(p) + da N1(p) + da^2 N2(p) with |da| <= da_max.

    2 max_k |c_{n-k}/c_n|^(1/k) (the last term halved), with |c_k| bounded over the da range by
    |N0_k| + da_max |N1_k| + da_max^2 |N2_k| (the leading coefficient is N0's; N1, N2 have lower
    degree, as for Eqs. 15 and 16). Much tighter than Cauchy's 1 + max|c_k/c_n|, which for these
    polynomials can reach 1e3-1e4 rad/s. The one root bound of the project: the polynomial curve's
    safety net and the Appendix B search region (:func:`pss.core.appendix_b.predictor.search_region`) use it.
    """
    N0 = np.asarray(N0, dtype=float)
    nz = np.flatnonzero(N0)
    deg = int(nz[-1])  # N0's degree; its leading coefficient is the polynomial's
    c = np.abs(N0[: deg + 1])
    for Nk, w in ((N1, da_max), (N2, da_max ** 2)):
        Nk = np.asarray(Nk, dtype=float)[: deg + 1]
        c[: len(Nk)] += w * np.abs(Nk)
    c = c / abs(N0[deg])
    k = np.arange(1, deg + 1)
    terms = np.concatenate([c[deg - k[:-1]], [c[0] / 2]]) ** (1.0 / k)
    return 2.0 * float(terms.max())

def _sign_changes(c: np.ndarray, n: int = 4001) -> np.ndarray:
    """:func:`_sign_changes_of`, memoised on the coefficients' bytes (N2 does not depend on de, dr)."""
    c = np.ascontiguousarray(c, dtype=float)
    return _sign_changes_cached(c.tobytes(), int(n)).copy()


@functools.lru_cache(maxsize=1024)
def _sign_changes_cached(key: bytes, n: int) -> np.ndarray:
    return _sign_changes_of(np.frombuffer(key, dtype=float), n)


def _sign_changes_of(c: np.ndarray, n: int = 4001) -> np.ndarray:
    """Real roots of a polynomial where it changes sign: companion roots plus a sampled scan.

    For the high-degree discriminant of the ninth-degree case, companion-matrix roots can be off
    by more than the width of the region they bound; a scan of n samples over the polynomial's own
    Fujiwara bound (every root, real or complex, lies inside it: :func:`fujiwara_bound`) catches
    every sign change the sampling resolves, and a vectorised Illinois iteration pins each to
    rounding. (The Fujiwara bound of the discriminant is 7-18 rad/s for A-D, where Cauchy's capped
    at 1e3: 4001 samples over it are 15-90 times finer than the 20001 over [-1e3, 1e3] used before.)
    """
    return _sign_changes_many([c], n)[0]


def _sign_changes_many(cs: list, n: int = 4001) -> list:
    """:func:`_sign_changes_of` of several polynomials: their companion roots in one
    :func:`real_roots_many`, the scans of those of one length in one stacked Horner loop, and every
    bracket's Illinois iteration in one call (each item with its own coefficients: elementwise the
    operations, and the per-item stopping, of one polynomial alone)."""
    out: list = [None] * len(cs)
    cs = [np.asarray(c, dtype=float) for c in cs]
    live = []
    for i, c in enumerate(cs):
        if not np.any(c):  # identically zero (e.g. no q r coupling through da): no breakpoints
            out[i] = np.zeros(0)
        else:
            live.append(i)
    comp = dict(zip(live, real_roots_many([cs[i] for i in live], 1e-3, np.inf)))
    scans = {}  # length of the trimmed polynomial -> [(i, ct, xs)]
    for i in live:
        c = cs[i]
        ct = c[: np.flatnonzero(np.abs(c) > 1e-13 * np.max(np.abs(c)))[-1] + 1]
        if len(ct) < 2:
            out[i] = np.array(list(comp[i]), dtype=float)
            continue
        R = fujiwara_bound(ct, np.zeros(1), np.zeros(1), 0.0) * (1 + 1e-12)
        scans.setdefault(len(ct), []).append((i, ct, np.linspace(-R, R, n)))
    cands = {i: list(comp[i]) for i in live}
    for L, items in scans.items():
        Ct = np.array([ct for _, ct, _ in items]).T  # (L, g): one column per polynomial
        X = np.array([xs for _, _, xs in items])  # (g, n)
        V = _hval(Ct[:, :, None], X)  # each row the Horner values of its polynomial alone
        ja, jb, fa, fb, own = [], [], [], [], []
        for g, (i, ct, xs) in enumerate(items):
            v = V[g]
            j = np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)
            if len(j) and len(cands[i]):  # a bracket holding one companion root already has its root
                cr = np.array(cands[i])
                n_in = np.sum((cr[None, :] >= xs[j, None]) & (cr[None, :] <= xs[j + 1, None]), axis=1)
                j = j[n_in != 1]
            ja.append(xs[j]), jb.append(xs[j + 1]), fa.append(v[j]), fb.append(v[j + 1])
            own.append(np.full(len(j), g))
        own = np.concatenate(own)
        if len(own):
            Co = Ct[:, own]  # each bracket's coefficients
            x = illinois(lambda x, idx: _hval(Co[:, idx], x), np.concatenate(ja), np.concatenate(jb),
                         np.concatenate(fa), np.concatenate(fb), xtol=1e-15)
            for g, (i, _, _) in enumerate(items):
                cands[i].extend(x[own == g])
        for i, _, _ in items:
            out[i] = np.unique(np.round(np.array(cands[i], dtype=float), 15))
    return out


def illinois(f, a, b, fa, fb, xtol: float = 1e-15, maxit: int = 100):
    """Roots of f in brackets [a, b] (arrays, f(a) f(b) < 0) by the Illinois method, vectorised.

    ``f(x, idx)`` evaluates item ``idx`` (an index array) at x. Only unconverged items are evaluated
    again; each keeps a bracket, so the result is within it whatever f does (a pole's sign change
    converges to the pole, which callers must screen out).
    """
    a, b, fa, fb = (np.array(v, dtype=float) for v in (a, b, fa, fb))
    act = np.flatnonzero(np.abs(b - a) > xtol * (1 + np.abs(b)))
    for _ in range(maxit):
        if not len(act):
            break
        A, B, FA, FB = a[act], b[act], fa[act], fb[act]
        with np.errstate(all="ignore"):
            c = B - FB * (B - A) / (FB - FA)
        lo_, hi_ = np.minimum(A, B), np.maximum(A, B)
        c = np.where(np.isfinite(c) & (c > lo_) & (c < hi_), c, 0.5 * (A + B))
        with np.errstate(all="ignore"):
            fc = np.asarray(f(c, act), dtype=float)
        same = np.sign(fc) == np.sign(FB)
        a[act] = np.where(same, A, B)
        fa[act] = np.where(same, 0.5 * FA, FB)
        b[act], fb[act] = c, fc
        done = ((fc == 0) | (np.abs(c - a[act]) <= xtol * (1 + np.abs(c))) | ~np.isfinite(fc)
                | (np.abs(c - B) <= xtol * (1 + np.abs(c))))
        act = act[~done]
    return b

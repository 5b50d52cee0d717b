"""Appendix B tracing by rows of constant alpha: exact polynomial roots in p, joined into lines.

At a fixed angle of attack every derivative of (B1)-(B5) is a number, and every coefficient of
(B1)-(B4) in the unknowns (q, r, beta, da), and every constant term, is affine in p (the p terms
are p q, p r, p beta, p (sin alpha0 + dalpha), N_p p, L_p p). So the pole-free curve function H
of :func:`pss.core.appendix_b.predictor.reduce_pa` is, on each row alpha = const, a POLYNOMIAL in p:
D (the 4x4 determinant) and the Cramer numerators N_i have degree <= 4, G D has degree <= 5 and
G D^2 (q r term) degree <= 9. Its coefficients are computed exactly to rounding, all rows at
once: the system is built by :func:`pss.core.appendix_b.predictor._affine_system` at p = 0 and p = 1
(checked affine at a third p); D, the N_i and G D are then signed minors of [A | b], whose
entries are affine in p, expanded as polynomials in real arithmetic (:func:`maximal_minors`:
Cramer's rule in closed form, sums of products of the entries' coefficients, the structural
zeros skipped; within ~3e-16 of the row's largest coefficient of exact rational arithmetic on
the same systems). Every real root of every row is then an eigenvalue of the companion matrix
(batched over all rows; a quadratic by its cancellation-free formula where its roots are apart;
in w = p^2 when H is even in p, which it is for dr = 0: the diagram's odd symmetry p -> -p is
then exact in the roots). The rows' systems are kept: the state
(q, r, beta, da) at a vertex is the solution of its row's system at its p
(:func:`_vertex_states`), not a second evaluation of the equations.

Joining rows (why no branch is missed between rows). All roots, complex ones included, are
matched between neighbouring rows by mutual nearest neighbours in w = z / (S + |z|) (a chart of
the Riemann sphere, so that a root passing through infinity is tracked too). A band between two
rows is ACCEPTED only when the matching is a bijection, every real root and every complex root
near the real axis (|Im w| <= 3 times its displacement) moved by less than a third of its
distance to every other root at both rows, and real roots are matched to real roots. Any other
band is cut into :data:`SPLIT` bands (new rows, batched), down to :data:`W_MIN` rad of alpha.
What this guarantees, and what it does not:
- at every accepted band the number of real roots is accounted for: each real root of a row
  continues to a real root of the next, so every real solution at every row lies on a line;
- a turning point in alpha (two real roots merging into a conjugate pair, e.g. the basic branch
  at p = 0) makes its band fail until it is W_MIN wide; there the two real roots without a
  continuation are joined to each other (adjacent in p among all real roots of the row),
  spanning ~sqrt(W_MIN) in p;
- a node (two arcs of the curve crossing in the (p, alpha) plane: where the 4x4 system is
  singular but consistent, da = 0/0, the two arcs carry different states and are different
  branches that merely project onto one point) also fails its band down to W_MIN; there each root
  is carried along its line's slope to the next row before matching, so both arcs go straight
  through the node;
- a component could be missed only if it lay wholly between two accepted rows: a conjugate pair
  that becomes real and complex again within the band although at both rows it moved less than a
  third of its distance to its conjugate (2 |Im|). That is not excluded by a proof (the root paths
  between rows are not bounded), but it needs a component narrower in alpha than the band whose
  pair stays far from the axis at both ends; the default 0.5 deg rows and a test with 7 initial
  rows (30 deg apart, tests/core/appendix_b/test_appendix_b_rows.py) find the same solutions.
Table breakpoints (kinks of the coefficients in alpha) are always rows. Density along the curve
is added per line afterwards (:func:`_densify`: vertices from intermediate rows, the root nearest
the chord), so the rows needed for the topology stay few.

No equation is restated here: the coefficients come from ``_affine_system`` (affine part, and the
q r coefficient by a mixed difference in the same evaluation of the equations).
"""

from __future__ import annotations

import functools
import itertools

import numpy as np

from .equations import _UNKNOWNS, _affine_system

#: Coefficients per row (> the degree bound 9 of G D^2).
N_NODES = 10
#: Scale (rad/s) of the row polynomials' variable u = p / P_SCALE and of the sphere chart.
P_SCALE = 4.0
#: Smallest band (rad of alpha) that is subdivided further.
W_MIN = 2e-7
#: Subdivision passes at most (each cuts every failing band into SPLIT bands).
MAX_PASSES = 40
SPLIT = 8
#: Coefficients below this fraction of the largest (over all rows) are structurally zero.
STRUCT_TOL = 1e-11
#: A coefficient below this fraction of its row's largest is rounding, hence zero (the error of
#: a coefficient, a sum of products of the entries' coefficients, measured against exact
#: rational arithmetic: ~1 ulp of the row's largest).
ROW_ROUNDING = 64 * np.finfo(float).eps
#: Narrowest sub-edge (rad of alpha) that :func:`_densify` creates. The density it adds serves the
#: starts of Newton refinements (crossings, folds, Hopf points), which converge from far coarser
#: edges; what it bounds is the work near a node or a pole of da, where the gap test in da never
#: stops asking (200 times finer than W_MIN, the rows' own limit).
W_DENSE = 1e-9
#: Rows evaluated per call of the row-root solver (bounds the temporary arrays: ~10 kB per row).
CHUNK = 20_000
#: The last line of defence (:class:`Budget`): rows added by subdivision and vertices added by
#: densification, at most, in one trace. The widths W_MIN and W_DENSE bound the work by
#: construction (a trace here needs ~1,000 rows and ~5,000 vertices); these caps are reached only
#: if that reasoning fails, and then the trace says so (a trace forced onto the vertex cap, grid
#: (361, 3000), peaked at ~100 MB of allocations and 3 s of CPU).
MAX_ROWS = 100_000
MAX_VERTICES = 200_000
#: A vertex whose square system has |D| / (product of its row norms) at most this gets its state
#: from the tracer's ``reduce`` (reduce_pa) instead of its row's system: reduce_pa's own handling
#: of a singular-but-consistent point applies below 1e-6 of the same ratio
#: (pss.core.appendix_b.predictor.SINGULAR_RCOND); the factor 100 covers the rounding between the
#: two evaluations of the system, and Cramer's rule above this loses at most ~4 digits.
STATE_RCOND = 1e-4


class Budget:
    """Work counter of one trace: ``charge(n, what)`` is False (and records why) once the cap of
    ``what`` would be exceeded; ``complete`` and ``reason`` tell the caller."""

    def __init__(self, rows=None, vertices=None):
        self.caps = dict(rows=MAX_ROWS if rows is None else rows,
                         vertices=MAX_VERTICES if vertices is None else vertices)
        self.used = dict(rows=0, vertices=0)
        self.reason = ""

    @property
    def complete(self) -> bool:
        return not self.reason

    def fail(self, reason: str) -> None:
        """Record that the trace is incomplete for another reason than a cap (the first one stays)."""
        self.reason = self.reason or reason

    def charge(self, n: int, what: str) -> bool:
        if self.used[what] + n > self.caps[what]:
            if not self.reason:
                self.reason = (f"appendix_b tracer: the budget of {self.caps[what]} {what} was reached "
                               f"({self.used[what]} used, {n} more asked); the traced curve is "
                               f"incomplete there")
            return False
        self.used[what] += n
        return True


def _systems(ap, als, de, dr, qr, four, check=True):
    """Affine-in-p system of each row: A0, A1 (n, 5, k), b0, b1 (n, 5), c_qr (n,).

    ``check``: also evaluate at a third p and refuse if the coefficients are not affine in p (the
    tracer checks its first batch of rows; the structure does not change with alpha)."""
    unknowns = _UNKNOWNS if four else ("q", "r", "beta")
    ps = np.array([0.0, 1.0, -2.5] if check else [0.0, 1.0])[:, None]
    # with the q r coefficient of (B5) (a mixed second difference in q and r, exact for a bilinear
    # term) from the same evaluation
    A, b, c = _affine_system(ap, ps, als[None, :], de, dr, unknowns, with_qr=True)
    A0, A1, b0, b1 = A[0], A[1] - A[0], b[0], b[1] - b[0]
    if check:
        # structure guard: the coefficients must be affine in p (true of (B1)-(B5); a new term that
        # is not would make the row polynomials wrong, so refuse loudly rather than trace wrongly)
        scale = np.abs(A0).max() + np.abs(A1).max() + np.abs(b0).max() + np.abs(b1).max() + 1e-300
        err = max(np.abs(A[2] - (A0 - 2.5 * A1)).max(), np.abs(b[2] - (b0 - 2.5 * b1)).max())
        if err > 1e-12 * scale:
            raise ValueError("appendix_b rows: the PSS equations are not affine in p at fixed alpha "
                             f"(defect {err:.3g}); the row-polynomial tracer does not apply")
    return A0, A1, b0, b1, qr * c[0]


def maximal_minors(E):
    """The k + 1 maximal minors of a k x (k + 1) matrix whose entries are polynomials in p:
    ``E[i][j]`` is entry (i, j), a list of coefficient arrays (low to high, one shape: the batch;
    None for a coefficient zero in the whole batch); m[j] is the determinant of E without its
    column j, a polynomial of the same kind.

    Laplace expansion row by row over all column subsets (the minors of the first r rows from those
    of the first r - 1). Each coefficient of a minor is a sum of signed products of entry
    coefficients (no division, no pivot: exact structure, and no breakdown where the matrix is
    singular); zero coefficients cost nothing, so the sparse Appendix-B systems (a few p terms)
    take about a hundred array products.

    Parameters
    ----------
    E : k sequences of k + 1 polynomials (lists of real arrays of one shape, or None), k >= 1.

    Returns
    -------
    list of k + 1 polynomials: the minors, column j deleted for the j-th.
    """
    pattern = tuple(tuple(tuple(x is not None for x in e) for e in row) for row in E)
    keys, n_slots, ops, outs = _minors_plan(pattern)
    vals = [E[i][j][g] for i, j, g in keys] + [None] * (n_slots - len(keys))
    for kind, d, x, y in ops:
        if kind == 0:
            vals[d] = vals[x] * vals[y]
        elif kind == 1:
            vals[d] = -(vals[x] * vals[y])
        elif kind == 2:
            vals[d] += vals[x] * vals[y]  # in place: vals[d] is an array made by this plan
        else:
            vals[d] -= vals[x] * vals[y]
    return [[None if i is None else vals[i] for i in out] for out in outs]


@functools.lru_cache(maxsize=256)
def _minors_plan(pattern):
    """The operations of :func:`maximal_minors` for one structure (``pattern[i][j][g]``: whether
    coefficient g of entry (i, j) is present), so that a batch runs them without the bookkeeping:
    (input slots (i, j, g), number of slots, ops (kind, destination, x, y) with kind 0: d = x y,
    1: d = -x y, 2: d += x y, 3: d -= x y, and the output slots of each minor per degree)."""
    k = len(pattern)
    keys = [(i, j, g) for i in range(k) for j in range(k + 1) for g, on in enumerate(pattern[i][j]) if on]
    slot = {key: n for n, key in enumerate(keys)}
    entry = [[[slot.get((i, j, g)) for g in range(len(pattern[i][j]))] for j in range(k + 1)] for i in range(k)]
    m = {(c,): entry[0][c] for c in range(k + 1)}
    ops, n_slots = [], len(keys)
    for r in range(1, k):
        nxt = {}
        for s in itertools.combinations(range(k + 1), r + 1):
            # expansion along row r of the rows 0..r, columns s: sign (-1)^(r + t) for column s[t]
            acc = {}
            for t, c in enumerate(s):
                neg = (r + t) % 2
                sub = m[s[:t] + s[t + 1:]]
                for i, x in enumerate(entry[r][c]):
                    if x is None:
                        continue
                    for j, y in enumerate(sub):
                        if y is None:
                            continue
                        v = acc.get(i + j)
                        if v is None:
                            acc[i + j] = n_slots
                            ops.append((1 if neg else 0, n_slots, x, y))
                            n_slots += 1
                        else:
                            ops.append((3 if neg else 2, v, x, y))
            nxt[s] = [acc.get(i) for i in range(max(acc) + 1)] if acc else []
        m = nxt
    return keys, n_slots, tuple(ops), [m[tuple(c for c in range(k + 1) if c != j)] for j in range(k + 1)]


def _pmul(a, b):
    """Product of two polynomials as in :func:`maximal_minors` (lists of arrays or None)."""
    out = [None] * (len(a) + len(b) - 1) if a and b else []
    for i, x in enumerate(a):
        if x is None:
            continue
        for j, y in enumerate(b):
            if y is not None:
                out[i + j] = x * y if out[i + j] is None else out[i + j] + x * y
    return out


def _padd(a, b, sign=1.0):
    """a + sign b for polynomials as in :func:`maximal_minors`."""
    out = list(a) + [None] * (len(b) - len(a))
    for i, y in enumerate(b):
        if y is not None:
            out[i] = (y if sign > 0 else -y) if out[i] is None else (out[i] + y if sign > 0 else out[i] - y)
    return out


def _bordered(sy):
    """The rows' systems (A0, A1, b0, b1, c_qr) of :func:`_systems` entry by entry: E0, E1
    (k + 1, k + 1, n) contiguous, [A | b] of the equations 0..k at p = 0 and its p coefficient
    (entry (i, j) of row n at [i, j, n]), and c_qr (n,)."""
    A0, A1, b0, b1, cqr = sy
    k = A0.shape[-1]
    E0 = np.ascontiguousarray(np.concatenate([A0[:, : k + 1], b0[:, : k + 1, None]], axis=-1).transpose(1, 2, 0))
    E1 = np.ascontiguousarray(np.concatenate([A1[:, : k + 1], b1[:, : k + 1, None]], axis=-1).transpose(1, 2, 0))
    return E0, E1, np.ascontiguousarray(cqr)


def row_coefficients(ap, als, de, dr, qr, four=True, check=True, even=False, systems=None):
    """Coefficients (n, m) of H(S u) in u = p / S, low to high, one row per alpha in ``als``.

    ``four``: the 4x4 route (aileron in (B1)-(B4)); else the paper's 3x3 route (H = (B9)).
    H is reduce_pa's H up to a positive factor per row (S with the q r term, whose H is
    K / p = G D^2 / p: the coefficients are those of K(S u) shifted by one). ``even`` (H known to
    be even in p) is accepted and changes nothing (no evaluation to save). ``systems``: the rows'
    systems (:func:`_systems` as :func:`_bordered` arranges them) if already computed (``als``,
    ``check`` are then not used).

    The polynomials themselves, in real arithmetic: every entry of [A | b] is affine in p, so the
    determinant D, the Cramer numerators N_i (D x = N) of the square system, and G D (the equation
    left over times D: the determinant of the bordered (k+1) x (k+1) system) are signed maximal
    minors of [A | b] (:func:`maximal_minors`), polynomials of degree <= k + 1 whose coefficients
    are sums of products of the entries' (Cramer's rule in closed form: no special case where
    the system is singular). Against exact rational arithmetic on the same systems the
    coefficients are within ~3e-16 of their row's largest (a complex LU at 10 nodes of a circle
    and an FFT: ~2e-15).

    Parameters
    ----------
    ap : Airplane
    als : array (n,) of alpha - alpha0 (rad), one per row.
    de, dr : float, controls (rad).
    qr : float, the q r term's factor (0 or 1).
    four, check, even, systems : see above.

    Returns
    -------
    array (n, N_NODES - 1 if the q r term is on else N_NODES): the coefficients in u, low to high.
    """
    if systems is None:
        systems = _bordered(_systems(ap, np.asarray(als, float), de, dr, qr, four, check))
    E0, E1, cqr = systems
    k = E0.shape[0] - 1
    n = E0.shape[-1]
    # [A | b] entry by entry: E[i][j] = [constant, p coefficient], each (n,) (None where zero)
    nz0, nz1 = np.any(E0 != 0.0, axis=-1), np.any(E1 != 0.0, axis=-1)
    E = [[[E0[i, j] if nz0[i, j] else None, E1[i, j] if nz1[i, j] else None] for j in range(k + 1)]
         for i in range(k + 1)]
    m = maximal_minors(E[:k])
    D = m[k]
    # N_i = det(square system with column i replaced by -b) = -(-1)^(k-1-i) m_i
    N = [m[i] if (k - i) % 2 == 0 else _padd([], m[i], -1.0) for i in range(k)]
    # the bordered determinant by its last row: G D = sum_j (-1)^(k+j) E[k, j] m_j
    K = []
    for j in range(k + 1):
        K = _padd(K, _pmul(E[k][j], m[j]), 1.0 if (k + j) % 2 == 0 else -1.0)
    shift = 0
    if four and qr != 0.0:  # G D^2, then H = G D^2 / p (K has the factor p: D has)
        K = _padd(_pmul(K, D), [None if x is None else cqr * x for x in _pmul(N[0], N[1])])
        shift = 1
    a = np.zeros((n, N_NODES - shift))
    for i, x in enumerate(K[shift:]):
        if x is not None:
            a[:, i] = x * P_SCALE ** (i + shift)  # in u = p / S
    return a


def row_structure(coef):
    """(degree, even) of a batch of row polynomials: the highest coefficient not structurally zero
    (above STRUCT_TOL of the largest), and whether every odd coefficient is (H even in p)."""
    big = np.abs(coef).max()
    live = np.flatnonzero(np.abs(coef).max(axis=0) > STRUCT_TOL * big)
    n = int(live.max()) if len(live) else 0
    return n, bool(n % 2 == 0 and np.all(np.abs(coef[:, 1 : n + 1 : 2]) <= STRUCT_TOL * big))


def row_roots(coef, structure=None):
    """All roots in p of each row's polynomial (n, d) complex, and whether H is even in p.

    ``structure``: (degree, even) of :func:`row_structure` (by default of this batch; the tracer
    fixes it from its first batch of rows, so that every row has the same roots count).
    Even (odd coefficients structurally zero, the case dr = 0): roots of the polynomial in
    w = u^2, then u = +-sqrt(w), so the p -> -p symmetry is exact.
    """
    n, even = row_structure(coef) if structure is None else structure
    coef = coef[:, : n + 1]
    # a coefficient at the rounding level of its row's largest is zero: at a row through a
    # double root (the trim point, p = 0 twice on the row alpha = alpha0) the rounding of the
    # constant term would otherwise make the pair +-i 1e-6 instead of the real double root
    coef = np.where(np.abs(coef) <= ROW_ROUNDING * np.abs(coef).max(axis=1, keepdims=True), 0.0, coef)
    c = coef[:, ::2] if even else coef
    m = c.shape[1] - 1
    if m < 1:
        return np.zeros((len(coef), 0), complex), even
    lead = c[:, -1].copy()
    tiny = 1e-14 * np.abs(c).max(axis=1) + 1e-300
    lead = np.where(np.abs(lead) < tiny, np.where(lead < 0, -tiny, tiny), lead)
    ev = np.empty((len(c), m), complex)
    rest = np.ones(len(c), bool)
    if m == 2:  # the quadratic formula where the two roots are well apart, else the companion
        ev[:], apart = _quadratic_roots(c[:, 0], c[:, 1], lead)
        rest = ~apart
    if np.any(rest):
        C = np.zeros((int(rest.sum()), m, m))
        C[:, 1:, :-1] = np.eye(m - 1)
        C[:, :, -1] = -c[rest, :m] / lead[rest, None]
        ev[rest] = np.linalg.eigvals(C)
    if even:
        s = np.sqrt(ev.astype(complex))
        ev = np.concatenate([s, -s], axis=1)
    return ev * P_SCALE, even


#: The quadratic formula serves a row whose discriminant exceeds this fraction of its terms
#: (c1^2 + 4 |c0 c2|); below, the roots are within ~1e-4 of a double root relative to their
#: size and come from the companion matrix's eigenvalues, as every other degree.
QUADRATIC_APART = 1e-8


def _quadratic_roots(c0, c1, c2):
    """Roots (n, 2) of c0 + c1 w + c2 w^2 by the quadratic formula in its cancellation-free form
    (q = -(c1 + sign(c1) sqrt(disc)) / 2, roots q / c2 and c0 / q; a conjugate pair where
    disc < 0), and the rows where it applies (the roots well apart: :data:`QUADRATIC_APART`).
    Each root then has a relative error of a few ulps (no subtraction of nearly equal terms). In
    the order of LAPACK's eigenvalues of the companion matrix (dlanv2: the root nearer zero
    first, of a pair the one with Im > 0 first), so that the rows' roots keep their order."""
    with np.errstate(all="ignore"):
        disc = c1 * c1 - 4.0 * c0 * c2
        apart = np.abs(disc) > QUADRATIC_APART * (c1 * c1 + 4.0 * np.abs(c0 * c2))
        sq = np.sqrt(np.abs(disc))
        q = -0.5 * (c1 + np.copysign(sq, c1))
        re = -c1 / (2.0 * c2)
        im = sq / (2.0 * np.abs(c2))
        w = np.where((disc > 0)[:, None], np.column_stack([c0 / q, q / c2]) + 0j,
                     np.column_stack([re + 1j * im, re - 1j * im]))
    apart &= np.all(np.isfinite(w), axis=1)
    return w, apart


def _is_real(z):
    return np.abs(z.imag) <= 1e-9 * (1.0 + np.abs(z.real))


def _chart(z):
    with np.errstate(all="ignore"):
        w = z / (P_SCALE + np.abs(z))
    return np.where(np.isfinite(w), w, 0.0)


class _Rows:
    """Rows alpha_k with their roots (n, d), real flags and affine systems (those of
    :func:`_systems` as :func:`_bordered` arranges them, kept for the states of the vertices on
    them: :func:`_vertex_states`)."""

    def __init__(self, ap, de, dr, qr, four):
        self.ap, self.de, self.dr, self.qr, self.four = ap, de, dr, qr, four
        self.al = np.zeros(0)
        self.z = None
        self.sys = None

    def roots(self, als):
        """(roots (n, d), real flags (n, d), systems) of the rows alpha - alpha0 = ``als``."""
        als = np.asarray(als, float)
        sy = _bordered(_systems(self.ap, als, self.de, self.dr, self.qr, self.four, check=self.z is None))
        coef = row_coefficients(self.ap, als, self.de, self.dr, self.qr, self.four, systems=sy)
        if self.z is None:
            self.structure = row_structure(coef)
            self.big = float(np.abs(coef).max())
            self.degenerate = []
        # a row whose polynomial vanishes identically lies wholly on the curve (e.g. alpha = alpha0
        # with alpha0 = 0, de = 0 and no constant term in (B1)-(B4): pure rolling at zero alpha
        # and sideslip solves them for every p); its roots mean nothing and that straight branch
        # is not traced: recorded, and the trace reports itself incomplete
        zero = np.abs(coef).max(axis=1) <= 1e-13 * self.big
        self.degenerate += [float(a) for a in als[zero]]
        z, self.even = row_roots(coef, self.structure)
        real = _is_real(z)
        return np.where(real, z.real + 0j, z), real, sy

    def add(self, als):
        """Append rows; returns their indices."""
        als = np.asarray(als, float)
        parts = [self.roots(als[c:c + CHUNK]) for c in range(0, max(len(als), 1), CHUNK)]
        z, real = np.concatenate([x[0] for x in parts]), np.concatenate([x[1] for x in parts])
        sy = tuple(np.concatenate([x[2][i] for x in parts], axis=-1) for i in range(3))
        n0 = len(self.al)
        w = _chart(z)
        sep = _nearest_other(w)
        if self.z is None:
            self.al, self.z, self.real, self.sys, self.w, self.sep = als, z, real, sy, w, sep
        else:
            if z.shape[1] != self.z.shape[1]:  # degree of another row set (should not happen)
                raise RuntimeError("appendix_b rows: inconsistent polynomial degree between rows")
            self.al = np.concatenate([self.al, als])
            self.z = np.concatenate([self.z, z])
            self.real = np.concatenate([self.real, real])
            self.sys = tuple(np.concatenate([u, v], axis=-1) for u, v in zip(self.sys, sy))
            self.w = np.concatenate([self.w, w])
            self.sep = np.concatenate([self.sep, sep])
        return np.arange(n0, len(self.al))

    def sort(self):
        """Sort the rows by alpha; returns the permutation (new row i is old row o[i])."""
        o = np.argsort(self.al, kind="stable")
        self.al, self.z, self.real, self.w, self.sep = self.al[o], self.z[o], self.real[o], self.w[o], self.sep[o]
        self.sys = tuple(x[..., o] for x in self.sys)
        return o


def _vertex_states(sy, idx, p, a, qr, four, reduce):
    """reduce_pa's dict (H, G, D, q, r, beta, da) at the vertices (p, a), each on the row idx of
    the systems ``sy`` (:func:`_bordered` systems of those rows, at alpha - alpha0 = a).

    The same computation as :func:`pss.core.appendix_b.predictor.reduce_pa` on the system it
    would evaluate (the affine system at p, here from the row's A0 + p A1, b0 + p b1, without
    evaluating the equations again): the square system by Cramer's rule in closed form
    (:func:`maximal_minors`), G from (B5)'s coefficients with the q r term, H = G D (qr = 0) or
    G D^2 / p, p = 0 read as 1e-12. Where the square system is singular or nearly
    (|D| / product of its row norms <= :data:`STATE_RCOND`), and on the 3x3 route, the state is
    ``reduce``'s own (reduce_pa's singular-but-consistent handling applies there)."""
    if not four:
        with np.errstate(all="ignore"):
            return dict(reduce(p, a))
    E0, E1, cqr = sy
    pe = np.where(p == 0.0, 1e-12, p)
    nz0, nz1 = np.any(E0 != 0.0, axis=-1), np.any(E1 != 0.0, axis=-1)
    zero = np.zeros(len(p))

    def entry(i, j):  # entry (i, j) of [A | b] at the vertices (a fresh array or the zeros)
        if nz0[i, j]:
            return E0[i, j][idx] + pe * E1[i, j][idx] if nz1[i, j] else E0[i, j][idx]
        return pe * E1[i, j][idx] if nz1[i, j] else zero

    E = [[entry(i, j) for j in range(5)] for i in range(5)]
    m = maximal_minors([[[E[i][j] if (nz0[i, j] or nz1[i, j]) else None] for j in range(5)] for i in range(4)])
    m = [np.zeros(len(p)) if (not x or x[0] is None) else x[0] for x in m]
    D = m[4]
    with np.errstate(all="ignore"):
        x = [m[i] / D if i % 2 == 0 else -m[i] / D for i in range(4)]  # Cramer: x_i = (-1)^i m_i / D
        q, r = x[0], x[1]
        G = E[4][0] * x[0] + E[4][1] * x[1] + E[4][2] * x[2] + E[4][3] * x[3] + E[4][4] + qr * cqr[idx] * q * r
        H = G * D if qr == 0 else G * D * D / pe
        norms = [np.sqrt(E[i][0] ** 2 + E[i][1] ** 2 + E[i][2] ** 2 + E[i][3] ** 2) for i in range(4)]
        rc = np.abs(D) / (norms[0] * norms[1] * norms[2] * norms[3])
    out = dict(H=H, G=G, D=D, q=q, r=r, beta=x[2], da=x[3])
    bad = np.flatnonzero(~(rc > STATE_RCOND))
    if len(bad):
        with np.errstate(all="ignore"):
            own = reduce(p[bad], a[bad])
        for key in out:
            out[key][bad] = own[key]
    return out


def _nearest_other(w):
    """Distance (n, d) from each root of a row to the nearest other root of that row, in the chart."""
    eye = np.eye(w.shape[1], dtype=bool)[None]
    return np.where(eye, np.inf, np.abs(w[:, :, None] - w[:, None, :])).min(axis=2, initial=np.inf)


def _match(wk, wl, sk, sl):
    """Mutual nearest-neighbour matching of the roots of two rows (n, d) each, in the chart.

    ``wk``, ``wl``: the roots in the chart (:func:`_chart`); ``sk``, ``sl``: their distances to
    the nearest other root of their row (:func:`_nearest_other`).
    Returns f (n, d) (index in row l of root i of row k), ok (n, d) (unambiguous), bij (n,).
    """
    Dm = np.abs(wk[:, :, None] - wl[:, None, :])
    f = np.argmin(Dm, axis=2)
    g = np.argmin(Dm, axis=1)
    bij = np.all(np.take_along_axis(g, f, axis=1) == np.arange(wk.shape[1])[None, :], axis=1)
    disp = np.take_along_axis(Dm, f[:, :, None], axis=2)[..., 0]
    sep = np.minimum(sk, np.take_along_axis(sl, f, axis=1))
    wf = np.take_along_axis(wl, f, axis=1)
    relevant = (np.abs(wk.imag) <= 3 * disp) | (np.abs(wf.imag) <= 3 * disp)
    ok = ~relevant | (disp < sep / 3.0)
    return f, ok, bij


def _band_ok(rows, k, l):
    """Acceptance of the bands (row k[i], row l[i]) (module docstring): a bijection, every
    relevant root unambiguous, real roots continue to real roots. Returns (accepted, f, bij) of
    :func:`_match`."""
    f, ok, bij = _match(rows.w[k], rows.w[l], rows.sep[k], rows.sep[l])
    rl = np.take_along_axis(rows.real[l], f, axis=1)
    return bij & np.all(ok & (rows.real[k] == rl), axis=1), f, bij


def initial_rows(alo: float, ahi: float, n_rows: int, breaks) -> np.ndarray:
    """The first rows of a trace (dalpha, rad, sorted): ``n_rows`` evenly over [alo, ahi], alpha0's
    (dalpha = 0) and every table breakpoint inside, one row per alpha (none within 1e-9 rad of another).

    A breakpoint is a row exactly: an even row (or alpha0's) within 1e-9 rad of it gives way to it,
    since the tracer's one-sided treatment of det J and Delta_4 at a kink finds the vertices on a
    breakpoint by equality. JSBSim tables have breakpoints at whole degrees, where the even grid of
    0.5 deg falls too, to within an ulp.

    Parameters
    ----------
    alo, ahi : float
        The range of dalpha (rad).
    n_rows : int
        Even rows over the range.
    breaks : array_like
        Table breakpoints as dalpha (rad); those outside (alo, ahi) are ignored.

    Returns
    -------
    numpy.ndarray
        The rows' dalpha (rad), increasing.
    """
    breaks = np.asarray(breaks, float)
    inner = np.unique(breaks[(breaks > alo) & (breaks < ahi)])
    grid = np.sort(np.concatenate([np.linspace(alo, ahi, n_rows), [0.0]]))
    grid = grid[np.concatenate([[True], np.diff(grid) > 1e-9])]
    if len(inner):
        grid = grid[np.abs(grid[:, None] - inner[None, :]).min(axis=1) > 1e-9]
    init = np.sort(np.concatenate([grid, inner]))
    return init[np.concatenate([[True], np.diff(init) > 1e-9])]


def trace_rows(ap, de, dr, qr, four, alo, ahi, breaks, n_rows, h_p, h_da, da_lim, reduce, budget=None):
    """Lines of the curve H = 0 over alpha - alpha0 in [alo, ahi] (rad): list of (p, dalpha, closed,
    reduce's dict at the vertices).

    ``budget``: a :class:`Budget` charged with the rows and vertices added (a fresh one if None);
    where it runs out the bands left are joined as they are and the lines are less dense.

    ``breaks``: dalpha values that must be rows (table breakpoints); ``reduce(p, dalpha)`` gives
    reduce_pa's dict (for the da of the vertices). Density: consecutive vertices of a line with
    |da| <= da_lim at either end are at most h_p (rad/s) and h_da (rad) apart (vertices are added
    on that line only, from the roots of intermediate rows).
    """
    budget = Budget() if budget is None else budget
    rows = _Rows(ap, de, dr, qr, four)
    breaks = np.asarray(breaks, float)
    init = initial_rows(alo, ahi, n_rows, breaks)
    rows.add(init)
    if rows.z.shape[1] == 0:
        return []
    k, l = np.arange(len(init) - 1), np.arange(1, len(init))
    tested = []  # (k, l, f, bij) of every band tested: the final ones are _join's matchings
    for _ in range(MAX_PASSES):
        accepted, f, bij = _band_ok(rows, k, l)
        tested.append((k, l, f, bij))
        bad = ~accepted & (rows.al[l] - rows.al[k] > W_MIN)
        if not np.any(bad):
            break
        k, l = k[bad], l[bad]
        if not budget.charge(len(k) * (SPLIT - 1), "rows"):
            break
        # each failing band is cut into SPLIT equal bands (fewer passes than halving)
        t = np.arange(1, SPLIT) / SPLIT
        m = rows.add((rows.al[k][:, None] + t[None, :] * (rows.al[l] - rows.al[k])[:, None]).ravel())
        m = m.reshape(len(k), SPLIT - 1)
        k, l = np.concatenate([k[:, None], m], axis=1).ravel(), np.concatenate([m, l[:, None]], axis=1).ravel()
    if rows.degenerate:
        budget.fail(f"appendix_b tracer: the row dalpha = {rows.degenerate[0]:.6g} rad lies wholly on the "
                    "solution set (its polynomial in p vanishes identically); that straight branch and "
                    "its crossings are not traced")
    o = rows.sort()
    rank = np.empty(len(o), int)
    rank[o] = np.arange(len(o))
    # the matching of each pair of neighbouring rows is that of the band they formed when tested
    # (the same computation on the same roots); a band never tested (the last pass cut short) is
    # matched in _join
    n, d = rows.z.shape
    f_all, bij_all = np.full((max(n - 1, 0), d), -1), np.zeros(max(n - 1, 0), bool)
    for k, l, f, bij in tested:
        rk, rl = rank[k], rank[l]
        final = rl == rk + 1
        f_all[rk[final]], bij_all[rk[final]] = f[final], bij[final]
    lines = _join(rows, f_all, bij_all)
    return _densify(rows, lines, h_p, h_da, da_lim, reduce, budget)


def _densify(rows, lines, h_p, h_da, da_lim, reduce, budget, passes=4, cap=256):
    """Insert vertices between neighbours of a line farther apart than h_p or h_da (module doc),
    all lines at once. Each new vertex is the root of an intermediate row nearest the chord
    (the band is accepted, so the path there is unambiguous); a root that is not clearly the
    nearest (another root within twice its distance, as at a node where two arcs cross) is not
    taken. Bounded by construction: no sub-edge narrower than :data:`W_DENSE` in alpha, at most
    ``cap`` new vertices per edge and pass, rows evaluated in chunks of :data:`CHUNK`; the total
    of new vertices is charged to ``budget`` (:class:`Budget`), which stops the refinement when
    spent (the lines are then coarser than asked, and the budget says so)."""
    if not lines:
        return []
    n = np.array([len(l[0]) for l in lines])
    p, a = np.concatenate([l[0] for l in lines]), np.concatenate([l[1] for l in lines])
    line = np.repeat(np.arange(len(lines)), n)
    red = _vertex_states(rows.sys, np.concatenate([l[3] for l in lines]), p, a, rows.qr, rows.four, reduce)
    da = red["da"]
    for _ in range(passes):
        dp, dd = np.abs(np.diff(p)), np.abs(np.diff(da))
        # an edge reaching into |da| <= da_lim, or straddling it (e.g. through a pole of da, from
        # +1.6 to -1.6 rad between two vertices near p = 0: else it brackets every da between)
        with np.errstate(invalid="ignore"):
            near = (np.minimum(da[:-1], da[1:]) <= da_lim) & (np.maximum(da[:-1], da[1:]) >= -da_lim)
        with np.errstate(invalid="ignore"):
            need = np.maximum(dp / h_p, np.where(np.isfinite(dd), dd / h_da, 0.0))
        width = np.abs(np.diff(a))
        inner = (line[:-1] == line[1:]) & (width > 0)
        room = np.floor(width / W_DENSE) - 1  # sub-edges no narrower than W_DENSE
        m = np.where(near & inner, np.minimum(np.minimum(np.ceil(need) - 1, cap), room), 0)
        m = np.maximum(m, 0).astype(int)
        if not np.any(m > 0):
            break
        total = int(m.sum())
        if not budget.charge(total, "vertices"):
            break
        e = np.repeat(np.arange(len(m)), m)
        # t = 1/(m+1), ..., m/(m+1) on each edge with m new vertices
        t = (np.arange(total) - np.repeat(np.cumsum(m) - m, m) + 1) / np.repeat(m + 1, m)
        at = a[e] + t * (a[e + 1] - a[e])
        pt = p[e] + t * (p[e + 1] - p[e])
        zz = np.empty(len(at), complex)
        keep = np.empty(len(at), bool)
        # one row per distinct alpha (two lines often ask for the same one: with dr = 0 every line
        # off p = 0 has its mirror image p -> -p, whose new vertices lie on the same rows)
        ua, inv = np.unique(at, return_inverse=True)
        parts = [rows.roots(ua[c0:c0 + CHUNK]) for c0 in range(0, len(ua), CHUNK)]
        zu, realu = np.concatenate([x[0] for x in parts]), np.concatenate([x[1] for x in parts])
        syu = tuple(np.concatenate([x[2][i] for x in parts], axis=-1) for i in range(3))
        wu = _chart(zu)
        for c0 in range(0, len(at), CHUNK):
            sl = slice(c0, c0 + CHUNK)
            iu = inv[sl]
            dist = np.abs(wu[iu] - _chart(pt[sl] + 0j)[:, None])
            j = np.arange(len(dist))
            r = np.argmin(dist, axis=1)  # the nearest root (the first of equals)
            zz[sl] = zu[iu, r]
            if dist.shape[1] > 1:  # clearly the nearest: the next nearest at least twice as far
                d1 = dist[j, r]
                dist[j, r] = np.inf
                clear = d1 < 0.5 * dist.min(axis=1)
            else:
                clear = np.ones(len(dist), bool)
            keep[sl] = realu[iu, r] & clear
        red_new = _vertex_states(syu, inv[keep], zz.real[keep], at[keep], rows.qr, rows.four, reduce)
        pos = np.concatenate([np.arange(len(p)).astype(float), e[keep] + t[keep]])
        o = np.argsort(pos, kind="stable")
        p = np.concatenate([p, zz.real[keep]])[o]
        a = np.concatenate([a, at[keep]])[o]
        red = {k: np.concatenate([v, red_new[k]])[o] for k, v in red.items()}
        da = red["da"]
        line = np.concatenate([line, line[e[keep]]])[o]
    cuts = np.flatnonzero(np.diff(line)) + 1
    P, A = np.split(p, cuts), np.split(a, cuts)
    R = {k: np.split(v, cuts) for k, v in red.items()}
    return [(p_, a_, l[2], {k: R[k][i] for k in R}) for i, (p_, a_, l) in enumerate(zip(P, A, lines))]


def _join(rows, f=None, bij=None):
    """Chains of real roots across rows: continuations between rows, and joins across a
    turning point in alpha (two real roots of one row that have no continuation on one side).
    ``f``, ``bij``: the matching of each row with the next (:func:`_match`) where known (rows of
    f that are -1 are matched here). Returns lines (p, dalpha, closed, row index of each vertex)."""
    al, z, real = rows.al, rows.z, rows.real
    n, d = z.shape
    if n < 2:
        return []
    if f is None:
        f, bij = np.full((n - 1, d), -1), np.zeros(n - 1, bool)
    todo = np.flatnonzero(f[:, 0] < 0) if d else np.zeros(0, int)
    if len(todo):
        f[todo], _, bij[todo] = _match(rows.w[todo], rows.w[todo + 1], rows.sep[todo], rows.sep[todo + 1])
    up = np.full(n * d, -1)
    down = np.full(n * d, -1)
    turn = np.full(n * d, -1)
    K = np.arange(n - 1)[:, None]
    I = np.arange(d)[None, :]
    cont = real[:-1] & np.take_along_axis(real[1:], f, axis=1)
    clean = bij[:, None] & cont
    src = (K * d + I)[clean]
    dst = ((K + 1) * d + f)[clean]
    up[src] = dst
    down[dst] = src
    # bands that are not a clean bijection (W_MIN wide: turning points, and nodes, where two arcs
    # cross): each root is carried to the next row along its line's slope before the nearest root
    # is taken, so two arcs crossing at a node continue straight through it (the nearest root
    # alone would send both to the same side); greedy by distance, in Python
    wz = rows.w

    def distances(ks):
        """Distances (len(ks), d, d) in the chart from the roots of row k carried along their
        lines' slopes (where row k - 1 gives a slope) to the roots of row k + 1."""
        pred = z[ks].copy()
        prev = down[ks[:, None] * d + np.arange(d)]
        has = real[ks] & (prev >= 0) & (ks > 0)[:, None]
        with np.errstate(all="ignore"):
            w = np.broadcast_to(((al[ks + 1] - al[ks]) / (al[ks] - al[ks - 1]))[:, None], pred.shape)
        pred[has] = z[ks][has] + w[has] * (z[ks][has] - z.ravel()[prev[has]])
        return np.abs(_chart(pred)[:, :, None] - wz[ks + 1][:, None, :])

    def pair(k, Dm):
        # the candidates of root i: the roots of the next row at its nearest distance (to
        # rounding: a double root, e.g. p = 0 twice on the row through the trim point, offers
        # both copies); real to real only (a real root nearest a complex one turns, below)
        cand = (Dm <= Dm.min(axis=1, keepdims=True) * (1 + 1e-9) + 1e-15) & real[k][:, None] & real[k + 1][None, :]
        used_i, used_j = set(), set()
        ii, jj = np.nonzero(cand)
        o = np.argsort(Dm[ii, jj], kind="stable")
        for i, j in zip(ii[o].tolist(), jj[o].tolist()):
            if i not in used_i and j not in used_j:
                used_i.add(i)
                used_j.add(j)
                up[k * d + i] = (k + 1) * d + j
                down[(k + 1) * d + j] = k * d + i
        # a multiple root of row k (copies of one root: p = 0 twice on the row through the trim
        # point, where the basic branch touches the row) splits into as many roots on the next
        # row, all its copies nearest to the same one: a copy left without a continuation takes
        # the nearest real root of the next row left free, if that is about as near as the copy
        # that took the nearest (else the copy turns, below)
        for i in np.flatnonzero(real[k]).tolist():
            if i in used_i:
                continue
            twins = [t for t in used_i if abs(z[k, t] - z[k, i]) <= 1e-12 * (1.0 + abs(z[k, i]))]
            free = [j for j in np.flatnonzero(real[k + 1]).tolist() if j not in used_j]
            if not twins or not free:
                continue
            j = min(free, key=lambda j: Dm[i, j])
            near = min(Dm[t, (up[k * d + t] - (k + 1) * d)] for t in twins)
            if Dm[i, j] <= 4.0 * near + 1e-15:
                used_i.add(i)
                used_j.add(j)
                up[k * d + i] = (k + 1) * d + j
                down[(k + 1) * d + j] = k * d + i

    # bands after a clean one read only the clean links: batched; a band after another unclean
    # one reads that one's links: in order
    nb = np.flatnonzero(~bij)
    after = np.isin(nb - 1, nb)
    first = nb[~after]
    if len(first):
        for k, Dm in zip(first.tolist(), distances(first)):
            pair(k, Dm)
    for k in nb[after].tolist():
        pair(k, distances(np.array([k]))[0])
    # real roots without a continuation on one side pair up with their neighbour in p
    # (two arcs of the curve cannot cross, so the pairs are adjacent)
    for side in (up, down):
        loose = np.flatnonzero(real.ravel() & (side < 0))
        if side is up:
            loose = loose[loose // d < n - 1]
        else:
            loose = loose[loose // d > 0]
        kl = loose // d
        for ids in np.split(loose, np.flatnonzero(np.diff(kl)) + 1) if len(loose) else ():
            k = ids[0] // d
            ids = [i for i in ids[np.argsort(z.ravel()[ids].real)] if turn[i] < 0]
            # adjacent among ALL real roots of the row, not only among the loose ones: a root of
            # another line between the two would have to cross one of them
            rank = {int(i): r_ for r_, i in enumerate(k * d + np.flatnonzero(real[k])[np.argsort(z[k, real[k]].real)])}
            for a_, b_ in zip(ids[0::2], ids[1::2]):
                if abs(rank[int(a_)] - rank[int(b_)]) == 1:
                    turn[a_], turn[b_] = b_, a_
    zr, alr = z.ravel().real, np.repeat(al, d)
    # every real root has at most two links (up, down, or a turn where one of those is missing):
    # the lines are the paths and cycles of that graph. Its vertical chains (maximal runs of up
    # links) by pointer jumping along down: head and position of every root
    head = np.where(down >= 0, down, np.arange(n * d))
    pos = (down >= 0).astype(np.int64)
    while True:
        nxt = head[head]
        if np.array_equal(nxt, head):
            break
        pos = pos + pos[head]
        head = nxt
    nodes = np.flatnonzero(real.ravel())
    order = nodes[np.lexsort((pos[nodes], head[nodes]))]
    cuts = np.flatnonzero(np.diff(head[order])) + 1
    chains = np.split(order, cuts)
    chain_of = np.full(n * d, -1)
    chain_of[order] = np.repeat(np.arange(len(chains)), np.diff(np.concatenate([[0], cuts, [len(order)]])))
    seen = np.zeros(len(chains), bool)

    def walk(start, step):
        """The nodes from ``start`` along its chain in direction ``step`` (+1 up, -1 down), then
        across turns through the chains they reach; stops at an end without a turn, or before
        ``start`` (a cycle: closed)."""
        segs, node, prev, first = [], start, -1, True
        while True:
            c = int(chain_of[node])
            arr, i = chains[c], int(pos[node])
            seg = arr[i:] if step > 0 else arr[i::-1]
            if not first and c == chain_of[start]:  # back in the start's chain: a cycle
                j = int(pos[start])
                segs.append(arr[i:j] if step > 0 else arr[i:j:-1])
                return segs, True
            seen[c] = True
            segs.append(seg)
            first = False
            end = int(seg[-1])
            prev = int(seg[-2]) if len(seg) > 1 else prev
            t = int(turn[end])
            if t < 0 or t == prev:
                return segs, False
            if t == start:
                return segs, True
            prev, node = end, t
            step = 1 if pos[t] == 0 else -1

    lines = []
    # the walk of every line from its first end (in root order), then the loops (from their first
    # root, the bottom of a chain: upward): the order and orientation of a walk node by node
    deg = (up[nodes] >= 0).astype(int) + (down[nodes] >= 0) + (turn[nodes] >= 0)
    bottoms = np.array([int(x[0]) for x in chains], int)
    for start in np.concatenate([nodes[deg <= 1], np.sort(bottoms)]).tolist():
        if seen[chain_of[start]]:
            continue
        segs, closed = walk(start, 1 if up[start] >= 0 else -1)
        c = np.concatenate(segs)
        if closed:
            c = np.append(c, c[0])
        if len(c) >= 2:
            lines.append((zr[c], alr[c], closed, c // d))
    return lines

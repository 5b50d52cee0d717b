"""Periodic orbits by orthogonal collocation (as in AUTO), and their Floquet multipliers.

A periodic orbit x(t) = x(t + T) of x' = f(x, lam) is written on the unit interval, tau = t / T, as
u'(tau) = T f(u(tau), lam), u(0) = u(1). The interval is cut into ``ntst`` mesh intervals; on each
the solution is the polynomial of degree ``ncol`` through its values at ``ncol + 1`` equally spaced
nodes, and the equation holds exactly at the ``ncol`` Gauss-Legendre points of the interval
(orthogonal collocation: the mesh values are accurate to O(h^(2 ncol)), de Boor & Swartz 1973;
Doedel, Keller & Kernevez 1991). Neighbouring intervals share their end node and the last node is
the first (periodicity), so the unknowns are the ``ntst * ncol`` node values, T and lam.

The intervals need not be equal: :meth:`Mesh.adapted` places them so that they equidistribute the
collocation error of a solution, as AUTO does (Doedel et al. 1991; AUTO-07p's ``adapt``/``newmsh``):
the ncol-th derivative of each interval's polynomial is a constant, the differences of neighbouring
intervals' constants over their mean width estimate the (ncol+1)-th derivative at the mesh points,
and the new mesh points divide the integral of |u^(ncol+1)|^(1/(ncol+1)) into equal parts; a
solution moves to a new mesh by evaluating its piecewise polynomial there (:meth:`Mesh.transfer`).

Two scalar equations close the system (Doedel et al. 1991):

- the integral phase condition  int_0^1 u(tau) . v'(tau) dtau = 0, v a reference orbit (the
  predicted one), which fixes the time shift by minimising the L2 distance to v;
- the pseudo-arclength condition <u - u0, du0> + wT (T - T0) dT0 + (lam - lam0) dlam0 = ds, with
  the same L2 inner product (Gauss quadrature on the mesh) and (du0, dT0, dlam0) the unit tangent.

The Jacobian is sparse (a block-bidiagonal band plus two dense rows and two dense columns); it is
written straight into its compressed-column pattern (computed once per mesh) and factorised by
SuperLU, about once per orbit: the corrector is a chord iteration on the previous orbit's
factorisation, refreshed only where it contracts slowly (:meth:`System.newton`). A condensation of
the interior collocation unknowns (AUTO's "condensation of parameters") written in numpy does not
beat SuperLU at this size (60 intervals x 4 points x 5 states: SuperLU ~1.3 ms per factorisation;
the batched QR of the 60 interval blocks alone ~0.5 ms and the dense LU of the 302 x 302 reduced
system ~0.85 ms, with every chord solve then several numpy calls instead of one). Derivatives of
f are complex-step derivatives (exact to rounding), so ``f`` must accept complex states and
parameter.

Floquet multipliers. The linearised collocation equations of one mesh interval relate its
``ncol + 1`` node values; eliminating the interior ones (a small, well-conditioned solve per
interval) leaves x_end = M_j x_start, the interval's transition matrix (the condensation of the
block-bidiagonal system, as AUTO does). Each M_j spans 1/ntst of the period, so it is close to the
identity and well conditioned, but their product, the monodromy matrix, is not: toward a homoclinic
orbit its largest eigenvalue reaches 1e8-1e16, and the eigenvalues of the formed product near the
unit circle (the ones that decide stability) carry an absolute error of about eps times it. So the
product is not formed: the factors are reduced to one pencil by orthogonal eliminations and the
multipliers are its generalized eigenvalues (:func:`periodic_eig`; Fairgrieve & Jepson 1991, as
AUTO-07p's FLOWKM). The trivial multiplier (eigenvector along the flow f(x(0))) is identified by
that eigenvector and its distance from 1 is the self-test of each orbit.

Everything here is dimension-free: time in the units of f, the parameter ``lam`` whatever f takes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.polynomial import legendre, polynomial as npoly

#: Step of the complex-step derivatives (exact to rounding for any step below ~1e-8 of the scale).
CSTEP = 1e-30


class Field:
    """A vector field x' = f(x, lam), vectorised over columns, with complex-step derivatives.

    Parameters
    ----------
    f : callable
        ``f(X, lam)`` with ``X`` of shape (n, M) (real or complex) and ``lam`` a scalar (real or
        complex) returning an array of shape (n, M): the rates at each column.
    n : int
        The state dimension.
    """

    def __init__(self, f, n: int):
        self.f = f
        self.n = n

    def __call__(self, X, lam):
        return np.asarray(self.f(X, lam))

    def jac(self, X: np.ndarray, lam: float):
        """f, its Jacobian and its lam-derivative at the columns of real X (n, M).

        Returns (F (n, M), J (M, n, n), Flam (n, M)), each by one complex-step evaluation.
        """
        n, m = X.shape
        Z = X[:, None, :] + 1j * CSTEP * np.eye(n)[:, :, None]  # (n, direction, M)
        FZ = self(Z.reshape(n, n * m), lam).reshape(n, n, m)
        J = np.moveaxis(FZ.imag / CSTEP, 2, 0)  # J[m, i, k] = d f_i / d x_k
        F = FZ[:, 0, :].real  # the real part equals f(X) to O(CSTEP^2)
        Flam = self(X.astype(complex), lam + 1j * CSTEP).imag / CSTEP
        return F, J, Flam

    def jac_at(self, x: np.ndarray, lam: float) -> np.ndarray:
        """The n x n Jacobian at one state x (n,)."""
        return self.jac(np.asarray(x, float)[:, None], lam)[1][0]


def _lagrange(nodes: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values L[c, k] = L_k(z_c) and derivatives D[c, k] = L_k'(z_c) of the Lagrange basis on ``nodes``."""
    m = len(nodes)
    L = np.empty((len(z), m))
    D = np.empty((len(z), m))
    for k in range(m):
        others = np.delete(nodes, k)
        c = npoly.polyfromroots(others) / np.prod(nodes[k] - others)
        L[:, k] = npoly.polyval(z, c)
        D[:, k] = npoly.polyval(z, npoly.polyder(c))
    return L, D


#: Per (ntst, ncol, n): the collocation block's sparsity (rows, columns) and the compressed-column
#: patterns of the Jacobian (they do not depend on the interval widths, so every mesh of one size
#: shares them).
_PATTERNS: dict = {}
#: Per ncol: the ncol-th derivatives of the Lagrange basis on the equally spaced local nodes.
_DM: dict = {}


class Mesh:
    """A collocation mesh of ``ntst`` intervals with ``ncol`` Gauss points each, for n states.

    The intervals' widths ``h`` (on the unit interval of tau = t / T) are uniform by default, or
    given (``widths``, positive, normalised to sum to one): :meth:`adapted` gives the mesh that
    equidistributes the collocation error of a solution, as AUTO's adaptation does.

    Attributes
    ----------
    nn : int
        Number of distinct nodes (``ntst * ncol``; node ``nn`` is node 0).
    h : ndarray (ntst,)
        The intervals' widths; ``t`` (ntst + 1,) the mesh points, from 0 to 1.
    tau : ndarray (nn,)
        The nodes' times on [0, 1).
    G : ndarray (ntst, ncol + 1)
        Node index of each interval's local node (the last one of the last interval is 0).
    """

    def __init__(self, ntst: int, ncol: int, n: int, widths=None):
        if ntst < 2 or not 1 <= ncol <= 7:
            raise ValueError(f"collocation mesh needs ntst >= 2 and 1 <= ncol <= 7, got {ntst}, {ncol}")
        self.ntst, self.ncol, self.n = ntst, ncol, n
        self.nn = ntst * ncol
        if widths is None:
            self.h = np.full(ntst, 1.0 / ntst)
            self.uniform = True
        else:
            h = np.asarray(widths, float)
            if h.shape != (ntst,) or not np.all(h > 0):
                raise ValueError(f"mesh widths must be {ntst} positive numbers")
            self.h = h / h.sum()
            self.uniform = False
        if self.uniform:
            self.t = np.arange(ntst + 1) / ntst
        else:
            self.t = np.concatenate([[0.0], np.cumsum(self.h)])
            self.t[-1] = 1.0
        zg, wg = legendre.leggauss(ncol)
        self.z = (zg + 1) / 2  # Gauss points on [0, 1]
        self.w = wg / 2  # their weights
        self.hw = self.h[:, None] * self.w[None, :]  # quadrature weights (ntst, ncol)
        s = np.linspace(0.0, 1.0, ncol + 1)
        self.s = s
        self.L, self.D = _lagrange(s, self.z)
        if self.uniform:
            self.tau = (np.arange(self.nn) // ncol + (np.arange(self.nn) % ncol) / ncol) * (1.0 / ntst)
        else:
            self.tau = (self.t[:-1, None] + s[None, :-1] * self.h[:, None]).ravel()
        self.G = (np.arange(ntst)[:, None] * ncol + np.arange(ncol + 1)[None, :]) % self.nn
        self.size = self.nn * n + 2
        key = (ntst, ncol, n)
        if key not in _PATTERNS:
            # sparsity pattern of the collocation block: row (j, c, i), column (node G[j, k], l)
            j, c, i, k, l = np.meshgrid(np.arange(ntst), np.arange(ncol), np.arange(n), np.arange(ncol + 1),
                                        np.arange(n), indexing="ij")
            _PATTERNS[key] = (((j * ncol + c) * n + i).ravel(), (self.G[j, k] * n + l).ravel(), {})
        self._rows, self._cols, self._csc = _PATTERNS[key]
        self._fine = {}

    def __getstate__(self) -> dict:
        # the sparsity pattern and the sampling matrices are shared per mesh size: not pickled (an orbit
        # handed to another process carries its widths and nodes only), rebuilt there on unpickling
        return {k: v for k, v in self.__dict__.items() if k not in ("_rows", "_cols", "_csc", "_fine")}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._fine = {}
        key = (self.ntst, self.ncol, self.n)
        if key not in _PATTERNS:
            Mesh(self.ntst, self.ncol, self.n)  # builds the pattern of this size
        self._rows, self._cols, self._csc = _PATTERNS[key]

    def csc_pattern(self, closing: str) -> tuple:
        """The compressed-column pattern of the collocation Jacobian (see :meth:`System.assemble`)
        for a closing row ``closing`` ("arc": dense, "lam": one entry): (order, indices, indptr),
        ``order`` taking the entries in assembly order to column order. Computed once per kind and
        mesh size."""
        hit = self._csc.get(closing)
        if hit is not None:
            return hit
        k = self.nn * self.n
        rows = [self._rows, np.arange(k), np.arange(k), np.full(k, self.size - 2)]
        cols = [self._cols, np.full(k, self.size - 2), np.full(k, self.size - 1), np.arange(k)]
        if closing == "arc":
            rows.append(np.full(self.size, self.size - 1))
            cols.append(np.arange(self.size))
        else:
            rows.append(np.array([self.size - 1]))
            cols.append(np.array([self.size - 1]))
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        order = np.lexsort((rows, cols))  # by column, rows ascending within a column
        indptr = np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=self.size))])
        hit = (order, rows[order].astype(np.int32), indptr.astype(np.int32))
        self._csc[closing] = hit
        return hit

    # --- quadrature on the mesh ------------------------------------------------------------
    def at_gauss(self, X: np.ndarray) -> np.ndarray:
        """Values at the Gauss points (ntst, ncol, n) of the piecewise polynomial with node values X (nn, n)."""
        return np.matmul(self.L, X[self.G])  # L[c, k] X[G[j, k], n] summed over k

    def deriv_gauss(self, X: np.ndarray) -> np.ndarray:
        """d/dtau at the Gauss points (ntst, ncol, n)."""
        return np.matmul(self.D, X[self.G]) / self.h[:, None, None]

    def weight_gauss(self, Y: np.ndarray) -> np.ndarray:
        """The gradient with respect to the node values of int u . y dtau, y given at the Gauss
        points (ntst, ncol, n): an array (nn, n) (the adjoint of :meth:`at_gauss` with weights)."""
        g = np.matmul(self.L.T, Y * self.hw[:, :, None])
        out = np.empty((self.nn, self.n))
        # each interval's first ncol nodes are distinct and cover every node once; its end node is
        # the next interval's first
        out[self.G[:, :-1]] = g[:, :-1]
        out[self.G[:, -1]] += g[:, -1]
        return out

    def ip(self, U: np.ndarray, V: np.ndarray) -> float:
        """The L2 inner product int_0^1 u . v dtau of two node-value arrays (nn, n) (exact for the
        piecewise polynomials: Gauss quadrature of degree 2 ncol - 1)."""
        return float(np.sum(self.at_gauss(U) * self.at_gauss(V) * self.hw[:, :, None]))

    def fine(self, X: np.ndarray, per: int = 4) -> np.ndarray:
        """The piecewise polynomial sampled at ``per * ncol`` equally spaced points per interval."""
        L = self._fine.get(per)
        if L is None:
            s = np.linspace(0.0, 1.0, per * self.ncol, endpoint=False)
            L = self._fine[per] = _lagrange(self.s, s)[0]
        return np.matmul(L, X[self.G]).reshape(-1, self.n)

    # --- the mesh's adaptation --------------------------------------------------------------
    def evaluate(self, X: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The piecewise polynomial with node values X (nn, n) at times ``tau`` (any, taken mod 1):
        an array (len(tau), n)."""
        tau = np.mod(np.asarray(tau, float), 1.0)
        j = np.clip(np.searchsorted(self.t, tau, side="right") - 1, 0, self.ntst - 1)
        s = (tau - self.t[j]) / self.h[j]
        # Lagrange basis on the equally spaced local nodes, at each s (barycentric-free: small ncol)
        L = np.ones((len(tau), self.ncol + 1))
        for k in range(self.ncol + 1):
            for q in range(self.ncol + 1):
                if q != k:
                    L[:, k] *= (s - self.s[q]) / (self.s[k] - self.s[q])
        return np.einsum("mk,mkn->mn", L, X[self.G[j]])

    def transfer(self, X: np.ndarray, other: "Mesh") -> np.ndarray:
        """The node values on mesh ``other`` of the piecewise polynomial X (nn, n) on this mesh."""
        return self.evaluate(X, other.tau)

    def derivative_jumps(self, X: np.ndarray) -> np.ndarray:
        """The (ncol+1)-th derivative of the solution estimated at each mesh point, as AUTO does: the
        ncol-th derivative of each interval's polynomial is a constant, and the difference of the
        neighbouring intervals' constants over their mean width estimates the next derivative at
        the mesh point between them. Returns (ntst, n): row j at the point between interval j and
        j + 1 (the last one between the last interval and the first: the orbit is periodic)."""
        m = self.ncol
        c = _DM.get(m)
        if c is None:  # d^m L_k / ds^m (a constant), once per degree
            c = _DM[m] = np.array([npoly.polyder(npoly.polyfromroots(np.delete(self.s, k))
                                                 / np.prod(self.s[k] - np.delete(self.s, k)), m)[0]
                                   for k in range(m + 1)])
        dm = np.einsum("k,jkn->jn", c, X[self.G]) / self.h[:, None] ** m  # d^m u / dtau^m per interval
        return (np.roll(dm, -1, axis=0) - dm) / (0.5 * (self.h + np.roll(self.h, -1)))[:, None]

    def error_density(self, X: np.ndarray) -> np.ndarray:
        """AUTO's equidistribution function per interval (ntst,): for interval j, sum over the states of
        |u^(ncol+1)|^(1/(ncol+1)) at its two end points; the local error of interval j is of the
        order of (h_j * density_j)^(ncol+1), so an equidistributing mesh has h_j * density_j equal."""
        d = np.abs(self.derivative_jumps(X)) ** (1.0 / (self.ncol + 1))
        return np.sum(d + np.roll(d, 1, axis=0), axis=1)

    def indicator(self, X: np.ndarray) -> np.ndarray:
        """h_j * density_j per interval (:meth:`error_density`): equal on an equidistributing mesh."""
        return self.h * self.error_density(X)

    def adapted(self, X: np.ndarray, ntst: int | None = None, floor: float = 0.02) -> "Mesh":
        """The mesh of ``ntst`` intervals (default this one's) that equidistributes the error density
        of the solution X on this mesh (AUTO's ``newmsh``: the mesh points at equal steps of the
        cumulative integral of the piecewise constant density). ``floor`` (a fraction of the mean
        density, added to it) bounds the widest interval where the solution is nearly linear."""
        ntst = self.ntst if ntst is None else int(ntst)
        dens = self.error_density(X)
        dens = dens + floor * np.sum(dens * self.h) + 1e-300
        cum = np.concatenate([[0.0], np.cumsum(dens * self.h)])
        t_new = np.interp(np.linspace(0.0, cum[-1], ntst + 1), cum, self.t)
        return Mesh(ntst, self.ncol, self.n, np.diff(t_new))


@dataclass
class Point:
    """One solution of the collocation system: node values X (nn, n), period T, parameter lam."""

    X: np.ndarray
    T: float
    lam: float

    def vector(self) -> np.ndarray:
        return np.concatenate([self.X.ravel(), [self.T, self.lam]])


def unpack(mesh: Mesh, u: np.ndarray) -> Point:
    return Point(u[:-2].reshape(mesh.nn, mesh.n), float(u[-2]), float(u[-1]))


@dataclass
class Tangent:
    """A unit tangent (dX, dT, dlam) of the family in the weighted norm (wT on the period)."""

    X: np.ndarray
    T: float
    lam: float

    def vector(self) -> np.ndarray:
        return np.concatenate([self.X.ravel(), [self.T, self.lam]])


class System:
    """The collocation equations of periodic orbits of ``field`` on ``mesh``, with the phase and
    one closing condition (pseudo-arclength, or a fixed parameter)."""

    def __init__(self, field: Field, mesh: Mesh, wT: float = 1.0):
        self.field, self.mesh, self.wT = field, mesh, wT

    def norm2(self, t: Tangent) -> float:
        return self.mesh.ip(t.X, t.X) + self.wT * t.T ** 2 + t.lam ** 2

    def assemble(self, u: np.ndarray, ref_dX: np.ndarray, closing) -> tuple:
        """Residual and sparse Jacobian at u.

        ``ref_dX``: d/dtau of the phase reference at the Gauss points (ntst, ncol, n).
        ``closing``: ("arc", u0, tangent, ds) or ("lam", value).
        Returns (R, Jac (csc), J_gauss (ntst*ncol, n, n), T): the last two for :func:`monodromy`.
        """
        m, n = self.mesh, self.field.n
        pt = unpack(m, u)
        Xc = m.at_gauss(pt.X)
        dXc = m.deriv_gauss(pt.X)
        F, J, Flam = self.field.jac(Xc.reshape(-1, n).T, pt.lam)
        Fg = F.T.reshape(m.ntst, m.ncol, n)
        R = np.empty(m.size)
        R[:-2] = (dXc - pt.T * Fg).ravel()
        # collocation block: D[c,k]/h delta_il - T L[c,k] J[j,c,i,l]
        Jg = J.reshape(m.ntst, m.ncol, n, n)
        blk = _block(m, Jg, pt.T)
        vals = [blk.ravel(), -Fg.ravel(), -pt.T * Flam.T.ravel()]
        # phase condition: int u . v' = 0
        R[-2] = float(np.sum(Xc * ref_dX * m.hw[:, :, None]))
        vals.append(m.weight_gauss(ref_dX).ravel())
        # closing condition
        if closing[0] == "arc":
            _, u0, t, ds = closing
            gX = self._arc_row(t)
            R[-1] = float(gX @ (u - u0)) - ds
            vals.append(gX)
        else:
            R[-1] = pt.lam - closing[1]
            vals.append(np.array([1.0]))
        order, indices, indptr = m.csc_pattern(closing[0])
        Jac = sp.csc_matrix((np.concatenate(vals)[order], indices, indptr), shape=(m.size, m.size))
        Jac.has_sorted_indices = True
        return R, Jac, J, pt.T

    def _arc_row(self, t: Tangent) -> np.ndarray:
        """The gradient of the pseudo-arclength condition <u - u0, t> (weighted L2 norm) in u,
        remembered for the last tangent (the chord iterations of one step share it)."""
        hit = getattr(self, "_arc_cache", None)
        if hit is not None and hit[0] is t:
            return hit[1]
        m = self.mesh
        g = np.concatenate([m.weight_gauss(m.at_gauss(t.X)).ravel(), [self.wT * t.T, t.lam]])
        self._arc_cache = (t, g)
        return g

    def residual(self, u: np.ndarray, ref_dX: np.ndarray, closing) -> np.ndarray:
        """The residual of :meth:`assemble` alone (no derivatives)."""
        m, n = self.mesh, self.field.n
        pt = unpack(m, u)
        Xc = m.at_gauss(pt.X)
        F = self.field(Xc.reshape(-1, n).T, pt.lam)
        R = np.empty(m.size)
        R[:-2] = (m.deriv_gauss(pt.X) - pt.T * F.T.reshape(m.ntst, m.ncol, n)).ravel()
        R[-2] = float(np.sum(Xc * ref_dX * m.hw[:, :, None]))
        if closing[0] == "arc":
            _, u0, t, ds = closing
            R[-1] = float(self._arc_row(t) @ (u - u0)) - ds
        else:
            R[-1] = pt.lam - closing[1]
        return R

    def newton(self, u: np.ndarray, ref_dX: np.ndarray, closing, tol: float = 1e-10, max_iter: int = 8,
               lu0=None):
        """Newton's method from u. Returns (u, lu, J_gauss, T, iterations) or None if it fails.

        With ``lu0`` (the factorisation at a nearby solution) a chord iteration is tried first:
        the residual is re-evaluated but the matrix is not re-factorised, as long as the steps
        shrink by half or more. Where they do not (or without ``lu0``) the matrix is re-factorised
        at the last accepted iterate and the chord iteration continues with it (Newton's method
        with the Jacobian refreshed when the contraction is poor: Shamanskii's variant), at most
        ``max_iter`` factorisations. Converged when the step is below ``tol`` (relative to
        1 + max|u|). ``lu`` is a fresh factorisation at the solution (for the tangent and the next
        chord iteration), J_gauss the Jacobian of f there; ``iterations`` counts the chord's
        iterations with ``lu0`` when they converge, else the factorisations (as Newton's would).
        """
        u0 = u
        if lu0 is not None:
            out = self._chord(u0.copy(), ref_dX, closing, tol, lu0)
            if out:
                return out
        # from the predictor again: the chord's iterates may have drifted toward another solution
        u = u0.copy()
        for refresh in range(1, max_iter + 1):
            R, Jac, _, _ = self.assemble(u, ref_dX, closing)
            if not np.all(np.isfinite(R)):
                return None
            try:
                lu = spla.splu(Jac)
            except RuntimeError:  # exactly singular
                return None
            out = self._chord(u, ref_dX, closing, tol, lu, R0=R, count=refresh)
            if out is None:  # slow contraction: refresh the matrix at the last accepted iterate
                continue
            return out or None
        return None

    def _chord(self, u, ref_dX, closing, tol, lu, max_iter: int = 12, R0=None, count=None):
        """Chord iterations on u in place (``R0``: the residual at u if known); on failure u is the
        last accepted iterate and the result None (a slow contraction), or u is the start and the
        result False (a non-finite residual or step, or a non-positive period: no orbit there).
        The iterations reported are the chord's, or ``count`` if given."""
        prev = np.inf
        u0 = u.copy()
        for it in range(1, max_iter + 1):
            R = R0 if (it == 1 and R0 is not None) else self.residual(u, ref_dX, closing)
            du = lu.solve(-R) if np.all(np.isfinite(R)) else R
            nd = float(np.max(np.abs(du)))
            if not np.isfinite(nd):
                u[:] = u0
                return False
            if nd > 0.5 * prev:
                return None
            u += du
            if nd <= tol * (1 + np.max(np.abs(u))):
                return self._finish(u, ref_dX, closing, it if count is None else count)
            if u[-2] <= 0:  # a non-positive period: no orbit
                u[:] = u0
                return False
            prev = nd
        return None

    def _finish(self, u, ref_dX, closing, it):
        """A fresh factorisation at the converged u and one full Newton step with it (which makes
        a chord iteration's linear convergence quadratic at the end); the Jacobian of f at the
        Gauss points of the result."""
        R, Jac, _, _ = self.assemble(u, ref_dX, closing)
        try:
            lu = spla.splu(Jac)
        except RuntimeError:
            return None
        u = u + lu.solve(-R)
        pt = unpack(self.mesh, u)
        Xc = self.mesh.at_gauss(pt.X).reshape(-1, self.field.n).T
        return u, lu, self.field.jac(Xc, pt.lam)[1], pt.T, it

    def tangent(self, lu, prev: Tangent | None) -> Tangent:
        """The unit tangent at a solution whose Jacobian (closing row = previous tangent) is ``lu``,
        oriented along ``prev``."""
        m = self.mesh
        e = np.zeros(m.size)
        e[-1] = 1.0
        v = lu.solve(e)
        t = Tangent(v[:-2].reshape(m.nn, m.n), float(v[-2]), float(v[-1]))
        s = 1.0 / np.sqrt(self.norm2(t))
        if prev is not None and (m.ip(t.X, prev.X) + self.wT * t.T * prev.T + t.lam * prev.lam) < 0:
            s = -s
        return Tangent(t.X * s, t.T * s, t.lam * s)


def _block(m: Mesh, Jg: np.ndarray, T: float) -> np.ndarray:
    """The collocation block D[c,k]/h_j delta_il - T L[c,k] J[j,c,i,l], (ntst, ncol, n, ncol+1, n),
    for the Jacobian of f at the Gauss points Jg (ntst, ncol, n, n)."""
    n = m.n
    if m.uniform:  # one scalar width: the identity part broadcasts from a small array
        return (m.D[None, :, None, :, None] / m.h[0] * np.eye(n)[None, None, :, None, :]
                - T * m.L[None, :, None, :, None] * Jg[:, :, :, None, :])
    blk = (-T) * m.L[None, :, None, :, None] * Jg[:, :, :, None, :]
    Dh = m.D[None, :, :] / m.h[:, None, None]  # (ntst, ncol, ncol+1)
    for i in range(n):
        blk[:, :, i, :, i] += Dh
    return blk


def transition_matrices(mesh: Mesh, J: np.ndarray, T: float) -> np.ndarray:
    """The transition matrix of each mesh interval from the linearised collocation equations (the
    condensation of the block-bidiagonal system: interior nodes eliminated).

    Parameters
    ----------
    mesh : Mesh
        The collocation mesh.
    J : ndarray, shape (ntst * ncol, n, n)
        The Jacobian of f at the Gauss points.
    T : float
        The period.

    Returns
    -------
    ndarray, shape (ntst, n, n)
        M_j, with x(t_{j+1}) = M_j x(t_j) for the linearised flow.
    """
    m, n = mesh, mesh.n
    Jg = J.reshape(m.ntst, m.ncol, n, n)
    blk = _block(m, Jg, T)  # (ntst, ncol, n, ncol+1, n)
    A = blk.reshape(m.ntst, m.ncol * n, (m.ncol + 1) * n)
    Y = np.linalg.solve(A[:, :, n:], -A[:, :, :n])  # interior and end nodes from the start node
    return Y[:, -n:, :]


def monodromy(Mj: np.ndarray) -> np.ndarray:
    """The product M = M_{N-1} ... M_0 of the transition matrices (formed in double precision: its
    eigenvalues near the unit circle lose about eps times its norm; :func:`periodic_eig` does not
    form it).

    Parameters
    ----------
    Mj : ndarray, shape (N, n, n)
        The factors, in the order they act (M_0 first).

    Returns
    -------
    ndarray, shape (n, n)
    """
    M = np.eye(Mj.shape[1])
    for j in range(len(Mj)):
        M = Mj[j] @ M
    return M


def _reduce(Mj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pencil (C, D) with C x_0 + D x_N = 0 for every solution of x_{j+1} = M_j x_j, by
    orthogonal eliminations of the intermediate x_j, never the product of the M_j over the period.

    Each interval's equation is a relation C_j x_j + D_j x_{j+1} = 0 (C_j = -M_j, D_j = I).
    Neighbouring relations (C_a, D_a) on (x_a, x_b) and (C_b, D_b) on (x_b, x_c) are merged by the QR
    factorisation of the stacked [D_a; C_b] (2n x n): the last n rows of Q^T annihilate it, so
    (Q^T_{2,1} C_a) x_a + (Q^T_{2,2} D_b) x_c = 0. The merges are done pairwise, all pairs of a level
    in one batched QR (log2 N levels): Fairgrieve & Jepson's reduction (SIAM J. Numer. Anal. 28,
    1991; AUTO-07p's FLOWKM) in cyclic-reduction order. The first level multiplies neighbouring
    factors instead (M_{2i+1} M_{2i}: two intervals of a mesh of 60-120, near the identity), which
    halves the QR work; its rounding, eps |M_{2i+1}| |M_{2i}|, is of the size of a merge's backward
    error (measured on C and B near their homoclinic ends: the multipliers near the unit circle
    move by no more than their sensitivity to one rounding in each factor)."""
    n = Mj.shape[1]
    Mj = np.asarray(Mj, dtype=float)
    if len(Mj) >= 4:  # the first level as products of neighbouring pairs (see below)
        k = len(Mj) - len(Mj) % 2
        Mj = np.concatenate([Mj[1:k:2] @ Mj[0:k:2], Mj[k:]])
    C = -Mj
    D = np.broadcast_to(np.eye(n), C.shape).copy()
    while len(C) > 1:
        odd = len(C) % 2
        k = len(C) - odd
        S = np.concatenate([D[0:k:2], C[1:k:2]], axis=1)  # (k/2, 2n, n)
        Q = np.linalg.qr(S, mode="complete")[0]
        Qt = np.swapaxes(Q[:, :, n:], 1, 2)  # the last n rows of Q^T: (k/2, n, 2n)
        Cn = Qt[:, :, :n] @ C[0:k:2]
        Dn = Qt[:, :, n:] @ D[1:k:2]
        if odd:
            Cn = np.concatenate([Cn, C[-1:]])
            Dn = np.concatenate([Dn, D[-1:]])
        C, D = Cn, Dn
    return C[0], D[0]


#: Multipliers of a larger modulus (and above the square root of the largest one) come from the
#: formed product's dominant eigenvalues (:func:`periodic_eig`): the pencil's relative accuracy
#: there, eps mu, is worse than the product's, eps mu_max / mu; 1e8 = 1/sqrt(eps), where the
#: pencil's reaches sqrt(eps).
BIG = 1e8


def periodic_eig(Mj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The eigenvalues and eigenvectors of the product M_{N-1} ... M_0 without forming it.

    The factors are reduced by orthogonal transformations to one pencil (C, D) with
    C x_0 + D x_N = 0 (:func:`_reduce`); the multipliers are its generalized eigenvalues,
    det(C + mu D) = 0, by the QZ algorithm (LAPACK's dggev on (C, -D)), and its right eigenvectors
    the eigenvectors x_0 (Fairgrieve & Jepson 1991, as AUTO-07p's FLOWKM). Every step is
    orthogonal, so the result is backward stable for the pencil: multipliers of modulus near one
    (the ones that decide stability, the trivial one, a pair through -1 or on the unit circle) keep
    an absolute accuracy of a few eps times their condition, where the eigenvalues of the formed
    product have an absolute error of about eps times the largest multiplier or more (measured on
    C, degree 9 near its homoclinic end, against 600-bit arithmetic on the same factors: largest
    multiplier 1.6e6-1.9e11, error near the unit circle 5e-10-1e-4 against 3e-3-1.3 from the
    product; perturbing each factor's entries by one rounding moves those multipliers by
    2e-9-3e-5, so the reduction's error is 0.2-3.5 times what the double-precision factors
    determine at all). The pencil resolves a large multiplier mu only to a relative eps mu (through
    1/mu) and a tiny one to an absolute eps: the multipliers above :data:`BIG` and the square root
    of the largest (or infinite: a zero beta) are taken from the formed product instead, whose
    dominant eigenvalues keep a relative accuracy of eps times the largest over each of them.
    Multipliers below about eps carry no relative accuracy (they only enter as "inside the circle").

    Parameters
    ----------
    Mj : ndarray, shape (N, n, n)
        The factors, in the order they act (M_0 first).

    Returns
    -------
    mu : ndarray, shape (n,), complex
        The eigenvalues of the product (real ones with a zero imaginary part).
    V : ndarray, shape (n, n), complex
        Their eigenvectors, column by column (unit length).
    """
    if not np.all(np.isfinite(Mj)):
        raise np.linalg.LinAlgError("transition matrices with infs or NaNs")
    C, D = _reduce(Mj)
    mu, V = _qz(C, -D)
    big = ~(np.abs(mu) <= BIG)
    if big.any():
        dom = np.linalg.eigvals(monodromy(Mj))
        big = ~(np.abs(mu) <= max(BIG, np.sqrt(np.abs(dom).max())))
        order = np.argsort(-np.abs(mu))[: int(big.sum())]  # the pencil's largest, largest first
        mu[order] = dom[np.argsort(-np.abs(dom))][: len(order)]
    return mu, V / np.linalg.norm(V, axis=0)


def _qz(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The generalized eigenvalues alpha / beta of the real pencil (A, B) (infinite where beta = 0)
    and their right eigenvectors, by LAPACK's dggev (what ``scipy.linalg.eig(A, B)`` calls, without
    its checks: ~10 us instead of ~120 us at 5 x 5)."""
    ar, ai, beta, _, vr, _, info = sla.lapack.dggev(A, B, compute_vl=0, compute_vr=1)
    if info != 0:
        return sla.eig(A, B)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = (ar + 1j * ai) / beta
    V = vr.astype(complex)
    j = 0
    while j < len(ai):  # a complex pair: columns j, j+1 hold the real and imaginary parts
        if ai[j] != 0 and j + 1 < len(ai):
            V[:, j] = vr[:, j] + 1j * vr[:, j + 1]
            V[:, j + 1] = vr[:, j] - 1j * vr[:, j + 1]
            j += 2
        else:
            j += 1
    return mu, V


def _trivial_index(mu: np.ndarray, V: np.ndarray, flow0: np.ndarray) -> int:
    """The multiplier whose eigenvector (columns of V) is most nearly parallel to ``flow0``; among
    equally aligned ones (to rounding) the one nearest 1."""
    f = flow0 / (np.linalg.norm(flow0) or 1.0)
    Vn = V / np.linalg.norm(V, axis=0)
    align = np.abs(np.conj(Vn).T @ f)
    cand = np.flatnonzero(align >= align.max() - 1e-6)
    return int(cand[np.argmin(np.abs(mu[cand] - 1))])


def floquet(Mj: np.ndarray, flow0: np.ndarray) -> tuple[np.ndarray, int]:
    """The Floquet multipliers of an orbit and the index of the trivial one.

    Parameters
    ----------
    Mj : ndarray, shape (ntst, n, n)
        The transition matrices of the mesh intervals (:func:`transition_matrices`).
    flow0 : ndarray, shape (n,)
        The vector field at the orbit's first mesh point (the trivial multiplier's eigenvector).

    Returns
    -------
    mu : ndarray, shape (n,), complex
        The multipliers, from the factors without forming their product (:func:`periodic_eig`).
    k : int
        The index of the trivial multiplier (eigenvector most nearly along ``flow0``).
    """
    mu, V = periodic_eig(Mj)
    return mu, _trivial_index(mu, V, flow0)

"""Appendix B: PSS solutions for aerodynamics nonlinear in alpha, with the q r term.

The five PSS equations (B1)-(B5) are the gravity-free equations (A1)-(A5) of
:mod:`pss.core.model.appendix_a` set to zero, with every derivative taken at the current angle of
attack alpha = alpha0 + dalpha (see that module for how the file's alpha-dependent derivatives map
onto the paper's l(alpha, da, dr), m(alpha, de), n(alpha, da, dr), y(alpha, da, dr), z(alpha, de)).
They are evaluated only through :func:`pss.core.model.appendix_a.rates5`, never re-typed here.

The paper's route (fixed controls): for fixed (p, alpha), (B1)-(B3) are linear in (q, r, beta),
with determinant C(p, alpha) (B6); substituting into (B4) and (B5) gives (B7) and (B8), whose
numerators are the quartics (B9), (B10); their crossings in the (p, alpha) plane are the solutions.

The route used for the whole aileron sweep (the issue's generalisation). For fixed (p, alpha) and
(de, dr), (B1)-(B4) are linear in (q, r, beta, da), because the aileron enters linearly. Solving
that 4x4 system leaves the residual of the rolling equation (B5), q r term included:
G(p, alpha) = 0 is the whole solution set over da, and da is explicit along it. G has poles where
the 4x4 determinant D vanishes (D has the factor p, as the paper's C has), so the curve is traced
as the zero set of the pole-free H = G D (without q r) or G D^2 / p (with q r: q r adds a double
pole, and q carries the factor p). On every row alpha = const the derivatives are numbers and H
is a POLYNOMIAL in p (degree <= 8; 4 or 6 for the test airplanes and the f16, even in p for
dr = 0), so each row's real roots are computed exactly (companion eigenvalues, all rows at
once) and joined between rows into lines by root matching, with bisection of every band where
the matching is not unambiguous; table breakpoints are rows (:mod:`pss.core.appendix_b.rows`,
whose docstring states why no branch is missed between rows). Where the square system is singular
but consistent (a branch crossing the trim alpha at de = 0 on the 3x3 route, where the right-hand
sides of (B1)-(B3) vanish with the determinant; or a singular point of the 4x4 route without the
q r term), the state is the least-squares solution of all the affine equations, which are
consistent and of full column rank there (:func:`_consistent_state`); with the q r term such a
point of the 4x4 route is a node of the projected curve (two branches with different states).
If the aileron enters
neither (B1) nor (B4) (N_da = y_da = 0 at every alpha), the paper's 3x3 system is used instead,
the curve is the numerator (B9) of (B7), and da follows from (B5).

The coefficients of the linear systems are extracted from the equations exactly by complex
evaluation: an affine f gives f(x + i e_j) = f(x) + i c_j, so Im is the coefficient c_j with no
rounding. The Jacobian for stability is the exact one of (A1)-(A5) by complex-step
differentiation (rounding-level exact, alpha-dependence of every derivative included, e.g.
dL_beta/dalpha beta). Folds are the extrema of da along the curve, where the Jacobian has a zero
eigenvalue: refined by Newton on (H, det J) = 0, and the refined fold replaces the extremal vertex
(so every da up to the fold's is bracketed by two vertices). Solutions at a given da are refined
by Newton on (H, da - target) and then polished by Newton on all five equations. Hopf points:
Newton on (H, Delta_4) = 0 (Hurwitz determinant, as the core). An extremum of da that is not a
verified fold (zero eigenvalue of the exact Jacobian, as :mod:`pss.core.polynomial.bifurcations` requires) is
a *corner* where a table breakpoint lies on it (piecewise-linear tables have a kink there, det J
jumps, the curve turns with no zero eigenvalue), else an unverified turn: both cut the curve into
monotone segments and are kept in ``Curve.corners``, never reported as folds. Curve points with
|da| > :data:`DA_MAX` are dropped (the curve runs off to infinite aileron near the poles of da).

Evidence that the tracing is complete: with constant derivatives it finds exactly the polynomial
method's solutions, folds and Hopf points (tests/core/appendix_b/test_appendix_b.py); finer rows, and only 7
initial rows, find the same solutions for the nonlinear test airplane; solutions that fsolve
reaches at |p| > 6 are found (tests/core/appendix_b/test_appendix_b_rows.py).

``degree`` keeps the core's meaning: 9 includes the q r term of (B5) (the full equations), 5 drops
it (the model of Eq. 16).

The search region. In p it is unbounded: every real root of every row's polynomial is taken,
whatever its size (no root bound is needed to find them; :func:`search_region` still states the
frozen-derivative Fujiwara bound on |p| for |da| <= 90 deg, for reference, sampled in alpha).
In alpha it is the stated physical range |alpha| <= 90 deg (:data:`ALPHA_RANGE_DEG`): nothing in
(B1)-(B5) bounds alpha (tables hold their end values beyond their range, so the airplane is linear
there, and its branches near a root of Q run to any alpha; polynomials grow without bound). So
every real solution with |alpha| <= 90 deg lies on the traced curve, up to the between-row
argument of :mod:`pss.core.appendix_b.rows`. Vertices are at most 1/grid[1] rad/s and
:data:`GRID_DA_DEG` deg of aileron apart where |da| <= 90 deg.

Angles rad, rates rad/s. References: Schy & Hannah (1977), Appendix B; Eq. (17) for stability.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..model.airplane import ALPHA_FUNCTIONS, AlphaPoly, AlphaTable, Airplane, Derivatives
from .rows import Budget, trace_rows
from ..model.appendix_a import rates5, residual_scale5
from .equations import B1, B2, B3, B4, B5, _UNKNOWNS, _affine_system, pss_residuals  # noqa: F401
from ..polynomial.bifurcations import hopf_table
from ..cycles.families import AirplaneCycles, hopf_controls, predictor_cycles, predictor_stable_cycles
from ..polynomial.curve import _check_degree
from ..polynomial.folds import FOLD_EIG_TOL
from ..capabilities import RefusesPolynomialCapabilities
from ..errors import NotSupported
from ..labels import LABEL_DA, label_points
from ..polynomial.roots import fujiwara_bound
from ..model.pss_equations import polynomials
from ..polynomial.solutions import Solutions
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH, charpoly, classify, hopf_frequency, qr_factor

#: Angle-of-attack range searched, absolute alpha in degrees: a stated PHYSICAL range, not derived.
#: Nothing in (B1)-(B5) bounds alpha by itself: tables hold their end values beyond their range
#: (so the airplane is linear there, with solutions at any alpha the linear equations give), and
#: polynomials grow without bound. Beyond +/-90 deg the airplane would fly backwards, far outside
#: any derivative data; a solution there is not searched for and not reported.
ALPHA_RANGE_DEG = (-90.0, 90.0)
#: The derived region covers every aileron |da| <= max(DA_REGION, the |da| asked for) (rad): one
#: region, hence one traced curve (cached), serves every call with |da| <= 90 deg.
DA_REGION = math.pi / 2
#: Spacing of the alpha samples (deg) of the frozen-derivative root bound (every table
#: breakpoint inside ALPHA_RANGE_DEG is sampled too); see :func:`search_region`.
REGION_ALPHA_STEP_DEG = 2.5
#: Tracing resolution: (initial rows of constant alpha over ALPHA_RANGE_DEG, vertices per rad/s
#: of p along the curve); rows are bisected where the root matching needs it.
DEFAULT_GRID = (361, 10)
#: Largest step of da (deg) between neighbouring vertices of the traced curve at DEFAULT_GRID.
GRID_DA_DEG = 0.5
#: Curve points with |da| beyond this (rad) are not traced: near the poles of da (e.g. p -> 0 away
#: from trim, where (q, r, beta, da) grow like 1/p) the curve runs off to infinite aileron.
DA_MAX = 10.0
#: Points per pass of the onset refinement in :func:`critical_controls` (k-section).
ONSET_SPLIT = 15
#: Accepted scaled residual of the five equations for a reported solution.
RESIDUAL_TOL = 1e-9
#: Accepted scaled residual of a traced vertex (it is only the start of the Newton refinements):
#: a root of a row polynomial solves the five equations to rounding, except through a pole of da.
VERTEX_TOL = 1e-6
#: A traced vertex whose scaled residual exceeds this is polished on its row (a row root is exact
#: to ~1e-13 except near a double root of its row or near p = 0).
POLISH_TRIGGER = 1e-10


def _solve_batch(A, rhs):
    """Batched linear solves; singular matrices give NaN instead of an exception.

    Parameters
    ----------
    A : ndarray, S + (k, k)
    rhs : ndarray, S + (k,)

    Returns
    -------
    x : ndarray, S + (k,)
        The solutions; NaN where the determinant is zero or not finite.
    det : ndarray, S
        The determinants.
    """
    with np.errstate(all="ignore"):
        det = np.linalg.det(A)
    ok = np.isfinite(det) & (det != 0)
    if ok.all():
        # the common case: every matrix regular, solved as it is (each one by its own LU, so the
        # same numbers as the guarded path below)
        try:
            return np.linalg.solve(A, rhs[..., None])[..., 0], det
        except np.linalg.LinAlgError:
            pass
    Asafe = np.where(ok[..., None, None], A, np.eye(A.shape[-1]))
    x = np.linalg.solve(Asafe, rhs[..., None])[..., 0]
    x[~ok] = np.nan
    return x, det


#: Below this |det| / (product of the row norms) (a reciprocal condition bound) the square
#: system's solution is replaced by the least-squares solution of all the affine equations
#: (:func:`_consistent_state`); Cramer's rule there loses ~-log10 of it in digits.
SINGULAR_RCOND = 1e-6


def _consistent_state(A, b, x, D):
    """The state where the square system (the first k rows of A x + b = 0) is singular or nearly.

    At such a point on the curve (e.g. where a branch crosses the trim alpha at de = 0: the
    right-hand sides of (B1)-(B3) vanish there with the determinant, so Cramer's rule gives 0/0 and
    the solve returns q = r = beta = 0), the k + 1 affine equations (square rows and the one left
    over, (B4) or (B5)) are consistent and of full column rank, so their least-squares solution is
    the state, continuous through the point. Elsewhere x is returned unchanged (on the curve both
    agree; off it Cramer keeps the square rows exact)."""
    k = A.shape[-1]
    Ak = A[..., :k, :]
    with np.errstate(all="ignore"):
        # the row norms as np.linalg.norm(Ak, axis=-1) computes them, without its generic overhead
        rc = np.abs(D) / np.prod(np.sqrt(np.add.reduce(Ak * Ak, axis=-1)), axis=-1)
    bad = ~(rc > SINGULAR_RCOND)
    if not np.any(bad):
        return x
    x = np.array(x, float, copy=True)
    Ab, bb = A[bad][..., : k + 1, :], b[bad][..., : k + 1]
    ok = np.all(np.isfinite(Ab), axis=(-2, -1)) & np.all(np.isfinite(bb), axis=-1)
    sol = np.full(bb.shape[:-1] + (k,), np.nan)
    if np.any(ok):
        sol[ok] = (np.linalg.pinv(Ab[ok]) @ -bb[ok][..., None])[..., 0]
    x[bad] = sol
    return x


def B6(ap: Airplane, p, dalpha):
    """(B6) C(p, alpha): determinant of (B1)-(B3) as a linear system in (q, r, beta).

    Generalised (N_q, L_q, M_alphadot and z_q honoured): equals p^3 - p (n_beta - m_q n_r) in the paper's
    hatted units times Jz Jy, with the sign of the residual form. Has the factor p.
    """
    A, _ = _affine_system(ap, p, dalpha, 0.0, 0.0, ("q", "r", "beta"))
    return np.linalg.det(A[..., :3, :])


def _paper_state(ap, p, dalpha, da, de, dr):
    A, b = _affine_system(ap, p, dalpha, de, dr, ("q", "r", "beta"), da=da)
    x, C = _solve_batch(A[..., :3, :], -b[..., :3])
    return x[..., 0], x[..., 1], x[..., 2], C


def B7(ap: Airplane, p, dalpha, da, de, dr):
    """(B7): (B4) with q, r, beta from (B1)-(B3), a function of (p, alpha) for given controls."""
    q, r, beta, _ = _paper_state(ap, p, dalpha, da, de, dr)
    return B4(ap, p, q, r, dalpha, beta, da, de, dr)


def B8(ap: Airplane, p, dalpha, da, de, dr, qr: float = 0.0):
    """(B8): (B5) with q, r, beta from (B1)-(B3); ``qr=1`` adds the q r term (the paper drops it)."""
    q, r, beta, _ = _paper_state(ap, p, dalpha, da, de, dr)
    return B5(ap, p, q, r, dalpha, beta, da, de, dr, qr)


def B9(ap: Airplane, p, dalpha, da, de, dr):
    """(B9) = C (B7): the pole-free numerator of (B7) (a quartic in p for fixed alpha)."""
    q, r, beta, C = _paper_state(ap, p, dalpha, da, de, dr)
    return C * B4(ap, p, q, r, dalpha, beta, da, de, dr)


def B10(ap: Airplane, p, dalpha, da, de, dr, qr: float = 0.0):
    """(B10) = C (B8) (quartic in p); with the q r term, C^2 (B8) / p, which is pole-free."""
    q, r, beta, C = _paper_state(ap, p, dalpha, da, de, dr)
    g = B5(ap, p, q, r, dalpha, beta, da, de, dr, qr)
    return C * g if qr == 0 else C * C * g / np.where(p == 0, 1e-300, p)


# --- the reduced curve G(p, alpha) = 0 -------------------------------------------------------
def aileron_in_b1_b4(ap: Airplane) -> bool:
    """True unless N_da and y_da are both identically zero (then the 3x3 route is used)."""
    d = ap.derivatives
    return any(isinstance(v, ALPHA_FUNCTIONS) or v != 0 for v in (d.N_da, d.y_da))


def reduce_pa(ap: Airplane, p, dalpha, de: float, dr: float, qr: float = 1.0) -> dict:
    """For fixed (p, dalpha) and (de, dr): the state (q, r, beta, da) and the curve function H.

    Parameters
    ----------
    ap : Airplane
    p, dalpha : float or array
        Roll rate (rad/s) and alpha - alpha0 (rad), broadcasting together; p = 0 is taken as 1e-12.
    de, dr : float
        Elevator and rudder, rad.
    qr : float
        Factor of the q r term of (B5) (0: degree 5).

    Returns
    -------
    dict of arrays
        H (pole-free, zero exactly on the solution set), G (the residual of the equation left
        over), D (the determinant), q, r, beta, da. On the 3x3 route and on the 4x4 route
        without the q r term, the state where the square system is singular or nearly is the
        least-squares one of :func:`_consistent_state`; on the 4x4 route with the q r term it is
        NaN where the square system is singular (a node of the curve).
    """
    p = np.asarray(p, float)
    dalpha = np.asarray(dalpha, float)
    shape = np.broadcast_shapes(p.shape, dalpha.shape)
    size = math.prod(shape)
    if size > _CHUNK:  # in chunks (every point is independent: the same numbers)
        ps, als = (np.broadcast_to(v, shape).reshape(-1) for v in (p, dalpha))
        parts = [reduce_pa(ap, ps[i : i + _CHUNK], als[i : i + _CHUNK], de, dr, qr) for i in range(0, size, _CHUNK)]
        return {k: np.concatenate([part[k] for part in parts]).reshape(shape) for k in parts[0]}
    p = np.where(p == 0.0, 1e-12, p)  # H is smooth there; this avoids 0/0 in G D^2/p
    if aileron_in_b1_b4(ap):
        # the q r coefficient of (B5) only where the q r term is there
        A, b, *c_qr = _affine_system(ap, p, dalpha, de, dr, _UNKNOWNS, with_qr=qr != 0)
        x, D = _solve_batch(A[..., :4, :], -b[..., :4])
        if qr == 0:  # (B5) is then affine too: the state of a singular-but-consistent point
            x = _consistent_state(A, b, x, D)
        q, r, beta, da = (x[..., i] for i in range(4))
        # (B5) at the state, from its coefficients (the q r term's included): no second evaluation
        G = np.einsum("...j,...j->...", A[..., 4, :], x) + b[..., 4]
        if qr != 0:
            G = G + qr * c_qr[0] * q * r
        H = G * D if qr == 0 else G * D * D / p
    else:
        A, b = _affine_system(ap, p, dalpha, de, dr, ("q", "r", "beta"))
        x, D = _solve_batch(A[..., :3, :], -b[..., :3])
        G = B4(ap, p, x[..., 0], x[..., 1], dalpha, x[..., 2], 0.0, de, dr)
        H = G * D
        x = _consistent_state(A[..., :4, :], b[..., :4], x, D)
        q, r, beta = (x[..., i] for i in range(3))
        # (B5) is affine in da with coefficient L_da(alpha): complex evaluation gives both parts
        g = B5(ap, p, q + 0j, r, dalpha, beta, 1j, de, dr, qr)
        da = -np.real(g) / np.imag(g)
    return dict(H=H, G=G, D=D, q=q, r=r, beta=beta, da=da)


#: Complex step of :func:`jacobian` (exact derivatives to rounding: no subtraction).
_CSTEP = 1e-30
#: Row order of rates5's outputs (p, q, r, dalpha, beta) in Eq. (17)'s order (beta, alpha, p, q, r).
_EQ17_ROWS = (4, 3, 0, 1, 2)
#: Batches of up to this many points take :func:`jacobian`'s five complex steps in one evaluation of
#: the equations (the derivatives at alpha evaluated on the whole stack, complex); larger ones in
#: two (the four steps that leave alpha real, with the derivatives at the real alpha, and the step
#: in alpha), which moves less memory. Both give the same numbers, but for the sign of a zero: an
#: alpha function at a complex alpha with imaginary part 0 has its real value and imaginary part 0.
_ONE_EVALUATION_MAX = 256
#: :func:`jacobian` and :func:`reduce_pa` take larger batches in chunks of this many points (their
#: temporaries then stay in the cache; every point is computed on its own, so the same numbers).
_CHUNK = 2048


def _complex_step_jacobian(ap, p, q, r, dalpha, beta, da, de, dr, qr, eq17: bool) -> np.ndarray:
    """Exact Jacobian of rates5 by complex steps, (..., 5, 5), in Eq. (17)'s order (beta, alpha, p,
    q, r) for rows and columns if ``eq17``, else in rates5's state order (p, q, r, dalpha, beta).

    The steps are stacked on a leading axis, one slice per column of J (one evaluation, or two
    above :data:`_ONE_EVALUATION_MAX` points); each row of J is written from its rate directly
    (rows permuted on assignment), then J is transposed to S + (5, 5) in one copy.
    """
    st = [np.asarray(v, float) for v in (p, q, r, dalpha, beta, da)]
    h = _CSTEP
    shape = np.broadcast_shapes(*(v.shape for v in st))
    size = math.prod(shape)
    if size > _CHUNK:  # in chunks (every point is independent: the same numbers)
        flat = [np.broadcast_to(v, shape).reshape(-1) for v in st]
        J = np.empty((size, 5, 5))
        for i in range(0, size, _CHUNK):
            J[i : i + _CHUNK] = _complex_step_jacobian(ap, *(v[i : i + _CHUNK] for v in flat), de, dr, qr, eq17)
        return J.reshape(shape + (5, 5))
    cols = (2, 3, 4, 1, 0) if eq17 else (0, 1, 2, 3, 4)  # J's columns of p, q, r, dalpha, beta
    rows = _EQ17_ROWS if eq17 else (0, 1, 2, 3, 4)
    Jt = np.empty((5, 5) + shape)  # (row, column) + S
    if size <= _ONE_EVALUATION_MAX:
        # X[v]: state v on every slice, with +i h on the slice of its column
        X = np.empty((5, 5) + shape, complex)
        X.imag[...] = 0.0
        for v in range(5):
            X.real[v] = st[v]
        X[np.arange(5), cols] += 1j * h
        f = rates5(ap, X[0], X[1], X[2], X[3], X[4], st[5], de, dr, qr)
        for i, k in enumerate(rows):
            np.divide(f[k].imag, h, out=Jt[i])
    else:
        # slices p, q, r, beta (alpha real), then the step in alpha
        X = np.empty((4, 4) + shape, complex)
        X.imag[...] = 0.0
        for j, v in enumerate((0, 1, 2, 4)):
            X.real[j] = st[v]
        X[np.arange(4), np.arange(4)] += 1j * h
        f4 = rates5(ap, X[0], X[1], X[2], st[3], X[3], st[5], de, dr, qr)
        fa = rates5(ap, st[0], st[1], st[2], st[3] + 1j * h, st[4], st[5], de, dr, qr)
        for i, k in enumerate(rows):
            fi = f4[k].imag
            np.divide(fi[:3], h, out=Jt[i, cols[0] : cols[0] + 3])
            np.divide(fi[3], h, out=Jt[i, cols[4], ...])
            np.divide(fa[k].imag, h, out=Jt[i, cols[3], ...])
    return np.ascontiguousarray(Jt.transpose(tuple(range(2, 2 + len(shape))) + (0, 1)))


def jacobian(ap: Airplane, p, q, r, dalpha, beta, da, de, dr, qr: float = 1.0) -> np.ndarray:
    """Exact Jacobian of the gravity-free (A1)-(A5), states ordered (beta, alpha, p, q, r) as Eq. (17).

    Complex-step differentiation of :func:`pss.core.model.appendix_a.rates5` (step 1e-30 i): exact to
    rounding, with every alpha-derivative term (dL_beta/dalpha beta, dM_alpha/dalpha dalpha, ...).

    Parameters
    ----------
    ap : Airplane
    p, q, r, dalpha, beta, da : float or array
        State (rad/s, rad) and aileron (rad); broadcast together to the batch shape S.
    de, dr : float
        Elevator and rudder, rad.
    qr : float
        Factor of the -Jx q r term of (A1) (0: degree 5).

    Returns
    -------
    ndarray, S + (5, 5)
        J[..., i, j] = d rate_i / d state_j in Eq. (17)'s order; NaN where the state is NaN.
    """
    return _complex_step_jacobian(ap, p, q, r, dalpha, beta, da, de, dr, qr, eq17=True)


#: The signs of the mirror image (p, r, beta, da) -> -(p, r, beta, da) on Eq. (17)'s states
#: (beta, alpha, p, q, r): the Jacobian at the image of a state is S J S.
MIRROR_SIGNS = np.array([-1.0, 1.0, -1.0, 1.0, -1.0])


def mirror_symmetric(ap: Airplane, dr: float) -> bool:
    """True when (A1)-(A5) map onto themselves under the mirror image (p, r, beta, da) ->
    -(p, r, beta, da), q and alpha kept: then p-dot, r-dot and beta-dot change sign and q-dot and
    alpha-dot do not, term by term (p q, p r, q r, p beta and every derivative term), except the
    rudder's (dr must be 0) and the roll and yaw moments due to pitch rate, L_q q and N_q q (both
    must vanish at every alpha). The PSS diagram is then odd in (p, da)."""
    if dr != 0.0:
        return False
    for v in (ap.derivatives.L_q, ap.derivatives.N_q):
        vals = v.coeffs if isinstance(v, AlphaPoly) else v.values if isinstance(v, AlphaTable) else (v,)
        if any(float(x) != 0.0 for x in vals):
            return False
    return True


def _mirror_classes(ap: Airplane, dr: float, st: dict):
    """Vertices that are exact mirror images of each other, for computing a vertex function once per
    pair: (canon, inverse, flip) with vertex i the image (where flip[i]) of vertex canon[inverse[i]],
    or that vertex itself; None where the equations are not mirror-symmetric (:func:`mirror_symmetric`).

    A pair is two vertices on one row (the same dalpha) with p of opposite sign and q equal, r,
    beta and da opposite, all exactly (the tracer's roots in p are +-sqrt(w) on even rows, and
    everything computed from them is exact in the sign); anything else is its own class. Every
    operation of the equations is exact under a change of sign, so a function evaluated at the
    image equals the image of its value bit for bit (the Jacobian: S J S, :data:`MIRROR_SIGNS`)."""
    if not mirror_symmetric(ap, dr) or not len(st["p"]):
        return None
    p = st["p"]
    key = st["dalpha"] + 1j * np.abs(p)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    c = first[inverse]
    flip = (p != p[c]) & (p == -p[c]) & (st["q"] == st["q"][c]) & (st["r"] == -st["r"][c]) \
        & (st["beta"] == -st["beta"][c]) & (st["da"] == -st["da"][c])
    alone = (c != np.arange(len(p))) & ~flip  # same key but not an exact image: its own class
    if np.any(alone):
        canon = np.concatenate([first, np.flatnonzero(alone)])
        inverse = inverse.copy()
        inverse[alone] = len(first) + np.arange(int(alone.sum()))
        return canon, inverse, flip
    return first, inverse, flip


def _state5_jacobian(ap, x, da, de, dr, qr):
    """Jacobian of rates5 in the state order (p, q, r, dalpha, beta) (for Newton polishing)."""
    return _complex_step_jacobian(ap, x[0], x[1], x[2], x[3], x[4], da, de, dr, qr, eq17=False)


def polish(ap: Airplane, x, da, de, dr, qr: float = 1.0, iters: int = 8):
    """Newton on all five equations (A1)-(A5) = 0 at fixed controls from x = (p, q, r, dalpha, beta).

    Parameters
    ----------
    ap : Airplane
    x : array of 5
        Start (p, q, r, dalpha, beta), rad/s and rad.
    da, de, dr : float
        Controls, rad.
    qr : float
        Factor of the -Jx q r term of (A1).
    iters : int
        Most Newton steps; fewer when a step is below 1e-15 of the state or not finite.

    Returns
    -------
    ndarray of 5
        The polished state.
    """
    x = np.array(x, float)
    for _ in range(iters):
        f = np.array(rates5(ap, *x, da, de, dr, qr), float)
        J = _state5_jacobian(ap, x, da, de, dr, qr)
        try:
            step = np.linalg.solve(J, f)
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(step)):
            break
        x = x - step
        if np.max(np.abs(step)) < 1e-15 * (1 + np.max(np.abs(x))):
            break
    return x


def scaled_residual(ap: Airplane, x, da, de, dr, qr: float = 1.0) -> float:
    """max_i |rate_i| / (sum of |terms| of equation i + 1e-13): 0 for an exact solution.

    The absolute floor 1e-13 rad/s^2 keeps the trim point (every term ~0) from counting as
    unresolved.
    """
    f = np.abs(np.array(rates5(ap, *x, da, de, dr, qr), float))
    s = np.array(residual_scale5(ap, *x, da, de, dr, qr), float) + 1e-13
    return float(np.max(f / s))



# --- the search region ----------------------------------------------------------------------------
def _frozen(ap: Airplane, alpha: float) -> Airplane:
    """The linear airplane whose constant derivatives are ``ap``'s at the absolute alpha (rad)."""
    from dataclasses import replace

    d = ap.derivatives.at(alpha)
    return replace(ap, derivatives=Derivatives(**{k: float(v) for k, v in d.as_dict().items()}))


def _region_alphas(ap: Airplane) -> np.ndarray:
    """Absolute alphas (rad) at which the frozen root bound is sampled (breakpoints included)."""
    lo, hi = np.radians(ALPHA_RANGE_DEG)
    funcs = [v for v in ap.derivatives.as_dict().values() if isinstance(v, ALPHA_FUNCTIONS)]
    bps = [np.clip(np.asarray(v.alpha), lo, hi) for v in funcs if isinstance(v, AlphaTable)]
    if all(isinstance(v, AlphaTable) for v in funcs):
        # tables only: every derivative is constant beyond its table, so alpha beyond the outermost
        # breakpoints gives the same frozen airplane as that breakpoint: sample between them only
        lo, hi = min(b.min() for b in bps), max(b.max() for b in bps)
    n = max(int(np.ceil(np.degrees(hi - lo) / REGION_ALPHA_STEP_DEG)) + 1, 2)
    return np.unique(np.concatenate([np.linspace(lo, hi, n)] + bps))


def search_region(ap: Airplane, de: float, dr: float = 0.0, degree: int = 9,
                  da_max: float = DA_REGION) -> tuple[float, float, float]:
    """The region (p_max rad/s, dalpha_lo rad, dalpha_hi rad) holding every real PSS solution with
    |da| <= da_max and alpha in :data:`ALPHA_RANGE_DEG`, derived from the airplane and the controls.

    For reference only: the tracer (:func:`trace`) takes every real root in p of every row, so it
    needs no bound on p; p_max is reported (and checked against the traced solutions in
    benchmarks/bench_appendix_b.py). The alpha range is the one traced.

    Derivation. Every term of (B1)-(B5) is a derivative taken at the current alpha times a state or
    control. So a solution x* with angle of attack alpha* is also a solution, at the same controls,
    of the LINEAR airplane whose constant derivatives are the nonlinear ones frozen at alpha*: the
    equations agree at x*. Its roll rate p* is therefore a real root of that frozen airplane's
    PSS polynomial in p (Eq. 16 for degree 5; Eq. 15, with the q r term, for degree 9), and the
    project's one root bound, Fujiwara's (:func:`pss.core.polynomial.roots.fujiwara_bound`, over |da| <=
    da_max), bounds |p*|. p_max is the largest of these bounds over alpha.
    - Tables hold their end values outside their range, so beyond the first and last breakpoint the
      frozen airplane, hence its bound, is constant: the samples inside the tables cover all alpha
      (an airplane with tables only is sampled between its outermost breakpoints alone).
    - Polynomials are evaluated as they are, over the whole alpha range.
    - The bound is SAMPLED in alpha (every :data:`REGION_ALPHA_STEP_DEG` deg and at every table
      breakpoint), not proved between samples; the frozen bound is continuous in alpha, and
      Fujiwara's bound itself over-estimates the largest root (a factor up to 2).
    - alpha is not bounded by the equations (see :data:`ALPHA_RANGE_DEG`): the dalpha range is the
      stated physical range of alpha minus alpha0.
    For a linear airplane this is the polynomial method's own bound (one sample).
    """
    _check_degree(degree)
    return _search_region(ap, float(de), float(dr), int(degree), float(max(da_max, DA_REGION)))


@functools.lru_cache(maxsize=64)
def _search_region(ap, de, dr, degree, da_max):
    alphas = np.array([ap.alpha0]) if ap.is_linear else _region_alphas(ap)
    pmax = 0.0
    for al in alphas:
        P = polynomials(ap if ap.is_linear else _frozen(ap, float(al)))
        if degree == 5:
            N0, N1 = P.V5_affine(de, dr)
            N2 = np.zeros(1)
        else:
            N0, N1, N2 = P.N9_quadratic(de, dr)
        pmax = max(pmax, fujiwara_bound(N0, N1, N2, da_max))
    lo, hi = np.radians(ALPHA_RANGE_DEG)
    return (pmax, float(lo - ap.alpha0), float(hi - ap.alpha0))


# --- tracing ------------------------------------------------------------------------------------
@dataclass
class Curve:
    """The traced solution set over da for fixed (de, dr): refined polylines in (p, dalpha).

    ``lines``: list of dicts with arrays p, dalpha, q, r, beta, da (vertices: real roots of the row
    polynomials, :mod:`pss.core.appendix_b.rows`; a verified fold replaces its extremal vertex)
    and ``closed``; ``grid`` is the tracing resolution (:data:`DEFAULT_GRID`). ``segments``: list of (line index, start, stop) vertex slices
    between folds and corners; ``folds``: list of dicts (p, dalpha, da, line, index, seg_a, seg_b),
    verified (zero eigenvalue); ``corners``: the same plus ``kind``, turns of da that are no fold.
    """

    ap: Airplane
    de: float
    dr: float
    degree: int
    box: tuple
    grid: tuple
    lines: list = field(default_factory=list)
    segments: list = field(default_factory=list)
    folds: list = field(default_factory=list)
    corners: list = field(default_factory=list)
    #: False where the tracer's work budget (:class:`pss.core.appendix_b.rows.Budget`) was reached
    #: (the curve is then coarser than asked and may miss a branch), or a row of constant alpha
    #: lies wholly on the solution set (not traced); ``reason`` says which.
    complete: bool = True
    reason: str = ""
    #: The solutions at da = 0 (:func:`_crossings_many`'s list), once computed (:func:`_zero_crossings`).
    zero: list | None = field(default=None, repr=False, compare=False)
    #: Newton results (p, dalpha, ok) from the extremal vertices of da, by (line, vertex index before
    #: the hidden folds were inserted): computed in :func:`_insert_hidden_folds`'s batch, used and
    #: emptied by :func:`_find_folds`.
    fold_newton: dict = field(default_factory=dict, repr=False, compare=False)
    #: The aileron bound (rad) of the traced region: vertices are dense, and Hopf points found, where
    #: |da| <= da_lim.
    da_lim: float = DA_REGION
    #: Every Hopf point with |da| <= da_lim, as rows of :func:`pss.core.polynomial.bifurcations.hopf_table`
    #: in the order of their segments (:func:`_hopf_rows`); None until computed.
    hopf_rows: list | None = field(default=None, repr=False, compare=False)
    #: The Hopf refinements of the trace's Newton batch, before their segments are known.
    hopf_raw: list = field(default_factory=list, repr=False, compare=False)

    @property
    def qr(self) -> float:
        return qr_factor(self.degree)

    @property
    def basic_segment(self) -> int | None:
        """The segment through the solution of smallest |p| at da = 0 (None if there is none)."""
        sol0 = _zero_crossings(self)
        return min(sol0, key=lambda s: abs(s["x"][0]))["segment"] if sol0 else None

    @property
    def fold_links(self) -> list:
        """(da, segment_a, segment_b) of every fold and corner between two segments: the adjacency
        :mod:`pss.core.labels` numbers the branches by. Corners join their two segments for the
        labels too (the branch turns there), though they are not folds."""
        return [(f["da"], f["seg_a"], f["seg_b"]) for f in self.folds + self.corners if f["seg_b"] >= 0]


def _newton2v(fun, p, a, iters=30, tol=1e-15, with_index=False, converged=False, patience=4):
    """Newton on a 2-vector function of (p, dalpha) with a forward-difference Jacobian, for many
    starts at once: ``fun(P, A)`` maps arrays to a (2, n) array (``fun(P, A, I)`` with
    ``with_index``: I the index of the start each entry belongs to).

    Returns (p, a, ok); ok is False where a step was non-finite or larger than 0.5 rad/s in p or
    0.2 rad in dalpha (Newton left the neighbourhood of its start), and with ``converged`` also
    where it had not converged (to ``tol``, or stalled at rounding) within ``iters`` steps.
    From step ``patience`` on, a start whose step has not halved stops (is dropped, with
    ``converged``): below. ``iters``, ``converged`` and ``patience`` may be arrays, one value per
    start (starts of different searches share one batch; each start's arithmetic is its own).
    """
    p, a = np.array(p, float).ravel(), np.array(a, float).ravel()
    n = len(p)
    iters = np.broadcast_to(np.asarray(iters, int), (n,))
    converged = np.broadcast_to(np.asarray(converged, bool), (n,))
    patience = np.broadcast_to(np.asarray(patience, int), (n,))
    ok = np.ones(n, bool)
    done = np.zeros(n, bool)
    last = np.full(n, np.inf)
    for it in range(int(iters.max()) if n else 0):
        act = np.flatnonzero(ok & ~done & (iters > it))
        if not len(act):
            break
        pa, aa = p[act], a[act]
        hp, ha = 1e-7 * (1 + np.abs(pa)), np.full(len(act), 1e-7)
        with np.errstate(all="ignore"):
            # forward differences: the Jacobian's O(h) error only slows the quadratic convergence to
            # a linear one with ratio ~1e-7, two evaluations fewer per step than central ones
            args = (np.concatenate([pa, pa + hp, pa]), np.concatenate([aa, aa, aa + ha]))
            F = np.asarray(fun(*args, np.tile(act, 3)) if with_index else fun(*args)).reshape(2, 3, len(act))
            f, Jp, Ja = F[:, 0], (F[:, 1] - F[:, 0]) / hp, (F[:, 2] - F[:, 0]) / ha
            det = Jp[0] * Ja[1] - Ja[0] * Jp[1]
            dp = (f[0] * Ja[1] - Ja[0] * f[1]) / det
            dq = (Jp[0] * f[1] - f[0] * Jp[1]) / det
        bad = ~(np.isfinite(dp) & np.isfinite(dq)) | (np.abs(dp) > 0.5) | (np.abs(dq) > 0.2)
        ok[act[bad]] = False
        g = ~bad
        p[act[g]] -= dp[g]
        a[act[g]] -= dq[g]
        size = np.abs(dp[g]) / (1 + np.abs(p[act[g]])) + np.abs(dq[g])
        # converged, or stalled at rounding (the step no longer shrinks once below 1e-11), or
        # converged with this step: below 1e-11 after contracting by 1e-3 or more, the next one
        # would be below ~1e-18 (quadratic, or linear with ratio ~1e-7), under rounding
        done[act[g]] = (size < tol) | ((size < 1e-11) & ((size >= last[act[g]]) | (size < 1e-3 * last[act[g]])))
        if np.any(it >= patience[act[g]]):
            # Newton that converges contracts by orders of magnitude per step by now (the forward
            # differences make the rate linear with ratio ~1e-7); a start whose step has not shrunk
            # by half cannot meet ``tol`` within ``iters`` (e.g. a start at a sign change of det J
            # or Delta_4 across a table breakpoint, where they jump, and Newton oscillates between
            # the two sides; or a crossing next to p = 0, where the reduction's 1/p loss of digits
            # leaves steps of rounding noise): with ``converged`` it is dropped now, else it stops
            # where it is (the callers verify the point, or polish it on the five equations)
            stuck = act[g][(it >= patience[act[g]]) & (size > 1e-9) & (size > 0.5 * last[act[g]])]
            ok[stuck[converged[stuck]]] = False
            done[stuck[~converged[stuck]]] = True
        last[act[g]] = size
    ok[converged] &= done[converged]
    return p, a, ok


def _state_jac(ap, de, dr, qr, p, a):
    """reduce_pa's state at arrays (p, dalpha) and the exact Jacobian there (NaN where undefined)."""
    red = reduce_pa(ap, p, a, de, dr, qr)
    with np.errstate(all="ignore"):
        J = jacobian(ap, p, red["q"], red["r"], a, red["beta"], red["da"], de, dr, qr)
    J = np.where(np.all(np.isfinite(J), axis=(-2, -1))[..., None, None], J, np.nan)
    return red, J


def trace(ap: Airplane, de: float, dr: float = 0.0, degree: int = 9, box=None,
          grid=DEFAULT_GRID, da_max: float = DA_REGION) -> Curve:
    """Trace the whole solution set over da for fixed (de, dr) (see module docstring).

    ``box`` (p_max, dalpha_lo, dalpha_hi): the region searched; None (the default): every real p,
    alpha in :data:`ALPHA_RANGE_DEG` (module docstring). ``grid``: :data:`DEFAULT_GRID`.
    """
    _check_degree(degree)
    if box is None:  # every real root in p of every row: p is not bounded (module docstring)
        lo, hi = np.radians(ALPHA_RANGE_DEG)
        box = (math.inf, float(lo - ap.alpha0), float(hi - ap.alpha0))
    return _trace(ap, float(de), float(dr), int(degree), tuple(map(float, box)), tuple(map(int, grid)),
                  float(max(DA_REGION, da_max)))


@functools.lru_cache(maxsize=64)
def _trace(ap, de, dr, degree, box, grid, da_lim=DA_REGION) -> Curve:
    qr = 0.0 if degree == 5 else 1.0
    pmax, alo, ahi = box
    curve = Curve(ap, de, dr, degree, box, grid, da_lim=da_lim)

    def red(p, a):
        return reduce_pa(ap, p, a, de, dr, qr)

    breaks = _breakpoints(ap) - ap.alpha0
    h_p = 1.0 / grid[1]
    h_da = math.radians(GRID_DA_DEG) * DEFAULT_GRID[1] / grid[1]
    budget = Budget()
    lines = trace_rows(ap, de, dr, qr, aileron_in_b1_b4(ap), alo, ahi, breaks, grid[0], h_p, h_da,
                       da_lim, red, budget)
    if not budget.complete:
        curve.complete, curve.reason = False, budget.reason
        warnings.warn(f"{ap.name}, de = {de:.6g} rad, dr = {dr:.6g} rad, degree {degree}: {budget.reason}",
                      RuntimeWarning, stacklevel=3)
    # every line's vertices in one batch for the checks and polishes below (split back per line after)
    states, goods = [], []
    if lines:
        nv = [len(ln[0]) for ln in lines]
        pp, aa = np.concatenate([ln[0] for ln in lines]), np.concatenate([ln[1] for ln in lines])
        red_ = {k: np.concatenate([ln[3][k] for ln in lines]) for k in ("q", "r", "beta", "da")}
        state = dict(p=pp, dalpha=aa, q=red_["q"], r=red_["r"], beta=red_["beta"], da=red_["da"])
        # keep only vertices that solve all five equations (drops roots through poles of da); the
        # residual of a vertex is its mirror image's, bit for bit (computed once per pair)
        mirror = _mirror_classes(ap, dr, state)
        take = mirror[0] if mirror is not None else slice(None)
        with np.errstate(all="ignore"):
            args = (pp[take], red_["q"][take], red_["r"][take], aa[take], red_["beta"][take], red_["da"][take])
            f = np.abs(np.array(rates5(ap, *args, de, dr, qr)))
            s = np.array(residual_scale5(ap, *args, de, dr, qr))
            res = np.max(f / s, axis=0)
            fin = np.all(np.isfinite(f), axis=0)
            if mirror is not None:
                res, fin = res[mirror[1]], fin[mirror[1]]
            fin &= np.abs(red_["da"]) <= DA_MAX
        good = fin & (res < VERTEX_TOL)
        # a row root loses digits near a double root of its row (two arcs close in p) and near
        # p = 0 (D has the factor p: (q, r, beta, da) lose digits like 1/p): such a vertex is
        # polished by Newton on the five equations, first on its row (alpha fixed, so that the
        # vertices stay in order along the line and a spurious extremum of da made of rounding
        # goes), else at its da; it is kept where that converges next to it (a root through a
        # pole of da does not)
        lost = np.flatnonzero(fin & (res > POLISH_TRIGGER))
        if len(lost):
            X0 = np.column_stack([pp, red_["q"], red_["r"], aa, red_["beta"], red_["da"]])[lost]
            X = _polish_on_rows(ap, X0, de, dr, qr)
            with np.errstate(invalid="ignore"):
                ok = (np.all(np.abs(X - X0) <= VERTEX_TOL * (1 + np.abs(X0)), axis=1)
                      & (_scaled_residuals(ap, X[:, :5], X[:, 5], de, dr, qr) < VERTEX_TOL))
            rest = ~ok & ~good[lost]
            if np.any(rest):
                Xd = _polish_many(ap, X0[rest, :5], X0[rest, 5], de, dr, qr)
                with np.errstate(invalid="ignore"):
                    okd = (np.all(np.abs(Xd - X0[rest, :5]) <= VERTEX_TOL * (1 + np.abs(X0[rest, :5])), axis=1)
                           & (_scaled_residuals(ap, Xd, X0[rest, 5], de, dr, qr) < VERTEX_TOL))
                X[np.flatnonzero(rest)[okd], :5] = Xd[okd]
                X[np.flatnonzero(rest)[okd], 5] = X0[rest, 5][okd]
                ok[np.flatnonzero(rest)[okd]] = True
            for name, col in (("p", 0), ("q", 1), ("r", 2), ("dalpha", 3), ("beta", 4), ("da", 5)):
                state[name] = np.array(state[name], float, copy=True)
                state[name][lost[ok]] = X[ok, col]
            good[lost[ok]] = True
        cuts = np.cumsum(nv)[:-1]
        states = [dict(zip(state, v)) for v in zip(*(np.split(x, cuts) for x in state.values()))]
        goods = np.split(good, cuts)
    for ln, state, good in zip(lines, states, goods):
        closed, pp = ln[2], state["p"]
        good &= np.abs(pp) <= pmax
        # vertices within 1e-4 rad/s of p = 0 can fail only by the 0/0 of the factor p of D (the
        # curve crosses p = 0 at the trim point): they are dropped without cutting the line
        lone = ~good & (np.abs(pp) < 1e-4)
        keep = good | lone
        idx = np.flatnonzero(keep)
        if not len(idx):
            continue
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        if closed and not keep.all():
            # a loop with a gap is an open line: join its pieces across the closing point
            if len(runs) > 1 and runs[0][0] == 0 and runs[-1][-1] == len(pp) - 1:
                runs = [np.concatenate([runs[-1], runs[0][1:]])] + runs[1:-1]
            closed = False
        runs = [r[good[r]] for r in runs]
        for run in runs:
            if len(run) < 2:
                continue
            curve.lines.append(dict({k: v[run] for k, v in state.items()}, closed=closed))
    _insert_hidden_folds(curve)
    _find_folds(curve)
    _segment(curve)
    _hopf_rows(curve)
    return curve


def _sign_changes(dalpha, up, down, i):
    """The edges (i, i + 1) (vertex indices ``i``) over which a vertex function changes sign, each end
    taking its one-sided value: ``up`` the vertex's own, ``down`` the one just below a table
    breakpoint (equal to ``up`` elsewhere), so that an edge that leaves a vertex downwards in alpha
    reads the interval below (at a breakpoint det J and Delta_4 jump, and a jump at a vertex is no
    sign change of an edge). Returns (the edges' positions in ``i`` with a sign change, the values at
    the lower-index ends, at the higher-index ends, whether each edge rises in alpha)."""
    rising = dalpha[i + 1] >= dalpha[i]
    h0, h1 = np.where(rising, up[i], down[i]), np.where(rising, down[i + 1], up[i + 1])
    return np.flatnonzero(np.sign(h0) * np.sign(h1) < 0), h0, h1, rising


def _insert_hidden_folds(curve: Curve) -> None:
    """Folds between two vertices that show no extremum of da: det J changes sign on the edge.

    The vertices are at most GRID_DA_DEG apart in da, so a fold pair of smaller height (an S of the
    curve between two vertices, e.g. a fold next to a table corner) leaves the vertices' da monotone
    or shows only one of its extrema. det J of the exact Jacobian is continuous along the curve and
    changes sign at every simple fold: each edge where it does is refined by Newton on (H, det J)
    from the sign change, and a verified fold (zero eigenvalue) inside the edge's bracket is
    inserted there as a vertex, so that :func:`_find_folds` sees it as an extremum of da.
    """
    ap, de, dr, qr = curve.ap, curve.de, curve.dr, curve.qr
    if not curve.lines:
        curve.hopf_raw = []
        return
    n = [len(ln["p"]) for ln in curve.lines]
    st = {k: np.concatenate([ln[k] for ln in curve.lines]) for k in ("p", "q", "r", "dalpha", "beta", "da")}

    mirror = _mirror_classes(ap, dr, st)

    def dets(sel=None, below=False):
        """det J and J at the vertices ``sel`` (boolean; all by default), with alpha just below the
        vertex's with ``below``; computed once per mirror pair (:func:`_mirror_classes`)."""
        idx = np.arange(len(st["p"])) if sel is None else np.flatnonzero(sel)
        if mirror is not None:  # the pairs' first vertices, then the images by S J S
            canon, inverse, flip = mirror
            ci, back = np.unique(inverse[idx], return_inverse=True)
            take = canon[ci]
        else:
            take = idx
        a_ = st["dalpha"][take]
        if below:
            a_ = a_ - 1e-12 * (1.0 + np.abs(a_))
        with np.errstate(all="ignore"):
            J = jacobian(ap, st["p"][take], st["q"][take], st["r"][take], a_, st["beta"][take], st["da"][take],
                         de, dr, qr)
            fin = np.all(np.isfinite(J), axis=(1, 2))
            d = np.full(len(J), np.nan)
            d[fin] = np.linalg.det(J[fin])
        if mirror is not None:
            J, d = J[back], d[back]
            f_ = flip[idx]
            J[f_] *= np.outer(MIRROR_SIGNS, MIRROR_SIGNS)
        return d, J

    # at a vertex on a table breakpoint det J jumps: each edge takes the one-sided value of its own
    # side (the derivatives of the interval below, evaluated just below the breakpoint, for an edge
    # that leaves the vertex downwards in alpha), so that a corner's jump does not cancel a fold's
    # sign change on the edge next to it
    bps = _breakpoints(ap) - ap.alpha0
    up, Jv = dets()
    down = up.copy()
    Jb = Jv.copy()
    on = np.isin(st["dalpha"], bps)
    if np.any(on):
        down[on], Jb[on] = dets(on, below=True)
    # the exact Jacobian at every vertex is kept with its line (ln["J"]), and its one-sided value
    # below a table breakpoint (ln["J_below"], = J elsewhere): the Hopf scan needs them too
    for ln, Jl, Jbl in zip(curve.lines, np.split(Jv, np.cumsum(n)[:-1]), np.split(Jb, np.cumsum(n)[:-1])):
        ln["J"], ln["J_below"] = Jl, Jbl
    # (line, k): a sign change of det J on the edge (k, k + 1), and det J at its two ends
    off = np.concatenate([[0], np.cumsum(n)[:-1]])
    line = np.repeat(np.arange(len(n)), n)
    edges = np.flatnonzero(line[:-1] == line[1:])
    j, d0, d1, _ = _sign_changes(st["dalpha"], up, down, edges)
    cands = [(int(line[e]), int(e - off[line[e]])) for e in edges[j]]
    d0, d1 = d0[j], d1[j]
    # the extrema of da among the vertices (the candidates of _find_folds, which are not moved by
    # the insertions below) and the Hopf points (:func:`_hopf_starts`) are refined in the same
    # Newton batch, each start with its own options (one pass of the batch's evaluations, not three)
    ext = _extremum_candidates(curve)
    ie = np.array([off[li] + k for li, k in ext], int)
    hP0, hA0, hline, hk = _hopf_starts(curve, st, n, Jv, Jb, mirror, on)
    i0 = np.array([off[li] + k for li, k in cands], int)
    w = d0 / (d0 - d1)
    P0 = st["p"][i0] + w * (st["p"][i0 + 1] - st["p"][i0])
    A0 = st["dalpha"][i0] + w * (st["dalpha"][i0 + 1] - st["dalpha"][i0])
    m, me, mh = len(cands), len(ie), len(hP0)
    opt = {k: np.concatenate([np.full(m, _SIGN_CHANGE_NEWTON[k]), np.full(me, _EXTREMUM_NEWTON[k]),
                              np.full(mh, _HOPF_NEWTON[k])]) for k in _SIGN_CHANGE_NEWTON}
    is_hopf = np.concatenate([np.zeros(m + me, bool), np.ones(mh, bool)])
    P, A, ok = _newton2v(_fold_hopf_fun(ap, de, dr, qr, is_hopf), np.concatenate([P0, st["p"][ie], hP0]),
                         np.concatenate([A0, st["dalpha"][ie], hA0]), with_index=True, **opt)
    curve.fold_newton = {c: (P[m + j], A[m + j], ok[m + j]) for j, c in enumerate(ext)}
    curve.hopf_raw = _hopf_verified(curve, P[m + me:], A[m + me:], ok[m + me:], hline, hk, pre_insertion=True)
    P, A, ok = P[:m], A[:m], ok[:m]
    if not m:
        return
    red, Jf = _state_jac(ap, de, dr, qr, P, A)
    fin = np.all(np.isfinite(Jf), axis=(-2, -1))
    lam = np.full((len(P), 5), np.inf)
    if np.any(fin):
        lam[fin] = np.abs(np.linalg.eigvals(Jf[fin]))
    ok &= lam.min(axis=1) <= FOLD_EIG_TOL * np.maximum(1.0, np.where(np.isfinite(lam), lam, 0).max(axis=1))
    with np.errstate(invalid="ignore"):
        ok &= np.abs(red["da"]) <= DA_MAX
    for c, (li, k) in enumerate(cands):  # inside the edge's bracket (widened by half for the bulge)
        ln = curve.lines[li]
        for v, ends in ((P[c], ln["p"][k:k + 2]), (A[c], ln["dalpha"][k:k + 2])):
            wd = ends.max() - ends.min()
            if not ends.min() - 0.5 * wd - 1e-12 <= v <= ends.max() + 0.5 * wd + 1e-12:
                ok[c] = False
    ok &= _first_of_same_state(np.column_stack([P, A, red["da"]]), ok)
    new = {}
    for c in np.flatnonzero(ok):
        li, k = cands[c]
        ln = curve.lines[li]
        x = (P[c], A[c], red["da"][c])
        if any(np.max(np.abs(np.array(x) - (ln["p"][j], ln["dalpha"][j], ln["da"][j]))) <= SAME_STATE_TOL * (1 + np.max(np.abs(x)))
               for j in (k, k + 1)):
            continue  # the fold is a vertex already
        new.setdefault(li, []).append((k, c))
    for li, ins in new.items():
        ln = curve.lines[li]
        pos = np.array([k for k, _ in ins]) + 1
        ln["orig"] = np.insert(np.arange(len(ln["p"])), pos, -1)  # vertex -> its index before
        cs = [c for _, c in ins]
        vals = dict(p=P[cs], dalpha=A[cs], q=red["q"][cs], r=red["r"][cs], beta=red["beta"][cs], da=red["da"][cs],
                    J=Jf[cs], J_below=Jf[cs], verified=np.ones(len(cs), bool))
        ln.setdefault("verified", np.zeros(len(ln["p"]), bool))
        for name, v in vals.items():
            ln[name] = np.insert(ln[name], pos, v, axis=0)


def _vertex_jacobians(curve: Curve, li: int, below: bool = False) -> np.ndarray:
    """The exact Jacobian (Eq. 17 order) at every vertex of line ``li`` (n, 5, 5): the one the trace
    keeps with the line, else computed (a Curve built by hand). ``below``: at a vertex on a table
    breakpoint, the one-sided Jacobian of the interval below it (the trace's ``J_below``; the
    Jacobian itself elsewhere, and where the trace did not keep it)."""
    ln = curve.lines[li]
    if "J" not in ln or len(ln["J"]) != len(ln["p"]):
        with np.errstate(all="ignore"):
            ln["J"] = jacobian(curve.ap, ln["p"], ln["q"], ln["r"], ln["dalpha"], ln["beta"], ln["da"],
                               curve.de, curve.dr, curve.qr)
    if below and "J_below" in ln and len(ln["J_below"]) == len(ln["p"]):
        return ln["J_below"]
    return ln["J"]


def _breakpoints(ap: Airplane) -> np.ndarray:
    """Every table breakpoint of the airplane (absolute alpha, rad), sorted."""
    pts = [np.asarray(v.alpha) for v in ap.derivatives.as_dict().values() if isinstance(v, AlphaTable)]
    return np.unique(np.concatenate(pts)) if pts else np.zeros(0)


#: Two bifurcation points (p, dalpha, da) closer than this, relative to 1 + their size, are the
#: same point (Newton-refined points agree to ~1e-13; two distinct folds this close would be a
#: cusp, where the two have merged to this precision anyway).
SAME_STATE_TOL = 1e-9


def _first_of_same_state(X, mask=None):
    """The one merge rule for folds and Hopf points: among the rows of X (n, m) (mask: the rows
    taking part) that land on the same point (every coordinate within SAME_STATE_TOL (1 + |x|)),
    only the first is kept. Returns the boolean keep mask (False outside ``mask``)."""
    X = np.asarray(X, float).reshape(len(X), -1)
    keep = np.ones(len(X), bool) if mask is None else np.array(mask, bool)
    for i in np.flatnonzero(keep):
        if not keep[i]:
            continue
        later = np.flatnonzero(keep)
        later = later[later > i]
        if len(later):
            tol = SAME_STATE_TOL * (1.0 + np.abs(X[i]))
            same = np.all(np.abs(X[later] - X[i]) <= tol, axis=1)
            keep[later[same]] = False
    return keep


#: Newton options of a fold refinement from an extremal vertex of da. The candidates are mostly
#: folds (converging by orders of magnitude per step) or corners (a table breakpoint on the arc:
#: det J jumps and Newton oscillates across it from its first step), so a start not halving its
#: step from the third stops there (it is then verified, or not, as any other).
_EXTREMUM_NEWTON = dict(iters=30, converged=False, patience=2)
#: ... and of a fold refinement from a sign change of det J on an edge (:func:`_insert_hidden_folds`):
#: converged, and dropped from the third step if its step has not halved (a simple fold converges
#: from the interpolated sign change as fast as from an extremal vertex; a sign change through a
#: pole of det J, or its jump at a breakpoint off the rows, makes Newton oscillate from the first).
_SIGN_CHANGE_NEWTON = dict(iters=12, converged=True, patience=2)


def _extremum_candidates(curve: Curve) -> list:
    """(line, vertex index) of every extremum of da among the vertices of each line (a loop's
    first vertex included where da turns across its closing point): the fold candidates."""
    cands = []
    for li, ln in enumerate(curve.lines):
        d = np.diff(ln["da"])
        n = len(d) + 1
        cands += [(li, int(k)) for k in np.flatnonzero(d[:-1] * d[1:] < 0) + 1]
        if ln["closed"] and n > 3 and d[-1] * d[0] < 0:
            cands.append((li, 0))
    return cands


def _find_folds(curve: Curve) -> None:
    """Folds: extrema of da along each line, refined by Newton on (H, det J) = 0 and VERIFIED.

    A fold is kept only where Newton converges near the extremal vertex and the exact Jacobian
    there has an eigenvalue |lambda| <= FOLD_EIG_TOL max(1, max |lambda|) (the criterion of
    :mod:`pss.core.polynomial.bifurcations` for linear airplanes). An extremum of da that is not such a point
    is not a fold: where a table breakpoint lies on the arc (the derivatives have a kink there,
    det J jumps and the curve turns without a zero eigenvalue) it is a *corner*; otherwise an
    unverified turn. Both still cut the line (da stays monotone on each segment), and are kept in
    ``curve.corners`` (kind "corner" or "turn"), never among the folds.
    """
    ap, de, dr, qr = curve.ap, curve.de, curve.dr, curve.qr
    bps = _breakpoints(ap)
    cands = _extremum_candidates(curve)
    if not cands:
        return
    P0 = np.array([curve.lines[li]["p"][k] for li, k in cands])
    A0 = np.array([curve.lines[li]["dalpha"][k] for li, k in cands])
    # a candidate that is a fold inserted by _insert_hidden_folds is refined and verified already
    # (Newton converged there, zero eigenvalue, inside its edge): it is taken as it is, and the
    # checks below pass it unchanged; a vertex of the line before the insertions was refined by
    # Newton from it in _insert_hidden_folds's batch (Curve.fold_newton); the others (an extremum
    # that only the insertions made) are refined here
    P, A, OK = P0.copy(), A0.copy(), np.ones(len(cands), bool)
    todo = []
    for c, (li, k) in enumerate(cands):
        ln = curve.lines[li]
        if "verified" in ln and ln["verified"][k]:
            continue
        ko = int(ln["orig"][k]) if "orig" in ln else k
        if (li, ko) in curve.fold_newton:
            P[c], A[c], OK[c] = curve.fold_newton[(li, ko)]
        else:
            todo.append(c)
    curve.fold_newton = {}
    if todo:
        P[todo], A[todo], OK[todo] = _newton2v(_fold_hopf_fun(ap, de, dr, qr, np.zeros(len(todo), bool)),
                                               P0[todo], A0[todo], with_index=True, **_EXTREMUM_NEWTON)
    red, J = _state_jac(ap, de, dr, qr, P, A)
    fin = np.all(np.isfinite(J), axis=(-2, -1))
    lam = np.full((len(P), 5), np.inf)
    if np.any(fin):
        lam[fin] = np.abs(np.linalg.eigvals(J[fin]))
    # the fold of candidate c is the extremum of da on the arc between its neighbours k - 1 and
    # k + 1 (da is smooth there, and larger/smaller at k than at both): Newton must land inside
    # that bracket (its bounding box, widened by half its size for the arc's bulge). A result
    # outside belongs to another candidate's bracket: two candidates must never give one fold.
    inside = np.zeros(len(cands), bool)
    for c, (li, k) in enumerate(cands):
        ln = curve.lines[li]
        n = len(ln["p"])
        km, kp = (k - 1) % (n - 1 if ln["closed"] else n), (k + 1) % n  # a loop's last vertex is its first
        for v, lo_hi in ((P[c], ln["p"][[km, k, kp]]), (A[c], ln["dalpha"][[km, k, kp]])):
            w = lo_hi.max() - lo_hi.min()
            if not lo_hi.min() - 0.5 * w - 1e-12 <= v <= lo_hi.max() + 0.5 * w + 1e-12:
                break
        else:
            inside[c] = True
    # and on the right side of the extremal vertex: the extremum of da on the arc around a local
    # maximum of the vertices is not below it (nor that around a minimum above it); else the Newton
    # result is the neighbouring candidate's fold (two adjacent extrema, a fold next to a corner)
    right = np.zeros(len(cands), bool)
    for c, (li, k) in enumerate(cands):
        ln = curve.lines[li]
        n = len(ln["p"])
        km = (k - 1) % (n - 1 if ln["closed"] else n)
        s = np.sign(ln["da"][k] - ln["da"][km])  # +1 at a maximum, -1 at a minimum
        with np.errstate(invalid="ignore"):
            right[c] = s * (red["da"][c] - ln["da"][k]) >= -1e-12 * (1.0 + abs(ln["da"][k]))
    verified = OK & inside & right & (lam.min(axis=1) <= FOLD_EIG_TOL * np.maximum(1.0, np.where(np.isfinite(lam), lam, 0).max(axis=1)))
    verified &= _first_of_same_state(np.column_stack([P, A, red["da"]]), verified)
    for c, (li, k) in enumerate(cands):
        ln = curve.lines[li]
        n = len(ln["p"])
        p0, a0, p, a = float(P0[c]), float(A0[c]), float(P[c]), float(A[c])
        km, kp = (k - 1) % n, (k + 1) % n
        span_a = (min(ln["dalpha"][km], ln["dalpha"][kp], a0), max(ln["dalpha"][km], ln["dalpha"][kp], a0))
        if not verified[c]:
            al = ap.alpha0 + np.array(span_a)
            kind = "corner" if np.any((bps >= al[0] - 1e-12) & (bps <= al[1] + 1e-12)) else "turn"
            curve.corners.append(dict(p=p0, dalpha=a0, da=float(ln["da"][k]), line=li, index=k, kind=kind))
            continue
        curve.folds.append(dict(p=p, dalpha=a, da=float(red["da"][c]), line=li, index=k, refined=True))
        # the fold replaces the extremal vertex: it lies on the arc between the vertices
        # k - 1 and k + 1, and then every da up to the fold's is bracketed by two vertices
        ks = [k] + ([n - 1] if ln["closed"] and k == 0 else [])
        for kk in ks:
            ln["p"][kk], ln["dalpha"][kk] = p, a
            for name in ("q", "r", "beta", "da"):
                ln[name][kk] = red[name][c]
            if "J" in ln:
                ln["J"][kk] = J[c]
            if "J_below" in ln:
                ln["J_below"][kk] = J[c]


def _segment(curve: Curve) -> None:
    """Cut every line at its folds into segments (da monotone on each); find the basic one."""
    cuts = {}
    for f in curve.folds + curve.corners:  # da is monotone between folds and corners
        cuts.setdefault(f["line"], []).append(f["index"])
    for li, ln in enumerate(curve.lines):
        n = len(ln["p"])
        c = sorted(set(cuts.get(li, [])))
        bounds = [0] + [k for k in c if 0 < k < n - 1] + [n - 1]
        if ln["closed"] and c:
            # a closed loop: segments between consecutive folds, the last one wraps around
            c = sorted(c)
            for a, b in zip(c, c[1:]):
                curve.segments.append((li, a, b + 1))
            curve.segments.append((li, c[-1], n - 1 + c[0] + 1))  # wraps (indices mod n-1)
            continue
        for a, b in zip(bounds[:-1], bounds[1:]):
            curve.segments.append((li, a, b + 1))
    for f in curve.folds + curve.corners:
        f["seg_a"], f["seg_b"] = _segments_at(curve, f["line"], f["index"])
    # the basic segment (the one through the solution of smallest |p| at da = 0) is found when first
    # asked for (Curve.basic_segment), with the crossings its caller computes anyway where it can


def _seg_indices(curve, s):
    li, a, b = curve.segments[s]
    n = len(curve.lines[li]["p"])
    idx = np.arange(a, b)
    if curve.lines[li]["closed"]:
        idx = idx % (n - 1)
    return li, idx


def _segments_at(curve, li, k):
    segs = []
    for s in range(len(curve.segments)):
        l2, idx = _seg_indices(curve, s)
        if l2 == li and (idx[0] == k or idx[-1] == k):
            segs.append(s)
    segs += [-1, -1]
    return segs[0], segs[1]


def _crossings(curve: Curve, target: float, segments=None) -> list[dict]:
    """Every solution at da = target on the traced curve (or on ``segments``), refined and polished."""
    if float(target) == 0.0 and segments is None:
        return _zero_crossings(curve)
    return _crossings_many(curve, np.array([float(target)]), segments)[0]


def _zero_crossings(curve: Curve) -> list[dict]:
    """The solutions at da = 0 on the whole curve, computed once and kept with it (``Curve.zero``)."""
    if curve.zero is None:
        curve.zero = _crossings_many(curve, np.zeros(1))[0]
    return curve.zero


def _crossings_and_zero(curve: Curve, targets) -> list[list[dict]]:
    """:func:`_crossings_many` at ``targets`` on the whole curve, with the solutions at da = 0 found in
    the same batch where the curve has not got them yet (one Newton pass instead of two)."""
    targets = np.asarray(targets, float)
    if curve.zero is not None:
        return _crossings_many(curve, targets)
    out = _crossings_many(curve, np.append(targets, 0.0))
    curve.zero = out[-1]
    return out[:-1]


def _scaled_residuals(ap, X, da, de, dr, qr):
    """:func:`scaled_residual` of many states X (n, 5) at once."""
    with np.errstate(all="ignore"):
        f = np.abs(np.array(rates5(ap, *X.T, da, de, dr, qr), float))
        s = np.array(residual_scale5(ap, *X.T, da, de, dr, qr), float) + 1e-13
        r = np.max(f / s, axis=0)
    return np.where(np.isfinite(r), r, np.inf)


def _polish_many(ap, X, da, de, dr, qr, iters=8):
    """:func:`polish` of many states X (n, 5) (order p, q, r, dalpha, beta) at once."""
    perm = [2, 3, 4, 1, 0]  # Eq. (17) order (beta, alpha, p, q, r) -> (p, q, r, dalpha, beta)
    X = np.array(X, float)
    act = np.all(np.isfinite(X), axis=1)
    last = np.full(len(X), np.inf)
    for _ in range(iters):
        i = np.flatnonzero(act)
        if not len(i):
            break
        x = X[i]
        with np.errstate(all="ignore"):
            f = np.array(rates5(ap, *x.T, da[i], de, dr, qr), float).T
            J = jacobian(ap, *x.T, da[i], de, dr, qr)[:, perm][:, :, perm]
        okJ = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(f), axis=1)
        okJ[okJ] &= np.abs(np.linalg.det(J[okJ])) > 0
        step = np.zeros_like(x)
        if np.any(okJ):
            step[okJ] = np.linalg.solve(J[okJ], f[okJ][:, :, None])[:, :, 0]
        okS = okJ & np.all(np.isfinite(step), axis=1)
        X[i[okS]] = x[okS] - step[okS]
        small, last[i] = _polished(step, X[i], last[i])
        act[i[~okS | small]] = False
    return X


def _polished(step, X, last):
    """(done, size) of Newton steps on the five equations with their exact Jacobian, per point:
    done where the step is below 1e-15 relative (to 1 + |x|), or below 1e-11 and no smaller than the
    one before (stalled: Newton converges quadratically, so steps that stop shrinking are rounding
    noise, and polishing on only moves the point by rounding). A point converging to a state near
    zero (the trim point) keeps shrinking its steps and is polished to 1e-15 as before: its scaled
    residual is measured against an absolute floor of 1e-13 (:func:`scaled_residual`)."""
    size = np.max(np.abs(step), axis=1) / (1 + np.max(np.abs(X), axis=1))
    with np.errstate(invalid="ignore"):
        done = (size < 1e-15) | ((size < 1e-11) & (size >= last))
    return done, size


def _polish_on_rows(ap, X, de, dr, qr, iters=8):
    """Newton on the five equations (A1)-(A5) at fixed dalpha, in (p, q, r, beta, da), for many
    states X (n, 6) (order p, q, r, dalpha, beta, da) at once; complex-step Jacobian (exact)."""
    X = np.array(X, float)
    act = np.all(np.isfinite(X), axis=1)
    free = [0, 1, 2, 4, 5]  # p, q, r, beta, da
    h = 1e-30
    last = np.full(len(X), np.inf)
    for _ in range(iters):
        i = np.flatnonzero(act)
        if not len(i):
            break
        x = X[i]
        Z = np.broadcast_to(x.T.astype(complex), (6, 6, len(i))).copy()  # (step, variable, point)
        for j, v in enumerate(free):
            Z[j + 1, v] += 1j * h
        with np.errstate(all="ignore"):
            R = np.array(rates5(ap, Z[:, 0], Z[:, 1], Z[:, 2], Z[:, 3], Z[:, 4], Z[:, 5], de, dr, qr))
        R = np.broadcast_to(R, (5, 6, len(i)))
        f = R[:, 0].real.T
        J = np.moveaxis(R[:, 1:].imag / h, -1, 0)  # (point, equation, variable)
        okJ = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(f), axis=1)
        okJ[okJ] &= np.abs(np.linalg.det(J[okJ])) > 0
        step = np.zeros((len(i), 5))
        if np.any(okJ):
            step[okJ] = np.linalg.solve(J[okJ], f[okJ][:, :, None])[:, :, 0]
        okS = okJ & np.all(np.isfinite(step), axis=1)
        X[np.ix_(i[okS], free)] = x[okS][:, free] - step[okS]
        small, last[i] = _polished(step, X[i], last[i])
        act[i[~okS | small]] = False
    return X


def _crossings_many(curve: Curve, targets: np.ndarray, segments=None) -> list[list[dict]]:
    """Every solution at each da in ``targets`` on the traced curve (or on ``segments``): one list
    of dicts (x = (p, q, r, dalpha, beta), segment) per target, refined and polished, batched.

    da is monotone on every segment (they are cut at every extremum), so each segment meets a
    target at most once: its edge is found by binary search. Start: linear interpolation on the
    edge; Newton on (H, da - target) = 0, then Newton on all five equations.
    """
    ap, de, dr, qr = curve.ap, curve.de, curve.dr, curve.qr
    targets = np.asarray(targets, float)
    T, P0, A0, S = [], [], [], []
    fold_at = {(f["line"], f["index"]) for f in curve.folds}
    for s in (range(len(curve.segments)) if segments is None else segments):
        li, idx = _seg_indices(curve, s)
        ln = curve.lines[li]
        v, p, a = ln["da"][idx], ln["p"][idx], ln["dalpha"][idx]
        if len(v) < 2:
            continue
        ends = [(li, int(idx[0])) in fold_at, (li, int(idx[-1])) in fold_at]
        if v[-1] < v[0]:
            v, p, a = v[::-1], p[::-1], a[::-1]
            ends = ends[::-1]
        t = np.flatnonzero((targets >= v[0]) & (targets <= v[-1]))
        if not len(t):
            continue
        j = np.clip(np.searchsorted(v, targets[t], side="right") - 1, 0, len(v) - 2)
        with np.errstate(all="ignore"):
            w = np.where(v[j + 1] != v[j], (targets[t] - v[j]) / (v[j + 1] - v[j]), 0.0)
        # near a fold end of the segment, da - da_fold grows like the square of the distance along
        # the curve: there the start is interpolated in u = sqrt(|da - da_fold|), about linear in
        # that distance (linear in da it would lie too near the fold, where Newton on
        # (H, da - target) is singular and jumps to the other branch); the fold end nearer in da
        # to the target, where both ends are folds
        if ends[0] or ends[1]:
            tt = targets[t]
            near0 = np.abs(tt - v[0]) <= np.abs(tt - v[-1])
            use0 = ends[0] & (near0 | (not ends[1]))
            vf = np.where(use0, v[0], v[-1])
            with np.errstate(all="ignore"):
                uj, uk, ut = (np.sqrt(np.abs(x - vf)) for x in (v[j], v[j + 1], tt))
                wu = np.where(uk != uj, (ut - uj) / (uk - uj), w)
            w = np.clip(np.where(np.isfinite(wu), wu, w), 0.0, 1.0)
        T.append(t)
        P0.append(p[j] + w * (p[j + 1] - p[j]))
        A0.append(a[j] + w * (a[j + 1] - a[j]))
        S.append(np.full(len(t), s))
    out = [[] for _ in targets]
    if not T:
        return out
    T, P0, A0, S = (np.concatenate(x) for x in (T, P0, A0, S))
    tg = targets[T]

    def g(p, a, i):
        red = reduce_pa(ap, p, a, de, dr, qr)
        return np.array([red["H"], red["da"] - tg[i]])

    # polish finishes: a start that stops halving its step (from the third; e.g. next to p = 0,
    # where the reduction loses digits like 1/p) is handed to it as it is
    P, A, ok = _newton2v(g, P0, A0, iters=12, tol=1e-13, with_index=True, patience=2)
    P, A = np.where(ok, P, P0), np.where(ok, A, A0)
    red = reduce_pa(ap, P, A, de, dr, qr)
    X = np.column_stack([P, red["q"], red["r"], A, red["beta"]])
    X = _polish_many(ap, X, tg, de, dr, qr)
    good = np.all(np.isfinite(X), axis=1)
    good[good] &= _scaled_residuals(ap, X[good], tg[good], de, dr, qr) <= RESIDUAL_TOL
    # de-duplicate (a crossing exactly at a shared vertex is seen from both sides; a start on a
    # coarse edge may converge onto another segment's solution): the segment credited with a
    # solution is the one whose start lay nearest it
    moved = np.abs(X[:, 0] - P0) / (1 + np.abs(X[:, 0])) + np.abs(X[:, 3] - A0)
    for c in np.flatnonzero(good)[np.argsort(moved[good], kind="stable")]:
        x, lst = X[c], out[T[c]]
        if not any(np.max(np.abs(x - u["x"])) < 1e-8 * (1 + np.max(np.abs(u["x"]))) for u in lst):
            lst.append(dict(x=x, segment=int(S[c])))
    for lst in out:
        lst.sort(key=lambda u: u["x"][0])
    return out


# --- public core functions (same shapes as pss.core.predictor) ---------------------------------
def _stability(ap, X, da, de, dr, qr, growth):
    if not len(X):
        return np.zeros((0, 5), complex), np.zeros(0, bool), np.zeros(0, bool), np.zeros(0)
    J = jacobian(ap, X[:, 0], X[:, 1], X[:, 2], X[:, 3], X[:, 4], da, de, dr, qr)
    eig = np.linalg.eigvals(J)
    stable, attractor, max_re = classify(eig, growth)
    return eig, stable, attractor, max_re


def solve(ap: Airplane, da: float, de: float, dr: float = 0.0, degree: int = 9,
          growth: float = DEFAULT_ATTRACTOR_GROWTH, box=None, grid=DEFAULT_GRID) -> Solutions:
    """All PSS solutions inside ``box`` (default: every real p, |alpha| <= 90 deg) at controls (rad), with stability: a :class:`Solutions`.

    ``degree`` 9 includes the q r term of (B5), 5 drops it. ``near_q0`` is always False (there is
    no Q for alpha-dependent aerodynamics). References: (B1)-(B5), Eq. (17).
    """
    curve = trace(ap, de, dr, degree, box, grid, da_max=abs(float(da)))
    sols = _crossings(curve, float(da))
    X = np.array([s["x"] for s in sols]).reshape(-1, 5)
    seg = np.array([s["segment"] for s in sols], dtype=int)
    eig, stable, attractor, max_re = _stability(ap, X, da, de, dr, curve.qr, growth)
    basic = seg == (curve.basic_segment if curve.basic_segment is not None else -99)
    return Solutions(da, de, dr, degree, X[:, 0], X[:, 1], X[:, 2], X[:, 4], X[:, 3], eig, stable,
                     attractor, max_re, np.zeros(len(X), bool), basic, seg, [])


def basic_state(ap: Airplane, da: float, de: float, dr: float = 0.0, degree: int = 9, **kw):
    """(p, q, r, dalpha, beta) on the basic branch I at these controls, or None beyond its fold."""
    sol = solve(ap, da, de, dr, degree, **kw)
    idx = np.flatnonzero(sol.basic)
    if not len(idx):
        return None
    return sol.state(idx[np.argmin(np.abs(sol.p[idx]))])


@dataclass
class BranchSetB:
    """Every branch in an aileron range (same fields as :class:`pss.core.polynomial.branches.BranchSet`)."""

    curve: Curve
    da_range: tuple
    labels: dict
    points: dict
    folds: dict
    hopf: dict


def branches(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], degree: int = 9,
             points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH, box=None,
             grid=DEFAULT_GRID, stability: bool = True) -> BranchSetB:
    """Every branch inside ``box`` (default: every real p, |alpha| <= 90 deg) for aileron in ``da_range`` (rad), sampled, with stability, folds
    and Hopf points (a :class:`BranchSetB`, the fields of the core's ``BranchSet``).

    ``stability=False`` leaves the samples' stability out (no ``stable``, ``attractor``,
    ``max_real_eig`` in ``points``): what the predictor's ``bifurcations`` needs (folds, Hopf points
    and labels) does not use it.
    """
    lo, hi = da_range
    curve = trace(ap, de, dr, degree, box, grid, da_max=max(abs(lo), abs(hi)))
    cols = {k: [] for k in ("segment", "p", "q", "r", "beta", "dalpha", "da")}
    for s in range(len(curve.segments)):
        li, idx = _seg_indices(curve, s)
        ln = curve.lines[li]
        keep = idx[(ln["da"][idx] >= lo) & (ln["da"][idx] <= hi)]
        if not len(keep):
            continue
        if len(keep) > points_per_branch:
            keep = keep[np.unique(np.round(np.linspace(0, len(keep) - 1, points_per_branch)).astype(int))]
        cols["segment"].append(np.full(len(keep), s))
        for k in ("p", "q", "r", "beta", "dalpha", "da"):
            cols[k].append(ln[k][keep])
    fin = [f for f in curve.folds if lo <= f["da"] <= hi]
    if fin:  # the folds end their segments: exact end points, as the core has them
        red = reduce_pa(ap, np.array([f["p"] for f in fin]), np.array([f["dalpha"] for f in fin]), de, dr,
                        curve.qr)
        for i, f in enumerate(fin):
            for s_ in sorted({f["seg_a"], f["seg_b"]} - {-1}):
                cols["segment"].append(np.array([s_]))
                for k, v in (("p", f["p"]), ("q", red["q"][i]), ("r", red["r"][i]), ("dalpha", f["dalpha"]),
                             ("beta", red["beta"][i]), ("da", f["da"])):
                    cols[k].append(np.array([v]))
    # the exact solutions at the ends of the range, as the core gives them
    for target, sols in zip((lo, hi), _crossings_and_zero(curve, [lo, hi])):
        for s_ in sols:
            x = s_["x"]
            cols["segment"].append(np.array([s_["segment"]]))
            for k, v in zip(("p", "q", "r", "dalpha", "beta", "da"), (*x, target)):
                cols[k].append(np.array([v]))
    if cols["p"]:
        pts = {k: np.concatenate(v) for k, v in cols.items()}
        # order along each segment, as the core does (by p within a segment)
        order = np.lexsort((pts["p"], pts["segment"]))
        pts = {k: v[order] for k, v in pts.items()}
    else:
        pts = {k: np.zeros(0) for k in cols}
    X = np.column_stack([pts["p"], pts["q"], pts["r"], pts["dalpha"], pts["beta"]])
    if stability:
        if len(X):
            J = jacobian(ap, X[:, 0], X[:, 1], X[:, 2], X[:, 3], X[:, 4], pts["da"], de, dr, curve.qr)
            stable, attractor, max_re = classify(np.linalg.eigvals(J), growth)
        else:
            stable = attractor = np.zeros(0, bool)
            max_re = np.zeros(0)
        pts.update(stable=stable, attractor=attractor, max_real_eig=max_re)
    pts["segment"] = pts["segment"].astype(int)
    if degree == 9:
        pts["near_q0"] = np.zeros(len(X), bool)
    labels = label_points(curve, pts["segment"], pts["p"], (lo, hi))
    rows = [f for f in curve.folds if lo <= f["da"] <= hi]
    fx = np.array([[f["p"], f["dalpha"], f["da"]] for f in rows]).reshape(-1, 3)
    red = reduce_pa(ap, fx[:, 0], fx[:, 1], de, dr, curve.qr)
    if len(fx):
        J = jacobian(ap, fx[:, 0], red["q"], red["r"], fx[:, 1], red["beta"], fx[:, 2], de, dr, curve.qr)
        min_eig = np.abs(np.linalg.eigvals(J)).min(axis=1)
    else:
        min_eig = np.zeros(0)
    folds = dict(p=fx[:, 0], da=fx[:, 2], dalpha=fx[:, 1], q=red["q"], r=red["r"], beta=red["beta"],
                 seg_a=np.array([f["seg_a"] for f in rows], int), seg_b=np.array([f["seg_b"] for f in rows], int),
                 min_abs_eig=min_eig, near_q0=np.zeros(len(rows), bool),
                 refined=np.array([f["refined"] for f in rows], bool))
    hopf = _hopf(curve, lo, hi)
    return BranchSetB(curve, (lo, hi), labels, pts, folds, hopf)


def _delta4(J):
    """Delta_4 (the fourth Hurwitz determinant of the characteristic polynomial) of each J
    (n, 5, 5): zero where a pair of eigenvalues is +-i omega; NaN where J is not finite. From the
    Faddeev-LeVerrier coefficients (:func:`pss.core.model.stability.charpoly`), in the closed form
    of the degree-5 Hurwitz matrix's 4 x 4 minor that :func:`pss.core.model.stability.hurwitz_stable`
    uses (Delta_2 (a3 a4 - a2 a5) - (a1 a4 - a5)^2, Delta_2 = a1 a2 - a3; the determinant itself up to
    rounding), as both the scan and the Newton refinement evaluate it: a scan over many vertices
    costs a tenth of one by eigenvalues (Orlando's formula), and a sign change of the one function
    is what Newton refines."""
    ok = np.all(np.isfinite(J), axis=(-2, -1))
    out = np.full(J.shape[:-2], np.nan)
    if np.any(ok):
        a1, a2, a3, a4, a5 = np.moveaxis(charpoly(J[ok])[..., 1:6], -1, 0)
        out[ok] = (a1 * a2 - a3) * (a3 * a4 - a2 * a5) - (a1 * a4 - a5) ** 2
    return out


#: Newton options of a Hopf refinement from a sign change of Delta_4: a start at a simple sign
#: change converges in ~5 steps; one that has not in 12 has left the curve (e.g. a sign change of
#: Delta_4 through a pole, next to a pole of da).
_HOPF_NEWTON = dict(iters=12, converged=True, patience=4)


def _fold_hopf_fun(ap, de, dr, qr, is_hopf):
    """The Newton function of the trace's batch: (H, det J) at a fold start, (H, Delta_4) at a Hopf
    start (``is_hopf`` by start index), from one reduction and one exact Jacobian per point."""
    def fun(p, a, i):
        red, J = _state_jac(ap, de, dr, qr, p, a)
        ok = np.all(np.isfinite(J), axis=(-2, -1))
        h = is_hopf[i]
        second = np.full(len(p), np.nan)
        with np.errstate(all="ignore"):
            if np.any(ok & ~h):
                second[ok & ~h] = np.linalg.det(J[ok & ~h])
            if np.any(h):
                second[h] = _delta4(J[h])
        return np.array([red["H"], second])
    return fun


def _hopf_starts(curve: Curve, st: dict, n: list, J: np.ndarray, Jb: np.ndarray, mirror, on=None):
    """Starts of the Hopf refinements over the traced region: (P0, A0, line, k) of every edge (k, k + 1)
    of a line that reaches into |da| <= curve.da_lim and on which Delta_4 changes sign.

    ``st``: the lines' vertices concatenated (``n`` per line), ``J`` / ``Jb`` their exact Jacobians
    and the one-sided ones below a table breakpoint (``on``: the vertices where they may differ; all
    by default), ``mirror``: :func:`_mirror_classes` of ``st``.
    At a vertex on a breakpoint Delta_4 jumps (as det J does): each edge takes the one-sided value of
    its own side, so that the jump is no sign change. Delta_4 is proportional to the product of the
    sums of pairs of eigenvalues (Orlando), so it also vanishes where two of them add to zero off the
    axis (two complex pairs a +- ib and -a +- ib, or a real pair +-mu): no Hopf point. At a Hopf
    point a pair crosses the axis, so the number of eigenvalues with a positive real part differs
    between the edge's ends (by 2, or by 1 or 3 with a fold on the edge too); an edge where it does
    not is not refined (were a Hopf point on it, a second zero of Delta_4 on the same edge would
    cancel its sign change). Start: linear interpolation of Delta_4 on the edge."""
    empty = (np.zeros(0), np.zeros(0), np.zeros(0, int), np.zeros(0, int))
    p, a, da = st["p"], st["dalpha"], st["da"]
    line = np.repeat(np.arange(len(n)), n)
    i = np.flatnonzero(line[:-1] == line[1:])
    with np.errstate(invalid="ignore"):
        near = (np.minimum(da[i], da[i + 1]) <= curve.da_lim) & (np.maximum(da[i], da[i + 1]) >= -curve.da_lim)
    i = i[near]
    if not len(i):
        return empty
    used = np.zeros(len(p), bool)
    used[i] = used[i + 1] = True
    v = np.flatnonzero(used)
    hu = np.full(len(p), np.nan)
    with np.errstate(all="ignore"):
        if mirror is not None:  # once per mirror pair (Delta_4 of S J S is Delta_4 of J, bit for bit)
            canon, inverse, _ = mirror
            cls, back = np.unique(inverse[v], return_inverse=True)
            hu[v] = _delta4(J[canon[cls]])[back.ravel()]
        else:
            hu[v] = _delta4(J[v])
        hd = hu.copy()
        jump = v if on is None else v[on[v]]
        jump = jump[np.any(Jb[jump] != J[jump], axis=(1, 2))]
        if len(jump):
            hd[jump] = _delta4(Jb[jump])
    j, h0, h1, rising = _sign_changes(a, hu, hd, i)
    if not len(j):
        return empty
    Ja = np.where(rising[j][:, None, None], J[i[j]], Jb[i[j]])
    Jz = np.where(rising[j][:, None, None], Jb[i[j] + 1], J[i[j] + 1])
    with np.errstate(all="ignore"):
        fin = np.all(np.isfinite(Ja), axis=(1, 2)) & np.all(np.isfinite(Jz), axis=(1, 2))
        n_a = np.full(len(j), -1)
        n_z = np.full(len(j), -1)
        if np.any(fin):
            n_a[fin] = np.sum(np.linalg.eigvals(Ja[fin]).real > 0, axis=1)
            n_z[fin] = np.sum(np.linalg.eigvals(Jz[fin]).real > 0, axis=1)
    j = j[~fin | (n_a != n_z)]
    e = i[j]
    w = h0[j] / (h0[j] - h1[j])
    off = np.concatenate([[0], np.cumsum(n)[:-1]])
    return (p[e] + w * (p[e + 1] - p[e]), a[e] + w * (a[e + 1] - a[e]), line[e], e - off[line[e]])


def _hopf_verified(curve: Curve, P, A, ok, line, k, pre_insertion: bool) -> list:
    """The Hopf refinements that converged to a Hopf point (exact Jacobian finite, |da| <= da_lim, a
    pair of eigenvalues on the imaginary axis, as the core requires), with the edge they came from."""
    if not len(P):
        return []
    ap, de, dr, qr = curve.ap, curve.de, curve.dr, curve.qr
    red, Jh = _state_jac(ap, de, dr, qr, P, A)
    ok = ok & np.all(np.isfinite(Jh), axis=(1, 2))
    with np.errstate(invalid="ignore"):
        ok &= np.abs(red["da"]) <= curve.da_lim
    out = []
    for c in np.flatnonzero(ok):
        omega = hopf_frequency(np.linalg.eigvals(Jh[c]))
        if omega is not None:
            out.append(dict(p=float(P[c]), dalpha=float(A[c]), da=float(red["da"][c]), omega=omega, q=red["q"][c],
                            r=red["r"][c], beta=red["beta"][c], line=int(line[c]), k=int(k[c]), pre=pre_insertion))
    return out


def _hopf_rows(curve: Curve) -> None:
    """Each Hopf point of the trace (``curve.hopf_raw``) on its segment: ``curve.hopf_rows``, ordered
    by segment and along it, and each point once (:func:`_first_of_same_state`).

    A point refined from the edge (k, k + 1) of a line before the hidden folds were inserted lies on
    the sub-edge where Delta_4 changes sign once those are in (one-sided at a breakpoint, as the
    scan); the segment is the one holding that edge."""
    placed = []
    for h in curve.hopf_raw:
        ln = curve.lines[h["line"]]
        k0, k1 = h["k"], h["k"] + 1
        if h["pre"] and "orig" in ln:
            k0, k1 = (int(np.flatnonzero(ln["orig"] == x)[0]) for x in (k0, k1))
        e = k0
        if k1 > k0 + 1:  # folds inserted on the edge: the sub-edge with the sign change
            idx = np.arange(k0, k1 + 1)
            with np.errstate(all="ignore"):
                hu = _delta4(_vertex_jacobians(curve, h["line"])[idx])
                hd = _delta4(_vertex_jacobians(curve, h["line"], below=True)[idx])
            sc = _sign_changes(ln["dalpha"][idx], hu, hd, np.arange(len(idx) - 1))[0]
            if len(sc):
                e = k0 + int(sc[0])
            else:  # the sub-edge whose bounding box (p, dalpha) is nearest the point
                lo_p, hi_p = np.minimum(ln["p"][idx[:-1]], ln["p"][idx[1:]]), np.maximum(ln["p"][idx[:-1]], ln["p"][idx[1:]])
                e = k0 + int(np.argmin(np.maximum(lo_p - h["p"], 0) + np.maximum(h["p"] - hi_p, 0)))
        seg = _segment_of_edge(curve, h["line"], e)
        if seg is not None:
            placed.append((seg, h))
    placed.sort(key=lambda x: x[0])
    rows = []
    if placed:
        X = np.array([[h["p"], h["dalpha"], h["da"]] for _, h in placed])
        for c in np.flatnonzero(_first_of_same_state(X)):
            (s_, _), h = placed[c]
            rows.append((h["p"], h["da"], s_, h["omega"], h["q"], h["r"], h["beta"], h["dalpha"]))
    curve.hopf_rows = rows


def _segment_of_edge(curve: Curve, li: int, e: int):
    """(segment, position along it) of the edge (e, e + 1) of line ``li``; None if no segment holds it."""
    ln = curve.lines[li]
    n = len(ln["p"])
    a, b = (e % (n - 1), (e + 1) % (n - 1)) if ln["closed"] else (e, e + 1)
    for s_, (l2, _, _) in enumerate(curve.segments):
        if l2 != li:
            continue
        idx = _seg_indices(curve, s_)[1]
        j = np.flatnonzero((idx[:-1] == a) & (idx[1:] == b))
        if len(j):
            return s_, int(j[0])
    return None


def _hopf(curve: Curve, lo: float, hi: float) -> dict:
    """Hopf points with lo <= da <= hi: a complex pair crosses the imaginary axis (Hurwitz
    determinant Delta_4 = 0).

    Sign changes of Delta_4 between curve vertices (:func:`_hopf_starts`), refined by Newton on
    (H, Delta_4) = 0 in the trace's batch, kept when the eigenvalue nearest the imaginary axis is a
    complex pair on it (as the core does), once over the traced region (``curve.hopf_rows``): here
    the range's. A curve built by hand gets its Hopf points here, the same way.
    """
    if curve.hopf_rows is None:
        ap, de, dr, qr = curve.ap, curve.de, curve.dr, curve.qr
        n = [len(ln["p"]) for ln in curve.lines]
        if curve.lines:
            st = {k: np.concatenate([ln[k] for ln in curve.lines]) for k in ("p", "q", "r", "dalpha", "beta", "da")}
            J = np.concatenate([_vertex_jacobians(curve, li) for li in range(len(curve.lines))])
            Jb = np.concatenate([_vertex_jacobians(curve, li, below=True) for li in range(len(curve.lines))])
            P0, A0, line, k = _hopf_starts(curve, st, n, J, Jb, _mirror_classes(ap, dr, st))
            is_hopf = np.ones(len(P0), bool)
            P, A, ok = _newton2v(_fold_hopf_fun(ap, de, dr, qr, is_hopf), P0, A0, with_index=True, **_HOPF_NEWTON)
            curve.hopf_raw = _hopf_verified(curve, P, A, ok, line, k, pre_insertion=False)
        _hopf_rows(curve)
    return hopf_table([r for r in curve.hopf_rows if lo <= r[1] <= hi])


# --- critical controls (same dicts as pss.core.predictor.critical_controls) --------------------
def critical_controls(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], degree: int = 9,
                      growth: float = DEFAULT_ATTRACTOR_GROWTH, use_attractors: bool = True,
                      cycles: bool = False) -> list[dict]:
    """Critical aileron values for fixed (de, dr), one dict per side, as the core defines them.

    ``basic_fold_da``: where branch I ends nearest da = 0 on that side, at a fold or at a corner (a
    table breakpoint where it turns back with no zero eigenvalue; ``basic_end`` is "fold" or
    "corner"); ``first_other_stable_da``:
    smallest |da| on that side where another branch has a stable (or attractor) solution, refined
    by bisection on da along that branch to 1e-10 rad; ``autorotation``: more than one solution
    at da = 0 (inside the box).
    """
    bs = branches(ap, de, dr, da_range, degree, growth=growth)
    curve, pts, f = bs.curve, bs.points, bs.folds
    lo, hi = da_range
    basic = curve.basic_segment if curve.basic_segment is not None else -99
    sol0 = solve(ap, 0.0, de, dr, degree, growth)
    good0 = sol0.attractor if use_attractors else sol0.stable
    okpts = pts["attractor"] if use_attractors else pts["stable"]
    out = []
    for side in (+1, -1):
        row = dict(side=side, de=de, dr=dr, degree=degree, autorotation=len(sol0) > 1,
                   n_solutions_at_zero=len(sol0), other_attractor_at_zero=bool(np.any(~sol0.basic & good0)))
        # the basic branch ends where it turns back: at a fold, or at a corner (a table breakpoint
        # where da turns with no zero eigenvalue); the nearer to da = 0 is its critical aileron,
        # and ``basic_end`` says which kind it is
        ends = [(float(f["da"][j]), float(f["p"][j]), "fold") for j in range(len(f["da"]))
                if basic in (f["seg_a"][j], f["seg_b"][j])]
        ends += [(c["da"], c["p"], "corner") for c in curve.corners
                 if c["kind"] == "corner" and basic in (c["seg_a"], c["seg_b"]) and lo <= c["da"] <= hi]
        ends = [e for e in ends if np.sign(e[0]) == side]
        if ends:
            da_e, p_e, kind = min(ends, key=lambda e: abs(e[0]))
            row.update(basic_fold_da=da_e, basic_fold_p=p_e, basic_end=kind)
        else:
            row.update(basic_fold_da=np.nan, basic_fold_p=np.nan, basic_end="")
        sel = (pts["segment"] != basic) & okpts & (side * pts["da"] >= 0)
        if np.any(sel):
            j = np.flatnonzero(sel)[np.argmin(np.abs(pts["da"][sel]))]
            da_j, p_j = _refine_onset(curve, pts, j, use_attractors, growth)
            row.update(first_other_stable_da=da_j, first_other_stable_p=p_j,
                       first_other_stable_branch=bs.labels.get(int(pts["segment"][j]), "?"))
        else:
            row.update(first_other_stable_da=np.nan, first_other_stable_p=np.nan, first_other_stable_branch="")
        out.append(row)
    return hopf_controls(ap, de, dr, da_range, degree, bs, out, cycles)  # the basic branch's Hopf point


def _refine_onset(curve: Curve, pts: dict, j: int, use_attractors: bool, growth: float):
    """Bisect on da between sample j (good) and the neighbouring sample of its segment with smaller |da|."""
    seg = int(pts["segment"][j])
    same = np.flatnonzero(pts["segment"] == seg)
    side = 1.0 if pts["da"][j] >= 0 else -1.0
    nb = [k for k in same if abs(pts["da"][k]) < abs(pts["da"][j]) and side * pts["da"][k] >= 0]
    crosses_zero = any(side * pts["da"][k] < 0 for k in same)

    def good(das):
        """(good, p) at each da: the solution of this segment there (it meets each da once)."""
        das = np.atleast_1d(np.asarray(das, float))
        res = [None] * len(das)
        sols = _crossings_many(curve, das, [seg])
        idx = [i for i, s_ in enumerate(sols) if s_]
        if idx:
            X = np.array([min(sols[i], key=lambda s_: abs(s_["x"][0] - pts["p"][j]))["x"] for i in idx])
            _, st, at, _ = _stability(curve.ap, X, das[idx], curve.de, curve.dr, curve.qr, growth)
            ok = at if use_attractors else st
            for c, i in enumerate(idx):
                res[i] = (bool(ok[c]), float(X[c, 0]))
        return res

    dg, pg = float(pts["da"][j]), float(pts["p"][j])
    if nb:
        db = float(pts["da"][min(nb, key=lambda k: abs(pts["da"][k] - pts["da"][j]))])
    elif crosses_zero:  # the branch runs on through da = 0: the onset may be there
        res = good(0.0)[0]
        if res is not None and res[0]:
            return 0.0, res[1]
        db = 0.0
    else:  # already at a segment end (a fold or the range limit)
        return dg, pg
    # k-section (ONSET_SPLIT points per pass, one batched crossing search): the bracket [db, dg]
    # shrinks by ONSET_SPLIT + 1 per pass down to 1e-10 rad, as bisection would give
    t = np.arange(1, ONSET_SPLIT + 1) / (ONSET_SPLIT + 1)
    for _ in range(60):
        if abs(dg - db) < 1e-10:
            break
        xs = db + t * (dg - db)  # ordered from the bad end towards the good one
        res = good(xs)
        first = next((i for i, r_ in enumerate(res) if r_ is not None and r_[0]), None)
        if first is None:
            db = float(xs[-1])
        else:
            dg, pg = float(xs[first]), res[first][1]
            if first > 0:
                db = float(xs[first - 1])
    return dg, pg


# --- many control settings at once (same flat dict as pss.core.polynomial.grid.solve_grid) -----------------
def solve_grid(ap: Airplane, da, de, dr: float = 0.0, degree: int = 9,
               growth: float = DEFAULT_ATTRACTOR_GROWTH) -> dict:
    """All PSS solutions and their stability on a grid da x de (rad) for an Appendix B airplane.

    One traced curve per de (:func:`trace`, cached); every da of the grid is met on each
    monotone segment by binary search and refined in one batched Newton pass on (H, da - target),
    then on all five equations (A1)-(A5) (each kept solution has a scaled residual <=
    :data:`RESIDUAL_TOL`); stability from the exact Jacobian's eigenvalues (:func:`classify`).
    ``degree`` 9 includes the q r term, 5 drops it. Returns flat arrays, as
    :func:`pss.core.polynomial.grid.solve_grid`: i_da, i_de, da, de, p, q, r, beta, dalpha, stable,
    attractor, basic (rad, rad/s).
    """
    _check_degree(degree)
    da = np.atleast_1d(np.asarray(da, dtype=float))
    de = np.atleast_1d(np.asarray(de, dtype=float))
    dmax = float(np.max(np.abs(da))) if da.size else 0.0
    qr = qr_factor(degree)
    cols = {k: [] for k in ("i_da", "i_de", "x", "basic")}
    for k, de_k in enumerate(de):
        curve = trace(ap, float(de_k), dr, degree, da_max=dmax)
        at = _crossings_and_zero(curve, da)  # the basic segment's da = 0 crossings in the same batch
        basic = curve.basic_segment if curve.basic_segment is not None else -99
        for i, sols in enumerate(at):
            for s in sols:
                cols["i_da"].append(i)
                cols["i_de"].append(k)
                cols["x"].append(s["x"])
                cols["basic"].append(s["segment"] == basic)
    keys = ("i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic")
    if not cols["x"]:
        out = {k: np.zeros(0) for k in keys}
        out.update(i_da=np.zeros(0, int), i_de=np.zeros(0, int), stable=np.zeros(0, bool),
                   attractor=np.zeros(0, bool), basic=np.zeros(0, bool))
        return out
    X = np.array(cols["x"])
    i_da, i_de = np.array(cols["i_da"], int), np.array(cols["i_de"], int)
    J = jacobian(ap, X[:, 0], X[:, 1], X[:, 2], X[:, 3], X[:, 4], da[i_da], de[i_de], dr, qr)
    stable, attractor, _ = classify(np.linalg.eigvals(J), growth)
    return dict(i_da=i_da, i_de=i_de, da=da[i_da], de=de[i_de], p=X[:, 0], q=X[:, 1], r=X[:, 2],
                beta=X[:, 4], dalpha=X[:, 3], stable=np.asarray(stable, bool),
                attractor=np.asarray(attractor, bool), basic=np.array(cols["basic"], bool))


# --- the Appendix-B predictor (pss.core.interface.Predictor) ------------------------------------
@functools.lru_cache(maxsize=256)
def _labels(ap: Airplane, de: float, dr: float, degree: int) -> dict:
    """Segment -> numeral of the traced curve, from its branches over |da| <= LABEL_DA (one range for
    every call, so a segment's numeral does not depend on the range a caller looks at)."""
    return branches(ap, de, dr, (-LABEL_DA, LABEL_DA), degree).labels


class AppendixBPredictor(RefusesPolynomialCapabilities):
    """The :class:`pss.core.interface.Predictor` of an airplane with alpha-dependent derivatives.

    Wraps this module's functions (radians, rad/s). ``degree`` 9 includes the q r term of (B5), 5
    drops it; the default is 5, as for the polynomial predictor (the module's own functions keep
    their default of 9). Solutions are those inside the search region (every real p,
    |alpha| <= 90 deg); ``near_q0`` is always False. The critical boundary, Phillips' rates, the
    certificate and the Eq. (17) Jacobian need linear aerodynamics: they raise
    :class:`pss.core.errors.NotSupported`. ``trim_linear`` is the trim linearisation, whose
    Phillips' rate and classical estimate the critical controls report.
    """

    kind = "appendix_b"

    def __init__(self, ap: Airplane):
        self.airplane = ap
        self.trim_linear = ap.linearised()

    def __repr__(self) -> str:
        return f"AppendixBPredictor({self.airplane.name!r})"

    def _refuse(self, what: str) -> NotSupported:
        ap = self.airplane
        return NotSupported(f"airplane {ap.name!r} has alpha-dependent derivatives "
                            f"({', '.join(ap.derivatives.alpha_dependent)}): {what} is available "
                            "only for linear aerodynamics (the polynomial predictor)")

    def solve(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5,
              growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact") -> Solutions:
        """All PSS solutions at controls (rad): :func:`solve`."""
        if jacobian_kind != "exact":
            raise NotSupported(f"airplane {self.airplane.name!r} has alpha-dependent derivatives (Appendix B): "
                               "option 'jacobian' is available only for linear aerodynamics")
        return solve(self.airplane, da, de, dr, degree, growth)

    def basic_state(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5):
        """(p, q, r, dalpha, beta) on branch I, or None beyond its fold: :func:`basic_state`."""
        return basic_state(self.airplane, da, de, dr, degree)

    def branches(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                 points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> BranchSetB:
        """Every branch in ``da_range`` (rad): :func:`branches`."""
        return branches(self.airplane, de, dr, da_range, degree, points_per_branch, growth)

    def bifurcations(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> BranchSetB:
        """Folds and Hopf points in ``da_range`` (rad): those of :func:`branches` (a few points per branch,
        without their stability, which ``.folds``, ``.hopf`` and ``.labels`` do not need)."""
        return branches(self.airplane, de, dr, da_range, degree, 20, stability=False)

    def bifurcations_many(self, des, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> list:
        """:meth:`bifurcations` for each elevator value (rad), in order."""
        return [self.bifurcations(de, dr, da_range, degree=degree) for de in des]

    def critical_controls(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                          growth: float = DEFAULT_ATTRACTOR_GROWTH, use_attractors: bool = True,
                          cycles: bool = False) -> list[dict]:
        """Critical aileron values, one dict per side: :func:`critical_controls`."""
        return critical_controls(self.airplane, de, dr, da_range, degree, growth, use_attractors, cycles)

    def cycles(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> AirplaneCycles:
        """Families of periodic orbits from every Hopf point in ``da_range`` (rad): :func:`pss.core.cycles.families.predictor_cycles`."""
        return predictor_cycles(self, de, dr, da_range, degree)

    def stable_cycles(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> list:
        """Stable periodic orbits at controls (rad), each (5, m): :func:`pss.core.cycles.families.predictor_stable_cycles`."""
        return predictor_stable_cycles(self, da, de, dr, degree)

    def grid(self, da, de, dr: float = 0.0, *, degree: int = 5, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> dict:
        """Every solution on the grid da x de (rad): :func:`solve_grid`."""
        return solve_grid(self.airplane, da, de, dr, degree, growth)

    def labels(self, de: float, dr: float, *, degree: int = 5) -> dict:
        """Segment -> numeral of the traced curve, numbered over |da| <= LABEL_DA (:mod:`pss.core.labels`)."""
        return _labels(self.airplane, float(de), float(dr), int(degree))

    def naming_degrees(self, degree: int) -> tuple[int, ...]:
        """Only the degree asked for: there is no Q whose roots would add branches."""
        return (degree,)


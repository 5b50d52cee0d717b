"""Limit cycles of the gravity-free equations: families of periodic orbits from every Hopf point.

The gravity-free rates (A1)-(A5) (:func:`pss.core.model.appendix_a.rates5`) have the PSS states as their
equilibria; where a branch of them has a Hopf point (:mod:`pss.core.polynomial.bifurcations`), a family of
periodic orbits is born. This module continues each family in the aileron da by orthogonal
collocation with an integral phase condition and pseudo-arclength steps, the period an unknown
(:mod:`pss.core.cycles.collocation`), starting from the Hopf point's eigenvector with a small
amplitude, and reports along it:

- every orbit: da, period, the range of p, its Floquet multipliers (from the collocation system),
  ``stable`` (every nontrivial multiplier inside the unit circle) and the distance of the trivial
  multiplier from 1 (the self-test of each orbit);
- events, each located by a secant (Illinois) iteration on its test function along the arclength:
  ``fold`` (the da-component of the tangent changes sign), ``period_doubling`` (det(M + I) changes
  sign: a multiplier through -1), ``torus`` (prod_{i<j} (mu_i mu_j - 1) over the nontrivial
  multipliers changes sign with a complex pair on the unit circle), and ``end`` with its reason:
  ``range`` (da reaches an end of the range: the orbit there is solved with da fixed), ``hopf``
  (the amplitude returns to zero: the secant root of amplitude^2 in da, matched to a Hopf point),
  ``homoclinic`` (the period grows past :data:`T_BLOWUP` times the Hopf period), ``budget`` (the
  step or time budget is spent) or ``no_convergence`` (the step size fell below its minimum).

:func:`first_lyapunov` gives the first Lyapunov coefficient at a Hopf point by the multilinear
formula (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., Eq. (3.20)), with the second
and third derivatives of the rates by central differences of the analytic (complex) extension.

Steps: pseudo-arclength with step control (longer after a quick convergence, shorter after a slow
one, halved after a failure, a tangent that turns by more than 60 deg or a corrector that falls
onto the equilibrium); the corrector is a chord iteration on the previous point's factorisation,
refreshed where it contracts slowly, with a final Newton step. A step that takes the
orbit through zero amplitude (onto the same family half a period later) is a return to a Hopf point.

Mesh. Each family starts on a uniform mesh of :data:`NTST` intervals; after each accepted step the
mesh is adapted to the last orbit as in AUTO (:meth:`pss.core.cycles.collocation.Mesh.adapted`:
interval widths equidistributing the (ncol+1)-th derivative estimated from the jumps of the
ncol-th derivatives), where the error indicator is far from equidistributed, and it grows up to
:data:`NTST_MAX` intervals as the orbit sharpens toward a homoclinic one; a failed step adapts
first and retries. Each orbit carries its own mesh (quadrature, transition matrices, sampling).

Limits. Near a homoclinic orbit the trivial multiplier's distance from 1 is about the largest
multiplier times the relative collocation error of one interval (the monodromy's norm amplifies
the error of the transition matrices; measured on C, degree 9: the ratio of the two is 1-15), so
the self-test (:data:`TRIVIAL_TOL`) fails where the largest multiplier exceeds ~1e4-1e6 whatever
the mesh. That is the discretisation's error, not rounding: the multipliers are computed without
forming the monodromy product (:func:`pss.core.cycles.collocation.periodic_eig`), and the trivial
one's distance from 1 equals that of the exact product of the same transition matrices (600-bit
arithmetic, tests/core/cycles/test_floquet.py); :func:`flow_residual` is the same identity checked interval by
interval, without the amplification (each orbit's ``flow_residual``). Orbits failing the self-test
get no period-doubling or torus events, and their ``stable`` is not claimed (they are all unstable
by a wide margin in the standard cases). Rates that are not smooth in the state (tabulated
derivatives, interpolated piecewise) break the high order of the collocation and the complex-step
derivatives: their orbits fail the self-test sooner.

Units: states (p, q, r rad/s; dalpha, beta rad), da rad, time and period s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field as dc_field

import numpy as np
import scipy.sparse.linalg as spla

from ..model.airplane import Airplane
from ..model.appendix_a import rates5
from .collocation import Field, Mesh, Point, System, Tangent, floquet, transition_matrices, unpack
from ..model.stability import qr_factor

#: Collocation mesh: intervals and Gauss points per interval at the start of a family (AUTO's
#: defaults are 20 and 4); the mesh is adapted and may grow along the family (:data:`NTST_MAX`).
NTST = 60
NCOL = 4
#: A family ends as homoclinic when its period exceeds this multiple of the Hopf period (the
#: approach to a homoclinic orbit: da converges exponentially in T, so the last orbit's da is the
#: homoclinic da to far better than the step).
T_BLOWUP = 8.0
#: Mesh adaptation: after each accepted step the mesh is moved to equidistribute the last orbit's
#: collocation error (:meth:`Mesh.adapted`) where its largest interval indicator exceeds this
#: multiple of their mean, and after a failed step where it exceeds ADAPT_RATIO_FAILED.
ADAPT = True
ADAPT_RATIO = 2.0
#: The mesh grows (in steps of 10 intervals, up to NTST_MAX) where the last orbit's flow residual
#: (:func:`flow_residual`, the relative collocation error of one interval) exceeds FLOW_GOAL: to the
#: intervals that bring it to FLOW_GOAL at the measured order h^6 (C, degree 9: 1.6e-10 with 60
#: intervals, 2.0e-12 with 120). Orbits near a Hopf point are at 1e-13-1e-11 with 60.
FLOW_GOAL = 1e-8
NTST_MAX = 120
ADAPT_RATIO_FAILED = 1.2
#: The Floquet self-test: an orbit whose trivial multiplier is farther than this from 1 has
#: multipliers too inaccurate to locate period-doubling or torus events by (they are skipped there).
TRIVIAL_TOL = 1e-6
#: Step and time budgets of one family.
MAX_STEPS = 400
TIME_BUDGET_S = 20.0
#: Pseudo-arclength step sizes (the weighted L2 norm of (x, T, da), rad/s, rad, s).
DS0, DS_MIN, DS_MAX = 0.01, 1e-6, 0.2
#: Weight of the period in the arclength norm, times 1/T_Hopf^2 (smaller: longer steps in T as the
#: period grows toward a homoclinic orbit).
T_WEIGHT = 0.1
#: Relative tolerance of the event location along the arclength.
EVENT_TOL = 1e-9
#: A fold is located where the da-component of the unit tangent is below this (its rounding
#: level: the tangent's components are of order one and solved to machine precision).
FOLD_NOISE = 1e-15


def airplane_field(ap: Airplane, de: float, dr: float, degree: int = 5) -> Field:
    """The gravity-free rates (A1)-(A5) as a :class:`Field` in the state (p, q, r, dalpha, beta)
    with the aileron da (rad) as parameter; degree 5 drops the q r term (as the PSS degree does)."""
    qr = qr_factor(degree)

    def f(X, da):
        p, q, r, dalpha, beta = X
        return np.array(rates5(ap, p, q, r, dalpha, beta, da, de, dr, qr))

    return Field(f, 5)


# --- the first Lyapunov coefficient ----------------------------------------------------------
def _quotients(field: Field, x, lam, h, d2_dirs, d3_dirs):
    """The central difference quotients D^2 f(x)[u, u] (second difference) for each u of
    ``d2_dirs`` and D^3 f(x)[u, u, u] (third difference) for each of ``d3_dirs``, step ``h`` (u may
    be complex: the analytic extension), from one vectorised evaluation of the field: every point
    x + s h u once (the field is evaluated column by column, so each value is what an evaluation
    of its own gives; a third difference's points at s = +-1 are its direction's second-difference
    points, or evaluated with them)."""
    X = x[:, None]
    U = np.column_stack(d2_dirs + d3_dirs)
    V = np.column_stack(d3_dirs) if d3_dirs else np.zeros((len(x), 0), complex)
    cols = np.concatenate([X + 0j, X + h * U, X - h * U, X + (2 * h) * V, X - (2 * h) * V], axis=1)
    F = field(cols, lam)
    m, k = len(d2_dirs) + len(d3_dirs), len(d3_dirs)
    F0, Fp, Fm = F[:, 0], F[:, 1:1 + m], F[:, 1 + m:1 + 2 * m]
    F2p, F2m = F[:, 1 + 2 * m:1 + 2 * m + k], F[:, 1 + 2 * m + k:]
    d2 = [(Fp[:, j] - 2 * F0 + Fm[:, j]) / h ** 2 for j in range(len(d2_dirs))]
    d3 = [(F2p[:, j] - 2 * Fp[:, len(d2_dirs) + j] + 2 * Fm[:, len(d2_dirs) + j] - F2m[:, j]) / (2 * h ** 3)
          for j in range(k)]
    return d2, d3


def first_lyapunov(field: Field, x0: np.ndarray, lam: float, omega: float, h: float = 1e-3) -> float:
    """The first Lyapunov coefficient l1 at a Hopf point (x0, lam) with frequency ``omega`` (rad/s).

    Kuznetsov (Elements of Applied Bifurcation Theory, 3rd ed., Eq. (3.20)):

        l1 = Re[<p, C(q, q, qbar)> - 2 <p, B(q, A^-1 B(q, qbar))>
                + <p, B(qbar, (2 i omega - A)^-1 B(q, q))>] / (2 omega)

    with A q = i omega q, A^T p = -i omega p, <p, q> = pbar . q = 1. l1 < 0: supercritical (stable
    small cycles where the equilibrium is unstable), l1 > 0: subcritical. Units 1/s per (state
    unit)^2 for |q| = 1. The derivatives are central differences of step ``h`` times |q| = 1
    (exact for quadratic rates, such as those of linear aerodynamics, up to rounding ~eps/h^2):
    B(u, v) = (D^2 f [u + v] - D^2 f [u - v]) / 4 and C(u, u, v) = (D^3 f [u + v] - D^3 f [u - v]
    - 2 D^3 f [v]) / 6 by polarisation, their evaluations of the field in two vectorised calls
    (:func:`_quotients`).
    """
    x0 = np.asarray(x0, float)
    n = len(x0)
    A = field.jac_at(x0, lam)
    w, V = np.linalg.eig(A)
    k = int(np.argmin(np.abs(w - 1j * omega)))
    q = V[:, k] / np.linalg.norm(V[:, k])
    wl, W = np.linalg.eig(A.T)
    kp = int(np.argmin(np.abs(wl + 1j * omega)))
    p = W[:, kp]
    p = p / np.conj(np.vdot(p, q))
    qb = np.conj(q)
    (s1, s2, s3, s4), (t1, t2, t3) = _quotients(field, x0, lam, h, [q + qb, q - qb, q + q, q - q],
                                                [q + qb, q - qb, qb])
    Bqqb = ((s1 - s2) / 4).real  # B(q, qbar), real for real f
    Bqq = (s3 - s4) / 4  # B(q, q)
    C = (t1 - t2 - 2 * t3) / 6  # C(q, q, qbar)
    a = np.linalg.solve(A, Bqqb)
    b = np.linalg.solve(2j * omega * np.eye(n) - A, Bqq)
    (r1, r2, r3, r4), _ = _quotients(field, x0, lam, h, [q + (a + 0j), q - (a + 0j), qb + b, qb - b], [])
    val = np.vdot(p, C) - 2 * np.vdot(p, (r1 - r2) / 4) + np.vdot(p, (r3 - r4) / 4)
    return float(val.real / (2 * omega))


# --- one family ---------------------------------------------------------------------------------
@dataclass
class Orbit:
    """One periodic orbit: parameter, period (s), node values, multipliers (trivial one removed)."""

    lam: float
    T: float
    X: np.ndarray
    multipliers: np.ndarray
    trivial_dev: float
    amplitude: float
    stable: bool
    p_min: float
    p_max: float
    x_min: np.ndarray | None = None  # (n,) the smallest value of each state along the orbit
    x_max: np.ndarray | None = None
    mesh: Mesh | None = None  # the collocation mesh of X (each orbit carries its own)
    flow_residual: float = float("nan")  # :func:`flow_residual`

    @property
    def floquet_max_abs(self) -> float:
        return float(np.max(np.abs(self.multipliers))) if len(self.multipliers) else float("nan")


@dataclass
class Event:
    """An event along a family: ``kind`` fold | period_doubling | torus | end; ``reason`` for an end;
    the orbit there (node values X, multipliers) where one was computed."""

    kind: str
    lam: float
    T: float
    reason: str = ""
    X: np.ndarray | None = None
    multipliers: np.ndarray | None = None


@dataclass
class Family:
    """A family of periodic orbits from one Hopf point (lam_h, omega_h), in order along it."""

    lam_h: float
    omega_h: float
    orbits: list = dc_field(default_factory=list)
    events: list = dc_field(default_factory=list)
    steps: int = 0
    seconds: float = 0.0
    remeshes: int = 0


class _State:
    """A converged point on the family with its tangent, Floquet data and test functions."""

    def __init__(self, sysm: System, u, lu, Jg, T, prev_t: Tangent | None):
        self.u = u
        self.lu = lu
        self.mesh = sysm.mesh
        self.pt = unpack(sysm.mesh, u)
        self.t = sysm.tangent(lu, prev_t)
        x0 = self.pt.X[0]
        flow0 = sysm.field(x0[:, None], self.pt.lam)[:, 0]
        Mj = transition_matrices(sysm.mesh, Jg, T)
        mu, k = floquet(Mj, flow0)
        self.trivial_dev = float(abs(mu[k] - 1))
        self._Mj, self._field = Mj, sysm.field  # for the flow residual of an orbit kept
        self.mu = np.delete(mu, k)
        m = sysm.mesh
        dev = self.pt.X - np.mean(self.pt.X, axis=0)
        self.amp = float(np.sqrt(max(m.ip(dev, dev), 0.0)))
        self.stable = bool(np.all(np.abs(self.mu) < 1.0))
        with np.errstate(over="ignore", invalid="ignore"):
            pd_test = float(np.real(np.prod(mu + 1)))
        self.g = {"fold": self.t.lam, "period_doubling": pd_test, "torus": _torus_test(self.mu)}
        self.trusted = self.trivial_dev < TRIVIAL_TOL

    def moved(self, mesh: Mesh, u: np.ndarray, t: Tangent) -> "_State":
        """This state on another mesh (node values ``u`` and tangent ``t`` interpolated onto it),
        without a factorisation there: the next step's corrector starts with a fresh one (as AUTO
        continues after its adaptation). Floquet data and test functions are this orbit's."""
        new = object.__new__(_State)
        new.__dict__.update(self.__dict__)
        new.u, new.lu, new.mesh, new.pt, new.t = u, None, mesh, unpack(mesh, u), t
        new._Mj = None  # the transition matrices were the old mesh's
        return new

    def orbit(self) -> Orbit:
        if self._Mj is None:
            raise RuntimeError("an orbit moved onto a new mesh has no Floquet data of its own")
        x = self.mesh.fine(self.pt.X)  # the collocation polynomials, 16 samples per interval
        return Orbit(self.pt.lam, self.pt.T, self.pt.X, self.mu, self.trivial_dev, self.amp, self.stable,
                     float(x[:, 0].min()), float(x[:, 0].max()), x.min(axis=0), x.max(axis=0), self.mesh,
                     flow_residual(self._field, self.mesh, self.pt.X, self.pt.lam, self._Mj))


def flow_residual(field: Field, mesh: Mesh, X: np.ndarray, lam: float, Mj: np.ndarray) -> float:
    """The largest relative residual max_j |M_j f(x_j) - f(x_{j+1})| / |f(x_{j+1})| of the interval
    transition matrices M_j carrying the vector field from one mesh point to the next.

    Along an exact orbit the linearised flow carries f(x(t)) to f(x(t + s)) exactly (the trivial
    multiplier's eigenvector is f(x(0))), so this is the interval-by-interval form of the trivial
    multiplier's self-test, without the product: it estimates the relative collocation error of one
    interval, where the trivial multiplier's distance from 1 is about that error times the largest
    multiplier (the monodromy's norm) and so grows without bound toward a homoclinic orbit."""
    pts = X[mesh.G[:, 0]]  # the mesh points t_0 ... t_{ntst-1}
    F = field(pts.T, lam).T
    Fn = np.roll(F, -1, axis=0)
    r = np.linalg.norm(np.einsum("jab,jb->ja", Mj, F) - Fn, axis=1) / np.maximum(np.linalg.norm(Fn, axis=1), 1e-300)
    return float(r.max())


def _torus_test(mu: np.ndarray) -> float:
    """prod_{i<j} (mu_i mu_j - 1) over the nontrivial multipliers (real: the set is closed under
    conjugation); zero where a complex pair lies on the unit circle (or at a neutral saddle)."""
    g = 1.0 + 0j
    with np.errstate(over="ignore", invalid="ignore"):
        for i in range(len(mu)):
            for j in range(i + 1, len(mu)):
                g *= mu[i] * mu[j] - 1
    return float(g.real) if np.isfinite(g) else float("nan")


def _has_unit_pair(mu: np.ndarray, tol: float = 1e-4) -> bool:
    return bool(np.any((np.abs(mu.imag) > tol) & (np.abs(np.abs(mu) - 1) < tol)))


class _Continuation:
    def __init__(self, field: Field, mesh: Mesh, wT: float):
        self.sys = System(field, mesh, wT)
        self.mesh = mesh

    def step(self, s: _State, ds: float):
        """The corrector from s along its tangent by ds: a new _State or None."""
        m = self.mesh
        u_pred = s.u + ds * s.t.vector()
        ref = m.deriv_gauss(unpack(m, u_pred).X)
        out = self.sys.newton(u_pred, ref, ("arc", s.u, s.t, ds), lu0=getattr(s, "lu", None))
        if out is None:
            return None, 99
        u, lu, Jg, T, it = out
        return _State(self.sys, u, lu, Jg, T, s.t), it

    def at_lam(self, s: _State, s_new: _State, lam: float):
        """The orbit with the parameter fixed at ``lam`` between two states (linear predictor)."""
        a = (lam - s.pt.lam) / (s_new.pt.lam - s.pt.lam)
        u_pred = (1 - a) * s.u + a * s_new.u
        u_pred[-1] = lam
        ref = self.mesh.deriv_gauss(unpack(self.mesh, u_pred).X)
        out = self.sys.newton(u_pred, ref, ("lam", lam))
        if out is None:
            return None
        u, lu, Jg, T, _ = out
        # the tangent needs the arclength row: one more factorisation with it
        R, Jac, Jg, T = self.sys.assemble(u, ref, ("arc", u, s.t, 0.0))
        return _State(self.sys, u, spla.splu(Jac), Jg, T, s.t)

    def locate(self, s: _State, ds: float, kind: str, new: _State):
        """The zero of test ``kind`` between s (arclength 0) and ``new`` (its step ds), by Illinois.

        Each trial orbit at arclength c from s is the corrector of the same pseudo-arclength
        condition as a step from s by c, predicted by the linear interpolation between the two
        states that bracket c and started with the factorisation of the nearer one (a few chord
        iterations, as the bracket shrinks). The iteration stops when the bracket is below
        :data:`EVENT_TOL` of the step, or a fold's test (the da-component of the unit tangent) is
        below :data:`FOLD_NOISE`, its rounding level."""
        a, b = 0.0, ds
        sa, sb = s, new
        ga, gb = s.g[kind], new.g[kind]
        best = None
        side = 0
        for _ in range(40):
            c = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
            if not (min(a, b) < c < max(a, b)):
                c = 0.5 * (a + b)
            sc = self._at_arclength(s, c, sa, a, sb, b)
            if sc is None:
                return best
            best = sc
            gc = sc.g[kind]
            if gc == 0 or abs(b - a) <= EVENT_TOL * abs(ds) or (kind == "fold" and abs(gc) <= FOLD_NOISE):
                return sc
            if np.sign(gc) == np.sign(gb):
                b, gb, sb = c, gc, sc
                if side == -1:
                    ga /= 2
                side = -1
            else:
                a, ga, sa = c, gc, sc
                if side == 1:
                    gb /= 2
                side = 1
            if abs(b - a) <= EVENT_TOL * abs(ds):
                return sc
        return best

    def _at_arclength(self, s: _State, c: float, sa: _State, a: float, sb: _State, b: float):
        """The orbit at arclength c from s (along s's tangent) between the states sa (at a) and sb
        (at b): predicted by their interpolation, corrected from the nearer one's factorisation."""
        m = self.mesh
        w = (c - a) / (b - a)
        u_pred = (1 - w) * sa.u + w * sb.u
        near = sa if w < 0.5 else sb
        ref = m.deriv_gauss(unpack(m, u_pred).X)
        out = self.sys.newton(u_pred, ref, ("arc", s.u, s.t, c), lu0=getattr(near, "lu", None))
        if out is None:
            return None
        u, lu, Jg, T, _ = out
        return _State(self.sys, u, lu, Jg, T, s.t)


def _remesh(field: Field, cont: _Continuation, s: _State, wT: float, force: bool = False,
            ntst_max: int | None = None):
    """The state s moved onto the mesh that equidistributes its collocation error (AUTO's adaptation),
    with its continuation: (s, cont) on the new mesh, or the given ones where the mesh is already
    near equidistribution (the largest interval indicator below :data:`ADAPT_RATIO` times their
    mean; ``force``: at a failed step, any non-uniformity) or the re-solve fails.

    The orbit and its tangent are interpolated onto the new mesh (:meth:`_State.moved`); the next
    step's corrector solves the new mesh's equations."""
    m = s.mesh
    ind = m.indicator(s.pt.X / max(s.amp, 1e-300))
    ratio = float(ind.max() / ind.mean())
    want = m.ntst
    if ntst_max is not None and ntst_max > m.ntst and s._Mj is not None:
        flow = flow_residual(s._field, m, s.pt.X, s.pt.lam, s._Mj)
        if flow > FLOW_GOAL:  # the error of one interval goes as h^6 (measured): more intervals
            want = int(min(ntst_max, 10 * np.ceil(m.ntst * (flow / FLOW_GOAL) ** (1 / 6) / 10)))
    if want == m.ntst and ratio < (ADAPT_RATIO_FAILED if force else ADAPT_RATIO):
        return s, cont
    new_mesh = m.adapted(s.pt.X, ntst=want)
    X = m.transfer(s.pt.X, new_mesh)
    t = Tangent(m.transfer(s.t.X, new_mesh), s.t.T, s.t.lam)
    t = Tangent(t.X, t.T, t.lam)
    c2 = _Continuation(field, new_mesh, wT)
    scale = 1.0 / np.sqrt(c2.sys.norm2(t))
    t = Tangent(t.X * scale, t.T * scale, t.lam * scale)
    return s.moved(new_mesh, Point(X, s.pt.T, s.pt.lam).vector(), t), c2


def continue_family(field: Field, x_h: np.ndarray, lam_h: float, omega: float, lam_range: tuple,
                    hopf_lams=(), *, ntst: int | None = None, ncol: int = NCOL, ds0: float = DS0,
                    ds_max: float | None = None, max_steps: int = MAX_STEPS,
                    time_budget: float = TIME_BUDGET_S, adapt: bool | None = None,
                    ntst_max: int | None = None) -> Family:
    """Continue the family of periodic orbits born at the Hopf point (x_h, lam_h) of frequency omega.

    Parameters
    ----------
    field : Field
        The vector field, parameter lam.
    x_h : ndarray (n,)
        The equilibrium at the Hopf point, lam_h its parameter, omega (rad/s) the pair's frequency.
    lam_range : (lo, hi)
        The family ends where lam leaves it.
    hopf_lams : sequence of float
        The other Hopf points' parameters (to name a family's return to one).

    Returns
    -------
    Family
        Orbits in order from the Hopf point, and events (the last one an ``end``).
    """
    t0 = time.process_time()
    ntst = NTST if ntst is None else ntst
    adapt = ADAPT if adapt is None else adapt
    ds_max = DS_MAX if ds_max is None else ds_max
    n = field.n
    mesh = Mesh(ntst, ncol, n)
    T0 = 2 * np.pi / omega
    wT = T_WEIGHT / T0 ** 2
    fam = Family(float(lam_h), float(omega))
    cont = _Continuation(field, mesh, wT)
    A = field.jac_at(x_h, lam_h)
    w, V = np.linalg.eig(A)
    v = V[:, int(np.argmin(np.abs(w - 1j * omega)))]
    Phi = np.real(v[None, :] * np.exp(2j * np.pi * mesh.tau)[:, None])
    Phi /= np.sqrt(mesh.ip(Phi, Phi))
    X0 = np.tile(np.asarray(x_h, float), (mesh.nn, 1))
    lo, hi = lam_range

    class _Start:  # the stationary solution at the Hopf point, tangent along the eigenvector
        pass

    s = _Start()
    s.u = Point(X0, T0, float(lam_h)).vector()
    s.pt = unpack(mesh, s.u)
    s.t = Tangent(Phi, 0.0, 0.0)
    s.g = {}
    ds = ds0
    amp_seen = 0.0
    history = []
    remeshed = False
    ntst_max = NTST_MAX if ntst_max is None else ntst_max
    while True:
        if fam.steps >= max_steps or time.process_time() - t0 > time_budget:
            last = history[-1] if history else None
            fam.events.append(Event("end", last.pt.lam if last else lam_h, last.pt.T if last else T0,
                                    f"budget ({fam.steps} steps, {time.process_time() - t0:.1f} s)"))
            break
        new, it = cont.step(s, ds)
        fam.steps += 1
        if new is None or (isinstance(s, _State) and (_turned(cont.sys, s, new) or _collapsed(s, new, ds))):
            if adapt and isinstance(s, _State) and not remeshed:
                # the corrector struggles: adapt the mesh to the last orbit first, then the same step
                s2, cont2 = _remesh(field, cont, s, wT, True, ntst_max)
                remeshed = True
                if s2 is not s:
                    s, cont = s2, cont2
                    fam.remeshes += 1
                    continue
            ds /= 2
            if ds < DS_MIN:
                last = history[-1] if history else None
                T_last = last.pt.T if last else T0
                reason = ("homoclinic (period blow-up, T = %.3g s)" % T_last if T_last > 5 * T0 and _growing(history)
                          else "no_convergence (step below %g)" % DS_MIN)
                fam.events.append(Event("end", last.pt.lam if last else lam_h, T_last, reason))
                break
            continue
        if isinstance(s, _State) and _through_zero(cont.mesh, s, new):
            # the step went through zero amplitude (an equilibrium: a Hopf point) and back onto the
            # same family half a period later (where da turns, as it is quadratic in the amplitude)
            fam.events.append(_hopf_end(s, new, hopf_lams))
            break
        # events between s and new
        if isinstance(s, _State):
            for kind in ("fold", "period_doubling", "torus"):
                if kind != "fold" and not (s.trusted and new.trusted):
                    continue
                g0, g1 = s.g[kind], new.g[kind]
                if np.isfinite(g0) and np.isfinite(g1) and g0 != 0 and np.sign(g1) != np.sign(g0):
                    e = cont.locate(s, ds, kind, new)
                    if e is None or (kind != "fold" and not e.trusted):
                        continue
                    if kind == "torus" and not _has_unit_pair(e.mu):
                        continue  # a neutral saddle (mu_i mu_j = 1 with real multipliers): no bifurcation
                    fam.events.append(Event(kind, e.pt.lam, e.pt.T, "", e.pt.X, e.mu))
        if not lo <= new.pt.lam <= hi:
            bound = hi if new.pt.lam > hi else lo
            e = cont.at_lam(s, new, bound) if isinstance(s, _State) else None
            if e is not None:
                fam.orbits.append(e.orbit())
                fam.events.append(Event("end", e.pt.lam, e.pt.T, "range"))
            else:
                fam.events.append(Event("end", bound, new.pt.T, "range"))
            break
        fam.orbits.append(new.orbit())
        history.append(new)
        amp_seen = max(amp_seen, new.amp)
        if new.pt.T > T_BLOWUP * T0:
            fam.events.append(Event("end", new.pt.lam, new.pt.T, "homoclinic (period blow-up)"))
            break
        if amp_seen > 20 * ds0 and new.amp < 0.5 * ds0 and isinstance(s, _State):
            fam.events.append(_hopf_end(s, new, hopf_lams))
            break
        # iterations counted as the chord's (about twice Newton's for the same contraction); a step
        # from an orbit just moved onto a new mesh counts Newton's (no factorisation to chord on):
        # its length is kept
        if getattr(s, "lu", True) is not None:
            ds = min(ds * (1.5 if it <= 7 else 1.0 if it <= 10 else 0.5), ds_max)
        s = new
        remeshed = False
        if adapt:
            s2, cont2 = _remesh(field, cont, s, wT, False, ntst_max)
            if s2 is not s:
                s, cont = s2, cont2
                fam.remeshes += 1
                remeshed = True
    _drop_flat_folds(fam)
    fam.seconds = time.process_time() - t0
    return fam


#: At a homoclinic end, a fold whose da is within this (rad) of the end's is rounding, not a fold:
#: da converges exponentially as the period grows and is flat there to rounding (on the adapted
#: mesh the sign changes of the tangent's da-component at 6-8 Hopf periods lie 1e-16-1e-13 rad from
#: the end's da and are not reproduced on a finer mesh).
FLAT_FOLD_DA = 1e-10


def _drop_flat_folds(fam: Family) -> None:
    """Remove the folds of a family ending homoclinic that lie within :data:`FLAT_FOLD_DA` of the
    end's da (the family is flat in da there to rounding)."""
    end = fam.events[-1] if fam.events else None
    if end is None or not end.reason.startswith("homoclinic"):
        return
    fam.events = [e for e in fam.events if not (e.kind == "fold" and abs(e.lam - end.lam) < FLAT_FOLD_DA)]


def _turned(sysm: System, s: _State, new: _State, cos_min: float = 0.5) -> bool:
    """Whether the unit tangent turned by more than acos(cos_min) in one step (the corrector may
    have jumped to another family): the step is then retried shorter."""
    a, b = s.t, new.t
    c = sysm.mesh.ip(a.X, b.X) + sysm.wT * a.T * b.T + a.lam * b.lam
    return bool(c < cos_min)


def _collapsed(s: _State, new: _State, ds: float) -> bool:
    """Whether the corrector left the family for the equilibrium (zero amplitude to rounding,
    from an orbit of finite amplitude): the step overshot a Hopf point and is retried shorter, so
    that the family's return to it is seen from orbits on the family."""
    return bool(new.amp < 1e-6 * min(s.amp, ds) and s.amp > 1e-3 * ds)


def _growing(history) -> bool:
    return len(history) >= 3 and history[-1].pt.T > history[-2].pt.T > history[-3].pt.T


def _through_zero(mesh: Mesh, s: _State, new: _State) -> bool:
    """Whether the orbit's deviation from its mean changed sign between s and new (opposite
    profiles: the corrector passed through an equilibrium)."""
    ds_, dn = s.pt.X - s.pt.X.mean(axis=0), new.pt.X - new.pt.X.mean(axis=0)
    return mesh.ip(ds_, dn) < 0


#: A family's return to zero amplitude is named after a listed Hopf point within this da (rad).
HOPF_MATCH = 1e-3


def _hopf_end(s: _State, new: _State, hopf_lams) -> Event:
    """The end of a family at zero amplitude, at the secant root of amplitude^2 in lam, named after
    the nearest listed Hopf point within :data:`HOPF_MATCH` (whose lam it then reports)."""
    lam_end = _amp_root(s, new)
    near = [lh for lh in hopf_lams if abs(lh - lam_end) < HOPF_MATCH]
    if near:
        return Event("end", float(min(near, key=lambda lh: abs(lh - lam_end))), new.pt.T, "hopf")
    return Event("end", float(lam_end), new.pt.T, "hopf (not a listed Hopf point)")


def _amp_root(s: _State, new: _State) -> float:
    """Where amplitude^2 (linear in lam near a Hopf point) reaches 0, by the secant through s and new."""
    a0, a1 = s.amp ** 2, new.amp ** 2
    if a1 == a0:
        return new.pt.lam
    return float(new.pt.lam - a1 * (new.pt.lam - s.pt.lam) / (a1 - a0))


# --- every family of an airplane --------------------------------------------------------------
@dataclass
class HopfStart:
    """A Hopf point of the gravity-free equations: da (rad), state x (p, q, r, dalpha, beta),
    frequency omega (rad/s), its branch segment, and the first Lyapunov coefficient l1."""

    da: float
    x: np.ndarray
    omega: float
    segment: int
    l1: float


@dataclass
class AirplaneCycles:
    """The families of periodic orbits from every Hopf point in an aileron range (rad).

    ``families[i]`` is the family of ``hopf[i]``: a family that joins two Hopf points is computed
    once, from the first, and is the same object for both (its ``lam_h`` is the first's).
    ``reason`` says why there are none (empty ``families``)."""

    hopf: list
    families: list
    reason: str = ""
    field: Field | None = None


def airplane_cycles(ap: Airplane, de: float, dr: float, da_range: tuple, degree: int = 5, *, hopf: dict,
                    ntst: int | None = None, max_steps: int = MAX_STEPS,
                    time_budget: float = TIME_BUDGET_S) -> AirplaneCycles:
    """Continue the family of periodic orbits from every Hopf point of ``hopf`` with da in
    ``da_range`` (rad), in the gravity-free equations of the same degree (5: no q r term), each
    within ``da_range``; with each Hopf point's first Lyapunov coefficient. A family that ends at
    another Hopf point is not computed again from that one.

    Parameters
    ----------
    ap : Airplane
    de, dr : float
        Elevator and rudder, rad.
    da_range : (lo, hi)
        Aileron range, rad.
    degree : int
        5 (no q r term) or 9.
    hopf : dict
        The predictor's Hopf points (``predictor_for(ap).bifurcations(...).hopf``: arrays da, p, q, r,
        dalpha, beta, omega, segment); :meth:`Predictor.cycles` passes them.

    Returns
    -------
    AirplaneCycles
    """
    lo, hi = float(da_range[0]), float(da_range[1])
    h = hopf
    field = airplane_field(ap, de, dr, degree)
    starts = []
    for k in range(len(h["da"])):
        if not lo <= float(h["da"][k]) <= hi:
            continue
        x = np.array([h["p"][k], h["q"][k], h["r"][k], h["dalpha"][k], h["beta"][k]], float)
        lam, om = float(h["da"][k]), float(h["omega"][k])
        starts.append(HopfStart(lam, x, om, int(h["segment"][k]), first_lyapunov(field, x, lam, om)))
    if not starts:
        return AirplaneCycles([], [], f"no Hopf point with da in [{np.degrees(lo):g}, {np.degrees(hi):g}] deg")
    fams: list = []
    for st in starts:
        # a family that ended at this Hopf point is this point's family too (traversed the other way)
        same = [f for f in fams if f.events and f.events[-1].reason == "hopf" and f.events[-1].lam == st.da]
        fams.append(same[0] if same else continue_family(
            field, st.x, st.da, st.omega, (lo, hi), [o.da for o in starts if o is not st], ntst=ntst,
            max_steps=max_steps, time_budget=time_budget))
    return AirplaneCycles(starts, fams, "", field)


_CYCLES_CACHE: dict = {}
_CPU = [0.0]


def cpu_seconds() -> float:
    """CPU seconds this process has spent computing families in :func:`cycles_cached` (its misses)."""
    return _CPU[0]


def cycles_cached(ap: Airplane, de: float, dr: float, da_range: tuple, degree: int, hopf_fn,
                  time_budget: float = TIME_BUDGET_S) -> AirplaneCycles:
    """:func:`airplane_cycles` memoised per airplane (object identity, the object kept beside the
    value), controls, range, degree and time budget (at most 32 entries): the critical controls and
    the campaign's cycles table of one setting share one computation.

    ``hopf_fn()`` gives the predictor's Hopf points (called only on a miss); ``time_budget``: CPU s
    per family."""
    key = (id(ap), round(float(de), 10), round(float(dr), 10), round(float(da_range[0]), 10),
           round(float(da_range[1]), 10), int(degree), float(time_budget))
    hit = _CYCLES_CACHE.get(key)
    if hit is not None and hit[0] is ap:
        return hit[1]
    t0 = time.process_time()
    val = airplane_cycles(ap, de, dr, da_range, degree, hopf=hopf_fn(), time_budget=time_budget)
    _CPU[0] += time.process_time() - t0
    if len(_CYCLES_CACHE) >= 32:
        _CYCLES_CACHE.pop(next(iter(_CYCLES_CACHE)))
    _CYCLES_CACHE[key] = (ap, val)
    return val


# --- critical controls from a Hopf point of the basic branch ---------------------------------
#: A fold of cycles within this da (rad) of a homoclinic end is part of the approach to the
#: homoclinic orbit (da oscillates about its value as the period grows), not a fold of its own.
HOMOCLINIC_DA_TOL = 1e-4

#: The keys :func:`hopf_controls` adds to a row of critical controls (rad, rad/s, 1/s).
HOPF_KEYS = ("hopf_da", "hopf_p", "hopf_l1", "hopf_kind", "cycle_da", "cycle_kind")


def basic_hopf(hopf: dict, points: dict, basic_segment, side: int, limit_da: float):
    """The index (in ``hopf``) of the Hopf point where the basic branch first loses stability on one
    side (+1: da > 0), before ``limit_da`` (its fold, NaN: none), or None.

    A Hopf point of the basic segment is a loss of stability when the basic branch is stable at the
    sample of ``points`` next to it on the side of da = 0 (a pair crossing into the right half-plane
    as |da| grows); the first such point from da = 0."""
    if basic_segment is None or not len(hopf["da"]):
        return None
    lim = abs(limit_da) if np.isfinite(limit_da) else np.inf
    seg = np.asarray(points["segment"])
    b = seg == basic_segment
    da_b = np.asarray(points["da"])[b]
    st_b = np.asarray(points["stable"])[b]
    cands = [k for k in range(len(hopf["da"])) if int(hopf["segment"][k]) == basic_segment
             and side * float(hopf["da"][k]) > 0 and abs(float(hopf["da"][k])) < lim]
    for k in sorted(cands, key=lambda k: abs(float(hopf["da"][k]))):
        dk = float(hopf["da"][k])
        inside = (side * da_b >= 0) & (side * da_b < side * dk)
        if np.any(inside):
            i = np.flatnonzero(inside)[np.argmax(side * da_b[inside])]
            if bool(st_b[i]):
                return k
    return None


def cycle_end(fam: Family, subcritical: bool) -> tuple[float, str]:
    """(da rad, kind) of the cycle family from a basic Hopf point that bounds the basic state's fate.

    Subcritical (``subcritical``): where the unstable cycle that bounds the basic state's basin is
    born, the point of the family nearest da = 0 (smallest |da|): a ``fold`` of cycles there, or the
    family's ``homoclinic`` end (a fold within :data:`HOMOCLINIC_DA_TOL` of it belongs to the end);
    otherwise the end's reason (``range``, ``hopf``, ``budget``, ``no_convergence``) with NaN.
    Supercritical: where the stable cycle born there first stops being stable or ends (the first
    ``fold``, ``period_doubling`` or ``torus`` event, or a ``homoclinic`` end); a family that stays
    stable to the range's end gives (NaN, "range")."""
    end = fam.events[-1] if fam.events else None
    end_kind = end.reason.split(" ")[0] if end is not None else "no_convergence"
    homoclinic = end_kind == "homoclinic"
    if subcritical:
        cand = [(abs(o.lam), o.lam) for o in fam.orbits]
        cand += [(abs(e.lam), e.lam) for e in fam.events if e.kind == "fold"]
        if homoclinic:
            cand.append((abs(end.lam), end.lam))
        if not cand or not (homoclinic or any(e.kind == "fold" for e in fam.events)):
            return float("nan"), end_kind
        da = min(cand)[1]
        if homoclinic and abs(da - end.lam) <= HOMOCLINIC_DA_TOL:
            return float(end.lam), "homoclinic"
        folds = [e.lam for e in fam.events if e.kind == "fold" and abs(e.lam - da) <= HOMOCLINIC_DA_TOL]
        if folds:
            return float(folds[0]), "fold"
        return float("nan"), end_kind
    for e in fam.events:
        if e.kind in ("fold", "period_doubling", "torus"):
            return float(e.lam), e.kind
    if homoclinic:
        return float(end.lam), "homoclinic"
    return float("nan"), end_kind


def hopf_controls(ap: Airplane, de: float, dr: float, da_range: tuple, degree: int, bs, rows: list,
                  cycles: bool = False) -> list:
    """Add the Hopf point where the basic branch loses stability to each row of critical controls.

    Keys (:data:`HOPF_KEYS`): ``hopf_da`` (rad), ``hopf_p`` (rad/s) of the first Hopf point of the
    basic branch on the row's side at which it loses stability (:func:`basic_hopf`), before its fold
    ``basic_fold_da``; ``hopf_l1`` its first Lyapunov coefficient and ``hopf_kind``
    ("subcritical": l1 > 0, "supercritical", "none" without a Hopf point); with ``cycles``, the family
    of periodic orbits born there continued on that side of the range (:func:`cycle_end`):
    ``cycle_da``, ``cycle_kind``; without ``cycles`` these are NaN and "not computed" (NaN and "none"
    without a Hopf point).

    Parameters
    ----------
    ap, de, dr, da_range, degree : as :func:`pss.core.polynomial.critical.critical_controls` (rad).
    bs : the predictor's branch set (``hopf``, ``points`` with segment, da, stable; ``curve.basic_segment``).
    rows : one dict per side (``side``, ``basic_fold_da``), updated in place.
    cycles : bool
        Continue the family from a Hopf point found (one family per side).

    Returns
    -------
    list
        ``rows``.
    """
    field = None
    basic = bs.curve.basic_segment
    lo, hi = float(da_range[0]), float(da_range[1])
    for row in rows:
        side = int(row["side"])
        row.update(hopf_da=np.nan, hopf_p=np.nan, hopf_l1=np.nan, hopf_kind="none", cycle_da=np.nan,
                   cycle_kind="none")
        k = basic_hopf(bs.hopf, bs.points, basic, side, float(row.get("basic_fold_da", np.nan)))
        if k is None:
            continue
        h = bs.hopf
        field = field or airplane_field(ap, de, dr, degree)
        x = np.array([h["p"][k], h["q"][k], h["r"][k], h["dalpha"][k], h["beta"][k]], float)
        lam, om = float(h["da"][k]), float(h["omega"][k])
        l1 = first_lyapunov(field, x, lam, om)
        row.update(hopf_da=lam, hopf_p=float(x[0]), hopf_l1=l1, hopf_kind="subcritical" if l1 > 0 else "supercritical")
        if not cycles:
            row.update(cycle_kind="not computed")
            continue
        rng = (max(lo, 0.0), hi) if side > 0 else (lo, min(hi, 0.0))
        ac = cycles_cached(ap, de, dr, rng, degree, lambda: bs.hopf)
        fam = next((f for st, f in zip(ac.hopf, ac.families) if st.da == lam), None)
        if fam is None:
            row.update(cycle_kind="no_convergence")
            continue
        row.update(zip(("cycle_da", "cycle_kind"), cycle_end(fam, l1 > 0)))
    return rows


# --- stable orbits at one aileron, for the jump rule's references -------------------------
def stable_orbits_at(ac: AirplaneCycles, da: float, samples: int = 1) -> list:
    """The stable periodic orbits of the families of ``ac`` at aileron ``da`` (rad).

    Between two consecutive computed orbits of a family that are both stable and bracket ``da``, the
    orbit at ``da`` is their linear interpolation on the collocation mesh (consecutive orbits share
    the phase of the integral phase condition) polished by Newton's method with da fixed (the
    interpolation where Newton fails). Returns a list of (n, m) arrays: the orbit at ``samples * ncol``
    equally spaced points per interval of its own mesh (adapted: the samples are densest where the orbit moves
    fastest), states (p, q, r, dalpha, beta) in rows; the period is not needed."""
    out = []
    seen = set()
    for st, fam in zip(ac.hopf, ac.families):
        if id(fam) in seen or not fam.orbits:
            continue
        seen.add(id(fam))
        orbs = fam.orbits
        n = orbs[0].X.shape[1]
        for a, b in zip(orbs[:-1], orbs[1:]):
            if not (a.stable and b.stable and a.trivial_dev < TRIVIAL_TOL and b.trivial_dev < TRIVIAL_TOL):
                continue
            if not min(a.lam, b.lam) <= da <= max(a.lam, b.lam) or a.lam == b.lam:
                continue
            # each orbit carries its mesh: the interpolation and the polish on a's (b's orbit moved
            # onto it where the mesh was adapted between them)
            mesh = a.mesh if a.mesh is not None else Mesh(a.X.shape[0] // NCOL, NCOL, n)
            Xb = b.X if (b.mesh is None or b.mesh is a.mesh) else b.mesh.transfer(b.X, mesh)
            w = (da - a.lam) / (b.lam - a.lam)
            X = (1 - w) * a.X + w * Xb
            T = (1 - w) * a.T + w * b.T
            field = ac.field
            if field is not None:
                res = System(field, mesh).newton(Point(X, T, float(da)).vector(), mesh.deriv_gauss(X), ("lam", float(da)))
                if res is not None:
                    pt = unpack(mesh, res[0])
                    X = pt.X
            out.append(mesh.fine(X, samples).T)
    return out


@dataclass
class ReferenceCycles:
    """The stable-orbit references of one setting for the controls da in [lo, hi] (rad), as a process
    that computed the families hands them to another (a campaign's workers): the families of
    :func:`reference_range` cut to the consecutive orbits whose da spans meet [lo, hi], without the
    vector field (rebuilt from the airplane on first use), so that the other process need not compute
    them again. :meth:`at` gives what :func:`predictor_stable_cycles` gives there, to rounding."""

    de: float
    dr: float
    degree: int
    span: tuple
    lo: float
    hi: float
    cycles: AirplaneCycles

    def covers(self, da: float, de: float, dr: float, degree: int) -> bool:
        """Whether :meth:`at` answers for these controls (rad) and degree."""
        return (int(degree) == self.degree and float(de) == self.de and float(dr) == self.dr
                and self.lo <= float(da) <= self.hi and reference_range(float(da)) == self.span)

    def at(self, ap: Airplane, da: float) -> list:
        """The stable periodic orbits at ``da`` (rad): :func:`stable_orbits_at` of the cut families
        with the vector field of ``ap`` at this setting (built on first use; never pickled)."""
        live = self.__dict__.get("_live")
        if live is None:
            c = self.cycles
            field = airplane_field(ap, self.de, self.dr, self.degree) if c.families else None
            live = self.__dict__["_live"] = AirplaneCycles(c.hopf, c.families, c.reason, field)
        return stable_orbits_at(live, da)

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k != "_live"}


def _cut(ac: AirplaneCycles, lo: float, hi: float) -> AirplaneCycles:
    """``ac``'s families reduced to the runs of consecutive orbits whose pairs meet [lo, hi] (each run
    a family of its own beside its Hopf point, in the original order), without the vector field."""
    hopf, fams, seen = [], [], set()
    for st, fam in zip(ac.hopf, ac.families):
        if id(fam) in seen or not fam.orbits:
            continue
        seen.add(id(fam))
        orbs, run = fam.orbits, []
        for i in range(len(orbs) - 1):
            a, b = orbs[i].lam, orbs[i + 1].lam
            if min(a, b) <= hi and max(a, b) >= lo:
                run = run or [i]
                run.append(i + 1)
                continue
            if run:
                hopf.append(st)
                fams.append(Family(fam.lam_h, fam.omega_h, [orbs[j] for j in run]))
                run = []
        if run:
            hopf.append(st)
            fams.append(Family(fam.lam_h, fam.omega_h, [orbs[j] for j in run]))
    return AirplaneCycles(hopf, fams, ac.reason, None)


def reference_cycles(pred, da: float, de: float, dr: float, degree: int = 9,
                     da_hi: float | None = None) -> ReferenceCycles:
    """The references of :func:`predictor_stable_cycles` at the controls (rad), for ``da`` or, with
    ``da_hi``, every aileron from ``da`` to ``da_hi`` that shares ``da``'s :func:`reference_range`, as
    a :class:`ReferenceCycles` to hand to another process (the families are computed here, once, and
    memoised as for the predictor itself; the cut keeps only the orbits around those ailerons)."""
    span = reference_range(float(da))
    lo, hi = sorted((float(da), float(da if da_hi is None else da_hi)))
    ac = predictor_cycles(pred, de, dr, span, degree, REFERENCE_TIME_BUDGET_S)
    return ReferenceCycles(float(de), float(dr), int(degree), span, lo, hi, _cut(ac, lo, hi))


#: The jump rule's references take the families of one side up to a multiple of this (rad) past |da|.
CYCLE_SPAN = np.radians(15.0)
#: CPU seconds per family for the jump rule's references (every run that leaves the basic state asks
#: for them, on every airplane of an ensemble): the standard cases' families take 0.01-1.1 s, and a
#: family cut short by it keeps its first orbits (the stable ones of a supercritical Hopf point).
REFERENCE_TIME_BUDGET_S = 3.0


def reference_range(da: float) -> tuple[float, float]:
    """The aileron range (rad) whose families give the stable cycles at ``da``: from 0 to the next
    multiple of 15 deg at or beyond max(|da|, 45 deg) on the side of ``da``, so that the runs of one
    side share one computation."""
    span = CYCLE_SPAN * np.ceil(max(abs(da), np.radians(45.0)) / CYCLE_SPAN - 1e-9)
    return (0.0, float(span)) if da >= 0 else (-float(span), 0.0)


def predictor_cycles(pred, de: float, dr: float, da_range: tuple, degree: int = 5,
                     time_budget: float = TIME_BUDGET_S) -> AirplaneCycles:
    """The families of periodic orbits of ``pred.airplane`` from the Hopf points ``pred`` finds in
    ``da_range`` (rad): :func:`cycles_cached` with ``pred.bifurcations``. The one implementation of
    :meth:`pss.core.interface.Predictor.cycles` for the file's predictors."""
    return cycles_cached(pred.airplane, de, dr, da_range, degree,
                         lambda: pred.bifurcations(de, dr, (float(da_range[0]), float(da_range[1])), degree=degree).hopf,
                         time_budget)


def predictor_stable_cycles(pred, da: float, de: float, dr: float, degree: int = 5) -> list:
    """The stable periodic orbits at controls (rad) (:func:`stable_orbits_at` of the families over
    :func:`reference_range`, each within :data:`REFERENCE_TIME_BUDGET_S`): the one implementation of
    :meth:`Predictor.stable_cycles`."""
    return stable_orbits_at(predictor_cycles(pred, de, dr, reference_range(da), degree, REFERENCE_TIME_BUDGET_S), da)

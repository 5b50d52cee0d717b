"""The adaptive collocation mesh (pss.core.cycles.collocation.Mesh.adapted) against exact references.

- A planar oscillator near a saddle-node on an invariant circle (SNIC), whose periodic orbit and
  multipliers are known in closed form: r' = k r (1 - r^2), theta' = lam - cos(theta) (lam > 1).
  The orbit is the unit circle; theta' runs from lam - 1 (slow, near theta = 0) to lam + 1, so as
  lam -> 1 the orbit spends most of its period near one point (as near a homoclinic orbit) and a
  uniform mesh wastes its intervals. Exact: T = 2 pi / sqrt(lam^2 - 1), nontrivial multiplier
  exp(-2 k T), trivial multiplier 1.
- Airplane C (degree 9, de = 0): the family from the Hopf point at +36.44 deg ends homoclinic; its
  end's da on the adapted mesh of 60 intervals must agree with that of 120 (mesh refinement), where
  the uniform mesh of 60 does not.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pss
from pss.core.cycles.collocation import Field, Mesh, Point, System, floquet, transition_matrices, unpack
from pss.core.cycles.families import airplane_field, continue_family
from pss.core.interface import predictor_for

K = 0.02  # radial rate: the nontrivial multiplier exp(-2 K T) stays of order 0.01-1


def snic(X, lam):
    x, y = X
    r2 = x * x + y * y
    g = K * (1 - r2)
    w = lam - x / np.sqrt(r2)  # theta' = lam - cos(theta)
    return np.array([x * g - y * w, y * g + x * w])


FIELD = Field(snic, 2)


def exact(lam: float, tau: np.ndarray):
    """The exact orbit at times tau * T (theta(0) = 0) and its period T."""
    s = math.sqrt(lam * lam - 1)
    T = 2 * math.pi / s
    th = 2 * np.arctan(math.sqrt((lam - 1) / (lam + 1)) * np.tan(s * tau * T / 2))
    return np.stack([np.cos(th), np.sin(th)], axis=1), T


def solve(mesh: Mesh, X: np.ndarray, T: float, lam: float):
    """The collocation orbit at fixed lam from (X, T): (X, T, nontrivial multiplier, trivial's distance from 1)."""
    out = System(FIELD, mesh).newton(Point(X, T, lam).vector(), mesh.deriv_gauss(X), ("lam", lam), tol=1e-12,
                                     max_iter=20)
    assert out is not None
    u, _, Jg, T, _ = out
    pt = unpack(mesh, u)
    mu, k = floquet(transition_matrices(mesh, Jg, pt.T), FIELD(pt.X[0][:, None], lam)[:, 0])
    return pt.X, pt.T, float(np.delete(mu, k)[0].real), float(abs(mu[k] - 1))


def adapt_and_solve(mesh: Mesh, X: np.ndarray, T: float, lam: float, passes: int = 3):
    """Adapt the mesh to the solution and solve again on it, ``passes`` times."""
    for _ in range(passes):
        new = mesh.adapted(X)
        X, T, mu, dev = solve(new, mesh.transfer(X, new), T, lam)
        mesh = new
    return mesh, X, T, mu, dev


LAM = 1.002  # T = 99.3; theta' from 0.002 to 2.002


@pytest.fixture(scope="module")
def snic_runs():
    mesh = Mesh(20, 4, 2)
    X0, T_ex = exact(LAM, mesh.tau)
    uni = solve(mesh, X0, T_ex, LAM)
    ada = adapt_and_solve(mesh, uni[0], uni[1], LAM)
    return T_ex, mesh, uni, ada


def test_adaptive_mesh_resolves_an_orbit_a_uniform_one_does_not(snic_runs):
    """20 intervals of degree 4 at lam = 1.002. Measured: uniform period error 7e-4 relative,
    multiplier 2e-2 relative, trivial multiplier 2e-2 from 1 (fails the 1e-6 self-test); adapted
    2.6e-7, 9e-7 and 6e-10. The bounds below sit a factor 4-10 above the adapted mesh's measured
    errors (the error of an equidistributed mesh of 20 intervals, O(h^(2 ncol)) at the mesh points)
    and at least 100x below the uniform mesh's, so the test fails if adaptation does nothing."""
    T_ex, _, (Xu, Tu, muu, devu), (mesh, Xa, Ta, mua, deva) = snic_runs
    mu_ex = math.exp(-2 * K * T_ex)
    assert abs(Tu - T_ex) / T_ex > 1e-4
    assert devu > 1e-3
    assert abs(Ta - T_ex) / T_ex < 1e-6
    assert abs(mua - mu_ex) / mu_ex < 1e-5
    assert deva < 1e-8
    # the orbit is the unit circle: at the mesh points (superconvergent) measured 4e-8 adapted,
    # 6e-3 uniform
    r_a = np.abs(np.hypot(Xa[::4, 0], Xa[::4, 1]) - 1)
    r_u = np.abs(np.hypot(Xu[::4, 0], Xu[::4, 1]) - 1)
    assert r_a.max() < 2e-7 and r_u.max() > 1e-4
    # the intervals are shortest where theta' is largest (theta = pi, the fast side): widths vary a lot
    assert mesh.h.max() / mesh.h.min() > 10


def test_adapted_mesh_equidistributes_the_error_indicator(snic_runs):
    """After adaptation (and the re-solve on the new mesh) each interval's indicator h_j * density_j
    is within 20 % of their mean (measured 0.88-1.09 at 20 intervals; the uniform mesh: up to 3.8x)."""
    _, mesh0, (Xu, *_), (mesh, Xa, *_) = snic_runs
    ind0 = mesh0.indicator(Xu)
    ind = mesh.indicator(Xa)
    assert ind0.max() / ind0.mean() > 2.5
    assert 0.8 < ind.min() / ind.mean() and ind.max() / ind.mean() < 1.2


def test_adapted_mesh_converges_at_the_collocation_order():
    """Doubling the intervals of the adapted mesh (20 -> 40) reduces the period error by about
    2^6-2^8 (measured 2.6e-7 -> 3.0e-9, x87): at least 30x here, against an exact period."""
    errs = []
    for ntst in (20, 40):
        mesh = Mesh(ntst, 4, 2)
        X0, T_ex = exact(LAM, mesh.tau)
        X, T, _, _ = solve(mesh, X0, T_ex, LAM)
        _, _, T, _, _ = adapt_and_solve(mesh, X, T, LAM)
        errs.append(abs(T - T_ex) / T_ex)
    assert errs[0] / errs[1] > 30


def test_transfer_between_meshes_is_the_piecewise_polynomial():
    """Moving node values to another mesh evaluates the same piecewise polynomial: a polynomial of
    degree ncol in tau is reproduced exactly (to rounding) on any mesh."""
    a = Mesh(7, 4, 1)
    b = Mesh(7, 4, 1, widths=np.array([1, 2, 3, 1, 1, 5, 2.0]))
    poly = lambda t: (t ** 4 - 0.3 * t ** 2 + t)[:, None]
    X = poly(a.tau)
    # (a's last interval ends at node 0, the periodic closure, where this polynomial is not periodic)
    inside = b.tau < a.t[-2]
    assert inside.sum() > 15
    assert np.max(np.abs(a.transfer(X, b)[inside] - poly(b.tau)[inside])) < 1e-13


# --- airplane C: a homoclinic end under mesh refinement ----------------------------------------
@pytest.fixture(scope="module")
def c_homoclinic():
    """C, degree 9, de = 0: the family from the Hopf point at +36.44 deg (ends homoclinic at about
    34.0973 deg) on the default adapted mesh (60 intervals, growing to at most 120), on a finer
    adapted one (120 growing to 160: the reference) and on the uniform mesh of 60."""
    ap = pss.load_airplane("C")
    da_range = (math.radians(-40), math.radians(40))
    h = predictor_for(ap).bifurcations(0.0, 0.0, da_range, degree=9).hopf
    k = int(np.argmax(h["da"]))
    x = np.array([h[c][k] for c in ("p", "q", "r", "dalpha", "beta")])
    field = airplane_field(ap, 0.0, 0.0, 9)

    def fam(**kw):
        return continue_family(field, x, h["da"][k], h["omega"][k], da_range, list(h["da"]), **kw)

    return (field, 2 * math.pi / h["omega"][k], fam(), fam(ntst=120, ntst_max=160),
            fam(ntst=60, adapt=False))


def test_homoclinic_end_converges_on_the_adapted_mesh(c_homoclinic):
    """The end's da on the default adapted mesh is within 1e-9 rad of the finer reference (measured
    7e-13 rad), the uniform mesh of 60 misses it by more than 1e-7 rad (measured 2.4e-7 rad); the
    uniform mesh's fold events at the end (da oscillating at its error level) are not there on the
    adapted one."""
    _, _, ada, ref, uni = c_homoclinic
    for f in (ref, ada, uni):
        assert f.events[-1].reason.startswith("homoclinic")
    assert abs(ada.events[-1].lam - ref.events[-1].lam) < 1e-9
    assert abs(uni.events[-1].lam - ref.events[-1].lam) > 1e-7
    assert not [e for e in ada.events if e.kind == "fold"]
    assert [e for e in uni.events if e.kind == "fold"]
    assert ada.remeshes > 0
    # every orbit carries its mesh: the first ones uniform (60), the last ones grown and not uniform
    assert ada.orbits[0].mesh.ntst == 60 and ada.orbits[0].mesh.uniform
    last = ada.orbits[-1].mesh
    assert 60 < last.ntst <= 120 and last.h.max() / last.h.min() > 2


def _interval_closure(field, o) -> float:
    """The largest distance (relative to the orbit's peak-to-peak amplitude) between a mesh point
    integrated by solve_ivp (DOP853, rtol 1e-12) over its interval and the next mesh point."""
    m = o.mesh
    pts = o.X[m.G[:, 0]]
    nxt = np.roll(pts, -1, axis=0)
    amp = np.ptp(o.X, axis=0).max()
    err = 0.0
    for j in range(m.ntst):
        sol = solve_ivp(lambda t, y: field(y[:, None], o.lam)[:, 0], (0.0, m.h[j] * o.T), pts[j], method="DOP853",
                        rtol=1e-12, atol=1e-13)
        err = max(err, float(np.linalg.norm(sol.y[:, -1] - nxt[j]) / amp))
    return err


def test_orbits_near_the_homoclinic_end_against_solve_ivp(c_homoclinic):
    """The last orbits (period 6-8 times the Hopf period, largest multiplier 1e8-1e11): integrated
    interval by interval by solve_ivp, each mesh point lands on the next within 1e-8 of the
    amplitude on the adapted mesh (measured <= 7e-10), not on the uniform one (measured up to
    1.9e-5). Over a whole period the integration cannot close to 1e-8 there (the largest multiplier
    amplifies the start's error by 1e8 and more); it does for the orbits whose largest multiplier
    is below 1e5 (measured <= 1e-9 on the adapted mesh)."""
    field, T0, ada, _, uni = c_homoclinic
    late_a = [o for o in ada.orbits if o.T > 6 * T0][-2:]
    late_u = [o for o in uni.orbits if o.T > 6 * T0][-2:]
    assert len(late_a) == 2 and len(late_u) == 2
    assert max(_interval_closure(field, o) for o in late_a) < 1e-8
    assert max(_interval_closure(field, o) for o in late_u) > 1e-7
    checked = 0
    for o in ada.orbits:
        if o.floquet_max_abs < 1e5:
            sol = solve_ivp(lambda t, y: field(y[:, None], o.lam)[:, 0], (0.0, o.T), o.X[0], method="DOP853",
                            rtol=1e-12, atol=1e-13)
            assert np.linalg.norm(sol.y[:, -1] - o.X[0]) / np.ptp(o.X, axis=0).max() < 1e-8
            checked += 1
    assert checked >= 10


def test_flow_residual_bounds_the_trivial_multiplier(c_homoclinic):
    """The trivial multiplier's distance from 1 is at most about the largest multiplier times the
    flow residual (the relative error of one interval's transition matrix, amplified by the
    monodromy's norm): below 10 times that product on every orbit of both meshes where it is above
    rounding (measured ratios 1e-13 ... 0.14; 5e-13 ... 9.8 when the multipliers came from the formed
    product, whose rounding added to it). So toward a homoclinic end, where the largest
    multiplier reaches 1e8-1e16, the self-test fails on any mesh, while the flow residual, the same
    identity checked interval by interval, measures the accuracy without the amplification."""
    _, _, ada, _, uni = c_homoclinic
    n = 0
    for o in ada.orbits + uni.orbits:
        if o.trivial_dev > 1e-12:
            assert o.trivial_dev < 10 * o.floquet_max_abs * o.flow_residual, (o.T, o.trivial_dev)
            n += 1
    assert n >= 15
    # the adapted (and grown) mesh keeps the flow residual far below the uniform one's at the end
    assert ada.orbits[-1].flow_residual < 0.1 * uni.orbits[-1].flow_residual


def test_stable_orbits_at_uses_each_orbits_own_mesh():
    """The jump rule's stable orbit at a da between two computed orbits on different meshes: the
    second one moved onto the first's mesh, interpolated and polished there. Reference: the
    supercritical normal form r' = r (c - r^2) (r = sqrt(c) exactly at c = lam), theta' = 2: the
    orbit returned at c = 0.1 has radius sqrt(0.1) at every sample (to 1e-9: the polished
    collocation orbit of a circle, accurate to ~1e-12 at 60 intervals) whether or not the next
    orbit's mesh was replaced by an adapted (non-uniform) one."""
    from dataclasses import replace

    from pss.core.cycles.families import AirplaneCycles, HopfStart, stable_orbits_at

    def f(X, c):
        x, y = X
        g = c - (x * x + y * y)
        return np.array([x * g - 2.0 * y, y * g + 2.0 * x])

    field = Field(f, 2)
    fam = continue_family(field, np.zeros(2), 0.0, 2.0, (-0.05, 0.3))
    i = next(k for k, o in enumerate(fam.orbits[:-1]) if o.lam < 0.1 <= fam.orbits[k + 1].lam)
    a, b = fam.orbits[i], fam.orbits[i + 1]
    assert a.mesh is b.mesh  # the circle needs no adaptation
    nt = b.mesh.ntst
    other = Mesh(nt, b.mesh.ncol, 2, widths=1 + 0.8 * np.sin(2 * np.pi * (np.arange(nt) + 0.5) / nt))
    assert not other.uniform and other.h.max() / other.h.min() > 5
    moved = replace(b, X=b.mesh.transfer(b.X, other), mesh=other)
    start = HopfStart(0.0, np.zeros(2), 2.0, 0, -1.0)
    for orbs in ([a, b], [a, moved]):
        ac = AirplaneCycles([start], [replace(fam, orbits=orbs)], "", field)
        (X,) = stable_orbits_at(ac, 0.1, samples=2)
        assert X.shape == (2, 2 * a.mesh.ncol * a.mesh.ntst)  # samples x ncol points per interval
        assert np.max(np.abs(np.hypot(X[0], X[1]) - math.sqrt(0.1))) < 1e-9

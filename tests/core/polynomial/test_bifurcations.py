"""Folds and Hopf points: no false fold at a root of Q, invariance under one ulp, odd symmetry.

Independent checks: the number of real solutions of :func:`pss.core.predictor.solve` (per-point
polynomial roots, a different computation from the explicit curve) changes by two across every
reported fold; a fold has a zero eigenvalue of the exact Jacobian; the equations are odd in
(p, r, beta, da) for dr = 0, so folds and Hopf points come in +- pairs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as npoly

import pss
from pss.core.polynomial import bifurcations as bf
from pss.core.polynomial import folds as fv
from pss.core import predictor as pr
from pss.core.polynomial.curve import SolutionCurve
from pss.core.model.pss_equations import polynomials

R40 = (-40.0, 40.0)
DE_DEG = (-3.0, 0.0, 2.0, 3.0)


@pytest.fixture(scope="module")
def B():
    return pss.load_airplane("B")


def _q_rel(ap, p):
    Q = polynomials(ap).Q
    return np.abs(npoly.polyval(p, Q)) / npoly.polyval(np.abs(p), np.abs(Q))


@pytest.mark.parametrize("de_deg", DE_DEG)
def test_no_fold_at_a_root_of_Q_for_B_degree_9(B, de_deg):
    """The issue's case: 20 rows at p = +-3.696902 (a root of Q), none a fold. Every reported fold
    must lie away from the roots of Q and have a zero eigenvalue (relative 1e-7: the polished folds
    are at 1e-14, the false ones had |lambda| = 1.3-1.7)."""
    f = pss.folds(B, de_deg, 0.0, R40, 9)
    assert not f["near_q0"].any()
    assert np.all(_q_rel(B, f["p"].to_numpy()) > 1e-3)
    assert np.all(f["min_abs_eig"] < 1e-9)
    if de_deg == 0.0:  # AUTO-07p passes through the same (da, p) with no fold (peers.md)
        assert len(f) == 0


def test_the_points_at_roots_of_Q_are_nodes_not_folds(B):
    """What the old code took for folds: the curve's singular points at the roots of Q, where every
    numerator of Eq. (10) vanishes together (N = dN/dp = dN/dda = 0)."""
    curve = SolutionCurve(B, 0.0, 0.0, 9)
    rej = curve.verified["rejected"]
    assert rej, "the resultant has (multiple) roots at the roots of Q"
    roots_q = np.sort(np.abs(np.roots(polynomials(B).Q[::-1]).real))
    for p, _, reason in rej:
        assert np.min(np.abs(abs(p) - roots_q)) < 1e-5, p
        assert "node" in reason or "eigenvalue" in reason


@pytest.mark.parametrize("de_deg", DE_DEG)
def test_folds_identical_for_de_and_de_plus_minus_one_ulp(B, de_deg):
    de = math.radians(de_deg)
    tables = []
    names = []
    for d in (np.nextafter(de, -1.0), de, np.nextafter(de, 1.0)):
        f = pss.folds(B, math.degrees(d), 0.0, R40, 9)
        tables.append(f[["da_deg", "p"]].to_numpy())
        names.append(list(f["branch"]))
    for t in tables[1:]:
        assert t.shape == tables[0].shape
        # one ulp of de moves a simple fold by ~1e-16 rad; 1e-10 leaves room for the polish
        np.testing.assert_allclose(t, tables[0], rtol=0, atol=1e-10)
    assert names[0] == names[1] == names[2]  # and the branches they join keep their names


@pytest.mark.parametrize("de_deg", (2.0, 3.0))
def test_hopf_points_identical_for_de_and_de_plus_minus_one_ulp(B, de_deg):
    """The issue asks of Hopf points what it asks of folds: invariant under one ulp of the controls
    (B, degree 9, de = 2 and 3 deg: 2 and 4 Hopf points, two of them next to the roots of Q)."""
    de = math.radians(de_deg)
    hs = [pss.hopf(B, math.degrees(d), 0.0, R40, 9) for d in (np.nextafter(de, -1.0), de, np.nextafter(de, 1.0))]
    tables = [h[["da_deg", "p", "omega"]].to_numpy() for h in hs]
    assert len(tables[1])
    for t in tables[::2]:
        assert t.shape == tables[1].shape
        # one ulp of de moves a Hopf point by ~1e-16; the refinement stops at 1e-14 relative in p
        np.testing.assert_allclose(t, tables[1], rtol=0, atol=1e-10)
    # and the branches keep their names (before the nodes were joined by tangents, de = 3 deg named
    # the pair at p = -+4.17 VII and V, and 3 deg + 1 ulp V and V)
    assert [list(h["branch"]) for h in hs[::2]] == [list(hs[1]["branch"])] * 2


def test_nodes_are_the_breakpoints_at_the_real_roots_of_Q(B):
    """B's ninth-degree curve has nodes at the real roots of Q (the discriminant's double roots). Each
    is one breakpoint, exactly the root, with no scattered copy of it within NODE_SNAP; at each, the
    ends of the four pieces that meet pair into two segments that cross, each continuing with its
    own tangent (the two sheets swap there)."""
    from pss.core.polynomial import curve as cv
    from pss.core.polynomial.roots import real_roots

    for de_deg in DE_DEG:
        c = SolutionCurve(B, math.radians(de_deg), 0.0, 9)
        rq = real_roots(c.Q, 1e-9)
        assert len(rq) == 4 and np.array_equal(c.nodes, rq)
        for x in rq:
            near = c.breaks[np.abs(c.breaks - x) <= 10 * cv.NODE_SNAP * (1 + abs(x))]
            assert list(near) == [x], (de_deg, x, near)
            pe, ve, tp, tv, idx = c._ends()
            at = np.flatnonzero(pe == x)
            assert len(at) == 4
            segs = [c.pieces[i].segment for i in idx[at]]
            assert len(set(segs)) == 2 and all(segs.count(s) == 2 for s in set(segs))
            for s_ in set(segs):
                a, b = at[[k for k, g in enumerate(segs) if g == s_]]
                # a smooth continuation: the segment's two inward tangents there are opposite, to
                # 1e-6 (measured: -1 to 7 digits; joining the other branch instead would give
                # -0.38 ... -0.9999, the last at de = 3 deg where the branches cross at a small angle)
                assert tp[a] * tp[b] + tv[a] * tv[b] < -1 + 1e-6, (de_deg, x)


@pytest.mark.parametrize("name", ["A", "B", "C"])
@pytest.mark.parametrize("degree", [5, 9])
def test_folds_and_hopf_points_come_in_plus_minus_pairs(name, degree):
    ap = pss.load_airplane(name)
    for de_deg in DE_DEG:
        b = pss.bifurcations(ap, de_deg, 0.0, R40, degree)
        for tab in (b["folds"], b["hopf"]):
            pts = tab[["da_deg", "p"]].to_numpy()
            mirror = -pts[::-1]  # sorted by da: the mirror set sorted the other way
            assert len(pts) % 2 == 0
            # symmetric equations, independent computations of each point: 1e-9 deg / rad/s
            np.testing.assert_allclose(pts, mirror, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name,degree,de_deg", [("A", 5, 0.0), ("B", 9, 2.0), ("C", 9, -3.0)])
def test_solution_count_changes_by_two_across_each_fold(name, degree, de_deg):
    """Independent of the curve: per-point polynomial roots on either side of each fold."""
    ap = pss.load_airplane(name)
    f = pss.folds(ap, de_deg, 0.0, R40, degree)
    assert len(f)
    de = math.radians(de_deg)
    for da_deg in f["da_deg"]:
        da = math.radians(da_deg)
        h = 1e-6
        n = [int(np.sum(~pr.solve(ap, da + s * h, de, 0.0, degree).near_q0)) for s in (-1, 1)]
        assert abs(n[0] - n[1]) == 2, (da_deg, n)


def test_bifurcations_serves_folds_and_hopf(B):
    b = pss.bifurcations(B, 3.0, 0.0, R40, 9)
    f, h = pss.folds(B, 3.0, 0.0, R40, 9), pss.hopf(B, 3.0, 0.0, R40, 9)
    np.testing.assert_array_equal(b["folds"]["da_deg"].to_numpy(), f["da_deg"].to_numpy())
    np.testing.assert_array_equal(b["hopf"]["da_deg"].to_numpy(), h["da_deg"].to_numpy())
    assert len(h) == 4


def test_fold_tolerances_are_stated():
    assert 0 < fv.FOLD_EIG_TOL <= 1e-6 and 0 < fv.NODE_TOL <= 1e-6


@pytest.mark.parametrize("name,degree", [("A", 5), ("B", 9)])
def test_branch_labels_do_not_depend_on_the_requested_range(name, degree):
    """Issue 11: the same branch of A was III over -30:30 and V over 0:30. A branch is identified
    by its state at a control setting: the label of the solutions at da = 10 deg must be the same
    whichever range is asked for, and the same as pss.solve gives."""
    ap = pss.load_airplane(name)
    sol = pss.solve(ap, 10.0, 0.0, 0.0, degree, label=True)
    for rng in ((-30.0, 30.0), (0.0, 30.0), (5.0, 12.0), (-40.0, 40.0)):
        df = pss.branches(ap, 0.0, 0.0, rng, degree)
        for _, row in sol.iterrows():
            seg = df[df["branch"] == row["branch"]]
            assert len(seg), (rng, row["branch"])
            # the branch passes through this solution: some sample is close in (da, p)
            d = np.hypot(np.radians(seg["da_deg"] - 10.0), seg["p"] - row["p"])
            assert d.min() < 0.05, (rng, row["branch"], d.min())


def test_basic_fold_from_folds_equals_critical_controls():
    """core.critical.basic_fold (folds only) is the basic_fold_* of critical_controls (full branches), exactly:
    the same fold table and selection, so the cheap path used by the PSS acceptance cannot drift from it."""
    import glob

    from pss.airplane_file import load_airplane
    from pss.core.polynomial.critical import basic_fold, critical_controls

    rng = (-np.radians(80.0), np.radians(80.0))
    for f in sorted(glob.glob("pss/airplanes/[A-D].yaml")):
        ap = load_airplane(f)
        for de in (np.radians(-2.0), 0.0, np.radians(3.0)):
            rows = critical_controls(ap, de, 0.0, rng)
            for row in rows:
                da, p = basic_fold(ap, de, 0.0, rng, row["side"])
                for got, want in ((da, row["basic_fold_da"]), (p, row["basic_fold_p"])):
                    assert (np.isnan(got) and np.isnan(want)) or got == want, (f, de, row["side"])


@pytest.mark.parametrize("name", "ABCD")
@pytest.mark.parametrize("degree", [5, 9])
def test_mirror_points_carry_mirror_labels(name, degree):
    """With dr = 0 the equations are odd in (p, r, beta, da), so the branch through (-da, -p) is the
    mirror image of the one through (da, p) and shares its numeral: a Hopf point and its mirror are
    on branches of one label, a fold and its mirror join the same two labels (named in p order, so
    the mirror names them the other way round). Exact: labels are names, not numbers. B at degree 9
    is the hard case: its nodes at the real roots of Q, where rounding used to decide the joins
    (de = 0: the Hopf points at -+4.872 deg were on branches XI and VI)."""
    ap = pss.load_airplane(name)
    for de_deg in DE_DEG:
        b = pss.bifurcations(ap, de_deg, 0.0, R40, degree)
        for kind, tab in b.items():
            lab = list(tab["branch"])
            if kind == "folds":
                lab = [tuple(sorted(x.split("/"))) for x in lab]
            assert lab == lab[::-1], (kind, de_deg, list(zip(lab, tab["da_deg"].round(4))))


@pytest.mark.parametrize("de_deg", (1.5, 3.5))
def test_hopf_points_next_to_the_nodes_are_found_in_pairs(B, de_deg):
    """Before the nodes were exact breakpoints, B at degree 9 lost Hopf points next to them: one of
    the pair at -+2.886 deg (de = 1.5 deg) and both at -+0.417 deg, p = -+4.215 (de = 3.5 deg), where
    the spans beyond a node went missing. Each reported point is checked independently: pss.solve
    (per-point polynomial roots and eigenvalues) on the same branch, 0.02 deg either side, has its
    largest real eigenvalue change sign (measured |Re| ~1e-3 there, far above rounding)."""
    h = pss.hopf(B, de_deg, 0.0, R40, 9)
    pts = h[["da_deg", "p"]].to_numpy()
    assert len(pts) in (2, 4) and len(pts) % 2 == 0
    np.testing.assert_allclose(pts, -pts[::-1], rtol=0, atol=1e-9)
    for da_deg, p in pts:
        signs = []
        for s in (-1, 1):
            sol = pss.solve(B, da_deg + s * 0.02, de_deg, 0.0, 9)
            signs.append(np.sign(sol["max_real_eig"].iloc[int(np.argmin(np.abs(sol["p"] - p)))]))
        assert signs[0] == -signs[1] != 0, (da_deg, p)
    if de_deg == 3.5:  # the pair the old code lost entirely: pss.solve alone brackets one in 0.3-0.5 deg
        sgn = [np.sign(s_["max_real_eig"].iloc[int(np.argmin(np.abs(s_["p"] - 4.2)))])
               for s_ in (pss.solve(B, d, de_deg, 0.0, 9) for d in (0.3, 0.5))]
        assert sgn[0] == -sgn[1] != 0
        assert np.any((pts[:, 0] > 0.3) & (pts[:, 0] < 0.5))

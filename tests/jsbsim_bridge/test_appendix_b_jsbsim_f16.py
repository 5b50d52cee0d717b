"""The Appendix B predictor on JSBSim's f16 (one import, about 2-10 s): a fold next to a table corner.

At 20,000 ft, Mach 1.2 and de = -4 deg (degree 5) the basic branch folds at da = 26.1986 deg between
two vertices one of which is the corner of the alpha = 4 deg breakpoint (a local minimum of the
vertices' da next to the fold's local maximum). Both candidates' Newton refinements land on the
fold; the first in the line's order took it, so on one side the fold replaced the corner vertex and
the corner became an unverified turn: critical_controls found no basic end on the + side
(NaN) and -26.199 deg on the - side. The expectation is an exact identity: with dr = 0 the
equations are odd in (p, q, r, beta, da), so the folds and corners come in mirrored pairs
(p, da) -> (-p, -da), and both sides' critical ailerons are equal and opposite.
"""

import math

import numpy as np
import pytest

pytest.importorskip("jsbsim")

from pss.core.appendix_b import predictor as B  # noqa: E402
from pss.core.model.appendix_a import rates5  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402


def _mirrored(rows):
    X = np.array([[r["p"], r["da"]] for r in rows]).reshape(-1, 2)
    for x in X:
        # 1e-9: the mirrored roots of the even row polynomials are exact negatives; the Newton
        # refinements of the two sides agree to ~1e-13
        assert np.any(np.all(np.abs(X + x) <= 1e-9 * (1 + np.abs(x)), axis=1)), x


def test_f16_fold_next_to_a_corner_is_found_on_both_sides(tmp_path):
    ap = imp.import_jsbsim("f16", 20000, 1.2, step_checks=False, root_dir=tmp_path).airplane
    de = math.radians(-4.0)
    c = B.trace(ap, de, 0.0, 5)
    _mirrored(c.folds)
    _mirrored(c.corners)
    assert sorted(k["kind"] for k in c.corners if k["p"] > 0) == sorted(k["kind"] for k in c.corners if k["p"] < 0)
    cc = B.critical_controls(ap, de, 0.0, (-math.radians(40), math.radians(40)), 5)
    ends = {r["side"]: r["basic_fold_da"] for r in cc}
    assert np.isfinite(ends[1]) and ends[1] == pytest.approx(-ends[-1], rel=1e-9)
    assert all(r["basic_end"] == "fold" for r in cc)
    # the end is a fold: a zero eigenvalue of the exact Jacobian there (the criterion of core/polynomial/folds.py)
    f = min((f for f in c.folds if f["p"] > 0), key=lambda f: abs(f["da"] - ends[1]))
    red = B.reduce_pa(ap, np.array([f["p"]]), np.array([f["dalpha"]]), de, 0.0, 0.0)
    J = B.jacobian(ap, f["p"], red["q"][0], red["r"][0], f["dalpha"], red["beta"][0], f["da"], de, 0.0, 0.0)
    lam = np.abs(np.linalg.eigvals(J))
    assert f["da"] == ends[1] and lam.min() <= 1e-8 * max(1.0, lam.max())


def test_f16_fold_pair_lower_than_the_vertex_spacing_is_found(tmp_path):
    """At de = 3 deg, degree 9, the curve makes an S between two vertices (0.5 deg of alpha apart,
    0.13 deg of aileron): a fold at 22.631 deg (alpha 11.81 deg), the alpha = 12 deg table corner
    and a fold at 22.543 deg. The vertices' da showed only one extremum, so the fold at 22.631 deg
    and the solutions between (at 22.58 deg, above the corner's 22.540 and the other fold's 22.543:
    the two on either side of the fold at 22.631) were missing; AUTO-07p found them
    (benchmarks/bench_auto07p.py). Independent count: damped Newton on the five equations (A1)-(A5)
    at da = 22.58 deg from a 15 x 15 grid of starts over the S (p in [-6.75, -6.35] rad/s, alpha in
    [11, 12.6] deg; q, r, beta from the 3x3 system (B1)-(B3)), deduplicated to 1e-7."""
    ap = imp.import_jsbsim("f16", 20000, 1.2, step_checks=False, root_dir=tmp_path).airplane
    de, da = math.radians(3.0), math.radians(22.58)
    curve = B.trace(ap, de, 0.0, 9)
    folds = sorted(f["da"] for f in curve.folds if 0 < f["da"] < math.radians(40))
    assert any(abs(math.degrees(f) - 22.631) < 0.01 for f in folds), [math.degrees(f) for f in folds]
    P, A = np.meshgrid(np.linspace(-6.75, -6.35, 15), np.radians(np.linspace(11.0, 12.6, 15)) - ap.alpha0)
    P, A = P.ravel(), A.ravel()
    q, r, beta, _ = B._paper_state(ap, P, A, np.full(P.shape, da), de, 0.0)
    X = np.column_stack([P, q, r, A, beta])
    for _ in range(40):
        F = np.array(rates5(ap, *X.T, da, de, 0.0, 1.0)).T
        J = B.jacobian(ap, X[:, 0], X[:, 1], X[:, 2], X[:, 3], X[:, 4], da, de, 0.0, 1.0)[:, [2, 3, 4, 1, 0]][:, :, [2, 3, 4, 1, 0]]
        step = np.linalg.solve(J, F[:, :, None])[:, :, 0]
        s = np.max(np.abs(step), axis=1, keepdims=True)
        X = X - step * np.minimum(1.0, 0.1 / np.maximum(s, 1e-300))
    res = B._scaled_residuals(ap, X, np.full(len(X), da), de, 0.0, 1.0)
    ref = []
    for x in X[(res <= 1e-10) & (np.abs(X[:, 0] + 6.55) < 0.2) & (np.abs(np.degrees(X[:, 3] + ap.alpha0) - 11.8) < 0.8)]:
        if not any(np.max(np.abs(x - u)) < 1e-7 for u in ref):
            ref.append(x)
    sol = B.solve(ap, da, de, 0.0, 9)
    ours = [x for x in zip(sol.p, sol.dalpha) if abs(x[0] + 6.55) < 0.2 and abs(math.degrees(x[1] + ap.alpha0) - 11.8) < 0.8]
    assert len(ref) == 2 and len(ours) == len(ref)
    for x in ref:
        assert any(abs(x[0] - u[0]) < 1e-7 and abs(x[3] - u[1]) < 1e-7 for u in ours)

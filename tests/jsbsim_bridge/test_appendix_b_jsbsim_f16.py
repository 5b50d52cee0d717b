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

from pss.core import appendix_b as B  # noqa: E402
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
    # the end is a fold: a zero eigenvalue of the exact Jacobian there (the criterion of core/folds.py)
    f = min((f for f in c.folds if f["p"] > 0), key=lambda f: abs(f["da"] - ends[1]))
    red = B.reduce_pa(ap, np.array([f["p"]]), np.array([f["dalpha"]]), de, 0.0, 0.0)
    J = B.jacobian(ap, f["p"], red["q"][0], red["r"][0], f["dalpha"], red["beta"][0], f["da"], de, 0.0, 0.0)
    lam = np.abs(np.linalg.eigvals(J))
    assert f["da"] == ends[1] and lam.min() <= 1e-8 * max(1.0, lam.max())

"""The Appendix B predictor on JSBSim's F4N (one import, about 2-10 s): the trim-alpha crossing.

At 20,000 ft, Mach 0.95 the basic branch crosses the trim alpha near da = 19.864 deg (the 3x3 system
of (B1)-(B3) singular but consistent there); it used to be cut in two there (no solution at
19.8642 deg, a solution of another segment at 19.87 deg). Checked here: at 19.85, 19.8642 and 19.87
deg exactly one basic solution, on one segment, solving the five equations (A1)-(A5) (scaled
residual, an identity), and its roll rate continuous across the three (the branch is monotone,
so p moves by less than 0.01 rad/s over 0.02 deg of aileron: dp/dda ~ 0.2 rad/s per deg there).
The small-table version of each defect is tests/core/appendix_b/test_appendix_b_trim_crossing.py.
"""

import math

import numpy as np
import pytest

pytest.importorskip("jsbsim")

from pss.core.appendix_b import predictor as B  # noqa: E402
from pss.jsbsim_bridge import importer as imp  # noqa: E402


def test_f4n_basic_branch_is_not_cut_where_it_crosses_the_trim_alpha(tmp_path):
    ap = imp.import_jsbsim("F4N", 20000, 0.95, step_checks=False, root_dir=tmp_path).airplane
    assert not ap.is_linear
    sols = [B.solve(ap, math.radians(d), 0.0) for d in (19.85, 19.8642, 19.87)]
    segs = set()
    for s in sols:
        assert int(np.sum(s.basic)) == 1
        j = int(np.flatnonzero(s.basic)[0])
        x = (s.p[j], s.q[j], s.r[j], s.dalpha[j], s.beta[j])
        assert B.scaled_residual(ap, x, s.da, 0.0, 0.0, 1.0) <= 1e-9
        segs.add(int(s.segment[j]))
    assert len(segs) == 1
    p = [float(s.p[s.basic][0]) for s in sols]
    assert p == sorted(p) and p[-1] - p[0] < 0.01

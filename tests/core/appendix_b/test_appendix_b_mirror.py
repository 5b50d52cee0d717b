"""The mirror image (p, r, beta, da) -> -(p, r, beta, da) of the Appendix B equations.

With dr = 0 and no roll or yaw moment due to pitch rate, (A1)-(A5) are odd in (p, r, beta, da)
term by term, so the traced curve is odd too and the trace evaluates each vertex function (the
five residuals, the exact Jacobian) once per mirror pair. These are exact identities: every
comparison below is bit for bit (no tolerance), against a direct evaluation at every vertex.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.airplane import AlphaPoly
from pss.core.model.appendix_a import rates5

DATA = Path(__file__).resolve().parents[2] / "data"


def _with(ap, **kw):
    return dataclasses.replace(ap, derivatives=dataclasses.replace(ap.derivatives, **kw))


def test_mirror_symmetry_is_decided_by_the_rudder_and_the_pitch_rate_moments():
    ap = load_airplane(DATA / "nonlinear_fighter.yaml")
    assert B.mirror_symmetric(ap, 0.0)
    assert not B.mirror_symmetric(ap, 0.01)
    assert not B.mirror_symmetric(_with(ap, L_q=0.05), 0.0)
    assert not B.mirror_symmetric(_with(ap, N_q=AlphaPoly((0.0, 0.0, 1e-3))), 0.0)
    assert B.mirror_symmetric(_with(ap, N_q=AlphaPoly((0.0, 0.0))), 0.0)


@pytest.mark.parametrize("name", ["nonlinear_fighter.yaml", "table_fighter.yaml"])
def test_the_equations_are_odd_under_the_mirror_image(name):
    """rates5 at the image of random states is the image of rates5, bit for bit (the property the
    trace's once-per-pair evaluation rests on)."""
    ap = load_airplane(DATA / name)
    rng = np.random.default_rng(3)
    p, q, r, beta, da = rng.normal(size=(5, 200))
    dalpha = rng.uniform(-0.5, 0.8, 200)
    de = math.radians(-2.0)
    f = rates5(ap, p, q, r, dalpha, beta, da, de, 0.0, 1.0)
    g = rates5(ap, -p, q, -r, dalpha, -beta, -da, de, 0.0, 1.0)
    for i, sign in enumerate((-1, 1, -1, 1, -1)):  # p, q, r, alpha, beta dots
        assert np.array_equal(g[i], sign * f[i])
    J = B.jacobian(ap, p, q, r, dalpha, beta, da, de, 0.0, 1.0)
    Jm = B.jacobian(ap, -p, q, -r, dalpha, -beta, -da, de, 0.0, 1.0)
    assert np.array_equal(Jm, J * np.outer(B.MIRROR_SIGNS, B.MIRROR_SIGNS))


@pytest.mark.parametrize("name, change", [("nonlinear_fighter.yaml", {}), ("table_fighter.yaml", {}),
                                          ("nonlinear_fighter.yaml", {"L_q": 0.05})])
def test_vertex_jacobians_equal_a_direct_evaluation(name, change):
    """The Jacobians the trace keeps at its vertices (computed once per mirror pair where the
    equations are symmetric, at every vertex where not) equal jacobian() at each vertex."""
    ap = _with(load_airplane(DATA / name), **change)
    curve = B.trace(ap, math.radians(-2.0), 0.0, 9)
    bps = B._breakpoints(ap) - ap.alpha0
    n_pairs = 0
    for ln in curve.lines:
        J = B.jacobian(ap, ln["p"], ln["q"], ln["r"], ln["dalpha"], ln["beta"], ln["da"], curve.de, 0.0, 1.0)
        assert np.array_equal(ln["J"], J, equal_nan=True)
        on = np.isin(ln["dalpha"], bps)
        below = ln["dalpha"][on] - 1e-12 * (1.0 + np.abs(ln["dalpha"][on]))
        Jb = B.jacobian(ap, ln["p"][on], ln["q"][on], ln["r"][on], below, ln["beta"][on], ln["da"][on],
                        curve.de, 0.0, 1.0)
        assert np.array_equal(ln["J_below"][on], Jb, equal_nan=True)
    st = {k: np.concatenate([ln[k] for ln in curve.lines]) for k in ("p", "q", "r", "dalpha", "beta", "da")}
    classes = B._mirror_classes(ap, 0.0, st)
    if change:
        assert classes is None
    else:
        canon, inverse, flip = classes
        n_pairs = int(flip.sum())
        assert n_pairs > 0.4 * len(st["p"])  # the diagram is odd: most vertices have their image
        i = np.flatnonzero(flip)
        c = canon[inverse[i]]
        assert np.array_equal(st["p"][i], -st["p"][c]) and np.array_equal(st["da"][i], -st["da"][c])

"""The continuation across kinks and steps of the equations, on a piecewise-linear stand-in for the full
model whose branch, corner and far-side tangent are known exactly.

The stand-in's pseudosteady states are q = r = beta = 0, p = da and da = h(dalpha) with h piecewise
linear: slope 1 up to dalpha = 0.1, slope -1/2 beyond. The branch through the origin so rises to a corner
at dalpha = da = p = 0.1 and turns back there (da falls beyond it): a corner fold at da = 0.1 exactly, the
far side leaving along (dp, dalpha, dda) = (-1/2, 1, -1/2). A variant adds a step of 0.01 to the
alpha-dot equation at the same place (a switch, like the f16's leading-edge flap): no corner there, the
branch ends as "discontinuity".
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("jsbsim")

from pss.jsbsim_bridge.full_model import FullModel  # noqa: E402
from pss.jsbsim_bridge.full_model_branches import Box, Continuation  # noqa: E402

KINK = 0.1


class PiecewiseModel:
    """The stand-in: FullModel's interface that the continuation uses, rates in closed form."""

    def __init__(self, step: float = 0.0):
        # omega = 0.1 * 2V / b = 1: scaled and unscaled rates coincide
        self.trim = SimpleNamespace(V_fps=5.0, span_ft=1.0)
        self.step = step

    def residual_scale(self):
        return np.ones(5)

    def rates(self, x, u, alphadot=0.0):
        p, q, r, dal, b = (float(v) for v in x)
        da = float(u[0])
        h = dal if dal <= KINK else KINK - 0.5 * (dal - KINK)
        return np.array([p - da, q, r, h - da + (self.step if dal > KINK else 0.0), b])

    def forward_jacobian(self, x, u, f0=None):
        x, u = np.asarray(x, float), np.asarray(u, float)
        f0 = self.rates(x, u) if f0 is None else np.asarray(f0, float)
        hx = 1e-7
        A = np.column_stack([(self.rates(x + hx * e, u) - f0) / hx for e in np.eye(5)])
        dda = (self.rates(x, u + np.array([hx, 0.0, 0.0])) - f0) / hx
        return A, np.zeros(5), dda

    stability_matrix = staticmethod(FullModel.stability_matrix)


def _trace(step):
    cont = Continuation(PiecewiseModel(step), 0.0, 0.0, Box())
    zs, ts, Ss, end, Js = cont.trace(np.zeros(5), 0.0, (-1.0, 1.0), +1)
    return cont, zs, ts, end


def test_the_trace_crosses_a_kink_at_its_corner_and_turns_back_there():
    cont, zs, ts, end = _trace(0.0)
    Z = np.array(zs)
    assert Z[:, 3].max() > KINK + 0.05  # it went on past the kink
    corners = [np.frombuffer(k) for k in cont.corners]
    assert len(corners) == 1
    zc = corners[0]
    # the corner is the exact one: residual at Newton's tolerance, location to 1e-9
    np.testing.assert_allclose(zc[[0, 3, 5]], [KINK, KINK, KINK], atol=1e-9)
    t_before, t_after = cont.corners[zc.tobytes()]
    assert t_before[5] > 0 > t_after[5]
    exact = np.array([-0.5, 0.0, 0.0, 1.0, 0.0, -0.5])
    assert abs(float(t_after @ exact)) / np.linalg.norm(exact) == pytest.approx(1.0, abs=1e-6)
    # the fold test function finds it as a corner fold at da = 0.1 (the turn between the tangents:
    # directions (1, 1, 1) and (-1/2, 1, -1/2) in (p, dalpha, da): acos(0) = 90 deg)
    k = next(i for i, z in enumerate(zs) if np.array_equal(z, zc))
    f = cont.locate_fold(zs, ts, k, None)
    assert f is not None and f[2] == "corner" and f[0] == pytest.approx(KINK, abs=1e-9)
    assert math.degrees(f[3]) == pytest.approx(90.0, abs=1e-4)
    # beyond the corner every point is a root on the far side: p = da = 0.1 - (dalpha - 0.1) / 2
    far = Z[Z[:, 3] > KINK + 1e-6]
    np.testing.assert_allclose(far[:, 5], KINK - 0.5 * (far[:, 3] - KINK), atol=1e-8)
    np.testing.assert_allclose(far[:, 0], far[:, 5], atol=1e-8)


def test_a_step_of_the_equations_ends_the_branch_there():
    cont, zs, ts, end = _trace(0.01)
    Z = np.array(zs)
    assert end == "discontinuity" and not cont.corners
    assert Z[:, 3].max() <= KINK + 1e-9 and Z[-1, 3] == pytest.approx(KINK, abs=1e-3)
    assert cont.jumps(Z[-1], Z[-1] + np.array([0, 0, 0, 1e-3, 0, 0]))
    # a kink alone is no jump
    assert not Continuation(PiecewiseModel(0.0), 0.0, 0.0, Box()).jumps(Z[-1], Z[-1] + np.array([0, 0, 0, 1e-3, 0, 0]))

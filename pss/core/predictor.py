"""The polynomial predictor (linear aerodynamics): :class:`PolynomialPredictor`.

It answers the :class:`pss.core.interface.Predictor` protocol from the explicit solution curve of
the fifth- or ninth-degree PSS polynomial (Eqs. 15, 16). The implementation is split by concept,
and each name is defined (and imported by its callers) in one of these modules:

- :mod:`pss.core.polynomial.curve`: the explicit solution curve da(p) for fixed (de, dr), its monotone pieces
  and segments (design: see that module's docstring);
- :mod:`pss.core.polynomial.roots`: real roots of polynomials (batched), the Fujiwara root bound, bracketing;
- :mod:`pss.core.polynomial.folds`: fold candidates, their polish and verification;
- :mod:`pss.core.polynomial.safety_net`: the sampled monotonicity check of every piece;
- :mod:`pss.core.polynomial.spans`: the part of each piece inside an aileron range;
- :mod:`pss.core.polynomial.bifurcations`: the shared (labelled) curve, Hopf points, :func:`bifurcations`;
- :mod:`pss.core.labels`: the branch numerals I, II, ... (shared with Appendix B);
- :mod:`pss.core.polynomial.branches`: branches over an aileron range;
- :mod:`pss.core.polynomial.solutions`: all solutions at one control setting (:func:`solve`, :func:`basic_state`);
- :mod:`pss.core.model.stability`: Jacobian, eigenvalue labels, characteristic polynomial, Hurwitz tests;
- :mod:`pss.core.polynomial.critical`: critical controls and the critical boundary;
- :mod:`pss.core.polynomial.grid`: :func:`solve_grid`.

The module-level functions ``solve``, ``basic_state``, ``branches``, ``critical_controls``,
``solve_grid``, ... are kept here for one release, for scripts that call
``pss.core.predictor.solve``; new code asks ``predictor_for(ap)`` (:mod:`pss.core.interface`) or
imports from the defining module.
"""

from __future__ import annotations

import numpy as np

from .model.airplane import Airplane
from .polynomial.bifurcations import bifurcations, bifurcations_many, prepared_curve, solution_labels
from .polynomial.branches import BranchSet, branches
from .polynomial.critical import critical_boundary, critical_controls
from .cycles.families import AirplaneCycles, predictor_cycles, predictor_stable_cycles
from .polynomial.curve import NEAR_Q0_TOL
from .polynomial.grid import solve_grid
from .model.pss_equations import phillips_critical_rates
from .polynomial.solutions import Solutions, basic_state, solve
from .model.stability import DEFAULT_ATTRACTOR_GROWTH, charpoly, classify, hurwitz_det, jacobian

__all__ = ["PolynomialPredictor", "Solutions", "BranchSet", "solve", "basic_state", "branches", "bifurcations",
           "bifurcations_many", "critical_controls", "critical_boundary", "solve_grid", "solution_labels",
           "prepared_curve", "DEFAULT_ATTRACTOR_GROWTH", "NEAR_Q0_TOL", "charpoly", "classify", "hurwitz_det",
           "jacobian"]


class PolynomialPredictor:
    """The :class:`pss.core.interface.Predictor` of a linear-aerodynamics airplane (radians, rad/s).

    ``degree`` 5 is Eq. (16) (no q r term), 9 is Eq. (15). Every capability is provided.
    """

    kind = "polynomial"

    def __init__(self, ap: Airplane):
        self.airplane = ap
        self.trim_linear = ap

    def __repr__(self) -> str:
        return f"PolynomialPredictor({self.airplane.name!r})"

    def supports(self, capability: str) -> bool:
        """Every optional capability (critical boundary, Phillips' rates, certificate, Eq. 17)."""
        return True

    def solve(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5,
              growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact") -> Solutions:
        """All real PSS solutions at controls (rad): :func:`pss.core.polynomial.solutions.solve`."""
        return solve(self.airplane, da, de, dr, degree, growth, jacobian_kind)

    def basic_state(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5):
        """(p, q, r, dalpha, beta) on branch I, or None: :func:`pss.core.polynomial.solutions.basic_state`."""
        return basic_state(self.airplane, da, de, dr, degree)

    def branches(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                 points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> BranchSet:
        """Every branch in ``da_range`` (rad): :func:`pss.core.polynomial.branches.branches`."""
        return branches(self.airplane, de, dr, da_range, degree, points_per_branch, growth)

    def bifurcations(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5):
        """Folds and Hopf points in ``da_range`` (rad): :func:`pss.core.polynomial.bifurcations.bifurcations`."""
        return bifurcations(self.airplane, de, dr, da_range, degree)

    def bifurcations_many(self, des, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> list:
        """:meth:`bifurcations` for several elevator values in one batch (the same bits as one by one)."""
        return bifurcations_many(self.airplane, list(des), dr, da_range, degree)

    def critical_controls(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                          growth: float = DEFAULT_ATTRACTOR_GROWTH, use_attractors: bool = True,
                          cycles: bool = False) -> list[dict]:
        """Critical aileron values, one dict per side: :func:`pss.core.polynomial.critical.critical_controls`."""
        return critical_controls(self.airplane, de, dr, da_range, degree, growth, use_attractors, cycles)

    def cycles(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> AirplaneCycles:
        """Families of periodic orbits from every Hopf point in ``da_range`` (rad): :func:`pss.core.cycles.families.predictor_cycles`."""
        return predictor_cycles(self, de, dr, da_range, degree)

    def stable_cycles(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> list:
        """Stable periodic orbits at controls (rad), each (5, m): :func:`pss.core.cycles.families.predictor_stable_cycles`."""
        return predictor_stable_cycles(self, da, de, dr, degree)

    def grid(self, da, de, dr: float = 0.0, *, degree: int = 5, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> dict:
        """Every solution on the grid da x de (rad): :func:`pss.core.polynomial.grid.solve_grid`."""
        return solve_grid(self.airplane, da, de, dr, degree, growth)

    def labels(self, de: float, dr: float, *, degree: int = 5) -> dict:
        """Segment -> numeral of the shared curve (:func:`pss.core.polynomial.bifurcations.solution_labels`)."""
        return solution_labels(self.airplane, float(de), float(dr), degree)

    def naming_degrees(self, degree: int) -> tuple[int, ...]:
        """A ninth-degree solution is named after the fifth-degree branch it lies on, if one is near:
        the ninth degree adds branches next to the roots of Q that would take numerals first."""
        return (5, 9) if degree == 9 else (degree,)

    def critical_boundary(self, de_range, dr: float = 0.0, da_range=(-np.pi / 2, np.pi / 2), n: int = 4001) -> dict:
        """The (de, da) multiple-solution boundary (fifth degree): :func:`pss.core.polynomial.critical.critical_boundary`."""
        return critical_boundary(self.airplane, de_range, dr, da_range, n)

    def phillips_rates(self) -> np.ndarray:
        """Phillips' critical roll rates (positive real roots of Q, Eq. 11), rad/s."""
        return phillips_critical_rates(self.airplane)

    def certify(self, da, de, dr, degree: int = 5, level: str = "basic", growth: float = DEFAULT_ATTRACTOR_GROWTH,
                **kw):
        """The no-jump certificate over a box of controls (:func:`pss.core.certify.certificate.certify`)."""
        # imported on use: the certificate needs python-flint, which nothing else loads
        from .certify.certificate import certify

        return certify(self.airplane, da, de, dr, degree, level, growth, **kw)

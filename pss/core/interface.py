"""The predictor interface: what every PSS predictor answers, and :func:`predictor_for`.

A *predictor* finds the pseudosteady states of one airplane: every solution of the PSS equations at
a control setting, the branches they lie on as the aileron sweeps, the folds and Hopf points of those
branches, and the critical controls at which a jump becomes possible (Schy & Hannah 1977). Two
implementations live in the core:

- :class:`pss.core.predictor.PolynomialPredictor`, for linear aerodynamics: the explicit solution
  curve of the fifth- or ninth-degree polynomial in p (Eqs. 15, 16);
- :class:`pss.core.appendix_b.predictor.AppendixBPredictor`, for derivatives that depend on alpha: the traced
  solution set of (B1)-(B5).

:func:`predictor_for` picks one for an airplane; it is the one place that asks whether the
aerodynamics are linear. Everything above the core (the public API, the jump detector's branch
names, the campaign) asks the predictor, never the airplane's aerodynamics type. A third, JSBSim's
full model of an imported aircraft (:class:`pss.jsbsim_bridge.full_model_predictor.FullModelPredictor`),
lives above the core, which cannot import JSBSim; :func:`pss.predictors.predictor` chooses between
the file's and the full model by name.

Writing a new predictor. Implement the methods of :class:`Predictor` on radians and rad/s:

- ``solve`` returns a :class:`pss.core.polynomial.solutions.Solutions` (one entry per solution, with its
  stability, its ``segment`` on the predictor's own curve and whether it is on the basic branch);
- ``branches`` and ``bifurcations`` return objects with the fields of
  :class:`pss.core.polynomial.branches.BranchSet`: ``curve`` (with ``basic_segment``), ``labels`` (segment ->
  numeral), ``points`` (column -> array), ``folds`` (arrays p, da, q, r, beta, dalpha, seg_a, seg_b,
  min_abs_eig, near_q0) and ``hopf`` (arrays p, da, segment, omega, q, r, beta, dalpha);
- ``critical_controls`` returns one dict per side as :func:`pss.core.polynomial.critical.critical_controls`;
- ``cycles`` and ``stable_cycles``: the periodic orbits of the gravity-free equations from the
  predictor's Hopf points (:func:`pss.core.cycles.families.predictor_cycles`, one implementation for the
  file's predictors; a predictor without them raises :class:`pss.core.errors.NotSupported`);
- ``labels`` numbers the branches with :mod:`pss.core.labels` (the curve exposes
  ``basic_segment`` and ``fold_links``), so that every predictor names branches the same way.

``degree`` is an option of the polynomial predictors (5: Eq. 16, without the q r term; 9: Eq. 15 /
(B5) with it); a predictor without such a choice accepts and ignores it. The optional capabilities
(:meth:`Predictor.critical_boundary`, :meth:`Predictor.phillips_rates`, :meth:`Predictor.certify`,
``jacobian_kind="eq17"``) raise :class:`pss.core.errors.NotSupported` where an implementation lacks
them; ``supports(name)`` tells beforehand.

The linear path never imports :mod:`pss.core.appendix_b.predictor` (nor scipy.optimize): :func:`predictor_for`
loads it only for an airplane that needs it.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from .model.airplane import Airplane
from .predictor import PolynomialPredictor

from .capabilities import CAPABILITIES, RefusesPolynomialCapabilities  # noqa: F401  (the interface's names)


@runtime_checkable
class Predictor(Protocol):
    """The PSS predictor of one airplane (radians and rad/s throughout).

    Attributes
    ----------
    airplane : Airplane
        The airplane it predicts.
    trim_linear : Airplane
        The linear airplane of the trim point (itself for linear aerodynamics): Phillips' rate and
        the classical estimate of the critical aileron are trim-point quantities.
    """

    airplane: Airplane
    trim_linear: Airplane

    def supports(self, capability: str) -> bool:
        """Whether the optional ``capability`` (one of :data:`CAPABILITIES`) is provided."""

    def solve(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5, growth: float = ...,
              jacobian_kind: str = "exact"):
        """Every PSS solution at controls (rad), with stability: a :class:`~pss.core.polynomial.solutions.Solutions`."""

    def basic_state(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> np.ndarray | None:
        """(p, q, r, dalpha, beta) on the basic branch I (rad/s, rad), or None beyond its fold."""

    def branches(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                 points_per_branch: int = 200, growth: float = ...):
        """Every branch for aileron in ``da_range`` (rad), sampled, with stability, folds and Hopf points."""

    def bifurcations(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5):
        """Folds and Hopf points for aileron in ``da_range`` (rad) (``.folds``, ``.hopf``, ``.labels``)."""

    def bifurcations_many(self, des, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> list:
        """:meth:`bifurcations` for several elevator values (rad), in their order."""

    def critical_controls(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5,
                          growth: float = ..., use_attractors: bool = True, cycles: bool = False) -> list[dict]:
        """Critical aileron values for fixed (de, dr) (rad), one dict per side (da > 0, da < 0), with
        the basic branch's Hopf point (``hopf_*``) and, with ``cycles``, where its cycle family
        bounds the basic state (``cycle_da``, ``cycle_kind``; :func:`pss.core.cycles.families.hopf_controls`)."""

    def cycles(self, de: float, dr: float, da_range: tuple[float, float], *, degree: int = 5):
        """The families of periodic orbits of the gravity-free equations from every Hopf point in
        ``da_range`` (rad): a :class:`pss.core.cycles.families.AirplaneCycles` (memoised per setting)."""

    def stable_cycles(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> list:
        """The stable periodic orbits at controls (rad): a list of (5, m) arrays of states along each
        (:func:`pss.core.cycles.families.stable_orbits_at`), for the jump rule's references."""

    def grid(self, da, de, dr: float = 0.0, *, degree: int = 5, growth: float = ...) -> dict:
        """Every solution on the grid da x de (rad): flat arrays i_da, i_de, da, de, p, q, r, beta,
        dalpha, stable, attractor, basic."""

    def labels(self, de: float, dr: float, *, degree: int = 5) -> dict:
        """Segment -> branch numeral of the curve :meth:`solve` reports segments on, whatever the range."""

    def naming_degrees(self, degree: int) -> tuple[int, ...]:
        """The degrees whose branch diagrams name a solution of ``degree``, in order of preference."""

    def critical_boundary(self, de_range, dr: float = 0.0, da_range=..., n: int = 4001) -> dict:
        """Optional: the (de, da) boundary of the multiple-solution region (arrays p, de, da)."""

    def phillips_rates(self) -> np.ndarray:
        """Optional: Phillips' critical roll rates (positive real roots of Q, Eq. 11), rad/s."""

    def certify(self, da, de, dr, degree: int = 5, level: str = "basic", growth: float = ..., **kw):
        """Optional: prove or refute "no jump" over a box of controls (:mod:`pss.core.certify.certificate`)."""


def predictor_for(ap: Airplane) -> Predictor:
    """The predictor of an airplane: polynomial for linear aerodynamics, Appendix B otherwise.

    Predictors hold no state of their own (the curves are memoised by the modules that build them,
    per airplane and controls), so a new one per call costs nothing.

    Parameters
    ----------
    ap : Airplane
        Any airplane (constant or alpha-dependent derivatives).

    Returns
    -------
    Predictor
        :class:`~pss.core.predictor.PolynomialPredictor` if ``ap.is_linear``, else
        :class:`~pss.core.appendix_b.predictor.AppendixBPredictor`.
    """
    if ap.is_linear:
        return PolynomialPredictor(ap)
    # imported here, on first need: the linear path (and the command line's start-up) never loads it
    from .appendix_b.predictor import AppendixBPredictor

    return AppendixBPredictor(ap)

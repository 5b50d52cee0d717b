"""The data types of a calibration: pinned and free coefficients, targets (the paper's statements), specs."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.model.airplane import Airplane
from . import measures

#: Kinds of target: fitted equality and range, a checked statement, recorded information.
KINDS = ("equal", "range", "check", "info")


@dataclass(frozen=True)
class Pinned:
    """A class-typical value: the value used, the range it was taken from, and why (per rad)."""

    value: float
    lo: float
    hi: float
    why: str


@dataclass(frozen=True)
class Free:
    """A calibrated coefficient: optimiser start and bounds (the class-plausible range)."""

    start: float
    lo: float
    hi: float
    why: str


@dataclass(frozen=True)
class Target:
    """One of the paper's PSS statements, as a measurable quantity.

    Attributes
    ----------
    key : ``<airplane>.<name>``, e.g. ``"A.fold_de0"``.
    statement : the paper's statement in words.
    kind : ``"equal"`` (|value - goal| <= tol, fitted), ``"range"`` (lo <= value <= hi, fitted by a
        hinge), ``"check"`` (a boolean statement, verified but not fitted: value must be True),
        ``"info"`` (recorded, never required).
    measure : name of the function of :mod:`pss.calibration.measures` that gives the value; its name
        states the unit.
    args : keyword arguments of the measure (angles in deg, as its parameters are named).
    goal, tol, lo, hi : the goal and its band, in ``unit``.
    unit : the unit of the value, for display.
    fitted : False for statements that are only checked.
    """

    key: str
    statement: str
    kind: str
    measure: str
    args: dict = field(default_factory=dict)
    goal: float = float("nan")
    tol: float = float("nan")
    lo: float = float("nan")
    hi: float = float("nan")
    unit: str = ""
    fitted: bool = True

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"target {self.key}: kind {self.kind!r} is not one of {KINDS}")
        if not callable(getattr(measures, self.measure, None)):
            raise ValueError(f"target {self.key}: no measure {self.measure!r} in pss.calibration.measures")

    def value(self, ap: Airplane):
        """The measured value on ``ap`` (looked up by name at call time)."""
        return getattr(measures, self.measure)(ap, **self.args)

    def met(self, value) -> bool:
        if self.kind == "check":
            return bool(value)
        if self.kind == "info":
            return True
        if value is None or not np.isfinite(value):
            return False
        if self.kind == "equal":
            return abs(value - self.goal) <= self.tol
        return self.lo <= value <= self.hi

    def residual(self, value) -> float:
        """Scaled residual for the optimiser: 1 at the edge of the tolerance band."""
        if value is None or not np.isfinite(value):
            return 10.0
        if self.kind == "equal":
            return (value - self.goal) / self.tol
        # a fitted range ("between 1 and 2 deg") aims at its middle, with half the width as tolerance
        return (value - 0.5 * (self.lo + self.hi)) / (0.5 * (self.hi - self.lo))

    def goal_text(self) -> str:
        if self.kind == "check":
            return "true"
        if self.kind == "info":
            return "(none)"
        if self.kind == "equal":
            return f"{self.goal:g} +/- {self.tol:g} {self.unit}".strip()
        return f"{self.lo:g} .. {self.hi:g} {self.unit}".strip()


def is_fitted(t: Target) -> bool:
    """True for a target the optimiser fits (equal or range, not marked checked-only)."""
    return t.fitted and t.kind in ("equal", "range")


@dataclass(frozen=True)
class Spec:
    """Everything that defines one airplane's calibration."""

    name: str
    title: str
    airplane_class: str
    alpha0_deg: float
    alpha0_why: str
    geometry: dict  # wing_area_ft2, span_ft, chord_ft, weight_lb
    geometry_why: str
    pinned: dict  # coefficient -> Pinned
    free: dict  # coefficient -> Free
    targets: tuple
    #: If set, C_lda is not free but fixed by the classical estimate: L_da/|L_p| = p_crit / da_classical
    classical: tuple | None = None  # (p_crit rad/s, da_classical deg)
    notes: tuple = field(default_factory=tuple)
    #: Extra optimiser starts (each a dict of free-parameter values); the fit keeps the best.
    extra_starts: tuple = field(default_factory=tuple)

"""The fit: free coefficients of a spec by :func:`scipy.optimize.least_squares` from fixed, listed starts.

Deterministic: fixed starts, a fixed evaluation limit and finite-difference step, no randomness.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import least_squares

from ..core.model.airplane import Airplane
from .model import build_airplane, coefficients
from .spec import Spec, is_fitted


def _residuals(spec: Spec, x) -> np.ndarray:
    ap = build_airplane(spec, coefficients(spec, x))
    return np.array([t.residual(t.value(ap)) for t in spec.targets if is_fitted(t)])


@dataclass
class FitResult:
    """A calibrated airplane: its spec, coefficients (per rad; alpha0 in deg), airplane, the rows
    (target, achieved value, met), the optimiser's evaluations and final cost."""

    spec: Spec
    coeffs: dict
    airplane: Airplane
    rows: list  # (target, value, met)
    nfev: int
    cost: float


#: Optimiser settings (fixed: the calibration is deterministic).
MAX_NFEV = 60
DIFF_STEP = 1e-3


def fit(spec: Spec, on_eval: Callable[[int], None] | None = None) -> FitResult:
    """Calibrate the free coefficients of ``spec`` to its fitted targets (deterministic).

    ``on_eval(n)``, if given, is called after each evaluation of the targets (n = evaluations so far),
    for a progress display."""
    names = list(spec.free)
    nfev, cost = 0, 0.0
    x = None
    if names:
        lo = np.array([spec.free[n].lo for n in names])
        hi = np.array([spec.free[n].hi for n in names])
        starts = [{n: spec.free[n].start for n in names}] + [dict(s) for s in spec.extra_starts]
        best = None
        count = [0]
        for st in starts:  # fixed, listed starts: the targets are not smooth everywhere
            x0 = np.array([st.get(n, spec.free[n].start) for n in names])
            def residuals(x):
                out = _residuals(spec, x)
                count[0] += 1
                if on_eval is not None:
                    on_eval(count[0])
                return out

            sol = least_squares(residuals, x0, bounds=(lo, hi), x_scale=hi - lo,
                                diff_step=DIFF_STEP, max_nfev=MAX_NFEV, method="trf")
            nfev += int(sol.nfev)
            if best is None or sol.cost < best.cost:
                best = sol
        x, cost = best.x, float(best.cost)
    C = coefficients(spec, x)
    ap = build_airplane(spec, C)
    return FitResult(spec, C, ap, evaluate(spec, ap), nfev, cost)


def evaluate(spec: Spec, ap: Airplane) -> list:
    """(target, achieved value, met) for every target of the spec, measured on ``ap`` (no fit)."""
    rows = []
    for t in spec.targets:
        v = t.value(ap)
        rows.append((t, v, t.met(v)))
    return rows

"""All real PSS solutions at one control setting (Eqs. 9, 15, 16, 17).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.airplane import Airplane
from .bifurcations import solution_curve
from .curve import NEAR_Q0_TOL, _check_degree, _defined_at_q0, polish_on_equations
from .roots import _poly_scale, real_roots
from ..model.pss_equations import polynomials, pss_state
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH, classify, jacobian


# --- single control setting ----------------------------------------------------------------
@dataclass
class Solutions:
    """All real PSS solutions at one control setting (arrays, one entry per solution, by p)."""

    da: float
    de: float
    dr: float
    degree: int
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    beta: np.ndarray
    dalpha: np.ndarray
    eig: np.ndarray
    stable: np.ndarray
    attractor: np.ndarray
    max_real_eig: np.ndarray
    near_q0: np.ndarray
    basic: np.ndarray
    segment: np.ndarray
    discarded_at_q0: list = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.p)

    def state(self, i: int) -> np.ndarray:
        """(p, q, r, dalpha, beta) of solution i."""
        return np.array([self.p[i], self.q[i], self.r[i], self.dalpha[i], self.beta[i]])


def solve(ap: Airplane, da: float, de: float, dr: float = 0.0, degree: int = 5,
          growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact") -> Solutions:
    """All real PSS solutions at controls (rad), with their stability.

    Degree 5 roots that fall on a root of Q are discarded unless they are multiple roots, as the
    paper prescribes (the truncated Eq. 12 is singular there). Roots of either degree at a root of
    Q where Eq. (9) has no unique solution (the 4x4 system is singular) are discarded too. Both
    are listed in ``discarded_at_q0``. Degree 9 roots near Q = 0 are kept and flagged ``near_q0``.

    References: Eqs. (9), (15), (16), (17).
    """
    _check_degree(degree)
    P = polynomials(ap)
    coef = P.V5(da, de, dr) if degree == 5 else P.N9(da, de, dr)
    ps = polish_on_equations(ap, real_roots(coef), da, de, dr, degree)
    qrel = np.abs(npoly.polyval(ps, P.Q)) / _poly_scale(P.Q, ps) if len(ps) else np.zeros(0)
    discarded = []
    if degree == 5 and len(ps):
        on_q = qrel < 1e-10
        dV = npoly.polyval(ps, npoly.polyder(coef)) / np.maximum(_poly_scale(npoly.polyder(coef), ps), 1e-300)
        drop = on_q & (np.abs(dV) > 1e-6)  # a simple root on Q = 0 is spurious
        discarded = list(ps[drop])
        ps, qrel = ps[~drop], qrel[~drop]
    x = np.zeros((len(ps), 4))
    singular = np.zeros(len(ps), bool)
    for i, pi in enumerate(ps):  # per root: p may be an exact eigenvalue of M (Eq. 9 undefined)
        try:
            x[i] = pss_state(ap, pi, da, de, dr)
        except np.linalg.LinAlgError:
            singular[i] = True
    if len(ps):
        singular |= ~_defined_at_q0(ap, ps, x[:, 0], x[:, 1], x[:, 2], x[:, 3], da, de, dr, degree)
    if np.any(singular):
        discarded += list(ps[singular])
        ps, qrel, x = ps[~singular], qrel[~singular], x[~singular]
    q, r, beta, dalpha = x.T
    J = jacobian(ap, ps, q, r, dalpha, beta, degree, jacobian_kind)
    eig = np.linalg.eigvals(J) if len(ps) else np.zeros((0, 5), complex)
    stable, attractor, max_re = classify(eig, growth)
    curve = solution_curve(ap, de, dr, degree)
    seg = np.array([curve.locate(pi, da) for pi in ps], dtype=int)
    basic = seg == curve.basic_segment if curve.basic_segment is not None else np.zeros(len(ps), bool)
    return Solutions(da, de, dr, degree, ps, q, r, beta, dalpha, eig, stable, attractor, max_re,
                     qrel < NEAR_Q0_TOL if degree == 9 else np.zeros(len(ps), bool), basic, seg,
                     discarded)


def basic_state(ap: Airplane, da: float, de: float, dr: float = 0.0, degree: int = 5):
    """(p, q, r, dalpha, beta) on the basic branch I at these controls, or None beyond its fold."""
    sol = solve(ap, da, de, dr, degree)
    idx = np.flatnonzero(sol.basic)
    if not len(idx):
        return None
    i = idx[np.argmin(np.abs(sol.p[idx]))]
    return sol.state(i)

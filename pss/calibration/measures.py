"""The measurable PSS quantities the calibration targets name (degrees and deg/s at this edge).

Every public function here takes an :class:`~pss.core.model.airplane.Airplane` first and returns the value
its name states: ``*_deg`` an angle in degrees, ``*_degps`` a rate in deg/s, ``*_ratio`` a ratio, a
``bool`` for a statement, an ``int`` for a count. A :class:`~pss.calibration.spec.Target` names one of
them (``measure``) with its arguments, so the targets are data. Aileron values are searched on the
positive side within :data:`DA_SEARCH_DEG`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..core import predictor as pr
from ..core.model.airplane import Airplane
from ..core.polynomial.critical import basic_fold
from ..core.model.pss_equations import classical_critical_aileron, polynomials
from ..core.polynomial.roots import real_roots

D2R = math.pi / 180.0
R2D = 180.0 / math.pi
#: Aileron range searched by every target, deg (wide enough for airplane D's 56 deg).
DA_SEARCH_DEG = 85.0


def _rng():
    return (-DA_SEARCH_DEG * D2R, DA_SEARCH_DEG * D2R)


def _nan_if_none(d, key):
    return float("nan") if d is None else float(d[key])


# --- building blocks (dicts in deg and deg/s) ------------------------------------------------
def critical(ap: Airplane, de_deg: float) -> dict:
    """Critical controls on the positive-aileron side.

    Parameters
    ----------
    ap : the airplane.
    de_deg : elevator, deg.

    Returns
    -------
    dict
        ``basic_fold_da_deg``, ``first_other_stable_da_deg`` (deg), ``basic_fold_p_degps``,
        ``first_other_stable_p_degps`` (deg/s); NaN where there is none in range.
    """
    return dict(_critical(ap, float(de_deg)))


@functools.lru_cache(maxsize=64)
def _critical(ap: Airplane, de_deg: float) -> dict:
    # one airplane's statements ask for the same (airplane, de) up to four times (C); callers get a copy
    row = pr.critical_controls(ap, de_deg * D2R, 0.0, _rng())[0]
    return {"basic_fold_da_deg": row["basic_fold_da"] * R2D,
            "first_other_stable_da_deg": row["first_other_stable_da"] * R2D,
            "basic_fold_p_degps": row["basic_fold_p"] * R2D,
            "first_other_stable_p_degps": row["first_other_stable_p"] * R2D}


def other_stable(ap: Airplane, da_deg: float, de_deg: float = 0.0) -> dict | None:
    """The stable (attractor) non-basic solution with the largest p of the aileron's sign.

    Returns
    -------
    dict or None
        ``p_degps`` (deg/s), ``beta_deg``, ``dalpha_deg`` (deg), ``stable`` (bool); None if there is none.
    """
    s = pr.solve(ap, da_deg * D2R, de_deg * D2R, 0.0)
    m = s.attractor & ~s.basic & (np.sign(s.p) == np.sign(da_deg))
    if not np.any(m):
        return None
    i = np.flatnonzero(m)[np.argmax(np.abs(s.p[m]))]
    return dict(p_degps=s.p[i] * R2D, beta_deg=s.beta[i] * R2D, dalpha_deg=s.dalpha[i] * R2D,
                stable=bool(s.stable[i]))


def stable_branch_beyond_fold(ap: Airplane, de_deg: float, beyond_deg: float = 1.0) -> dict | None:
    """:func:`other_stable` just beyond the basic fold (``beyond_deg`` past it, deg); None without a fold."""
    f = basic_fold_deg(ap, de_deg)
    if not np.isfinite(f):
        return None
    return other_stable(ap, f + beyond_deg, de_deg)


# --- the measures the targets name ---------------------------------------------------------
def basic_fold_deg(ap: Airplane, de_deg: float) -> float:
    """Aileron (deg, > 0) where the basic branch I disappears, NaN if it never does in range.

    From the folds alone: the same value as ``critical(...)["basic_fold_da_deg"]``."""
    return basic_fold(ap, de_deg * D2R, 0.0, _rng())[0] * R2D


def critical_aileron_deg(ap: Airplane, de_deg: float) -> float:
    """Smallest positive aileron (deg) at which a jump is predicted: basic fold or another stable branch."""
    c = critical(ap, de_deg)
    vals = [v for v in (c["basic_fold_da_deg"], c["first_other_stable_da_deg"]) if np.isfinite(v) and v > 0]
    return min(vals) if vals else float("nan")


def first_other_stable_da_deg(ap: Airplane, de_deg: float) -> float:
    """Smallest positive aileron (deg) where a stable non-basic branch appears, NaN if none in range."""
    return critical(ap, de_deg)["first_other_stable_da_deg"]


def classical_critical_aileron_deg(ap: Airplane, p_radps: float) -> float:
    """The classical estimate (deg): the aileron whose linear roll rate (2V/b)(C_lda/C_lp) da reaches ``p_radps``."""
    return classical_critical_aileron(ap, p_radps) * R2D


def n_solutions_at_zero(ap: Airplane, de_deg: float) -> int:
    """Number of PSS solutions at da = 0 (elevator ``de_deg``, deg)."""
    return int(len(pr.solve(ap, 0.0, de_deg * D2R, 0.0).p))


def single_solution_at_zero(ap: Airplane, de_deg: float) -> bool:
    """A single PSS solution at da = 0: no autorotation."""
    return n_solutions_at_zero(ap, de_deg) == 1


def multiple_solutions_at_zero(ap: Airplane, de_deg: float) -> bool:
    """Several PSS solutions at da = 0: autorotation."""
    return n_solutions_at_zero(ap, de_deg) > 1


def first_multiple_deg(ap: Airplane, de_deg: float = 0.0) -> float:
    """Smallest positive aileron (deg) where multiple PSS solutions appear (the lowest fold of any branch)."""
    if n_solutions_at_zero(ap, de_deg) > 1:
        return 0.0
    bs = pr.branches(ap, de_deg * D2R, 0.0, _rng())
    da = bs.folds["da"]
    da = da[da > 0]
    return float(da.min() * R2D) if len(da) else float("nan")


def autorotation_onset_de_deg(ap: Airplane) -> float:
    """Smallest pitch-down elevator (deg, > 0) at which multiple solutions exist at da = 0.

    At da = 0 the fifth-degree V (Eq. 16) is V0(p) + de Ve(p); the solution count at da = 0 changes
    where de(p) = -V0/Ve has an extremum, i.e. at the real roots of V0' Ve - V0 Ve'. Returns 0 if there
    are several solutions at de = 0 already, NaN if none appear for de > 0.
    """
    if n_solutions_at_zero(ap, 0.0) > 1:
        return 0.0  # already autorotational without elevator
    P = polynomials(ap)
    V0, Ve = P.V[0], P.V[2]
    if V0[0] == 0.0 and Ve[0] == 0.0:  # p = 0 solves V for every de: divide it out (keeps the pitchfork)
        V0, Ve = V0[1:], Ve[1:]
    W = npoly.polysub(npoly.polymul(npoly.polyder(V0), Ve), npoly.polymul(V0, npoly.polyder(Ve)))
    ps = real_roots(W)
    with np.errstate(divide="ignore", invalid="ignore"):
        de = -npoly.polyval(ps, V0) / npoly.polyval(ps, Ve)
    de = de[np.isfinite(de) & (de > 0)]
    return float(de.min() * R2D) if len(de) else float("nan")


def basic_p_degps(ap: Airplane, da_deg: float, de_deg: float = 0.0) -> float:
    """Roll rate (deg/s) on the basic branch, NaN beyond its fold."""
    x = pr.basic_state(ap, da_deg * D2R, de_deg * D2R, 0.0)
    return float("nan") if x is None else float(x[0] * R2D)


def has_stable_branch_beyond_fold(ap: Airplane, de_deg: float) -> bool:
    """A stable non-basic branch exists 1 deg past the basic fold."""
    return stable_branch_beyond_fold(ap, de_deg) is not None


def beyond_fold_p_ratio(ap: Airplane, de_deg: float) -> float:
    """p on the stable branch 1 deg past the basic fold over p on the basic branch at its fold."""
    return _nan_if_none(stable_branch_beyond_fold(ap, de_deg), "p_degps") / critical(ap, de_deg)["basic_fold_p_degps"]


def beyond_fold_beta_deg(ap: Airplane, de_deg: float) -> float:
    """beta (deg) on the stable branch 1 deg past the basic fold."""
    return _nan_if_none(stable_branch_beyond_fold(ap, de_deg), "beta_deg")


def beyond_fold_abs_beta_deg(ap: Airplane, de_deg: float) -> float:
    """|beta| (deg) on the stable branch 1 deg past the basic fold."""
    return abs(beyond_fold_beta_deg(ap, de_deg))


def beyond_fold_dalpha_deg(ap: Airplane, de_deg: float) -> float:
    """dalpha (deg) on the stable branch 1 deg past the basic fold."""
    return _nan_if_none(stable_branch_beyond_fold(ap, de_deg), "dalpha_deg")


def beyond_fold_total_alpha_deg(ap: Airplane, de_deg: float) -> float:
    """Total angle of attack alpha0 + dalpha (deg) on the stable branch 1 deg past the basic fold."""
    return ap.alpha0 * R2D + beyond_fold_dalpha_deg(ap, de_deg)


def alpha_jump_deg(ap: Airplane, de_deg: float) -> float:
    """dalpha on the stable branch 1 deg past the basic fold minus dalpha on the basic branch at the fold, deg."""
    f = basic_fold_deg(ap, de_deg)
    if not np.isfinite(f):
        return float("nan")
    x = pr.basic_state(ap, (f - 1e-6) * D2R, de_deg * D2R)
    o = other_stable(ap, f + 1.0, de_deg)
    if x is None or o is None:
        return float("nan")
    return o["dalpha_deg"] - x[3] * R2D


def saturation_ratio(ap: Airplane, da_small_deg: float = 2.0, da_big_deg: float = 20.0) -> float:
    """Secant gain p/da of the basic branch at ``da_big_deg`` over that at ``da_small_deg`` (1 = linear)."""
    return (basic_p_degps(ap, da_big_deg) / da_big_deg) / (basic_p_degps(ap, da_small_deg) / da_small_deg)


def basic_p_at_branch_onset_degps(ap: Airplane, de_deg: float = 0.0) -> float:
    """Roll rate (deg/s) on the basic branch where the first other stable branch appears."""
    da = critical(ap, de_deg)["first_other_stable_da_deg"]
    return basic_p_degps(ap, da, de_deg) if np.isfinite(da) else float("nan")


def branch_onset_p_ratio(ap: Airplane, de_deg: float = 0.0) -> float:
    """p on the new stable branch over p on the basic branch, both 0.01 deg past the branch's onset aileron."""
    da = critical(ap, de_deg)["first_other_stable_da_deg"]
    if not np.isfinite(da):
        return float("nan")
    o = other_stable(ap, da + 0.01, de_deg)
    pb = basic_p_degps(ap, da + 0.01, de_deg)
    return _nan_if_none(o, "p_degps") / pb if o is not None and np.isfinite(pb) else float("nan")


def pitch_effect_deg(ap: Airplane, de_deg: float, basic_only: bool = False) -> float:
    """Critical aileron at ``de_deg`` minus that at de = 0, deg.

    ``basic_only``: the critical aileron is where the basic branch disappears (the paper's criterion for
    airplane A); otherwise the smaller of that and the onset of another stable branch.
    """
    f = basic_fold_deg if basic_only else critical_aileron_deg
    return f(ap, de_deg) - f(ap, 0.0)

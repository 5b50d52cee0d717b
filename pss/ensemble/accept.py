"""PSS acceptance: does a member meet every PSS statement of its airplane (the targets of pss.calibration)?

The statements are exactly those the shipped calibration uses (:data:`pss.calibration.SPECS`, ``targets``):
fitted ones ("equal"/"range" with their tolerance band) and checked ones; "info" targets are recorded, never
required. Evaluation stops at the first statement not met (most samples fail the first one), so the
features of a rejected member are NaN after the statement that rejected it.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from ..calibration import SPECS
from ..core.model.airplane import Airplane
from .sample import member_airplane

#: The PSS statement (calibration target) that is the paper's PSS critical aileron of each airplane; its goal
#: is the value the paper states (deg, our sign convention) and its statement says where.
PAPER_PSS_CRITICAL = {"A": "A.fold_de0", "B": "B.fold_de2", "C": "C.III_onset", "D": "D.first_multiple"}


def critical_target(airplane: str):
    """The :class:`pss.calibration.Target` of the paper's PSS critical aileron of ``airplane``."""
    return next(t for t in SPECS[airplane].targets if t.key == PAPER_PSS_CRITICAL[airplane])


def feature_name(key: str) -> str:
    """Column name of a PSS statement's value: ``A.fold_de0`` -> ``pss_fold_de0``."""
    return "pss_" + key.split(".", 1)[1]


def accept(airplane: str, ap: Airplane) -> dict:
    """Evaluate the PSS statements in order; returns ``accepted``, ``rejected_by`` and one value per statement."""
    out = {"accepted": True, "rejected_by": ""}
    for t in SPECS[airplane].targets:
        out[feature_name(t.key)] = math.nan
    for t in SPECS[airplane].targets:
        try:
            v = t.value(ap)
        except (ValueError, ArithmeticError, RuntimeError, IndexError) as err:  # a degenerate member
            out.update(accepted=False, rejected_by=f"{t.key} ({type(err).__name__})")
            break
        out[feature_name(t.key)] = float(v) if v is not None else math.nan
        if not t.met(v):
            out.update(accepted=False, rejected_by=t.key)
            break
    crit_key = PAPER_PSS_CRITICAL[airplane]
    out["pss_critical_da_deg"] = out[feature_name(crit_key)]
    return out


#: Conditioned sampling: one coefficient per airplane is not drawn but solved (within its prior range) so
#: that the airplane's main "equal" PSS statement holds -- the coefficient pss.calibration fits for it.
#: (Measured: projecting C's members onto its statements -- a bounded least-squares fit of the five
#: coefficients pss.calibration fits for C, from the drawn values or from the shipped calibration, up to 20
#: iterations, the checked ranges as hinges -- accepted none of the 7 members tried that pass the checks
#: "single solution" and "p saturates": the fit trades "p saturates" (gain ratio <= 0.75, drifting to 0.76-0.81)
#: or "basic p near 60 deg/s" (stuck at 53.9, C_lda at its prior bound) against the others. Not shipped.)
#: What was tried to reach airplane C's PSS statements, measured (seed 1, prior fighter_1970s unless
#: said); shown on the ensemble report page for every figure no member reproduces. Nothing below is shipped:
#: the shipped sampler is the 1-D conditioning of SOLVE_FOR.
SAMPLERS_TRIED = {
    "C": (
        "(1) the shipped sampler, C_lbeta solved (in [-0.25, -0.01]) for branch III at 24 deg: 0 of 4,096 accepted "
        "(rejected by C.saturation 3,261, C.III_onset 388, C.basic_p 259, C.III_ratio 122, C.autorot_de3 61, "
        "C.fold_de3 5); "
        "(2) two coefficients per draw, (C_lbeta, C_lda) by bounded least squares (scipy, 20 evaluations) on "
        "III_onset = 24 deg and basic p = 60 deg/s from the 1-D solution: 0 of 64 (saturation 51, III_onset 6, "
        "autorot_de3 4, III_ratio 3; 0.46 s per member); "
        "(3) three per draw, (C_lbeta, C_lda, C_mde) on III_onset, basic p and the fold at de = 3 deg (30 "
        "evaluations): 0 of 24, the fold at de = 3 deg undefined at every end point (4.5 s per member); "
        "(4) a five-coefficient projection (issue 12b): 0 of 7; "
        "(5) (1) and (2) with C_mq restricted to pss.calibrate's -8 .. -2 (not the shipped prior): 0 of 128 and "
        "0 of 64 (saturation 70 and 33). The first statement most draws fail, 'basic p saturates' (gain ratio <= "
        "0.75), is a range no coefficient is solved for; over the 3,914 members of (1) with a value its Spearman "
        "correlation is -0.50 with C_mq, -0.36 with C_lda, -0.22 with alpha0 (a less damped pitch, more aileron "
        "power and a higher trim alpha saturate more); "
        "(6) the shipped sampler (1) drawing every coefficient and alpha0 from pss.calibrate's ranges for C (the "
        "issue text's sampler, which reported 125 of 20,480): 1 of 4,096 accepted (member 3099: C_lbeta -0.105, "
        "C_lda 0.120, C_mq -2.21, C_mde -1.44, alpha0 4.6 deg; the rest rejected by saturation 2,311, "
        "III_onset 827, basic p 541, III ratio 285, autorot_de3 110, fold_de3 20, onset_de 1), and that member "
        "reproduces neither Fig. 7 (no jump at 24 deg in Appendix A, gravity-free or JSBSim) nor Fig. 9 in "
        "Appendix A or JSBSim (no jump at 6 deg; the gravity-free model jumps)"),
}

SOLVE_FOR = {"A": ("Clb", "A.fold_de0"), "B": ("Clda", "B.fold_de2"), "C": ("Clb", "C.III_onset"),
             "D": ("Clda", "D.first_multiple")}
GRID = 5
BISECT = 4


def condition(airplane: str, row: dict, lo: float, hi: float) -> tuple[dict, str]:
    """Replace ``row[name]`` by the root of (statement - goal) in [lo, hi]; returns (row, "" or why not).

    A coarse scan (:data:`GRID` points; :data:`BISECT` bisections to find where the statement becomes
    defined between a defined and an undefined point) finds the first sign change between finite values, then
    Brent's method narrows it (x to 1e-3 of the range). No root: the row is unchanged, the reason
    is returned (the member is then rejected by that statement).
    """
    name, key = SOLVE_FOR[airplane]
    t = next(t for t in SPECS[airplane].targets if t.key == key)

    def f(x):
        r = dict(row)
        r[name] = x
        try:
            v = t.value(member_airplane(airplane, r))
        except (ValueError, ArithmeticError, RuntimeError, IndexError):
            return math.nan
        return float(v) - t.goal if v is not None else math.nan

    xs = [lo + (hi - lo) * i / (GRID - 1) for i in range(GRID)]
    fs = [f(x) for x in xs]
    # where the statement is undefined on one side (no fold / no branch in range), move that end inward
    # by bisection towards the defined side until it is defined, so a root near the edge is not missed
    k = 0
    while k < len(xs) - 1:
        a, b, fa, fb = xs[k], xs[k + 1], fs[k], fs[k + 1]
        if math.isfinite(fa) != math.isfinite(fb):
            for _ in range(BISECT):
                m = 0.5 * (a + b)
                fm = f(m)
                if math.isfinite(fm) == math.isfinite(fa):
                    a, fa = m, fm
                else:
                    b, fb = m, fm
            xs[k + 1:k + 1], fs[k + 1:k + 1] = [a, b], [fa, fb]
            k += 3
        else:
            k += 1
    for i in range(len(xs) - 1):
        a, b, fa, fb = xs[i], xs[i + 1], fs[i], fs[i + 1]
        if math.isfinite(fa) and abs(fa) <= 0.25 * t.tol:
            r = dict(row); r[name] = a
            return r, ""
        if math.isfinite(fa) and math.isfinite(fb) and fa * fb < 0:
            try:
                x = brentq(f, a, b, xtol=1e-3 * (hi - lo), rtol=1e-4, maxiter=20)
            except ValueError:  # NaN inside the bracket
                continue
            if abs(f(x)) <= t.tol:  # a true root, not a jump of the statement across the bracket
                r = dict(row); r[name] = float(x)
                return r, ""
    if math.isfinite(fs[-1]) and abs(fs[-1]) <= 0.25 * t.tol:
        r = dict(row); r[name] = xs[-1]
        return r, ""
    return dict(row), f"{name}: no root of {key} in [{lo:g}, {hi:g}]"

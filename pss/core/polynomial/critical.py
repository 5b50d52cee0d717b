"""Critical controls for fixed (de, dr): basic-branch fold, first other stable branch, autorotation;
and the (de, da) boundary of the multiple-solution region.
"""

from __future__ import annotations

import math
import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.airplane import Airplane
from .bifurcations import bifurcations
from ..cycles.families import hopf_controls
from .branches import BranchSet, branches
from .roots import fujiwara_bound
from ..model.pss_equations import polynomials
from .solutions import solve
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH, _stability


#: Sub-intervals per round of the vectorised search for a stability transition (:func:`_refine_onset`).
ONSET_SECTIONS = 32


# --- critical controls ----------------------------------------------------------------------
def critical_controls(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], degree: int = 5,
                      growth: float = DEFAULT_ATTRACTOR_GROWTH, use_attractors: bool = True,
                      cycles: bool = False) -> list[dict]:
    """Critical aileron values for fixed (de, dr), one dict per side (da > 0 and da < 0).

    - ``basic_fold_da``: where the basic branch disappears (its fold nearest da = 0 on that side);
    - ``first_other_stable_da``: smallest |da| on that side where another branch has a stable
      (or, with ``use_attractors``, attractor) solution, so that a jump becomes possible;
    - ``autorotation``: more than one solution at da = 0 (the paper's criterion);
    - ``hopf_da``, ``hopf_p``, ``hopf_l1``, ``hopf_kind``: where the basic branch loses stability at a
      Hopf point before its fold, with the first Lyapunov coefficient (sub- or supercritical); with
      ``cycles``, ``cycle_da`` and ``cycle_kind``: where the unstable cycle that bounds the basic
      state's basin is born (subcritical: its fold of cycles or homoclinic end), or where the stable
      cycle ends (supercritical) (:func:`pss.core.cycles.families.hopf_controls`).
    Transitions are located by bisection on the solution curve (explicit in p) to 1e-12 rad/s.
    """
    bs = branches(ap, de, dr, da_range, degree, growth=growth)
    curve = bs.curve
    sol0 = solve(ap, 0.0, de, dr, degree, growth)
    valid0 = ~sol0.near_q0
    n0 = int(valid0.sum())
    other0 = valid0 & ~sol0.basic
    good = sol0.attractor if use_attractors else sol0.stable
    out = []
    pts = bs.points
    okpts = pts["attractor"] if use_attractors else pts["stable"]
    if degree == 9 and "near_q0" in pts:
        okpts = okpts & ~pts["near_q0"]
    for side in (+1, -1):
        row = dict(side=side, de=de, dr=dr, degree=degree, autorotation=n0 > 1, n_solutions_at_zero=n0,
                   other_attractor_at_zero=bool(np.any(other0 & good)))
        # basic fold
        basic = curve.basic_segment
        row.update(zip(("basic_fold_da", "basic_fold_p"), _basic_fold(bs.folds, basic, side)))
        # first other stable / attractor branch
        sel = (pts["segment"] != (basic if basic is not None else -99)) & okpts & (side * pts["da"] >= 0)
        at_zero = other0 & good & (np.sign(sol0.p) == side)
        if np.any(at_zero):  # already there at zero aileron (a stable autorotation): the onset is 0
            j = np.flatnonzero(at_zero)[np.argmin(np.abs(sol0.p[at_zero]))]
            row.update(first_other_stable_da=0.0, first_other_stable_p=float(sol0.p[j]),
                       first_other_stable_branch=bs.labels.get(int(sol0.segment[j]), "?"))
        elif np.any(sel):
            j = np.flatnonzero(sel)[np.argmin(np.abs(pts["da"][sel]))]
            da_j, p_j, seg_j = _refine_onset(bs, j, use_attractors, growth)
            row.update(first_other_stable_da=da_j, first_other_stable_p=p_j,
                       first_other_stable_branch=bs.labels.get(seg_j, "?"))
        else:
            row.update(first_other_stable_da=np.nan, first_other_stable_p=np.nan,
                       first_other_stable_branch="")
        out.append(row)
    return hopf_controls(ap, de, dr, da_range, degree, bs, out, cycles)


def _basic_fold(f: dict, basic, side: int) -> tuple[float, float]:
    """(da, p) of the basic branch's fold nearest da = 0 on one side (NaN, NaN if none)."""
    m = ((f["seg_a"] == basic) | (f["seg_b"] == basic)) & (np.sign(f["da"]) == side) & ~f["near_q0"]
    if np.any(m):
        j = np.flatnonzero(m)[np.argmin(np.abs(f["da"][m]))]
        return float(f["da"][j]), float(f["p"][j])
    return np.nan, np.nan


def basic_fold(ap: Airplane, de: float, dr: float, da_range: tuple[float, float], side: int = +1,
               degree: int = 5) -> tuple[float, float]:
    """(da, p) where the basic branch disappears on one side: the ``basic_fold_*`` of :func:`critical_controls`
    from the folds alone (no branch sampling, no stability of other branches), for callers that need only it."""
    bif = bifurcations(ap, de, dr, (float(da_range[0]), float(da_range[1])), degree, DEFAULT_ATTRACTOR_GROWTH, "exact")
    return _basic_fold(bif.folds, bif.curve.basic_segment, side)


def _refine_onset(bs: BranchSet, j: int, use_attractors: bool, growth: float):
    """Bisect between sample j (good) and its neighbour of smaller |da| on the same segment (bad)."""
    pts, curve = bs.points, bs.curve
    seg = pts["segment"][j]
    same = np.flatnonzero(pts["segment"] == seg)
    k = None
    for nb in (j - 1, j + 1):
        if nb in same and abs(pts["da"][nb]) < abs(pts["da"][j]):
            k = nb
    if k is None:  # already at a segment end (a fold or the range limit): that is the onset
        return float(pts["da"][j]), float(pts["p"][j]), int(seg)
    sheet = next(pc.sheet for pc in curve.pieces if pc.segment == seg
                 and pc.p_lo <= pts["p"][j] <= pc.p_hi)
    key = 1 if use_attractors else 0

    def good(p):
        da = curve.da_of_p(p, sheet)
        res = _stability(curve, p, da, growth, "exact")
        return res[6] if key else res[5]

    # 32-section: each round evaluates 31 interior points in one vectorised call and keeps the
    # interval from the last good point before the first bad one (counted from the good end), so
    # 1e-12 is reached in 8 rounds instead of 40 scalar bisections
    pg, pb = float(pts["p"][j]), float(pts["p"][k])
    u = np.arange(1, ONSET_SECTIONS) / ONSET_SECTIONS
    for _ in range(20):
        if abs(pg - pb) < 1e-12 * (1 + abs(pg)):
            break
        x = pg + (pb - pg) * u
        ok = good(x)
        first_bad = int(np.argmin(ok)) if not np.all(ok) else len(x)
        if first_bad > 0:
            pg = float(x[first_bad - 1])
        if first_bad < len(x):
            pb = float(x[first_bad])
    return float(curve.da_of_p(pg, sheet)), pg, int(seg)


def critical_boundary(ap: Airplane, de_range: tuple[float, float], dr: float = 0.0,
                      da_range: tuple[float, float] = (-math.pi / 2, math.pi / 2), n: int = 4001) -> dict:
    """The (de, da) boundary of the multiple-solution region (fifth degree), explicit in p.

    V = 0 and dV/dp = 0 are linear in (da, de) at each p, so each p gives one boundary point.
    Returns arrays p, da, de (rad), NaN-separated where the curve leaves the box.
    """
    P = polynomials(ap)
    V0 = P.V[0] + dr * P.V[3]
    Va, Ve = P.V[1], P.V[2]
    # Every boundary point is a real root p of V0 + da Va + de Ve with (de, da) in the box, so the
    # project's one root bound covers them all (fujiwara_bound, as for the solution curve): its
    # coefficient bound |V0_k| + s |W_k| with W = (da_max |Va| + de_max |Ve|) / s, s the larger range.
    da_max = max(abs(da_range[0]), abs(da_range[1]))
    de_max = max(abs(de_range[0]), abs(de_range[1]))
    s = max(da_max, de_max, 1e-300)
    R = fujiwara_bound(V0, (da_max * np.abs(Va) + de_max * np.abs(Ve)) / s, np.zeros(1), s)
    ps = np.linspace(-R, R, n)
    a11, a12, b1 = npoly.polyval(ps, Va), npoly.polyval(ps, Ve), -npoly.polyval(ps, V0)
    a21, a22 = npoly.polyval(ps, npoly.polyder(Va)), npoly.polyval(ps, npoly.polyder(Ve))
    b2 = -npoly.polyval(ps, npoly.polyder(V0))
    det = a11 * a22 - a12 * a21
    with np.errstate(divide="ignore", invalid="ignore"):
        da = (b1 * a22 - a12 * b2) / det
        de = (a11 * b2 - a21 * b1) / det
    inside = (de >= de_range[0]) & (de <= de_range[1]) & (da >= da_range[0]) & (da <= da_range[1])
    da = np.where(inside, da, np.nan)
    de = np.where(inside, de, np.nan)
    return dict(p=ps, da=da, de=de)

"""Public Python API of the predictor: degrees in argument names and columns, rates in rad/s.

Thin wrappers around the airplane's predictor (:func:`pss.core.interface.predictor_for`: the
polynomial one for linear aerodynamics, Appendix B's for alpha-dependent derivatives, with the same
columns) that convert units at the edge. ``ap`` may be an :class:`~pss.core.model.airplane.Airplane`, a
built-in name or a YAML path.

For Appendix-B airplanes ``degree=9`` means the full equations (q r term included) and
``degree=5`` drops the q r term; solutions are those inside the search region of
:mod:`pss.core.appendix_b.predictor` (every real p, |alpha| <= 90 deg), ``near_q0`` is always False, and the
Phillips / classical columns of :func:`critical_controls` are those of the trim linearisation.
:func:`critical_boundary`, :func:`phillips`, :func:`certify` and ``jacobian="eq17"`` need linear
aerodynamics: elsewhere they raise :class:`~pss.core.errors.NotSupported`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .airplane_file import load_airplane as _load
from .core.model.airplane import Airplane
from .core.cycles.families import TRIVIAL_TOL, airplane_field, first_lyapunov
from .core.errors import ArgumentError, NotSupported
from .core.interface import predictor_for
from .core.model.pss_equations import classical_critical_aileron
from .core.model.stability import DEFAULT_ATTRACTOR_GROWTH
from .results import (Bifurcations, BranchTable, CriticalControl, CriticalControls, FoldTable, HopfTable,
                      SolutionTable, branch_summary, frame)

if TYPE_CHECKING:  # the annotations only: pandas is imported where a frame is built (pss.results.frame)
    import pandas as pd

__all__ = ["load_airplane", "solve", "branches", "bifurcations", "folds", "hopf", "critical_controls",
           "critical_boundary", "phillips", "branch_summary", "certify", "certified_envelope", "cycles", "Cycles"]

rad = math.radians
deg = np.degrees


def load_airplane(ap) -> Airplane:
    """An :class:`Airplane` from itself, a built-in name (``"A"``) or a YAML path.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.

    Returns
    -------
    Airplane
        ``ap`` itself if it is an :class:`~pss.core.model.airplane.Airplane`, else the airplane the file
        defines (angles in radians inside).

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    return ap if isinstance(ap, Airplane) else _load(ap)


def _check(*, growth=None, jacobian=None, points_per_branch=None, degree=None, **angles_deg) -> None:
    """No API parameter is ignored or allowed to be NaN."""
    for name, v in angles_deg.items():
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not math.isfinite(v):
            raise ArgumentError(f"{name} must be a finite number of degrees, got {v!r}")
    if growth is not None and (isinstance(growth, bool) or not isinstance(growth, (int, float, np.floating))
                               or not math.isfinite(growth) or growth < 0):
        raise ArgumentError(f"growth must be a finite number >= 0 (1/s), got {growth!r}")
    if jacobian is not None and jacobian not in ("exact", "eq17"):
        raise ArgumentError(f"jacobian must be 'exact' or 'eq17', got {jacobian!r}")
    if points_per_branch is not None and (isinstance(points_per_branch, bool)
                                          or not isinstance(points_per_branch, (int, np.integer))
                                          or not 2 <= points_per_branch <= 100_000):
        raise ArgumentError(f"points_per_branch must be a whole number in [2, 100000], got {points_per_branch!r}")
    if degree is not None and degree not in (5, 9):
        raise ArgumentError(f"degree must be 5 or 9, got {degree!r}")


def _range(da_deg) -> tuple[float, float]:
    try:
        lo, hi = da_deg
    except (TypeError, ValueError):
        raise ArgumentError(f"da_deg range must be (low, high) in degrees, got {da_deg!r}") from None
    _check(da_low=lo, da_high=hi)
    if not lo < hi:
        raise ArgumentError(f"da_deg range must be (low, high) with low < high, got {da_deg!r}")
    return rad(lo), rad(hi)


def solve(ap, da_deg: float = 0.0, de_deg: float = 0.0, dr_deg: float = 0.0, degree: int = 5,
          growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian: str = "exact",
          label: bool = False) -> SolutionTable:
    """All real PSS solutions at one control setting (Eqs. 9, 15/16, 17).

    Returns a :class:`~pss.results.SolutionTable`; ``.to_frame()`` gives the DataFrame this function
    returned before (for one release the result still answers ``res["p"]``, ``len(res)`` and the
    DataFrame's methods). Columns: p, q, r (rad/s), beta_deg, alpha_deg (absolute), dalpha_deg,
    stable, attractor, max_real_eig (1/s), basic (on branch I), near_q0 (ninth-degree extra root
    near Q = 0); with ``label=True`` first a ``branch`` column (the numeral of the branch it lies
    on, numbered over |da| <= 90 deg as :func:`branches` numbers them, whatever the range).

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    da_deg : float, default 0.0
        Aileron from trim, degrees.
    de_deg : float, default 0.0
        Elevator from trim, degrees (positive pitch-down).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).
    growth : float, default 0.1
        Largest growth rate (1/s) of an unstable oscillation for which a solution still counts as an
        ``attractor`` (:data:`pss.core.model.stability.DEFAULT_ATTRACTOR_GROWTH`); >= 0.
    jacobian : {"exact", "eq17"}, default "exact"
        The Jacobian whose eigenvalues decide ``stable`` and ``attractor``: the exact one of the
        equations (A1)-(A5), or the paper's Eq. (17) (linear aerodynamics only).
    label : bool, default False
        Add the ``branch`` column (computes the branch labels of the whole curve at this de, dr).

    Returns
    -------
    SolutionTable
        One row per real solution (:class:`~pss.results.SolutionTable`), with the columns above;
        ``res.to_frame()`` is a :class:`pandas.DataFrame`, and for one release ``res["p"]``,
        ``len(res)`` and the DataFrame's methods still act on it. Context fields ``airplane``,
        ``da_deg``, ``de_deg``, ``dr_deg``, ``degree``.

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    NotSupported
        ``jacobian="eq17"`` for an airplane with alpha-dependent derivatives.
    """
    _check(growth=growth, jacobian=jacobian, degree=degree, da_deg=da_deg, de_deg=de_deg, dr_deg=dr_deg)
    ap = load_airplane(ap)
    pred = predictor_for(ap)
    s = pred.solve(rad(da_deg), rad(de_deg), rad(dr_deg), degree=degree, growth=growth, jacobian_kind=jacobian)
    branch = None
    if label:  # the branch each solution lies on, labelled as by branches() whatever its range
        labels = pred.labels(rad(de_deg), rad(dr_deg), degree=degree)
        branch = [labels.get(int(k), "?") if labels else "" for k in s.segment]
    return SolutionTable(ap.name, da_deg, de_deg, dr_deg, degree, branch, s.p, s.q, s.r, deg(s.beta),
                         deg(ap.alpha0 + s.dalpha), deg(s.dalpha), s.stable, s.attractor, s.max_real_eig,
                         s.basic, s.near_q0)


#: The former name of :class:`~pss.core.errors.NotSupported` (kept for one release).
LinearOnlyError = NotSupported


def branches(ap, de_deg: float = 0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5,
             points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> BranchTable:
    """Every PSS branch over an aileron range, sampled along each branch, with stability.

    Returns a :class:`~pss.results.BranchTable` (``.to_frame()``: the DataFrame of the previous
    release, which the result still stands in for). Columns: branch (I = basic, II, III, ... by
    increasing mean |p|; mirror images share a numeral), segment (unique id), basic, da_deg, p, q,
    r, beta_deg, alpha_deg, dalpha_deg, stable, attractor, max_real_eig (and near_q0 for degree 9).
    Rows are ordered along each segment.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float, default 0.0
        Elevator from trim, degrees (positive pitch-down).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).
    points_per_branch : int, default 200
        Samples along each branch segment, in [2, 100000].
    growth : float, default 0.1
        Largest growth rate (1/s) of an unstable oscillation for which a solution still counts as an
        ``attractor`` (:data:`pss.core.model.stability.DEFAULT_ATTRACTOR_GROWTH`); >= 0.

    Returns
    -------
    BranchTable
        One row per sample (:class:`~pss.results.BranchTable`): da_deg, beta_deg, alpha_deg,
        dalpha_deg in degrees, p, q, r in rad/s, max_real_eig in 1/s; ``res.summary()`` gives one
        line per segment (:func:`branch_summary`). For one release the result also answers as the
        DataFrame (``res["da_deg"]``, ``len(res)``).

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    _check(growth=growth, points_per_branch=points_per_branch, degree=degree, de_deg=de_deg, dr_deg=dr_deg)
    ap = load_airplane(ap)
    bs = predictor_for(ap).branches(rad(de_deg), rad(dr_deg), _range(da_deg), degree=degree,
                                    points_per_branch=points_per_branch, growth=growth)
    pts = bs.points
    seg = pts["segment"].astype(int)
    return BranchTable(
        ap.name, de_deg, dr_deg, degree, tuple(da_deg),
        branch=[bs.labels.get(s, "?") for s in seg], segment=seg,
        basic=seg == (bs.curve.basic_segment if bs.curve.basic_segment is not None else -1),
        da_deg=deg(pts["da"]), p=pts["p"], q=pts["q"], r=pts["r"],
        beta_deg=deg(pts["beta"]), alpha_deg=deg(ap.alpha0 + pts["dalpha"]),
        dalpha_deg=deg(pts["dalpha"]), stable=pts["stable"], attractor=pts["attractor"],
        max_real_eig=pts["max_real_eig"], near_q0=pts["near_q0"] if degree == 9 else None)


def bifurcations(ap, de_deg=0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5) -> Bifurcations:
    """Every fold and Hopf point in the aileron range, from one branch computation.

    Returns a :class:`~pss.results.Bifurcations`: ``res.folds`` (a :class:`~pss.results.FoldTable`)
    and ``res.hopf`` (a :class:`~pss.results.HopfTable`), with the columns of :func:`folds` and
    :func:`hopf` (which are views of this call); for one release ``res["folds"]`` and
    ``res["hopf"]`` still give the DataFrames of the previous release's dict. A fold is reported
    only if the exact Jacobian has a zero eigenvalue there (``min_abs_eig``; see
    :mod:`pss.core.polynomial.folds` for the tolerances), once.

    ``de_deg`` may also be a sequence of elevator values: the tables then hold all of them, with a
    first column ``de_deg``, in the order given and by da_deg within each. Their curves are computed
    in one batch (root finding, fold verification and Hopf refinement shared), which is faster than
    one call per value and gives the same numbers.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float or sequence of float, default 0.0
        Elevator from trim, degrees (positive pitch-down), or several values (non-empty).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).

    Returns
    -------
    Bifurcations
        ``.folds``: a :class:`~pss.results.FoldTable` (columns as :func:`folds`); ``.hopf``: a
        :class:`~pss.results.HopfTable` (columns as :func:`hopf`, with ``lyapunov1`` and
        ``criticality``). Both name the elevator value(s) in ``elevator_deg``. For one release
        ``res["folds"]`` / ``res["hopf"]``, ``keys()``, ``items()`` and ``len`` act as the dict of
        DataFrames the previous release returned.

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    many = not np.ndim(de_deg) == 0
    des = list(de_deg) if many else [de_deg]
    if many and not des:
        raise ArgumentError("de_deg must be a number of degrees or a non-empty sequence of them, got []")
    _check(degree=degree, dr_deg=dr_deg, **{f"de_deg[{i}]" if many else "de_deg": v for i, v in enumerate(des)})
    lo, hi = _range(da_deg)
    ap = load_airplane(ap)
    bs = predictor_for(ap).bifurcations_many([rad(de) for de in des], rad(dr_deg), (lo, hi), degree=degree)
    context = (ap.name, tuple(des) if many else de_deg, dr_deg, degree, tuple(da_deg))
    return Bifurcations(FoldTable(*context, **_table(des if many else None, [_fold_columns(ap, b) for b in bs])),
                        HopfTable(*context, **_table(des if many else None, [_hopf_columns(ap, b, rad(de), rad(dr_deg), degree)
                                                            for b, de in zip(bs, des)])))


def _table(des, parts: list) -> dict:
    """The columns of one table from column dicts (one per elevator value), sorted by da_deg (stable)
    within each, in numpy; ``de_deg`` names each part's value if ``des`` is given, else is None."""
    cols = {k: (sum((p[k] for p in parts), []) if isinstance(parts[0][k], list)
                else np.concatenate([np.asarray(p[k]) for p in parts])) for k in parts[0]}
    block = np.repeat(np.arange(len(parts)), [len(p["da_deg"]) for p in parts])
    o = np.lexsort((cols["da_deg"], block))
    out = {"de_deg": None if des is None else np.asarray(des, dtype=float)[block[o]]}
    out.update({k: ([v[i] for i in o] if isinstance(v, list) else v[o]) for k, v in cols.items()})
    return out


def _fold_columns(ap, b) -> dict:
    f = b.folds
    basic = b.curve.basic_segment
    lab = b.labels
    return {
        "branch": [f"{lab.get(a, '?')}/{lab.get(b_, '?')}" for a, b_ in zip(f["seg_a"], f["seg_b"])],
        "basic": (f["seg_a"] == basic) | (f["seg_b"] == basic),
        "da_deg": deg(f["da"]), "p": f["p"], "q": f["q"], "r": f["r"], "beta_deg": deg(f["beta"]),
        "alpha_deg": deg(ap.alpha0 + f["dalpha"]), "min_abs_eig": f["min_abs_eig"],
        "near_q0": f["near_q0"],
    }


def _hopf_columns(ap, b, de: float, dr: float, degree: int) -> dict:
    h = b.hopf
    field = airplane_field(ap, de, dr, degree)  # the gravity-free equations whose equilibria these are
    l1 = np.array([first_lyapunov(field, np.array([h["p"][k], h["q"][k], h["r"][k], h["dalpha"][k], h["beta"][k]],
                                                  float), float(h["da"][k]), float(h["omega"][k]))
                   for k in range(len(h["da"]))], dtype=float)
    return {
        "branch": [b.labels.get(int(s), "?") for s in h["segment"]],
        "da_deg": deg(h["da"]),
        "p": h["p"], "q": h["q"], "r": h["r"], "beta_deg": deg(h["beta"]),
        "alpha_deg": deg(ap.alpha0 + h["dalpha"]),
        "omega": h["omega"],
        "lyapunov1": l1,
        "criticality": ["subcritical" if v > 0 else "supercritical" for v in l1],
    }


def folds(ap, de_deg: float = 0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5) -> FoldTable:
    """Fold points (d(da)/dp = 0) of every branch in the range: where solutions appear or disappear.

    Returns a :class:`~pss.results.FoldTable` (``.to_frame()``: the DataFrame of the previous
    release, which the result still stands in for). Columns: branch ("I/II": the two branches that
    meet), basic (one of them is branch I), da_deg, p, q, r, beta_deg, alpha_deg, min_abs_eig
    (smallest |eigenvalue|: zero at a fold, verified), near_q0 (ninth degree: next to a root of Q;
    no verified fold is). The ``folds`` of :func:`bifurcations`.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float or sequence of float, default 0.0
        Elevator from trim, degrees (positive pitch-down); a sequence as in :func:`bifurcations`
        (then a first column ``de_deg``).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).

    Returns
    -------
    FoldTable
        One row per verified fold, by da_deg (:class:`~pss.results.FoldTable`): angles in degrees,
        p, q, r in rad/s, min_abs_eig in 1/s. For one release the result also answers as the
        DataFrame (``res["da_deg"]``, ``len(res)``).

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    return bifurcations(ap, de_deg, dr_deg, da_deg, degree).folds


def hopf(ap, de_deg: float = 0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5) -> HopfTable:
    """Hopf points: where a complex pair of eigenvalues crosses the imaginary axis along a branch.

    Returns a :class:`~pss.results.HopfTable` (``.to_frame()``: the DataFrame of the previous
    release, which the result still stands in for). Columns: branch, da_deg, p, q, r, beta_deg,
    alpha_deg, omega (rad/s, frequency of the pair), lyapunov1 (first Lyapunov coefficient of the
    gravity-free equations there), criticality ("subcritical" when lyapunov1 > 0, else
    "supercritical"). The ``hopf`` of :func:`bifurcations`.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float or sequence of float, default 0.0
        Elevator from trim, degrees (positive pitch-down); a sequence as in :func:`bifurcations`
        (then a first column ``de_deg``).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).

    Returns
    -------
    HopfTable
        One row per Hopf point, by da_deg (:class:`~pss.results.HopfTable`): angles in degrees,
        p, q, r and omega in rad/s. For one release the result also answers as the DataFrame
        (``res["da_deg"]``, ``len(res)``).

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    return bifurcations(ap, de_deg, dr_deg, da_deg, degree).hopf


def critical_controls(ap, de_deg: float = 0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5,
                      use_attractors: bool = True, cycles: bool = True) -> CriticalControls:
    """Critical aileron values for fixed (de, dr), one row per side (da > 0, da < 0).

    Returns a :class:`~pss.results.CriticalControls` (``.rows``: one
    :class:`~pss.results.CriticalControl` per side; ``.to_frame()``: the DataFrame of the previous
    release, which the result still stands in for). Columns: side, de_deg, dr_deg,
    basic_fold_da_deg, basic_fold_p, first_other_stable_da_deg, first_other_stable_p,
    first_other_stable_branch, autorotation, n_solutions_at_zero, other_attractor_at_zero,
    phillips_p (lowest positive root of Q; NaN when Q has no real root), classical_da_deg (the
    classical estimate with p = omega_psi, as the paper's text does), classical_phillips_da_deg
    (the same with Phillips' lowest rate), and where the basic branch loses stability at a Hopf point
    before its fold: hopf_da_deg, hopf_p (rad/s), hopf_lyapunov1 (the first Lyapunov coefficient) and
    hopf_criticality ("subcritical", "supercritical"; "none" without one); with ``cycles`` (the family of
    periodic orbits born there, continued on that side), cycle_da_deg and cycle_kind: for a
    subcritical Hopf point, where the unstable cycle that bounds the basic state's basin is born (a
    "fold" of cycles or its "homoclinic" end); for a supercritical one, where the stable cycle born
    there stops being stable or ends ("fold", "period_doubling", "torus", "homoclinic"); otherwise the
    family's end ("range", "hopf", "budget") with NaN.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float, default 0.0
        Elevator from trim, degrees (positive pitch-down).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).
    use_attractors : bool, default True
        Count attractor solutions (stable, or unstable only through a slowly growing oscillation)
        of the other branches as places to jump to, not only stable ones.
    cycles : bool, default True
        Continue the family of periodic orbits born at the basic branch's Hopf point (the
        ``cycle_*`` columns); False skips it (cycle_da_deg NaN, cycle_kind "not computed" where
        there is a Hopf point, "none" where there is not).

    Returns
    -------
    CriticalControls
        ``.rows``: two :class:`~pss.results.CriticalControl` (da > 0 first; angles in degrees,
        rates in rad/s; NaN where the branch has no such point in the range, and
        first_other_stable_branch "" then); ``.on_side(+1)`` picks one; ``.to_frame()`` the
        DataFrame with the columns above. For one release the result also answers as that
        DataFrame (``res["basic_fold_da_deg"]``, ``len(res)``).

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    _check(degree=degree, de_deg=de_deg, dr_deg=dr_deg)
    ap = load_airplane(ap)
    pred = predictor_for(ap)
    rows = pred.critical_controls(rad(de_deg), rad(dr_deg), _range(da_deg), degree=degree,
                                  use_attractors=use_attractors, cycles=cycles)
    # Phillips' rate and the classical estimate are trim-point quantities: for alpha-dependent
    # derivatives, those of the trim linearisation
    lin = pred.trim_linear
    rates = predictor_for(lin).phillips_rates()
    p_crit = float(rates[0]) if len(rates) else float("nan")
    out = []
    for r in rows:
        out.append(CriticalControl(
            side=r["side"], de_deg=de_deg, dr_deg=dr_deg, degree=degree,
            basic_fold_da_deg=deg(r["basic_fold_da"]), basic_fold_p=r["basic_fold_p"],
            first_other_stable_da_deg=deg(r["first_other_stable_da"]),
            first_other_stable_p=r["first_other_stable_p"],
            first_other_stable_branch=r["first_other_stable_branch"],
            autorotation=r["autorotation"], n_solutions_at_zero=r["n_solutions_at_zero"],
            other_attractor_at_zero=r["other_attractor_at_zero"],
            phillips_p=p_crit,
            classical_da_deg=r["side"] * deg(classical_critical_aileron(lin, lin.omega_psi)),
            classical_phillips_da_deg=r["side"] * deg(classical_critical_aileron(lin, p_crit)),
            hopf_da_deg=deg(r.get("hopf_da", np.nan)), hopf_p=r.get("hopf_p", np.nan),
            hopf_lyapunov1=r.get("hopf_l1", np.nan), hopf_criticality=r.get("hopf_kind", "none"),
            cycle_da_deg=deg(r.get("cycle_da", np.nan)), cycle_kind=r.get("cycle_kind", "none"),
        ))
    return CriticalControls(ap.name, tuple(out))


def critical_boundary(ap, de_deg=(-5.0, 5.0), dr_deg: float = 0.0, da_deg=(-90.0, 90.0), n: int = 4001) -> pd.DataFrame:
    """The (de, da) boundary of the multiple-solution region (fifth degree): columns p, de_deg, da_deg.

    Rows outside the box are NaN so that a plot breaks the line there.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : (float, float), default (-5.0, 5.0)
        Elevator range (low, high), degrees, low < high: the box's de side.
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-90.0, 90.0)
        Aileron range (low, high), degrees, low < high: the box's da side.
    n : int, default 4001
        Samples of p, evenly spaced over [-R, R] (R the root bound of the polynomial over the box).

    Returns
    -------
    pandas.DataFrame
        ``n`` rows: p (rad/s), de_deg and da_deg (degrees; NaN where the boundary point for that p
        lies outside the box).

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    NotSupported
        An airplane with alpha-dependent derivatives (the boundary needs Eq. 16's polynomial).
    """
    _range(de_deg)
    _check(dr_deg=dr_deg)
    ap = load_airplane(ap)
    b = predictor_for(ap).critical_boundary((rad(de_deg[0]), rad(de_deg[1])), rad(dr_deg), _range(da_deg), n)
    return frame({"p": b["p"], "de_deg": deg(b["de"]), "da_deg": deg(b["da"])})


def phillips(ap) -> pd.DataFrame:
    """Phillips' critical roll rates (positive real roots of Q, Eq. 11) and the classical estimates.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.

    Returns
    -------
    pandas.DataFrame
        One row per positive real root of Q, ascending: phillips_p (rad/s) and classical_da_deg (the
        classical estimate of the critical aileron at that roll rate, degrees). No rows when Q has no
        positive real root.

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    NotSupported
        An airplane with alpha-dependent derivatives.
    """
    ap = load_airplane(ap)
    rates = predictor_for(ap).phillips_rates()
    return frame({
        "phillips_p": rates,
        "classical_da_deg": [deg(classical_critical_aileron(ap, float(p))) for p in rates],
    })


# --- certify: a no-jump certificate over a box of controls ------------------------------
@dataclass
class CertifyResult:
    """Outcome of :func:`certify` (degrees at the edge; the core record is ``certificate``).

    ``status``: "certified" | "refuted" | "undecided"; ``witness`` (refuted): dict da_deg, de_deg,
    dr_deg, reason; ``pieces``: one row per control piece of the proof (columns da_lo_deg,
    da_hi_deg, de_lo_deg, de_hi_deg, dr_lo_deg, dr_hi_deg, status "proved"/"open", in_box, p_lo,
    p_hi (rad/s, where the basic root lies on the piece), fold_margin (min |dF/dp| lower/upper
    bound ratio on it), stability ("stable"/"attractor"), stability_margin (smallest relative
    Lienard-Chipart margin), other_clusters, note); ``open_pieces``: the open rows.

    Attributes
    ----------
    status : str
        "certified", "refuted" or "undecided".
    level : str
        The statement asked for: "basic" or "unique".
    degree : int
        5 (Eq. 16) or 9 (Eq. 15).
    box_deg : dict
        da_deg, de_deg, dr_deg -> (low, high), degrees: the box the claim is about.
    witness : dict or None
        For "refuted": da_deg, de_deg, dr_deg (degrees) of a point where the statement fails, and
        reason; else None.
    pieces : pandas.DataFrame
        One row per control piece, columns above (angles in degrees, p_lo and p_hi in rad/s).
    root_bound : float
        Bound R (rad/s) with every root p of the polynomial over the box in |p| < R.
    cells_examined : int
        Control pieces examined (at most the ``max_pieces`` budget).
    reason : str
        Why the status is what it is, in words.
    certificate : pss.core.certify.certificate.Certificate
        The core record, in radians.
    """

    status: str
    level: str
    degree: int
    box_deg: dict
    witness: dict | None
    pieces: pd.DataFrame
    root_bound: float
    cells_examined: int
    reason: str
    certificate: object = None

    @property
    def open_pieces(self) -> pd.DataFrame:
        return self.pieces[self.pieces["status"] == "open"].reset_index(drop=True)


def _deg_range(v, name):
    """A single value or a (low, high) range in degrees -> radians; NaN, infinity and other types
    are refused by name."""
    if np.ndim(v) == 0:
        _check(**{name: v})
        return rad(float(v))
    try:
        lo, hi = v
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a number of degrees or a (low, high) range, got {v!r}") from None
    _check(**{f"{name} low": lo, f"{name} high": hi})
    lo, hi = float(lo), float(hi)
    if not lo <= hi:
        raise ArgumentError(f"{name} range must be (low, high) with low <= high, got {v!r}")
    return rad(lo), rad(hi)


def certify(ap, da_deg=(-25.0, 25.0), de_deg=0.0, dr_deg=0.0, degree: int = 5, level: str = "basic",
            growth: float = DEFAULT_ATTRACTOR_GROWTH, max_pieces: int = 4000,
            progress=None) -> CertifyResult:
    """Prove or refute "no jump" over a box of controls (each argument a (lo, hi) range in degrees
    or a single value): see :mod:`pss.core.certify.certificate` for the statement of each ``level``.

    Linear aerodynamics only: an Appendix B airplane raises :class:`~pss.core.errors.NotSupported`.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    da_deg : (float, float) or float, default (-25.0, 25.0)
        Aileron from trim, degrees: a range (low, high), low <= high, or one value. The proof extends
        the range to include 0 (the basic branch is defined from da = 0); the claim is for the box.
    de_deg : (float, float) or float, default 0.0
        Elevator from trim, degrees (positive pitch-down): a range or one value.
    dr_deg : (float, float) or float, default 0.0
        Rudder from trim, degrees: a range or one value.
    degree : {5, 9}, default 5
        The rolling polynomial: Eq. 16 (5) or Eq. 15 (9).
    level : {"basic", "unique"}, default "basic"
        "basic": the basic branch exists, has no fold between da = 0 and each point, and is an
        attractor; "unique": in addition it is the only real PSS solution (:mod:`pss.core.certify.certificate`).
    growth : float, default 0.1
        Largest growth rate (1/s) of an unstable oscillation for which a solution still counts as an
        ``attractor`` (:data:`pss.core.model.stability.DEFAULT_ATTRACTOR_GROWTH`); >= 0.
    max_pieces : int, default 4000
        Budget of control pieces examined; when it runs out the status is "undecided".
    progress : callable, optional
        ``progress(examined, waiting)`` (two ints), called after each piece.

    Returns
    -------
    CertifyResult
        ``status`` ("certified", "refuted" or "undecided"), ``level``, ``degree``, ``box_deg`` (dict
        da_deg, de_deg, dr_deg -> (low, high) in degrees), ``witness`` (refuted: the point, degrees,
        and the reason; else None), ``pieces`` (DataFrame, columns above), ``open_pieces``,
        ``root_bound`` (rad/s: every root p lies in |p| < root_bound), ``cells_examined``,
        ``reason`` (text) and ``certificate`` (the core :class:`pss.core.certify.certificate.Certificate`,
        radians).

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    NotSupported
        An airplane with alpha-dependent derivatives
        (:class:`pss.core.certify.certificate.NotCertifiable`, a subclass).
    ValueError
        An unknown ``level``, a ``degree`` other than 5 or 9, or a range with low > high.
    """
    ap = load_airplane(ap)
    c = predictor_for(ap).certify(_deg_range(da_deg, "da_deg"), _deg_range(de_deg, "de_deg"),
                                  _deg_range(dr_deg, "dr_deg"), degree, level, growth, max_cells=max_pieces,
                                  progress=progress)
    rows = [{
        "da_lo_deg": deg(pc.box[0][0]), "da_hi_deg": deg(pc.box[0][1]),
        "de_lo_deg": deg(pc.box[1][0]), "de_hi_deg": deg(pc.box[1][1]),
        "dr_lo_deg": deg(pc.box[2][0]), "dr_hi_deg": deg(pc.box[2][1]),
        "status": pc.status, "in_box": pc.in_box, "p_lo": pc.p_lo, "p_hi": pc.p_hi,
        "fold_margin": pc.fold_margin, "stability": pc.stability,
        "stability_margin": pc.stability_margin, "other_clusters": pc.other_clusters, "note": pc.note,
    } for pc in c.pieces]
    cols = ["da_lo_deg", "da_hi_deg", "de_lo_deg", "de_hi_deg", "dr_lo_deg", "dr_hi_deg", "status", "in_box",
            "p_lo", "p_hi", "fold_margin", "stability", "stability_margin", "other_clusters", "note"]
    witness = None
    if c.witness is not None:
        w = c.witness
        witness = dict(da_deg=float(deg(w["da"])), de_deg=float(deg(w["de"])), dr_deg=float(deg(w["dr"])),
                       reason=w["reason"])
    box = {k: tuple(float(deg(x)) for x in b) for k, b in zip(("da_deg", "de_deg", "dr_deg"), c.box)}
    return CertifyResult(c.status, level, degree, box, witness, frame(rows, columns=cols),
                         c.root_bound, c.cells_examined, c.reason, c)


def certified_envelope(ap, de_values_deg, da_max_deg: float = 60.0, level: str = "basic", degree: int = 5,
                       dr_deg: float = 0.0, tol_deg: float = 0.25, max_pieces: int = 4000) -> pd.DataFrame:
    """The certified envelope: for each elevator, the largest A <= ``da_max_deg`` such that the box
    |da| <= A (at that de, dr) is certified, found by bisection to ``tol_deg``.

    Columns: de_deg, da_max_certified_deg (NaN if even |da| <= tol_deg is not certified), status:
    "certified" when the whole |da| <= da_max_deg box is, else the verdict ("refuted" or
    "undecided") of the smallest box tried beyond da_max_certified_deg. A certified box certifies
    every smaller box and a refuted box refutes every larger one, so the bisection is exact up to
    ``tol_deg`` wherever no box is undecided.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_values_deg : iterable of float
        Elevator values from trim, degrees (positive pitch-down), one row each, in order.
    da_max_deg : float, default 60.0
        Largest aileron half-width tried, degrees.
    level : {"basic", "unique"}, default "basic"
        The statement certified (:func:`certify`).
    degree : {5, 9}, default 5
        The rolling polynomial: Eq. 16 (5) or Eq. 15 (9).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    tol_deg : float, default 0.25
        Width, degrees, at which the bisection stops (and the smallest box tried).
    max_pieces : int, default 4000
        Budget of control pieces of each :func:`certify` call.

    Returns
    -------
    pandas.DataFrame
        One row per elevator value: de_deg, da_max_certified_deg (degrees), status.

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    NotSupported
        An airplane with alpha-dependent derivatives.
    ValueError
        An unknown ``level`` or a ``degree`` other than 5 or 9.
    """
    ap = load_airplane(ap)
    out = []
    for de_v in de_values_deg:
        def run(A):
            return certify(ap, (-A, A), float(de_v), dr_deg, degree, level, max_pieces=max_pieces).status

        top = run(da_max_deg)
        if top == "certified":
            out.append({"de_deg": float(de_v), "da_max_certified_deg": float(da_max_deg), "status": "certified"})
            continue
        lo, hi, hi_status = 0.0, float(da_max_deg), top
        if run(tol_deg) != "certified":
            out.append({"de_deg": float(de_v), "da_max_certified_deg": float("nan"), "status": run(tol_deg)})
            continue
        lo = tol_deg
        while hi - lo > tol_deg:
            m = 0.5 * (lo + hi)
            s = run(m)
            if s == "certified":
                lo = m
            else:
                hi, hi_status = m, s
        out.append({"de_deg": float(de_v), "da_max_certified_deg": lo, "status": hi_status})
    return frame(out, columns=["de_deg", "da_max_certified_deg", "status"])


# --- limit cycles: families of periodic orbits from every Hopf point -----------------------------
@dataclass(frozen=True, eq=False)
class Cycles:
    """Families of periodic orbits of the gravity-free equations from every Hopf point in a range
    (:func:`cycles`); degrees at the edge, rates rad/s, periods s.

    ``orbits`` (a new DataFrame on each access): one row per orbit in order along its family, columns
    family, hopf_da_deg, da_deg, period_s, p_min, p_max (rad/s), stable, floquet_max_abs (largest
    nontrivial multiplier's modulus), trivial_multiplier_dev (|mu_trivial - 1|: the self-test),
    floquet_ok (that deviation below :data:`pss.core.cycles.families.TRIVIAL_TOL`: where it is not,
    near a homoclinic end, where the largest multiplier amplifies the collocation error, its
    multipliers near the unit circle and ``stable`` are not claimed), flow_residual (the same identity
    checked interval by interval, max_j |M_j f(x_j) - f(x_{j+1})| / |f(x_{j+1})|: the relative
    collocation error of one mesh interval, without the amplification; below ~1e-8 the orbit itself is
    accurate even where floquet_ok is False), alpha_min_deg, alpha_max_deg, beta_min_deg, beta_max_deg
    (the orbit's range of absolute incidence and of sideslip, deg).
    ``events``: family, kind (fold, period_doubling, torus, end), hopf_da_deg, da_deg, period_s,
    reason (for ``end``: range, hopf, homoclinic, budget or no_convergence). ``hopf``: one row per
    Hopf point (family, hopf_da_deg, p, omega, lyapunov1, criticality); two Hopf points joined by
    one family share its number (it is computed from the first, whose da is its hopf_da_deg). ``reason``: why there are no
    families, if none. ``.to_frame()`` is ``orbits``.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    de_deg, dr_deg : float
        Elevator and rudder from trim, degrees.
    degree : int
        5 or 9, as in :func:`pss.solve`.
    da_range_deg : tuple of float
        The aileron range (low, high), degrees.
    reason : str
        Why there are no families ("" when there are).
    orbits, events, hopf : pandas.DataFrame
        The three tables above (properties: a new DataFrame on each access).
    _orbits, _events, _hopf : dict
        What they are built from: column name -> tuple of values, in the same units and order.
    """

    airplane: str
    de_deg: float
    dr_deg: float
    degree: int
    da_range_deg: tuple
    reason: str
    _orbits: dict
    _events: dict
    _hopf: dict

    @property
    def orbits(self) -> pd.DataFrame:
        return frame({k: list(v) for k, v in self._orbits.items()})

    @property
    def events(self) -> pd.DataFrame:
        return frame({k: list(v) for k, v in self._events.items()})

    @property
    def hopf(self) -> pd.DataFrame:
        return frame({k: list(v) for k, v in self._hopf.items()})

    def to_frame(self) -> pd.DataFrame:
        """The orbits as a new DataFrame."""
        return self.orbits

    def __repr__(self) -> str:
        head = (f"Cycles(airplane={self.airplane!r}, de_deg={self.de_deg!r}, dr_deg={self.dr_deg!r}, "
                f"degree={self.degree}, da_range_deg={self.da_range_deg!r}): {len(set(self._hopf['family']))} "
                f"families, {len(self._orbits['family'])} orbits")
        if self.reason:
            return f"{head} ({self.reason})"
        return (f"{head}\n{self.hopf.to_string(index=False)}\n"
                f"{self.events.to_string(index=False)}")


_CYCLE_ORBIT_COLUMNS = ("family", "hopf_da_deg", "da_deg", "period_s", "p_min", "p_max", "stable",
                        "floquet_max_abs", "trivial_multiplier_dev", "floquet_ok", "flow_residual", "alpha_min_deg",
                        "alpha_max_deg", "beta_min_deg", "beta_max_deg")
_CYCLE_EVENT_COLUMNS = ("family", "kind", "hopf_da_deg", "da_deg", "period_s", "reason")
_CYCLE_HOPF_COLUMNS = ("family", "hopf_da_deg", "p", "omega", "lyapunov1", "criticality")


def cycles(ap, de_deg: float = 0.0, dr_deg: float = 0.0, da_deg=(-30.0, 30.0), degree: int = 5) -> Cycles:
    """Limit cycles: the family of periodic orbits of the gravity-free equations (A1)-(A5) born at
    every Hopf point with da in ``da_deg``, continued in da within it, with Floquet stability.

    Orthogonal collocation with an integral phase condition and pseudo-arclength steps
    (:mod:`pss.core.cycles.families`). Returns a :class:`Cycles` (``orbits``, ``events``, ``hopf`` with each
    Hopf point's first Lyapunov coefficient). A range without Hopf points gives an empty result with
    its ``reason``; every family has a step and a time budget.

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``;
        :func:`pss.airplane_file.builtin_names` lists them) or the path of an airplane YAML file.
    de_deg : float, default 0.0
        Elevator from trim, degrees (positive pitch-down).
    dr_deg : float, default 0.0
        Rudder from trim, degrees.
    da_deg : (float, float), default (-30.0, 30.0)
        Aileron range (low, high), degrees, low < high.
    degree : {5, 9}, default 5
        5: the fifth-degree polynomial in p (Eq. 16, q r term dropped); 9: the ninth-degree one
        (Eq. 15, q r term kept). For Appendix-B airplanes: the full equations (9) or without q r (5).

    Returns
    -------
    Cycles
        The families: ``.orbits``, ``.events`` and ``.hopf`` (DataFrames; degrees in ``*_deg``
        columns, rates rad/s, periods s), ``.reason``; see :class:`Cycles`.

    Raises
    ------
    ValueError
        An argument that is not finite, out of its range or of the wrong kind (the message names it).
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file
        (:class:`~pss.airplane_file.AirplaneFileError`, a :class:`~pss.core.errors.PssError`).
    """
    _check(degree=degree, de_deg=de_deg, dr_deg=dr_deg)
    lo, hi = _range(da_deg)
    ap = load_airplane(ap)
    res = predictor_for(ap).cycles(rad(de_deg), rad(dr_deg), (lo, hi), degree=degree)
    orbits = {k: [] for k in _CYCLE_ORBIT_COLUMNS}
    events = {k: [] for k in _CYCLE_EVENT_COLUMNS}
    hopf = {k: [] for k in _CYCLE_HOPF_COLUMNS}
    ids: dict = {}  # a family joining two Hopf points is one family (one id, listed once)
    for st, fam in zip(res.hopf, res.families):
        new = id(fam) not in ids
        i = ids.setdefault(id(fam), len(ids))
        for k, v in zip(_CYCLE_HOPF_COLUMNS, (i, float(deg(st.da)), float(st.x[0]), st.omega, st.l1,
                                              "subcritical" if st.l1 > 0 else "supercritical")):
            hopf[k].append(v)
        if not new:
            continue
        hda = float(deg(fam.lam_h))
        for o in fam.orbits:
            for k, v in zip(_CYCLE_ORBIT_COLUMNS, (i, hda, float(deg(o.lam)), o.T, o.p_min, o.p_max, o.stable,
                                                   o.floquet_max_abs, o.trivial_dev,
                                                   o.trivial_dev < TRIVIAL_TOL, o.flow_residual,
                                                   float(deg(ap.alpha0 + o.x_min[3])), float(deg(ap.alpha0 + o.x_max[3])),
                                                   float(deg(o.x_min[4])), float(deg(o.x_max[4])))):
                orbits[k].append(v)
        for e in fam.events:
            for k, v in zip(_CYCLE_EVENT_COLUMNS, (i, e.kind, hda, float(deg(e.lam)), e.T, e.reason)):
                events[k].append(v)
    freeze = (lambda d: {k: tuple(v) for k, v in d.items()})
    return Cycles(ap.name, de_deg, dr_deg, degree, tuple(da_deg), res.reason, freeze(orbits), freeze(events),
                  freeze(hopf))


"""Result objects of the public predictor API: frozen dataclasses, degrees at the edge.

:func:`pss.solve`, :func:`pss.branches`, :func:`pss.folds`, :func:`pss.hopf`,
:func:`pss.bifurcations` and :func:`pss.critical_controls` return these. Each holds its columns as
arrays (angles in degrees, named ``*_deg``; rates in rad/s) with the controls it was computed for,
and gives a table with ``.to_frame()`` (a :class:`pandas.DataFrame`), a readable ``repr`` and an
HTML one for notebooks (``_repr_html_``).

Until the next release they also stand in for the DataFrame (or dict) these functions returned
before: ``res["da_deg"]``, ``len(res)``, iteration and the DataFrame's methods (``res.iloc``,
``res.groupby``, ``res.to_csv``, ...) act on ``res.to_frame()``. New code should call
``.to_frame()`` (or read the fields) explicitly.

pandas is imported only when a frame is built (:func:`frame`: ``.to_frame()``, the DataFrame-style
access, the repr), so that computing a result and printing it from ``.to_columns()`` never loads it.
"""

from __future__ import annotations

import functools
from dataclasses import asdict, dataclass, fields
from html import escape
from typing import Any

import numpy as np

#: Rows a repr shows (first and last halves) before it elides the rest.
_REPR_ROWS = 20

__all__ = ["SolutionTable", "BranchTable", "FoldTable", "HopfTable", "Bifurcations", "CriticalControl",
           "CriticalControls", "branch_summary", "frame"]


def frame(data=None, columns=None, attrs: dict | None = None):
    """A new :class:`pandas.DataFrame` from ``data`` (and ``columns``), with ``attrs``.

    The one place the result objects and the API functions that return a DataFrame import pandas: on
    the first frame built, so that a command that only prints a result never loads it (about 0.45 s of
    start-up; ``benchmarks/bench_startup.py``).

    Parameters
    ----------
    data : dict, list of dict, or anything :class:`pandas.DataFrame` accepts, optional
        The columns (name -> values) or rows; None gives an empty frame.
    columns : list of str, optional
        Column names and order (as for :class:`pandas.DataFrame`).
    attrs : dict, optional
        Copied into the frame's ``attrs``.

    Returns
    -------
    pandas.DataFrame
        A new frame.
    """
    import pandas as pd

    df = pd.DataFrame(data, columns=columns)
    if attrs:
        df.attrs.update(attrs)
    return df


class _Table:
    """A result that reads as a table: its array fields listed in ``_COLUMNS`` (in column order;
    a field that is None is not a column), the others its context."""

    _COLUMNS: tuple = ()
    _TITLE = "table"

    def _columns(self) -> dict:
        return {c: getattr(self, c) for c in self._COLUMNS if getattr(self, c) is not None}

    def to_columns(self) -> dict:
        """The table as a new dict column name -> array (or list), in column order, without pandas
        (what :func:`pss.console_table.render` prints)."""
        return dict(self._columns())

    def _attrs(self) -> dict:
        """The frame's ``attrs`` (none by default)."""
        return {}

    def _context(self) -> str:
        names = [f.name for f in fields(self) if f.name not in self._COLUMNS]
        return ", ".join(f"{n}={getattr(self, n)!r}" for n in names)

    def to_frame(self):
        """The table as a new :class:`pandas.DataFrame`, one row per entry."""
        return frame(self._columns(), attrs=self._attrs())

    @functools.cached_property
    def _frame(self):
        """The frame the DataFrame-style access of the previous release reads (built once)."""
        return self.to_frame()

    def __len__(self) -> int:
        cols = self._columns()
        return len(next(iter(cols.values()))) if cols else 0

    # --- the DataFrame of the previous release (one release): delegate to the frame ------------
    def __getitem__(self, key):
        return self._frame[key]

    def __setitem__(self, key, value) -> None:
        self._frame[key] = value

    def __iter__(self):
        return iter(self._frame)

    def __contains__(self, key) -> bool:
        return key in self._frame

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._frame, name)

    def __repr__(self) -> str:
        n = len(self)
        head = f"{type(self).__name__}({self._context()}): {n} {self._TITLE}{'' if n == 1 else 's'}"
        return head if not n else head + "\n" + self._frame.to_string(index=False, max_rows=_REPR_ROWS)

    def _repr_html_(self) -> str:
        n = len(self)
        return (f"<p><b>{type(self).__name__}</b> ({escape(self._context())}): {n} {self._TITLE}"
                f"{'' if n == 1 else 's'}</p>" + self._frame._repr_html_())


@dataclass(frozen=True, eq=False, repr=False)
class SolutionTable(_Table):
    """Every real PSS solution at one control setting (:func:`pss.solve`), with stability.

    Columns: branch (with ``label=True``), p, q, r (rad/s), beta_deg, alpha_deg (absolute),
    dalpha_deg, stable, attractor, max_real_eig (1/s), basic, near_q0.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    da_deg, de_deg, dr_deg : float
        The controls from trim, degrees (elevator positive pitch-down).
    degree : int
        5 or 9: the polynomial (Eq. 16 or 15) or, for Appendix-B airplanes, the equations without or
        with the q r term.
    branch : list of str or None
        The numeral of the branch each solution lies on ("I" = basic; "?" for an unlabelled
        segment, "" when the curve has no labels); None (no column) unless :func:`pss.solve` was
        called with ``label=True``.
    p, q, r : numpy.ndarray of float
        Body rates, rad/s.
    beta_deg : numpy.ndarray of float
        Sideslip, degrees.
    alpha_deg : numpy.ndarray of float
        Absolute incidence (trim alpha0 + dalpha), degrees.
    dalpha_deg : numpy.ndarray of float
        Incidence from trim, degrees.
    stable : numpy.ndarray of bool
        Every eigenvalue of the Jacobian has a negative real part.
    attractor : numpy.ndarray of bool
        Stable, or unstable only through complex pairs growing slower than ``growth`` (1/s).
    max_real_eig : numpy.ndarray of float
        Largest real part of the eigenvalues, 1/s.
    basic : numpy.ndarray of bool
        On the basic branch I.
    near_q0 : numpy.ndarray of bool
        Degree 9: an extra root next to a root of Q (Q = 0); always False at degree 5 and for
        Appendix-B airplanes.
    """

    airplane: str
    da_deg: float
    de_deg: float
    dr_deg: float
    degree: int
    branch: list | None
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    beta_deg: np.ndarray
    alpha_deg: np.ndarray
    dalpha_deg: np.ndarray
    stable: np.ndarray
    attractor: np.ndarray
    max_real_eig: np.ndarray
    basic: np.ndarray
    near_q0: np.ndarray

    _COLUMNS = ("branch", "p", "q", "r", "beta_deg", "alpha_deg", "dalpha_deg", "stable", "attractor",
                "max_real_eig", "basic", "near_q0")
    _TITLE = "solution"

    def _context(self) -> str:
        return (f"airplane={self.airplane!r}, da_deg={self.da_deg!r}, de_deg={self.de_deg!r}, "
                f"dr_deg={self.dr_deg!r}, degree={self.degree}")


@dataclass(frozen=True, eq=False, repr=False)
class BranchTable(_Table):
    """Every PSS branch over an aileron range (:func:`pss.branches`), sampled along each branch.

    Columns: branch (I = basic, II, ...), segment, basic, da_deg, p, q, r (rad/s), beta_deg,
    alpha_deg, dalpha_deg, stable, attractor, max_real_eig (1/s), near_q0 (degree 9). Rows are
    ordered along each segment. :meth:`summary` gives one line per segment.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    de_deg, dr_deg : float
        Elevator (positive pitch-down) and rudder from trim, degrees.
    degree : int
        5 or 9: the polynomial (Eq. 16 or 15) or, for Appendix-B airplanes, the equations without or
        with the q r term.
    da_range_deg : tuple of float
        The aileron range (low, high) asked for, degrees.
    branch : list of str
        Numeral of each point's branch: I = basic, II, III, ... by increasing mean |p| (mirror
        images share a numeral; "?" for a segment without a label).
    segment : numpy.ndarray of int
        Unique id of the curve segment each point lies on.
    basic : numpy.ndarray of bool
        On the basic branch's segment.
    da_deg : numpy.ndarray of float
        Aileron from trim, degrees.
    p, q, r : numpy.ndarray of float
        Body rates, rad/s.
    beta_deg : numpy.ndarray of float
        Sideslip, degrees.
    alpha_deg : numpy.ndarray of float
        Absolute incidence (trim alpha0 + dalpha), degrees.
    dalpha_deg : numpy.ndarray of float
        Incidence from trim, degrees.
    stable : numpy.ndarray of bool
        Every eigenvalue of the Jacobian has a negative real part.
    attractor : numpy.ndarray of bool
        Stable, or unstable only through complex pairs growing slower than ``growth`` (1/s).
    max_real_eig : numpy.ndarray of float
        Largest real part of the eigenvalues, 1/s.
    near_q0 : numpy.ndarray of bool or None
        Degree 9: next to a root of Q; None (no column) at degree 5.
    """

    airplane: str
    de_deg: float
    dr_deg: float
    degree: int
    da_range_deg: tuple
    branch: list
    segment: np.ndarray
    basic: np.ndarray
    da_deg: np.ndarray
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    beta_deg: np.ndarray
    alpha_deg: np.ndarray
    dalpha_deg: np.ndarray
    stable: np.ndarray
    attractor: np.ndarray
    max_real_eig: np.ndarray
    near_q0: np.ndarray | None = None

    _COLUMNS = ("branch", "segment", "basic", "da_deg", "p", "q", "r", "beta_deg", "alpha_deg", "dalpha_deg",
                "stable", "attractor", "max_real_eig", "near_q0")
    _TITLE = "point"

    def _context(self) -> str:
        return (f"airplane={self.airplane!r}, de_deg={self.de_deg!r}, dr_deg={self.dr_deg!r}, "
                f"degree={self.degree}, da_range_deg={self.da_range_deg!r}, "
                f"{len(np.unique(self.segment))} segments")

    def _attrs(self) -> dict:
        return dict(airplane=self.airplane, de_deg=self.de_deg, dr_deg=self.dr_deg, degree=self.degree)

    def summary(self):
        """One line per branch segment: extent and stability (:func:`pss.branch_summary`)."""
        return branch_summary(self.to_frame())


@dataclass(frozen=True, eq=False, repr=False)
class FoldTable(_Table):
    """Fold points (d(da)/dp = 0) in an aileron range (:func:`pss.folds`): where branches appear
    or disappear, each verified by a zero eigenvalue of the exact Jacobian.

    Columns: de_deg (for several elevator values only), branch ("I/II": the two that meet), basic
    (one of them is branch I), da_deg, p, q, r (rad/s), beta_deg, alpha_deg, min_abs_eig (1/s),
    near_q0. ``elevator_deg``: the elevator value, or the tuple of them.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    elevator_deg : float or tuple of float
        The elevator value(s) asked for, degrees (positive pitch-down).
    dr_deg : float
        Rudder from trim, degrees.
    degree : int
        5 or 9: the polynomial (Eq. 16 or 15) or, for Appendix-B airplanes, the equations without or
        with the q r term.
    da_range_deg : tuple of float
        The aileron range (low, high), degrees.
    de_deg : numpy.ndarray of float or None
        Each fold's elevator, degrees, when several values were asked for; else None (no column).
    branch : list of str
        The two branches that meet, "I/II".
    basic : numpy.ndarray of bool
        One of them is branch I.
    da_deg : numpy.ndarray of float
        Aileron of the fold, degrees.
    p, q, r : numpy.ndarray of float
        Body rates, rad/s.
    beta_deg : numpy.ndarray of float
        Sideslip, degrees.
    alpha_deg : numpy.ndarray of float
        Absolute incidence (trim alpha0 + dalpha), degrees.
    min_abs_eig : numpy.ndarray of float
        Smallest |eigenvalue| of the exact Jacobian there, 1/s (zero at a fold, verified).
    near_q0 : numpy.ndarray of bool
        Degree 9: next to a root of Q (no verified fold is).
    """

    airplane: str
    elevator_deg: Any
    dr_deg: float
    degree: int
    da_range_deg: tuple
    de_deg: np.ndarray | None
    branch: list
    basic: np.ndarray
    da_deg: np.ndarray
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    beta_deg: np.ndarray
    alpha_deg: np.ndarray
    min_abs_eig: np.ndarray
    near_q0: np.ndarray

    _COLUMNS = ("de_deg", "branch", "basic", "da_deg", "p", "q", "r", "beta_deg", "alpha_deg", "min_abs_eig",
                "near_q0")
    _TITLE = "fold"


@dataclass(frozen=True, eq=False, repr=False)
class HopfTable(_Table):
    """Hopf points (:func:`pss.hopf`): a complex pair of eigenvalues crosses the imaginary axis.

    Columns: de_deg (for several elevator values only), branch, da_deg, p, q, r (rad/s), beta_deg,
    alpha_deg, omega (rad/s, the pair's frequency), lyapunov1 (the first Lyapunov coefficient of
    the gravity-free equations there, :func:`pss.core.cycles.families.first_lyapunov`), criticality
    ("subcritical": l1 > 0, the cycles born there are unstable; "supercritical": stable).
    ``elevator_deg``: the elevator value, or the tuple of them.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    elevator_deg : float or tuple of float
        The elevator value(s) asked for, degrees (positive pitch-down).
    dr_deg : float
        Rudder from trim, degrees.
    degree : int
        5 or 9: the polynomial (Eq. 16 or 15) or, for Appendix-B airplanes, the equations without or
        with the q r term.
    da_range_deg : tuple of float
        The aileron range (low, high), degrees.
    de_deg : numpy.ndarray of float or None
        Each point's elevator, degrees, when several values were asked for; else None (no column).
    branch : list of str
        Numeral of the branch the Hopf point lies on.
    da_deg : numpy.ndarray of float
        Aileron of the Hopf point, degrees.
    p, q, r : numpy.ndarray of float
        Body rates, rad/s.
    beta_deg : numpy.ndarray of float
        Sideslip, degrees.
    alpha_deg : numpy.ndarray of float
        Absolute incidence (trim alpha0 + dalpha), degrees.
    omega : numpy.ndarray of float
        Frequency of the crossing pair, rad/s.
    lyapunov1 : numpy.ndarray of float or None
        First Lyapunov coefficient l1 (sign is what counts: > 0 subcritical).
    criticality : list of str or None
        "subcritical" or "supercritical".
    """

    airplane: str
    elevator_deg: Any
    dr_deg: float
    degree: int
    da_range_deg: tuple
    de_deg: np.ndarray | None
    branch: list
    da_deg: np.ndarray
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    beta_deg: np.ndarray
    alpha_deg: np.ndarray
    omega: np.ndarray
    lyapunov1: np.ndarray | None = None
    criticality: list | None = None

    _COLUMNS = ("de_deg", "branch", "da_deg", "p", "q", "r", "beta_deg", "alpha_deg", "omega", "lyapunov1",
                "criticality")
    _TITLE = "Hopf point"


@dataclass(frozen=True, eq=False)
class Bifurcations:
    """Folds and Hopf points from one branch computation (:func:`pss.bifurcations`).

    ``res.folds`` and ``res.hopf`` are a :class:`FoldTable` and a :class:`HopfTable`. For one
    release ``res["folds"]`` and ``res["hopf"]`` still give the DataFrames (the dict of the previous
    release), as do ``keys()``, ``items()``, iteration and ``len``.

    Attributes
    ----------
    folds : FoldTable
        The fold points (angles in degrees, rates in rad/s).
    hopf : HopfTable
        The Hopf points (angles in degrees, rates in rad/s).
    """

    folds: FoldTable
    hopf: HopfTable

    def __repr__(self) -> str:
        return f"Bifurcations:\n{self.folds!r}\n{self.hopf!r}"

    def _repr_html_(self) -> str:
        return self.folds._repr_html_() + self.hopf._repr_html_()

    # --- the dict of the previous release (one release) ----------------------------------------
    def __getitem__(self, key: str):
        if key not in ("folds", "hopf"):
            raise KeyError(key)
        return getattr(self, key)._frame

    def keys(self):
        return ("folds", "hopf")

    def items(self):
        return [(k, self[k]) for k in self.keys()]

    def values(self):
        return [self[k] for k in self.keys()]

    def __iter__(self):
        return iter(self.keys())

    def __len__(self) -> int:
        return 2

    def __contains__(self, key) -> bool:
        return key in self.keys()


@dataclass(frozen=True, eq=False)
class CriticalControl:
    """The critical aileron values on one side (``side`` +1: da > 0, -1: da < 0) for fixed (de, dr).

    ``basic_fold_da_deg``: where branch I disappears (p there: ``basic_fold_p`` rad/s);
    ``first_other_stable_da_deg``: the smallest |da| at which another branch has a stable (or
    attractor) solution (p, branch there); ``autorotation``: more than one solution at da = 0
    (``n_solutions_at_zero``), ``other_attractor_at_zero``; ``phillips_p`` (rad/s, NaN if Q has no
    positive real root), ``classical_da_deg`` (p = omega_psi) and ``classical_phillips_da_deg``;
    ``hopf_da_deg``, ``hopf_p`` (rad/s), ``hopf_lyapunov1``, ``hopf_criticality``: where the basic
    branch loses stability at a Hopf point before its fold (NaN, "none" if it does not); ``cycle_da_deg``
    and ``cycle_kind``: for a subcritical one, where the unstable cycle bounding the basic state's
    basin is born ("fold" of cycles, "homoclinic" end), for a supercritical one where its stable
    cycle stops being stable or ends (:func:`pss.critical_controls`).

    Attributes
    ----------
    side : int
        +1 (da > 0) or -1 (da < 0).
    de_deg, dr_deg : float
        Elevator (positive pitch-down) and rudder from trim, degrees.
    degree : int
        5 or 9, as in :func:`pss.solve`.
    basic_fold_da_deg : float
        Aileron of the basic branch's fold nearest da = 0 on this side, degrees (NaN if none in range).
    basic_fold_p : float
        Roll rate there, rad/s.
    first_other_stable_da_deg : float
        Smallest |da| on this side at which another branch has an attractor solution (a stable
        one with ``use_attractors=False``), degrees, signed (0 for such an autorotation at da = 0;
        NaN if none in range).
    first_other_stable_p : float
        Roll rate of that solution, rad/s.
    first_other_stable_branch : str
        Its branch numeral ("" if none).
    autorotation : bool
        More than one solution at da = 0 (the paper's criterion).
    n_solutions_at_zero : int
        Number of solutions at da = 0 (degree 9: without the ``near_q0`` roots).
    other_attractor_at_zero : bool
        A solution other than the basic one at da = 0 is an attractor (stable with
        ``use_attractors=False``).
    phillips_p : float
        Phillips' lowest critical roll rate (Eq. 11), rad/s; NaN if Q has no positive real root.
    classical_da_deg, classical_phillips_da_deg : float
        The classical critical-aileron estimate (p / (p/da), p/da = -L_da/L_p) at p = omega_psi
        and at ``phillips_p``, degrees, multiplied by ``side``.
    hopf_da_deg : float
        Aileron of the basic branch's Hopf point before its fold, degrees (NaN if none).
    hopf_p : float
        Roll rate there, rad/s.
    hopf_lyapunov1 : float
        Its first Lyapunov coefficient.
    hopf_criticality : str
        "subcritical", "supercritical" or "none".
    cycle_da_deg : float
        Aileron where the cycle family from that Hopf point bounds the basic state, degrees (NaN
        when not found or not computed).
    cycle_kind : str
        "fold", "homoclinic", "period_doubling", "torus"; else the family's end ("range", "hopf",
        "budget"), "not computed" or "none".
    """

    side: int
    de_deg: float
    dr_deg: float
    degree: int
    basic_fold_da_deg: float
    basic_fold_p: float
    first_other_stable_da_deg: float
    first_other_stable_p: float
    first_other_stable_branch: str
    autorotation: bool
    n_solutions_at_zero: int
    other_attractor_at_zero: bool
    phillips_p: float
    classical_da_deg: float
    classical_phillips_da_deg: float
    hopf_da_deg: float = float("nan")
    hopf_p: float = float("nan")
    hopf_lyapunov1: float = float("nan")
    hopf_criticality: str = "none"
    cycle_da_deg: float = float("nan")
    cycle_kind: str = "none"


@dataclass(frozen=True, eq=False, repr=False)
class CriticalControls(_Table):
    """Critical controls for fixed (de, dr) (:func:`pss.critical_controls`): one
    :class:`CriticalControl` per side, in ``rows`` (da > 0 first); the table has their fields as columns.

    Attributes
    ----------
    airplane : str
        Name of the airplane.
    rows : tuple of CriticalControl
        One per side, da > 0 first (degrees in ``*_deg`` fields, rates rad/s).
    """

    airplane: str
    rows: tuple

    _TITLE = "side"

    def _columns(self) -> dict:
        return {f.name: [getattr(r, f.name) for r in self.rows] for f in fields(CriticalControl)}

    def _context(self) -> str:
        return f"airplane={self.airplane!r}"

    def to_frame(self):
        """The table as a new :class:`pandas.DataFrame`, one row per side."""
        return frame([asdict(r) for r in self.rows])

    def __len__(self) -> int:
        return len(self.rows)

    def on_side(self, side: int) -> CriticalControl:
        """The row of one side (+1 or -1)."""
        return next(r for r in self.rows if r.side == side)


def branch_summary(df):
    """One line per branch segment of a :func:`pss.branches` table (a :class:`BranchTable` or its
    DataFrame): extent and stability, as a DataFrame.

    Parameters
    ----------
    df : BranchTable or pandas.DataFrame
        A table with at least the columns segment, branch, basic, da_deg, p, alpha_deg, beta_deg,
        stable and attractor.

    Returns
    -------
    pandas.DataFrame
        One row per segment, in the order met: branch, basic, da_deg_min, da_deg_max (degrees),
        p_min, p_max (rad/s), alpha_deg_min, alpha_deg_max, beta_deg_min, beta_deg_max (degrees),
        stable_fraction, attractor_fraction (fractions of the segment's points) and points.
    """
    rows = []
    for seg, g in df.groupby("segment", sort=False):
        rows.append({
            "branch": g["branch"].iloc[0], "basic": bool(g["basic"].iloc[0]),
            "da_deg_min": g["da_deg"].min(), "da_deg_max": g["da_deg"].max(),
            "p_min": g["p"].min(), "p_max": g["p"].max(),
            "alpha_deg_min": g["alpha_deg"].min(), "alpha_deg_max": g["alpha_deg"].max(),
            "beta_deg_min": g["beta_deg"].min(), "beta_deg_max": g["beta_deg"].max(),
            "stable_fraction": g["stable"].mean(), "attractor_fraction": g["attractor"].mean(),
            "points": len(g),
        })
    return frame(rows)

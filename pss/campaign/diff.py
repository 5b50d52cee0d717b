"""What changed between two run folders: the cases and agreement rows whose verdict, onset or grade moved.

:func:`diff_runs` reads ``tables/cases.parquet``, ``tables/agreement.parquet`` and
``tables/jump_sets.parquet`` of two folders written by ``pss run`` and returns one row per changed value
(long form, so that any number of simulators and any new column fit the same table). It is pure: two
folders in, a DataFrame out; the command ``pss diff`` prints or writes it.

What is compared
----------------
- verdict-like columns, exactly: a case's ``status``, ``verdict`` and ``jumped``; an agreement row's
  ``<model>_status``, ``<model>_agrees``, ``<model>_single_interval``, ``<model>_matches_paper`` and
  ``agree``;
- grades, exactly: every column named ``*_grade`` where both runs have it (a compared column that only
  one run has is one row, ``column only in A`` or ``column only in B``);
- onsets and predicted critical controls, within :data:`ONSET_TOL` in their own unit (deg for
  ``*_da_deg``, s for ``*_s``): a case's ``onset_s``; an agreement row's ``<model>_onset_da_deg``,
  ``<model>_onset_s``, ``pss_fold_da_deg``, ``pss_multi_stable_da_deg``, ``pss_basic_loss_da_deg``,
  ``pss_critical_da_deg`` and ``pss_band_lo_da_deg`` (and the critical control's kind, exactly);
- the jump sets: the aileron intervals in which each simulator jumps, end points within
  :data:`ONSET_TOL` deg;
- rows present in one run only (a case the other run did not plan or did not reach).

NaN equals NaN (no onset in either run is no change).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ..core.errors import PssError

#: a difference in an onset (deg or s) at or below this is rounding, not a change. A refactoring that
#: keeps the arithmetic reproduces onsets to the last bit; 1e-9 leaves room for a reordered sum
#: (relative 1e-16 on values of order 10) while any real move of the bisection (steps of 1/64 deg and
#: finer refinement) is orders of magnitude larger.
ONSET_TOL = 1e-9

#: the columns that identify a row of each table
CASE_KEY = ["study", "airplane", "de_deg", "dr_deg", "da_deg", "pulse_s", "model", "role"]
AGREEMENT_KEY = ["study", "airplane", "de_deg", "dr_deg", "candidate", "side"]
JUMP_SET_KEY = ["study", "airplane", "de_deg", "dr_deg", "model", "side"]

DIFF_COLUMNS = ["table", "row", "column", "a", "b", "change"]

_TABLES = {"cases": CASE_KEY, "agreement": AGREEMENT_KEY, "jump_sets": JUMP_SET_KEY}
#: columns each table must hold besides its key
_NEEDED = {"cases": ["verdict"], "agreement": [], "jump_sets": ["low_deg", "high_deg"]}


class DiffError(PssError):
    """A run folder that cannot be compared: missing, not a run, or a table that cannot be read."""


def read_run_tables(folder: str | Path) -> dict[str, pd.DataFrame]:
    """The tables of one run folder (``<folder>/tables/*.parquet``).

    Parameters
    ----------
    folder : str or Path
        A folder written by ``pss run`` (or ``pss validate-paper``).

    Returns
    -------
    dict
        ``{"cases": DataFrame, "agreement": DataFrame, "jump_sets": DataFrame}``.

    Raises
    ------
    DiffError
        If the folder or one of its tables is missing, unreadable or lacks a key column.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise DiffError(f"{folder}: not a folder (give the output folder of a `pss run`)")
    tables = folder / "tables"
    if not tables.is_dir():
        raise DiffError(f"{folder}: no tables/ folder; not the output folder of a `pss run`")
    out = {}
    for name, key in _TABLES.items():
        path = tables / f"{name}.parquet"
        if not path.is_file():
            raise DiffError(f"{path}: missing (a finished `pss run` writes it)")
        try:
            df = pd.read_parquet(path)
        except Exception as err:  # pyarrow raises several unrelated types for a damaged file
            raise DiffError(f"{path}: cannot be read as Parquet ({type(err).__name__}: {err})") from None
        missing = [c for c in key + _NEEDED[name] if c not in df.columns]
        if missing:
            raise DiffError(f"{path}: columns {missing} missing")
        out[name] = df
    return out


def _fmt(v) -> str:
    if v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.12g}"
    return str(v)


def _row_label(row: pd.Series, key: list[str]) -> str:
    parts = []
    for k in key:
        v = row[k]
        if _fmt(v) == "":
            continue
        parts.append(f"{k.removesuffix('_deg')}={_fmt(v)}" if k.endswith("_deg") or k in ("side", "candidate",
                                                                                         "pulse_s")
                     else _fmt(v))
    return " ".join(parts)


def _is_missing(v) -> bool:
    return v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v))


def _same(a, b, tol: float | None) -> bool:
    if _is_missing(a) or _is_missing(b):
        return _is_missing(a) and _is_missing(b)
    if tol is None:
        return a == b
    return abs(float(a) - float(b)) <= tol


def _compared_columns(table: str, a: pd.DataFrame, b: pd.DataFrame) -> list[tuple[str, float | None]]:
    """(column, tolerance or None for exact) of ``table`` present in either run."""
    cols = list(dict.fromkeys([*a.columns, *b.columns]))
    out = []
    for c in cols:
        if table == "cases":
            if c in ("status", "verdict", "jumped") or c.endswith("_grade"):
                out.append((c, None))
            elif c == "onset_s":
                out.append((c, ONSET_TOL))
        elif table == "agreement":
            if (c == "agree" or c.endswith(("_status", "_agrees", "_single_interval", "_matches_paper",
                                             "_grade")) or c == "pss_critical_kind"):
                out.append((c, None))
            elif c.endswith(("_onset_da_deg", "_onset_s")) or c in ("pss_fold_da_deg",
                                                                     "pss_multi_stable_da_deg",
                                                                     "pss_critical_da_deg",
                                                                     "pss_basic_loss_da_deg",
                                                                     "pss_band_lo_da_deg"):
                out.append((c, ONSET_TOL))
    return out


def _key_of(row: pd.Series, key: list[str]) -> tuple:
    # repr of floats: two runs of the same plan hold bit-identical control values
    return tuple(repr(row[k]) if isinstance(row[k], float) else _fmt(row[k]) for k in key)


def _keyed(df: pd.DataFrame, key: list[str]) -> dict[tuple, pd.Series]:
    return {_key_of(row, key): row for _, row in df.iterrows()}


def _diff_rows(table: str, a: pd.DataFrame, b: pd.DataFrame, key: list[str]) -> list[dict]:
    ka, kb = _keyed(a, key), _keyed(b, key)
    rows = []
    compared = _compared_columns(table, a, b)
    for col, _ in compared:  # a column one run lacks (e.g. grades added since): one row, not one per row
        if (col in a.columns) != (col in b.columns):
            rows.append(dict(table=table, row="(every row)", column=col,
                             a="present" if col in a.columns else "absent",
                             b="present" if col in b.columns else "absent",
                             change="column only in " + ("A" if col in a.columns else "B")))
    compared = [(c, t) for c, t in compared if c in a.columns and c in b.columns]
    for k in list(dict.fromkeys([*ka, *kb])):
        if k not in kb:
            rows.append(dict(table=table, row=_row_label(ka[k], key), column="", a="present", b="absent",
                             change="only in A"))
            continue
        if k not in ka:
            rows.append(dict(table=table, row=_row_label(kb[k], key), column="", a="absent", b="present",
                             change="only in B"))
            continue
        ra, rb = ka[k], kb[k]
        for col, tol in compared:
            va, vb = ra[col], rb[col]
            if _same(va, vb, tol):
                continue
            if tol is not None and not (_is_missing(va) or _is_missing(vb)):
                change = f"{float(vb) - float(va):+.6g}"
            else:
                change = "changed"
            rows.append(dict(table=table, row=_row_label(ra, key), column=col, a=_fmt(va), b=_fmt(vb),
                             change=change))
    return rows


def _intervals(df: pd.DataFrame) -> dict[tuple, list[tuple[float, float]]]:
    """(simulator, side) -> its sorted jump intervals, deg (a jump-set table has one row per interval)."""
    out: dict[tuple, list[tuple[float, float]]] = {}
    for _, row in df.iterrows():
        out.setdefault(_key_of(row, JUMP_SET_KEY), []).append((float(row["low_deg"]), float(row["high_deg"])))
    return {k: sorted(v) for k, v in out.items()}


def _diff_jump_sets(a: pd.DataFrame, b: pd.DataFrame) -> list[dict]:
    ia, ib = _intervals(a), _intervals(b)
    labels = {}
    for df in (a, b):
        for _, row in df.iterrows():
            labels.setdefault(_key_of(row, JUMP_SET_KEY), _row_label(row, JUMP_SET_KEY))

    def text(iv):
        return ", ".join(f"[{lo:.12g}, {hi:.12g}]" for lo, hi in iv) if iv else "none"

    rows = []
    for k in list(dict.fromkeys([*ia, *ib])):
        va, vb = ia.get(k, []), ib.get(k, [])
        same = len(va) == len(vb) and all(abs(x[0] - y[0]) <= ONSET_TOL and abs(x[1] - y[1]) <= ONSET_TOL
                                          for x, y in zip(va, vb))
        if not same:
            rows.append(dict(table="jump_sets", row=labels[k], column="intervals_deg", a=text(va), b=text(vb),
                             change="changed"))
    return rows


def diff_runs(run_a: str | Path, run_b: str | Path) -> pd.DataFrame:
    """Every verdict, onset and grade that differs between two run folders.

    Parameters
    ----------
    run_a, run_b : str or Path
        Output folders of two ``pss run`` (A: the reference, B: the new run).

    Returns
    -------
    DataFrame
        Columns :data:`DIFF_COLUMNS`: ``table`` (cases, agreement, jump_sets), ``row`` (the row's key
        in words, e.g. ``fig2_3_A A de=0 dr=0 da=6 appendix_a case``), ``column``, ``a`` and ``b``
        (the values as text; onsets in the column's own unit, deg or s), ``change`` (``b - a`` for an
        onset, else ``changed``, ``only in A`` or ``only in B`` for a row, ``column only in A`` or
        ``column only in B`` for a compared column). Empty when the runs agree.

    Raises
    ------
    DiffError
        If either folder is not a readable run folder.
    """
    ta, tb = read_run_tables(run_a), read_run_tables(run_b)
    rows = []
    for table in ("cases", "agreement"):
        rows += _diff_rows(table, ta[table], tb[table], _TABLES[table])
    rows += _diff_jump_sets(ta["jump_sets"], tb["jump_sets"])
    return pd.DataFrame(rows, columns=DIFF_COLUMNS)

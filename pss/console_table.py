"""Console tables that never cut a value: the command line's tables and the run summary of a campaign.

:func:`render` lays a table (a mapping column name -> values, a result object of :mod:`pss.results`, or
a DataFrame) out in one of three ways, chosen by the console width (``COLUMNS``, else
the terminal; output piped into a file or a CI log has no width limit):

- the whole table, aligned, when it fits;
- at 100 columns and more, the table in column groups that each fit, every group led by the first
  column so that a row can be followed;
- below 100 columns, one key/value block per row (long values wrap onto further lines).

A value is printed in full in every layout: floats with 6 significant digits (the precision the
commands have always printed), missing values as ``-``.

Standard library only (a table given as columns is rendered without pandas), so that a command that
prints a table does not pay for importing pandas.
"""

from __future__ import annotations

import math
import os
import shutil
import sys
import textwrap
from collections.abc import Mapping

#: below this console width, a table too wide to fit becomes key/value blocks
NARROW = 100
#: a table longer than this prints its first and last HALF rows (``--csv`` writes all of them)
MAX_ROWS = 60
HALF = MAX_ROWS // 2
GAP = "  "


def console_width(stream=None) -> int | None:
    """Columns available: ``COLUMNS`` if set, else the terminal's; None (no limit) when not a terminal."""
    env = os.environ.get("COLUMNS", "")
    if env.isdigit() and int(env) > 0:
        return int(env)
    stream = sys.stdout if stream is None else stream
    try:
        if stream.isatty():
            return shutil.get_terminal_size().columns
    except (AttributeError, ValueError, OSError):
        pass
    return None


def cell(v) -> str:
    """One value as text, in full."""
    if v is None:
        return "-"
    try:
        if v != v:  # NaN, pd.NA raise or are unequal to themselves
            return "-"
    except (TypeError, ValueError):
        return "-"
    if isinstance(v, bool) or type(v).__name__ == "bool_":
        return str(bool(v))
    if isinstance(v, float) or type(v).__name__.startswith("float"):
        f = float(v)
        return f"{f:.6g}" if math.isfinite(f) else str(f)
    return str(v)


def _numeric(values: list) -> bool:
    return all(isinstance(v, (int, float)) or type(v).__name__.startswith(("int", "float"))
               for v in values if cell(v) != "-") and any(cell(v) != "-" for v in values)


def _aligned(headers: list[str], cols: list[list[str]], right: list[bool]) -> list[str]:
    widths = [max([len(h)] + [len(c) for c in col]) for h, col in zip(headers, cols)]

    def line(items):
        return GAP.join(s.rjust(w) if r else s.ljust(w) for s, w, r in zip(items, widths, right)).rstrip()

    out = [line(headers)]
    for i in range(len(cols[0]) if cols else 0):
        out.append(line([col[i] for col in cols]))
    return out


def _groups(widths: list[int], width: int) -> list[list[int]]:
    """Column indices in groups that fit ``width``, each led by column 0."""
    groups, cur, used = [], [0], widths[0]
    for j in range(1, len(widths)):
        if len(cur) > 1 and used + len(GAP) + widths[j] > width:
            groups.append(cur)
            cur, used = [0], widths[0]
        cur.append(j)
        used += len(GAP) + widths[j]
    groups.append(cur)
    return groups


def _blocks(headers: list[str], cols: list[list[str]], width: int) -> list[str]:
    """One block per row, ``key : value``; a value too long wraps onto further lines, and where the keys
    leave less than 20 columns for it, each key stands on its own line above its value."""
    key_w = max(len(h) for h in headers)
    beside = width - key_w - 3 >= 20
    room = width - key_w - 3 if beside else max(width - 2, 10)
    out = []
    for i in range(len(cols[0])):
        if out:
            out.append("")
        for h, col in zip(headers, cols):
            parts = textwrap.wrap(col[i], room, break_long_words=True, break_on_hyphens=False) or [""]
            if beside:
                out.append(f"{h.ljust(key_w)} : {parts[0]}")
                out.extend(f"{'':{key_w}}   {p}" for p in parts[1:])
            else:
                out.append(f"{h}:")
                out.extend(f"  {p}" for p in parts)
    return out


def columns_of(table) -> dict[str, list]:
    """The columns of ``table`` as lists of plain values.

    Parameters
    ----------
    table : mapping, result object or pandas.DataFrame
        A mapping column name -> sequence (numpy arrays are read with ``tolist``), an object with a
        ``to_columns()`` method (the result objects of :mod:`pss.results`), or anything with
        ``columns`` and ``table[name].tolist()`` (a DataFrame).

    Returns
    -------
    dict
        Column name -> list of values, in column order.
    """
    if hasattr(table, "to_columns"):
        table = table.to_columns()
    if isinstance(table, Mapping):
        return {str(k): (v.tolist() if hasattr(v, "tolist") else list(v)) for k, v in table.items()}
    return {str(c): table[c].tolist() for c in table.columns}


def render(table, width: int | None = None, units: dict[str, str] | None = None, stream=None) -> str:
    """The table as text for the console.

    Parameters
    ----------
    table : mapping, result object or pandas.DataFrame
        The columns (see :func:`columns_of`), all of one length.
    width : int, optional
        Console columns; default :func:`console_width` (None: no limit).
    units : dict, optional
        Column -> unit, written into the header (``p [rad/s]``) where the name does not carry it.
    stream : file, optional
        Where the text goes (default ``sys.stdout``): its width if it is a terminal.

    Returns
    -------
    str
        The rendered table (no trailing newline).
    """
    width = console_width(stream) if width is None else width
    units = units or {}
    data = columns_of(table)
    headers = [f"{c} [{units[c]}]" if c in units else c for c in data]
    lengths = {len(v) for v in data.values()}
    if len(lengths) > 1:
        raise ValueError(f"columns of unequal length: { {c: len(v) for c, v in data.items()} }")
    n = lengths.pop() if lengths else 0
    shown = slice(None) if n <= MAX_ROWS else None
    raw = [v[shown] if shown else v[:HALF] + v[n - HALF:] for v in data.values()]
    cols = [[cell(v) for v in col] for col in raw]
    right = [_numeric(col) for col in raw]
    note = [f"... {n - MAX_ROWS} rows not shown between row {HALF} and row {n - HALF + 1} "
            f"(--csv FILE writes all {n})"] if n > MAX_ROWS else []
    if not headers:
        return "(no columns)"
    if n == 0:
        return GAP.join(headers) + "\n(no rows)"
    widths = [max([len(h)] + [len(c) for c in col]) for h, col in zip(headers, cols)]
    total = sum(widths) + len(GAP) * (len(widths) - 1)
    if width is None or total <= width:
        lines = _aligned(headers, cols, right)
    elif width < NARROW:
        lines = _blocks(headers, cols, width)
    else:
        lines = []
        for g in _groups(widths, width):
            if lines:
                lines.append("")
            lines += _aligned([headers[j] for j in g], [cols[j] for j in g], [right[j] for j in g])
    if note:
        # the omitted rows sit between the first and the last HALF rows
        if width is None or total <= width:
            lines.insert(HALF + 1, note[0])
        else:
            lines.append(note[0])
    return "\n".join(lines)

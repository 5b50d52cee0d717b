"""The report's import-table section (:mod:`pss.campaign.import_table`): the counts per outcome, the
aircraft imported without a hand-written adapter with every check passing, and one row per attempt.

It reads only the run's ``tables/import_table.parquet`` and the manifest's entry; it imports nothing
of the importer.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

import pandas as pd


def section(out: Path, man: dict) -> str:
    """The report's import-table section.

    Parameters
    ----------
    out : the run folder.
    man : the run's manifest (its ``import_table`` entry).

    Returns
    -------
    str
        HTML; empty when the run has no ``import_table:`` block.
    """
    entry = man.get("import_table")
    if not entry:
        return ""
    e = html.escape
    df = pd.read_parquet(out / entry["table"])
    s = entry["summary"]
    csv = entry["table"].removesuffix(".parquet") + ".csv"
    counts = "".join(f"<tr><td class=t>{e(k)}</td><td>{n}</td></tr>" for k, n in s["counts"].items())
    rows = []
    for r in df.itertuples():
        why = r.reason or r.checks
        imp = "" if r.import_s is None or (isinstance(r.import_s, float) and math.isnan(r.import_s)) \
            else f"{r.import_s:.2f}"
        rows.append(f"<tr><td class=t>{e(r.aircraft)}</td><td class=t>{e(r.condition)}</td><td class=t>"
                    f"{e(r.outcome)}</td><td class=t style=\"max-width:50em\">{e(str(why))}</td><td>{imp}</td></tr>")
    return ("<h2 id=import-table>Import table: pss import-jsbsim on JSBSim's aircraft</h2><p class=note>Each "
            "aircraft imported by the command line in its own process at a cruise-like condition of its class "
            f"(killed after {entry['settings'].get('timeout_s', 0):g} s: hung). <b>imported</b>: exit 0, every "
            "import check passes; <b>refused</b>: a typed one-line error (exit 2); <b>internal error</b>: any "
            "other exit or a traceback. Where a refusal advised <code>--throttle 1</code>, the advice was "
            f"followed once. Table: <a href=\"{e(csv)}\">{e(csv)}</a>.</p>"
            f"<table><tr><th>outcome</th><th>n</th></tr>{counts}</table>"
            f"<p>Imported without a hand-written adapter, every check passing ({len(s['passed'])}): "
            f"{e(', '.join(s['passed']))}</p>"
            "<table><tr><th>aircraft</th><th>condition</th><th>outcome</th><th>reason or checks</th>"
            f"<th>import s</th></tr>{''.join(rows)}</table>")

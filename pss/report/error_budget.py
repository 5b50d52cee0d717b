"""The report's error-budget section: per aircraft, the original JSBSim model's onset against the full
model's prediction over the checked points (median and worst |error|), and the error budget of each
elevator a study asked for (``error_budget: true``; :mod:`pss.campaign.error_budget`).

It reads only files the run wrote (``tables/agreement.parquet``, ``tables/error_budget.parquet``) and
imports no simulator and no predictor.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

import pandas as pd

#: the rows whose change is a step of the budget from one prediction or onset to the next, in words
_MEANING = {"full model": "aerodynamics (all ingredients)", "full model step, gravity-free": "step's transient",
            "full model step, with weight terms": "weight terms", "native, rule-free departure": "unexplained",
            "native, jump rule": "jump rule \u2212 rule-free test"}


def _f(v, signed: bool = False) -> str:
    if v is None or v is pd.NA or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    return f"{v:+.2f}" if signed else f"{v:.2f}"


def error_summary(agr: pd.DataFrame) -> pd.DataFrame:
    """Per airplane, over the rows where the original model's onset and a prediction are both known
    (checked points): how many, and the median and worst |native onset \u2212 prediction| (deg).

    Parameters
    ----------
    agr : the run's agreement table.

    Returns
    -------
    pandas.DataFrame
        airplane, n_full, median_abs_full_deg, worst_abs_full_deg (against the full model's critical
        aileron), n_file, median_abs_file_deg, worst_abs_file_deg (against the extracted file's); empty
        without a jsbsim_native check.
    """
    rows = []
    if "jsbsim_native_onset_da_deg" not in agr:
        return pd.DataFrame()
    for name, sub in agr.groupby("airplane", sort=False):
        native = sub["jsbsim_native_onset_da_deg"].astype(float)
        if not native.notna().any():
            continue
        row = {"airplane": name}
        for col, key in (("pss_full_critical_da_deg", "full"), ("pss_critical_da_deg", "file")):
            if col not in sub:
                row.update({f"n_{key}": 0, f"median_abs_{key}_deg": math.nan, f"worst_abs_{key}_deg": math.nan})
                continue
            err = (native - sub[col].astype(float)).abs().dropna()
            row.update({f"n_{key}": int(len(err)), f"median_abs_{key}_deg": float(err.median()) if len(err) else math.nan,
                        f"worst_abs_{key}_deg": float(err.max()) if len(err) else math.nan})
        if row["n_full"] or row["n_file"]:
            rows.append(row)
    return pd.DataFrame(rows)


def _summary_html(s: pd.DataFrame) -> str:
    head = ("<tr><th>airplane</th><th>checked points (full model)</th><th>median |native \u2212 full model|, deg</th>"
            "<th>worst, deg</th><th>checked points (file)</th><th>median |native \u2212 file|, deg</th>"
            "<th>worst, deg</th></tr>")
    body = "".join(
        f"<tr><td class=t>{html.escape(str(r['airplane']))}</td><td>{r['n_full']}</td><td>{_f(r['median_abs_full_deg'])}"
        f"</td><td>{_f(r['worst_abs_full_deg'])}</td><td>{r['n_file']}</td><td>{_f(r['median_abs_file_deg'])}</td>"
        f"<td>{_f(r['worst_abs_file_deg'])}</td></tr>" for _, r in s.iterrows())
    return f"<div class=scroll><table id=native-error-summary><thead>{head}</thead><tbody>{body}</tbody></table></div>"


def _budget_html(sub: pd.DataFrame, table_id: str) -> str:
    head = "<tr><th>row</th><th>\u03b4a, deg</th><th>change, deg</th><th>what</th></tr>"
    body = []
    for _, r in sub.iterrows():
        name = str(r["row"])
        strong = name in ("full model", "native, jump rule", "native, rule-free departure") or name.startswith("native (")
        label = html.escape(name) + (f" <i>({html.escape(_MEANING[name])})</i>" if name in _MEANING else "")
        cell = f"<b>{label}</b>" if strong else label
        body.append(f"<tr><td class=t>{cell}</td><td>{_f(r['da_deg'])}</td><td>{_f(r['change_deg'], True)}</td>"
                    f"<td class=t>{html.escape(str(r['what']))}</td></tr>")
    return (f"<div class=scroll><table id=\"{html.escape(table_id)}\"><thead>{head}</thead><tbody>{''.join(body)}"
            "</tbody></table></div>")


def section(out: Path, man: dict) -> str:
    """The error-budget section of the report.

    Parameters
    ----------
    out : the run folder.
    man : its manifest (``error_budget``: the table's path, when the run made one).

    Returns
    -------
    str
        HTML; empty when the run judged no JSBSim original against a prediction and made no budget.
    """
    out = Path(out)
    agr_path = out / "tables" / "agreement.parquet"
    agr = pd.read_parquet(agr_path) if agr_path.is_file() else pd.DataFrame()
    summ = error_summary(agr)
    eb = man.get("error_budget") or {}
    if not len(summ) and not eb:
        return ""
    parts = ["<h2 id=error-budget>The original JSBSim models against the prediction</h2>"]
    if len(summ):
        parts.append("<p class=note>Per airplane, over the settings where the original model (JSBSim native, open "
                     "loop, speed held) has an onset by the jump rule and the prediction one too: |native onset "
                     "\u2212 predicted critical aileron|, against the full model's prediction (its basic fold, or "
                     "where the basic branch loses stability) and against the extracted file's.</p>")
        parts.append(_summary_html(summ))
    if eb:
        df = pd.read_parquet(out / eb["table"])
        csv = eb["table"].removesuffix(".parquet") + ".csv"
        parts.append(
            "<h3>Error budget</h3><p class=note>What separates the prediction from the original model's onset, "
            "one table per elevator (\u03b4a &gt; 0 side). The extracted file's critical aileron; the file with "
            "each missing ingredient of the full model added alone (its change from the file's); what cannot be "
            "separated, and why; the interaction of the ingredients; the full model's critical aileron; then "
            "gravity-free step runs of the full model (the step's transient) and the same with the weight terms, "
            "by the rule-free departure test (late roll rate above the full model's critical roll rate + 1 "
            "rad/s); the original model by the same test (its change is the unexplained remainder) and by the "
            "jump rule with the full model's states as references; last, the error of each native test against "
            f"the full model's prediction. Table: <a href=\"{html.escape(csv)}\">{html.escape(csv)}</a>.</p>")
        for (study, de), sub in df.groupby(["study", "de_deg"], sort=False):
            name = str(sub["airplane"].iloc[0])
            parts.append(f"<h4>{html.escape(str(study))} ({html.escape(name)}), \u03b4e = {de:g} deg</h4>")
            parts.append(_budget_html(sub, f"error-budget-{study}-de{de:g}"))
    return "\n".join(parts)

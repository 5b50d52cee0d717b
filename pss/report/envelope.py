"""The report's text for a study's certified no-jump envelope: the caption under the figure
that shows it and the small table (de, certified |da| per level, verdict just beyond it)."""

from __future__ import annotations

import html
import math

import pandas as pd

LEVEL_TEXT = {
    "basic": "the basic branch I exists at every point of the box, never folds between da = 0 and that point, "
             "and stays an attractor (stable, or unstable only through an oscillation growing slower than "
             "the attractor threshold), so it cannot disappear under the pilot. Other PSS solutions may "
             "coexist with it, and a large, fast aileron input may still carry the motion across to one of "
             "them; <code>unique</code> excludes that too",
    "unique": "in addition, branch I is the only PSS solution at every point of the box, so there is nothing "
              "to jump to",
}
STATUS_TEXT = {"certified": "whole range certified",
               "refuted": "refuted: a counterexample within {tol:g} deg beyond",
               "undecided": "undecided within {tol:g} deg beyond (proof budget ran out)"}


def levels(env: pd.DataFrame) -> list[str]:
    lv = list(dict.fromkeys(env["level"])) if "level" in env else ["basic"]
    return sorted(lv, key=lambda x: list(LEVEL_TEXT).index(x) if x in LEVEL_TEXT else 9)


def caption(env: pd.DataFrame) -> str:
    """What the green bands mean and what the proof rests on."""
    lv = levels(env)
    r = env.iloc[0]
    shade = {"basic": " (light green)", "unique": " (dark green)"} if len(lv) > 1 else {}
    what = "".join(f"<li><b>{html.escape(x)}</b>{shade.get(x, '')}: {LEVEL_TEXT.get(x, html.escape(x))}.</li>"
                   for x in lv)
    same = "tol_deg" in env and all(env[c].nunique() == 1 for c in ("da_max_deg", "tol_deg", "max_pieces"))
    budget = (f" Found by bisection on boxes |da| &le; A, A up to {float(r['da_max_deg']):g} deg, to "
              f"{float(r['tol_deg']):g} deg: the first box that fails is at most {float(r['tol_deg']):g} deg wider "
              f"than the band. Budget: {int(r['max_pieces'])} proof pieces per box." if same else
              " Found by bisection on boxes |da| &le; A: the first box that fails is at most the study's "
              "tolerance wider than the band (each study's settings under its figure)." if "tol_deg" in env
              else "")
    return ("<div class=note id=envelope-caption><p><b>Certified no-jump envelope</b> (green): at each elevator, "
            "for <i>every</i> aileron with |da| inside the band (both signs; the rudder as in the study), it is "
            f"proved that</p><ul>{what}</ul><p>A proof, not sampling: <code>pss certify</code> encloses the "
            "PSS polynomial (Eq. 16 or 15) in ball arithmetic (python-flint arb) over the whole box, with a "
            "rigorous bound on every real root p, and splits the box until each piece is decided. It rests on the "
            "PSS model with the airplane's binary64 coefficients taken as exact; it says nothing directly about "
            "the time-history simulators. Just beyond a band: red X = refuted (a counterexample point exists), "
            f"open orange diamond = undecided (the budget ran out: neither proved nor refuted).{budget}</p></div>")


def study_caption(env: pd.DataFrame) -> str:
    """The line under a study's figure: which levels are shaded and this study's bisection settings; what
    the certificate proves is said once, in the summary (:func:`caption`, ``#envelope-caption``)."""
    lv = levels(env)
    r = env.iloc[0]
    shade = {"basic": "light green", "unique": "dark green"} if len(lv) > 1 else {}
    what = ", ".join(f"<code>{html.escape(x)}</code>" + (f" ({shade[x]})" if x in shade else "") for x in lv)
    budget = (f"; bisection on |da| &le; A up to {float(r['da_max_deg']):g} deg to {float(r['tol_deg']):g} deg, "
              f"{int(r['max_pieces'])} proof pieces per box" if "tol_deg" in env else "")
    return (f'<p class=note>Green: the certified no-jump envelope, levels {what}{budget}. What it proves and '
            f'rests on: <a href="#envelope-caption">the certificate</a>.</p>')


def _cell(r) -> tuple[str, str]:
    A = float(r["da_max_certified_deg"])
    st, tol = str(r["status"]), float(r["tol_deg"]) if "tol_deg" in r else float("nan")
    if not math.isfinite(A):
        return "none", html.escape(f"{st} already for |da| <= {tol:g} deg")
    return f"{A:.2f}", html.escape(STATUS_TEXT.get(st, st).format(tol=tol))


def table(env: pd.DataFrame, study: str) -> str:
    lv = levels(env)
    head = "<th>de, deg</th>" + "".join(f"<th>certified |da|, deg ({html.escape(x)})</th><th>beyond it ({html.escape(x)})"
                                       "</th>" for x in lv)
    rows = []
    for de in sorted(set(float(x) for x in env["de_deg"])):
        cells = [f"<td data-h='de, deg'>{de:g}</td>"]
        for x in lv:
            sub = env[(env["de_deg"] == de) & ((env["level"] == x) if "level" in env else True)]
            shown, beyond = _cell(sub.iloc[0]) if len(sub) else ("-", "")
            cells.append(f"<td data-h='certified |da|, deg ({html.escape(x)})'>{shown}</td>"
                         f"<td data-h='beyond it ({html.escape(x)})'>{beyond}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f"<table class=summary id=\"envelope-{html.escape(study)}\"><thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table>")


def summary_table(items: list[tuple[str, str, pd.DataFrame]]) -> str:
    """Every study's envelope on one table for the report's summary: airplane, study, de, then the
    certified |da| per level (deg; "whole range" when the largest |da| tried is certified)."""
    lv = list(dict.fromkeys(x for _, _, env in items for x in levels(env)))
    head = "<th>airplane</th><th>study</th><th>de, deg</th>" + "".join(
        f"<th>certified |da|, deg ({html.escape(x)})</th>" for x in lv)
    rows = []
    for study, name, env in items:
        for de in sorted(set(float(x) for x in env["de_deg"])):
            cells = [f"<td data-h='airplane'>{html.escape(name)}</td>",
                     f"<td data-h='study'><a href=\"#study-{html.escape(study)}\">{html.escape(study)}</a></td>",
                     f"<td data-h='de, deg'>{de:g}</td>"]
            for x in lv:
                sub = env[(env["de_deg"] == de) & (env["level"] == x)] if "level" in env else env[env["de_deg"] == de]
                if not len(sub):
                    cells.append(f"<td data-h='{html.escape(x)}'>-</td>")
                    continue
                r = sub.iloc[0]
                A, st = float(r["da_max_certified_deg"]), str(r["status"])
                shown = ("none" if not math.isfinite(A) else
                         f"{A:.1f} (whole range)" if st == "certified" else f"{A:.1f}, then {st}")
                cells.append(f"<td data-h='certified |da|, deg ({html.escape(x)})'>{shown}</td>")
            rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f"<table class=summary id=summary-envelope><thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table>")

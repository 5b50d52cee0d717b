"""The report page: a compact summary first, then the figures, from a finished run folder
(see :mod:`pss.campaign.runner`). Roll rate p is shown in deg/s, as the paper plots it; the
downloadable tables keep the API's units (rad/s), and every header says its unit."""

from __future__ import annotations

import html
import json
import math
import os
import re
from pathlib import Path

import pandas as pd

from . import claims, envelope, error_budget, figures, import_table, jump_map, summary
from .ensemble import campaign_block
from .provenance import write_provenance

CSS = """
body{font-family:system-ui,sans-serif;margin:1em auto;max-width:1360px;padding:0 12px;color:#222;line-height:1.4}
table{border-collapse:collapse;font-size:12px;margin:.5em 0}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:right;vertical-align:top}
th{background:#f0f0f0}
td.t{text-align:left;max-width:18em;white-space:normal}
table.summary{width:100%;font-size:13px}
table.summary th{text-align:left;font-weight:600}
table.summary td{text-align:left;overflow-wrap:normal;word-break:normal;hyphens:manual}
.band{color:#a60;font-weight:600}
a.gl{color:inherit;text-decoration:underline dotted}
dl#glossary-list dt{font-weight:600;margin-top:.4em}dl#glossary-list dd{margin-left:1.5em}
img{max-width:100%;height:auto;border:1px solid #eee;margin:.3em 0}
code{background:#f4f4f4;padding:1px 4px;overflow-wrap:anywhere}
.note{color:#665}
.ok{color:#060;font-weight:600}.bad{color:#b00;font-weight:600}.warn{color:#a60}
.flag{color:#a40;font-weight:600;white-space:nowrap}
table.summary .flag{white-space:normal}
.banner{border-left:4px solid #c80;background:#fff8e8;padding:.4em .8em;margin:.8em 0}
details{margin:.4em 0}
.scroll{overflow-x:auto;max-width:100%}
@media (max-width:1000px){
 table.summary,table.summary thead,table.summary tbody,table.summary tr,table.summary td{display:block;width:auto}
 table.summary thead{display:none}
 table.summary tr{display:flex;flex-wrap:wrap;border:1px solid #bbb;margin:.5em 0;padding:.2em}
 table.summary td{flex:1 1 45%;border:none;border-bottom:1px solid #eee}
 table.summary td::before{content:attr(data-h) ": ";font-weight:600;color:#555}
}
"""


def _e(x) -> str:
    return html.escape(str(x))


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)) or v is pd.NA:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 1e4 else f"{v:.4g}"
    return str(v)


def _table(df: pd.DataFrame, table_id: str) -> str:
    """A small table; headers in words with units."""
    head = "".join(f"<th>{_e(summary.header(c))}</th>" for c in df.columns)
    rows = []
    for _, r in df.iterrows():
        cells = "".join(f'<td{" class=t" if isinstance(v, str) else ""}>{_e(_fmt(v))}</td>' for v in r)
        rows.append(f"<tr>{cells}</tr>")
    return (f'<div class=scroll><table id="{table_id}"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table></div>')


#: (anchor, term, the words each first use is found by (regular expressions), definition HTML)
GLOSSARY = (
    ("basic", "basic branch (branch I)", (r"basic branch(?: I)?", r"branch I\b"),
     "The PSS solution through the trim state (the smallest |p| at \u03b4a = 0), followed in aileron: the "
     "steady roll the pilot asks for. Other branches are labelled II, III, ... by the order they appear."),
    ("fold", "fold", (r"folds?\b",),
     "A control value where two PSS solutions meet and disappear (V = 0 and dV/dp = 0). Past the fold of "
     "the basic branch there is no branch I to stay on: the PSS method says a jump must happen there."),
    ("hopf", "Hopf point", (r"Hopf points?",),
     "A control value where a complex pair of eigenvalues of a PSS solution crosses the imaginary axis: the "
     "solution gains or loses stability through an oscillation (it may still be an attractor just past it)."),
    ("attractor", "attractor", (r"attractors?\b",),
     "A PSS solution the motion can settle on: stable (every eigenvalue with a negative real part), or "
     "unstable only through an oscillation growing slower than 0.1/s (doubling in 7 s or more; the paper's "
     "\u201cpotential attractor states\u201d, its solid and long-dashed lines)."),
    ("grades", "sharp / inside the band / disagrees", (r"sharp\b", r"inside the band", r"disagrees\b"),
     "The grade of a simulator's onset against PSS, with the study's tolerance (2\u00b0 in the paper "
     "campaign). <b>Sharp</b>: within the tolerance of the control where PSS says a jump must happen (the "
     "basic fold, or where branch I stops being an attractor); where PSS predicts no jump in the range, "
     "a run without one. <b>Inside the band</b>: between the first other stable branch (0 with a stable "
     "autorotation at \u03b4a = 0) and that control: PSS allows a jump there but does not pin it; a wide "
     "band makes this grade weak. <b>Disagrees</b>: anything else. Sharp takes precedence where the two "
     "overlap."),
    ("unresolved", "unresolved", (r"unresolved\b",),
     "A run that left the basic state, arrived at no PSS state and was still at least 1 unit away from the "
     "basic state when it ended, even extended: neither jump nor no jump. Shown as such and counted apart, "
     "never as agreement."),
    ("held-out", "held out / fitted", (r"held[ -]out",),  # "fitted" alone also means the calibration's fit
     "A claim of the paper is <b>fitted</b> when the airplane's calibration targeted the same statement "
     "(its provenance says so), so reproducing it is no independent evidence; every other claim is "
     "<b>held out</b>: an independent test of the reconstruction and the method."),
    ("gravity", "gravity-dominated", (r"gravity[ -]dominated", r"gravity dominance"),
     "Where the gravity-free and the Appendix-A runs of the same input end in different places below the "
     "aileron where PSS allows a jump: the weight, not a pseudosteady state, drives the motion, so the PSS "
     "method does not apply there, whatever a simulator's verdict says."),
    ("units", "unit (of the jump rule)", (r"(?<=[0-9] )units\b",),
     "The jump detector's scaled distance: one unit is 1 rad/s (57 deg/s) of roll rate p, or 0.2 rad "
     "(11.5 deg) of angle of attack or sideslip. A run has left the basic state 1 unit away from it."),
)


def glossary() -> str:
    """The glossary section (``id=glossary``), one entry per :data:`GLOSSARY` term."""
    items = "".join(f'<dt id="g-{a}">{_e(term)}</dt><dd>{text}</dd>' for a, term, _, text in GLOSSARY)
    return f"<h2 id=glossary>Glossary</h2><dl id=glossary-list>{items}</dl>"


_NO_LINK = {"a", "code", "h1", "h2", "h3", "title", "style", "th", "dt", "dd", "summary", "script"}


def link_first_uses(page: str) -> str:
    """Each glossary term's first use in the page's text linked to its entry (``#g-<anchor>``): the first
    match of any of its words outside tags, attributes, links, code, headings and the glossary itself."""
    parts = re.split(r"(<[^>]+>)", page)
    done: set = set()
    stack: list = []
    pats = [(a, re.compile("|".join(f"(?:{w})" for w in words), re.I)) for a, _, words, _ in GLOSSARY]
    for i, part in enumerate(parts):
        if part.startswith("<"):
            m = re.match(r"<(/?)([a-zA-Z0-9]+)", part)
            if m:
                tag = m.group(2).lower()
                if m.group(1):
                    if tag in stack:
                        del stack[len(stack) - 1 - stack[::-1].index(tag):]
                elif tag in _NO_LINK and not part.endswith("/>"):
                    stack.append(tag)
            continue
        if stack or not part.strip():
            continue
        hits = []  # each pending term's first match in this text run, without overlaps
        for a, pat in pats:
            m = None if a in done else pat.search(part)
            if m and not any(m.start() < e and s0 < m.end() for s0, e, _ in hits):
                hits.append((m.start(), m.end(), a))
        out, pos = [], 0
        for s0, e, a in sorted(hits):
            done.add(a)
            out += [part[pos:s0], f'<a class=gl href="#g-{a}">{part[s0:e]}</a>']
            pos = e
        parts[i] = "".join(out) + part[pos:]
    return "".join(parts)


def _img(rel: str, alt: str) -> str:
    return f'<img src="{_e(rel)}" alt="{_e(alt)}">'


def _window_s(settings: dict):
    w = settings.get("window")
    if isinstance(w, dict) and w.get("time_s") is not None:
        return float(w["time_s"])
    return settings.get("window_s")


def _reconstruction_banner(man: dict, links: dict) -> str:
    names = [s["airplane_name"] for s in man["studies"]]
    names = list(dict.fromkeys(names))
    built = [n for n in names if links.get(n, {}).get("builtin")]
    items = []
    for n in names:
        if n in links:
            items.append(f'<a href="{_e(links[n]["file"])}">{_e(n)}</a>')
        else:
            items.append(_e(n))
    cal = links.get("_calibration")
    txt = ""
    if built:
        txt = (f"<b>The stability derivatives of airplane{'s' if len(built) > 1 else ''} {', '.join(map(_e, built))} "
               "are reconstructed, not the paper's.</b> Schy &amp; Hannah (1977) print only Table 1 (dynamic "
               "pressure, speed, inertias, \u03c9\u03b8, \u03c9\u03c8); every other number was fitted to the "
               "paper's own PSS statements by <code>pss calibrate</code>, with class-typical values for the "
               "rest. The paper's time histories were kept out of the fit. Differences from the paper below can "
               "come from the reconstruction as much as from the method. ")
    txt += "Provenance (each airplane's file, with where every number came from): " + ", ".join(items) + "."
    if cal:
        txt += (f' Calibration targets, goals and achieved values: <a href="{_e(cal)}">calibration_report.txt</a> '
                "(the <code>pss calibrate --report</code> table, evaluated on the shipped files without re-fitting).")
    return f"<div class=banner id=reconstruction>{txt}</div>"


def _flags(agr: pd.DataFrame) -> str:
    items = []
    for _, r in agr.iterrows():
        if summary.loosened_by_autorotation(r):
            lo, hi = summary.agree_window(r)
            fold = float(r["pss_fold_da_deg"])
            tol = float(r.get("tolerance_deg", 2.0))
            items.append(
                f"<li><b>{_e(r['study'])}</b> (airplane {_e(r['airplane'])}, δe = {float(r['de_deg']):g} deg): "
                f"the PSS solution has a stable autorotation at δa = 0, so an onset anywhere in [{lo:.1f}, "
                f"{abs(fold) - tol:.1f}) deg is graded inside the band, not a disagreement; only [{abs(fold) - tol:.1f}, "
                f"{hi:.1f}] deg, near the fold ({summary.deg(fold)}), is sharp.</li>")
    if not items:
        return ""
    return ("<h3>Where the reconstruction loosens a verdict</h3><p class=note>A stable autorotation at "
            "δa = 0 starts the band at 0, so almost nothing below the fold can disagree. Where the paper's claim "
            "(table above) does not state one for that airplane and elevator, it is a feature of the "
            "reconstruction: read those rows by their grade, sharp or inside the band:</p>"
            "<ul id=flags>" + "".join(items) + "</ul>")


def _write_column_legend(out: Path, tables: dict) -> None:
    """``tables/columns.csv``: table, column, the column in words with its unit."""
    rows = [{"table": name, "column": c, "meaning": summary.header(c)} for name, df in tables.items()
            for c in df.columns]
    tmp = out / "tables" / "columns.csv.tmp"
    pd.DataFrame(rows, columns=["table", "column", "meaning"]).to_csv(tmp, index=False)
    tmp.replace(out / "tables" / "columns.csv")


def _de_of(sid: str) -> float:
    """The elevator value encoded in a setting id (``study__de2_dr0``, m = minus, p = point)."""
    tok = sid.split("__")[1].split("_dr")[0].removeprefix("de")
    return float(tok.replace("m", "-").replace("p", "."))


def build_report(out_dir: str | Path) -> Path:
    """Write ``index.html`` (and ``figures/``, ``airplanes/``) in a run folder; returns the page's path."""
    out = Path(out_dir)
    man = json.loads((out / "manifest.json").read_text())
    figdir = out / "figures"
    figdir.mkdir(exist_ok=True)
    studies = {s["name"]: s for s in man["studies"]}
    agr = pd.read_parquet(out / "tables" / "agreement.parquet")
    cases = pd.read_parquet(out / "tables" / "cases.parquet")
    links = write_provenance(out, man)

    parts = [f"<h1>{_e(man['title'] or man['name'])}</h1>"]
    if man.get("description"):
        parts.append(f"<p>{_e(man['description'])}</p>")
    parts.append(_reconstruction_banner(man, links))
    parts.append(claims.claims_block(man))  # the paper's claims reproduced: k of n per simulator
    if len(agr):  # the headline's second half: each grade counted apart, the paper's verdict beside it
        parts.append("<h2 id=grades>Critical aileron against the PSS prediction, by grade</h2><p>Each simulator's "
                     "onset on each of the run's settings (the critical-aileron table of the "
                     "<a href=\"#summary\">summary</a>), graded: <b>sharp</b> where PSS pins it, <b>inside the "
                     "band</b> where PSS allows it without pinning it (weaker: a wide band can hardly disagree), "
                     "<b>disagrees</b>; <b>unresolved</b> runs apart. Beside them, how many of the same settings "
                     "meet the paper's own critical range.</p>" + summary.grades_table(agr))
    if man.get("ensembles"):  # the campaign's ensemble: block (pss.ensemble.campaign)
        parts.append(campaign_block(man))
    parts.append(jump_map.section(out, man))  # the campaign's jump_map: blocks (pss.campaign.jump_map)
    parts.append(error_budget.section(out, man))  # JSBSim originals against the prediction, the error budgets
    parts.append(import_table.section(out, man))  # the campaign's import_table: block (pss.campaign.import_table)

    # --- the summary: what a researcher reads first
    parts.append("<h2 id=summary>Summary</h2>")
    if len(agr):
        parts.append(
            "<h3>Critical aileron: PSS prediction against each simulator's onset</h3>"
            "<p class=note>PSS: where the basic branch ends at its fold (or stops being an attractor) a jump "
            "must happen; from the first other stable branch on (from 0 with a stable autorotation at "
            "\u03b4a = 0) a jump is possible but not pinned. Onset: the smallest |\u03b4a| at which a "
            "simulator jumps within the manoeuvre window, and the time of the jump. Each onset is graded "
            "against PSS: <b>sharp</b> (within the tolerance of the control where a jump must happen), "
            "<b>inside the band</b> (where PSS allows a jump without pinning it; the band's width is shown) or "
            "<b>disagrees</b>; an <b>unresolved</b> run is counted apart and never as agreement.</p>")
        parts.append(summary.critical_table(agr, studies))
        parts.append(_flags(agr))
    else:
        parts.append("<p id=agreement-empty>No critical-aileron candidates in this run.</p>")
    env_items = [(n, studies[n]["airplane_name"], pd.read_parquet(out / rel))
                 for n, rel in man.get("pss", {}).get("envelope", {}).items() if n in studies]
    if env_items:
        parts.append("<h3>Certified no-jump envelope</h3><p class=note>The largest |\u03b4a| at each \u03b4e for "
                     "which the box |\u03b4a| &le; that value is proved (ball arithmetic over the whole box, not "
                     "sampling) to keep the basic branch I an attractor without a fold (<code>basic</code>), and "
                     "to have no other PSS solution (<code>unique</code>); then the verdict of the next box tried. "
                     "Drawn on each study's diagram below.</p>")
        parts.append(envelope.caption(pd.concat([e for _, _, e in env_items], ignore_index=True)))
        parts.append(envelope.summary_table(env_items))
    if man["cases"]:
        parts.append("<h3>Time-history cases</h3>")
        parts.append(summary.cases_table(cases, man["cases"], studies))
    legend = {"agreement": agr, "cases": cases}
    cyc_table = out / "tables" / "cycles.parquet"  # one row per Hopf point of every setting (runs since cycles)
    if cyc_table.exists():
        legend["cycles"] = pd.read_parquet(cyc_table)
    _write_column_legend(out, legend)
    parts.append('<p id=downloads>Full tables (every column, units in the column names, p in rad/s; '
                 '<a href="tables/columns.csv">columns.csv</a> says each column in words with its unit): '
                 '<a href="tables/agreement.csv">agreement.csv</a>, '
                 '<a href="tables/agreement.parquet">agreement.parquet</a>, '
                 '<a href="tables/cases.csv">cases.csv</a> (every simulated case, onset-search steps included), '
                 '<a href="tables/cases.parquet">cases.parquet</a>' + (
                     ', <a href="tables/cycles.csv">cycles.csv</a> (every Hopf point with its first Lyapunov '
                     'coefficient and the family of limit cycles born there)' if "cycles" in legend else "") + '.</p>')
    st = man["stats"]
    parts.append(f"<p class=note>Campaign <code>{_e(man['name'])}</code> from <code>{_e(man['source'])}</code>"
                 f" (<a href=\"campaign.yaml\">copy</a>). The invocation of <code>pss run</code> that built this page "
                 f"(a later one with unchanged inputs reuses it): jobs {st['total']} (ran {st['ran']}, reused "
                 f"{st['skipped']}) on {_e(st.get('engine', ''))}; simulations run {st.get('sims_run', 0)}; "
                 f"wall time up to the tables {st.get('wall_s', float('nan')):.1f}\u00a0s.</p>")
    for n in man.get("notes", []):
        parts.append(f"<p class=note>Note: {_e(n)}</p>")

    pss = man.get("pss", {})
    for sname, s in studies.items():
        parts.append(f"<h2 id=\"study-{_e(sname)}\">{_e(sname)}: airplane {_e(s['airplane_name'])}</h2>")
        if s.get("paper"):
            parts.append(f"<p class=note>Paper: {_e(s['paper'])}</p>")
        env_rel = pss.get("envelope", {}).get(sname)
        env = pd.read_parquet(out / env_rel) if env_rel else None
        for sid, rel in sorted(pss.get("branches", {}).items()):
            if not sid.startswith(sname + "__"):
                continue
            b = pd.read_parquet(out / rel)
            ctl = sid.split("__")[1].replace("de", "de = ").replace("_dr", ", dr = ").replace("m", "-").replace("p", ".")
            env_here = None
            if env is not None and sname not in pss.get("summary", {}):  # else drawn on the summary
                de_here = float(b["de_deg"].iloc[0]) if "de_deg" in b else _de_of(sid)
                env_here = env[(env["de_deg"] - de_here).abs() < 1e-9]
            cyc = pss.get("cycles", {}).get(sid)  # the setting's limit cycles, drawn as envelopes
            png = figures.branch_diagram(b, figdir / f"branches__{sid}.png",
                                         f"{s['airplane_name']}: PSS branches, {ctl} deg (degree "
                                         f"{s['settings']['degree']})", envelope=env_here,
                                         cycles=pd.read_parquet(out / cyc) if cyc else None)
            parts.append(_img(os.path.relpath(png, out), f"PSS branches {sid}"))
            if env_here is not None and len(env_here):
                parts.append(envelope.study_caption(env_here))
        if sname in pss.get("summary", {}):
            sm = pd.read_parquet(out / pss["summary"][sname])
            png = figures.elevator_summary(sm, figdir / f"summary__{sname}.png",
                                           f"{s['airplane_name']}: PSS roll rate over elevator (Fig. 10 style)",
                                           envelope=env)
            parts.append("<h3>Summary over elevator</h3>" + _img(os.path.relpath(png, out), "elevator summary"))
            if env is not None:
                parts.append(envelope.study_caption(env))
        if env is not None:
            parts.append(envelope.table(env, sname))
        if sname in pss.get("boundary", {}):
            bd = pd.read_parquet(out / pss["boundary"][sname])
            png = figures.boundary(bd, figdir / f"boundary__{sname}.png",
                                   f"{s['airplane_name']}: (de, da) boundary of the multiple-solution region",
                                   envelope=env)
            parts.append("<h3>Critical boundary</h3>" + _img(os.path.relpath(png, out), "critical boundary")
                         + "<p class=note>Each point is a fold (V = 0 and dV/dp = 0) at one roll rate p; the "
                         "colour is |p| at the fold. The curve is broken where its parametrisation in p passes a "
                         "pole (it runs out of the box and returns from the other side), never joined across it. "
                         "The nearly straight pieces at large |p| are folds of outer branches, not artefacts.</p>")
        scases = [c for c in man["cases"] if c["study"] == sname]
        if scases:
            parts.append("<h3>Time histories</h3>")
        for c in scases:
            hist = {}
            for model, key in c["keys"].items():
                hp = out / "cases" / f"{key}.parquet"
                if hp.exists():
                    h = pd.read_parquet(hp)
                    hist[model] = h[h["label"] == "case"].drop(columns="label")
            sol_rel = pss.get("solve", {}).get(c["case_id"])
            sol = pd.read_parquet(out / sol_rel) if sol_rel else None
            inp = "constant" if c["pulse_s"] is None else f"pulse {c['pulse_s']:g} s"
            sub = cases[(cases["case_id"] == c["case_id"])]
            onsets = {r["model"]: float(r["onset_s"]) for _, r in sub.iterrows()
                      if pd.notna(r["onset_s"])}
            title = f"{s['airplane_name']}: da = {c['da_deg']:g}, de = {c['de_deg']:g}, dr = {c['dr_deg']:g} deg ({inp})"
            png = figures.time_history(hist, sol, figdir / f"th__{c['case_id']}.png", title,
                                       _window_s(s["settings"]), onsets)
            cols = [x for x in ("model", "status", "verdict", "onset_s", "arrived", "branch", "bank_at_onset_deg",
                                "matches_paper", "reason", "t_fail_s") if x in sub]
            small = sub[cols].copy()
            if "branch" in small:
                small["branch"] = small["branch"].map(summary.rates_in_degps)
            small["model"] = small["model"].map(summary.model_name)
            if "verdict" in small:  # the same words as the summary's cell (one text per outcome)
                small["verdict"] = [summary.plain(summary.outcome_words(summary.case_outcome_of(r)))
                                    for _, r in sub.iterrows()]
            rrd = man.get("recordings", {}).get(c["case_id"])
            link = (f' <a href="{_e(rrd)}">{_e(Path(rrd).name)}</a> (open: <code>rerun {_e(rrd)}</code>)'
                    if rrd else " none")
            parts.append(f"<div class=case id=\"case-{_e(c['case_id'])}\">{_img(os.path.relpath(png, out), title)}"
                         f"{_table(small, 'case-table-' + c['case_id'])}<p>Recording:{link}</p></div>")

    recs = man.get("recordings", {})
    if recs:
        camp = {k: v for k, v in recs.items() if k.startswith("campaign")}
        parts.append("<h2 id=recordings-head>Recordings</h2><p>Each .rrd holds the control inputs (\u03b4a, \u03b4e, "
                     "\u03b4r), p, q, r, \u03b1, \u03b2, \u03c6, \u03b8 of every simulator, the PSS states at the "
                     "case's controls as labelled reference lines (one colour per branch), the onset and bank-angle "
                     "marks as events on the timeline, the verdict as text, and the attitude in 3D. Open one with "
                     "<code>rerun FILE.rrd</code> (from this folder).</p>")
        for name, rel in camp.items():
            parts.append(f'<p>All cases in one viewer, one tab per case (click a tab to step to the next case): '
                         f'<a href="{_e(rel)}">{_e(Path(rel).name)}</a> <code>rerun {_e(rel)}</code></p>')
        parts.append("<ul id=recordings>")
        for name, rel in recs.items():
            if name in camp:
                continue
            parts.append(f'<li><a href="{_e(rel)}">{_e(name)}</a> <code>rerun {_e(rel)}</code></li>')
        parts.append("</ul>")
    div = cases[cases["status"] != "ok"] if "status" in cases else cases.iloc[:0]
    div = div[div["status"] != "no jump"]
    if len(div):
        parts.append("<h2>Cases that did not finish normally</h2>")
        parts.append(_table(div[["study", "airplane", "model", "da_deg", "de_deg", "dr_deg", "status",
                                 "reason", "t_fail_s"]], "failed"))
    parts.append(glossary())
    page = ("<!DOCTYPE html><html lang=en><head><meta charset=utf-8>"
            "<meta name=viewport content='width=device-width, initial-scale=1'>"
            f"<title>{_e(man['name'])} - pss report</title><link rel=icon href='data:,'><style>{CSS}</style></head><body>"
            + link_first_uses("\n".join(parts)) + "</body></html>")
    tmp = out / "index.html.tmp"
    tmp.write_text(page)
    tmp.replace(out / "index.html")
    return out / "index.html"

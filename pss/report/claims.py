"""The report's opening block: "the paper's claims reproduced: k of n" per simulator.

Reads only the manifest (``claims``, ``claims_summary``, ``models``): the simulators are whatever the
run had, never a fixed list. Held-out claims (not used to calibrate the airplane) are counted apart
from fitted ones; every disagreement links to its case (``#case-<case_id>``) or, for a critical-aileron
claim, to its study (``#study-<name>``), with the assumption it rests on beside it. When the campaign's studies
name an ``airplane_set`` (``claims_summary_by_set``), the sets are counted apart and shown side by side, with
every claim's verdict in each set (:func:`sets_block`).
"""

from __future__ import annotations

import html


def _e(x) -> str:
    return html.escape(str(x))


def claims_block(man: dict) -> str:
    """HTML: a per-simulator count table and the list of disagreements ('' when the run has no claims)."""
    summ = man.get("claims_summary") or {}
    claims = man.get("claims") or []
    if not summ:
        return ""
    models = [m for m in man.get("models", []) if m in summ] + [m for m in summ if m not in man.get("models", [])]
    unresolved: dict = {}  # claims whose run ended unresolved: no verdict, counted apart from k of n
    for c in claims:
        if c.get("outcome") == "unresolved":
            unresolved[c["model"]] = unresolved.get(c["model"], 0) + 1
    extra = (lambda m: f"<td>{unresolved.get(m, 0)}</td>") if unresolved else (lambda m: "")
    rows = "".join(
        f"<tr><td class=t>{_e(m)}</td><td>{summ[m]['held_out']['k']} of {summ[m]['held_out']['n']}</td>"
        f"<td>{summ[m]['fitted']['k']} of {summ[m]['fitted']['n']}</td>{extra(m)}</tr>" for m in models)
    by_set = man.get("claims_summary_by_set") or {}
    parts = ["<h2 id=claims>The paper's claims reproduced</h2>",
             "<p>Each claim of the paper (a case's jump or no jump, or the range of the critical aileron) "
             "checked against each simulator: a case by its verdict (jump within the manoeuvre window), a "
             "critical range by the simulator's first onset (within the search tolerance). <b>Held out</b>: "
             "not used to calibrate the airplane; <b>fitted</b>: the calibration targeted the same statement "
             "(see the airplane file's provenance), so reproducing it is no independent evidence.</p>",
             sets_block(man, models, by_set) if by_set else  # the sets side by side, not their sum
             "<table id=claims-summary><thead><tr><th>simulator</th><th>held out: k of n</th>"
             "<th>fitted: k of n</th>" + ("<th>unresolved (not in k of n)</th>" if unresolved else "")
             + f"</tr></thead><tbody>{rows}</tbody></table>"]
    bad = [c for c in claims if c.get("matches") is False]
    if bad:
        groups: dict = {}  # one line per claim (and case), the simulators that differ listed on it
        for c in bad:
            groups.setdefault((c["study"], c.get("claim_index"), c.get("case_id")), []).append(c)
        items = []
        for (study, _, case_id), cs in groups.items():
            c = cs[0]
            anchor = f"case-{case_id}" if case_id else f"study-{study}"
            paper = ("jump" if c["paper_jump"] else "no jump") if c.get("paper_jump") is not None else (
                "critical |da| in " + "-".join(f"{v:g}" for v in c.get("paper_critical_deg", [])) + " deg")
            what = case_id or f"{study}: critical aileron"
            ours = "; ".join(f"{_e(x['model'])}: {_e(str(x['verdict']).replace('_', ' '))}" for x in cs)
            ass = f" <span class=note>Assumption: {_e(c['assumption'])}</span>" if c.get("assumption") else ""
            items.append(f"<li><a href=\"#{_e(anchor)}\">{_e(what)}</a> ({_e(c['role'])}): paper {_e(paper)}; "
                         f"ours {ours}. <i>{_e(c['claim'])}</i>{ass}</li>")
        parts.append(f"<details open><summary>{len(bad)} disagreements with the paper ({len(groups)} claims)"
                     f"</summary><ul id=claims-differ>{''.join(items)}</ul></details>")
    return "\n".join(parts)


def _pairs(claims: list[dict], sets: list[str]) -> list[tuple]:
    """Claims of the sets matched by (text, simulator, occurrence): a campaign that runs the same studies on
    two sets of airplanes (same claims, same order) gives one row per claim with each set's verdict."""
    rows: dict = {}
    seen: dict = {}
    for c in claims:
        s = c.get("airplane_set") or ""
        if s not in sets:
            continue
        k0 = (s, c["claim"], c["model"])
        n = seen[k0] = seen.get(k0, -1) + 1
        rows.setdefault((c["claim"], n), {}).setdefault(c["model"], {})[s] = c
    return list(rows.items())


def _cell(c: dict | None) -> str:
    if c is None:
        return "<td>-</td>"
    mark = {True: "<span class=ok>reproduced</span>", False: "<span class=bad>differs</span>",
            None: "<span class=warn>no verdict</span>"}[c.get("matches")]
    return f"<td>{_e(c['verdict'])}<br>{mark} ({_e(c['role'].replace('_', ' '))})</td>"


def sets_block(man: dict, models: list[str], by_set: dict) -> str:
    """HTML: the counts per airplane set side by side (held out and fitted apart), then every claim with each
    set's verdict per simulator (the set whose studies name it; e.g. shipped airplanes vs picks)."""
    sets = list(by_set)
    head = "".join(f"<th colspan=2>{_e(s or '(no set)')}</th>" for s in sets)
    sub = "<th>held out</th><th>fitted</th>" * len(sets)
    rows = ""
    for m in models:
        cells = ""
        for s in sets:
            d = by_set[s].get(m)
            cells += ("<td>-</td><td>-</td>" if d is None else
                      f"<td>{d['held_out']['k']} of {d['held_out']['n']}</td><td>{d['fitted']['k']} of "
                      f"{d['fitted']['n']}</td>")
        rows += f"<tr><td class=t>{_e(m)}</td>{cells}</tr>"
    out = ["<p>By airplane set, side by side: the same claims checked on each set of airplanes (the studies' <code>airplane_set</code>; a study run in two sets "
           "counts once in each). A claim's "
           "role follows its airplane's own provenance: for a cross-validated pick the claims it was chosen on "
           "are fitted, the rest held out.</p>",
           f"<table id=claims-by-set><thead><tr><th rowspan=2>simulator</th>{head}</tr><tr>{sub}</tr></thead>"
           f"<tbody>{rows}</tbody></table>"]
    pairs = _pairs(man.get("claims") or [], sets)
    if pairs:
        mh = "".join(f"<th colspan={len(sets)}>{_e(m)}</th>" for m in models)
        sh = "".join(f"<th>{_e(s or '(no set)')}</th>" for _ in models for s in sets)
        body = []
        for (text, _), per_model in pairs:
            any_c = next(c for d in per_model.values() for c in d.values())
            paper = (("jump" if any_c["paper_jump"] else "no jump") if any_c.get("paper_jump") is not None else
                     "critical |da| in " + "-".join(f"{v:g}" for v in any_c.get("paper_critical_deg", [])) + " deg")
            cells = "".join(_cell(per_model.get(m, {}).get(s)) for m in models for s in sets)
            body.append(f"<tr><td class=t>{_e(text)}</td><td>{_e(paper)}</td>{cells}</tr>")
        out.append(f"<details open><summary>Every claim, each set's verdict ({len(pairs)} claims)</summary>"
                   f"<table id=claims-side-by-side><thead><tr><th rowspan=2>claim</th><th rowspan=2>paper</th>{mh}"
                   f"</tr><tr>{sh}</tr></thead><tbody>{''.join(body)}</tbody></table></details>")
    return "\n".join(out)

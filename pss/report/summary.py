"""The report's compact summary: what a researcher reads first.

Small tables built from the run's tables (never from a hard-coded list of simulators: the models
are whatever ``<model>_onset_da_deg`` columns the agreement table and the ``model`` column of the cases
table hold):

- *grades* (:func:`grades_table`): per simulator, how many settings are graded sharp, inside the band,
  disagrees and unresolved (each apart; :func:`pss.campaign.tables.grade`), and how many meet the
  paper's stated critical range;
- *critical aileron* (:func:`critical_table`): one row per (study, airplane, de, dr, side): the PSS
  prediction in one cell (where a jump must happen, the band where it may and the band's width), the
  paper's claim, each simulator's onset (aileron in deg, time in s), its grade and whether it matches
  the paper;
- *time-history cases* (:func:`cases_table`): one row per explicit case: each simulator's verdict (jump
  at t s to which branch, or none) and the paper's statement.

Every outcome, in every cell, is put into words by one function, :func:`outcome_words`, from the
table's ``outcome`` columns (``jump``, ``no_jump``, ``unresolved``, ...), so a cell cannot say "no jump"
beside "several intervals". Columns that the campaign engine adds when the campaign carries structured
paper claims (``paper_claim``, ``<model>_matches_paper``, ``verdict``, ``paper_jump``, ``matches_paper``,
``arrived``, ``claim_role``) are used when present; without them the summary says that no structured
claim was given and shows the agreement with the PSS prediction only.
"""

from __future__ import annotations

import html
import math
import re

import pandas as pd

from ..simulators import SIMULATORS

R2D = 180.0 / math.pi
MODEL_NAMES = {s.name: s.label for s in SIMULATORS}


def _e(x) -> str:
    return html.escape(str(x))


def _isnum(v) -> bool:
    return v is not None and v is not pd.NA and isinstance(v, (int, float)) and math.isfinite(float(v))


def _missing(v) -> bool:
    return v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v))


def deg(v, nd: int = 1) -> str:
    return f"{float(v):.{nd}f}\u00b0" if _isnum(v) else "\u2013"


def model_name(m: str) -> str:
    return MODEL_NAMES.get(m, m.replace("_", " "))


def models_of_agreement(agr: pd.DataFrame) -> list[str]:
    """Simulators present in the agreement table, in column order."""
    return [c[: -len("_onset_da_deg")] for c in agr.columns if c.endswith("_onset_da_deg")]


def rates_in_degps(text: str) -> str:
    """A jump detector's text as the report shows it: ``p=2.34 rad/s`` -> ``p = 134 deg/s`` (p in deg/s,
    as every plot), and its scaled distances with their unit (``distance 1.59`` -> ``distance 1.59
    units``, ``oscillating +-0.95`` -> ``oscillating +-0.95 units``; one unit of the jump rule is 1 rad/s
    of p or 0.2 rad of alpha or beta, :mod:`pss.core.simulate.jump`)."""
    text = re.sub(r"p=(-?[0-9.]+) rad/s", lambda m: f"p = {float(m.group(1)) * R2D:.0f} deg/s", str(text))
    return re.sub(r"(distance|oscillating \+-)\s?([0-9.]+)(?![0-9.]| unit)", lambda m: f"{m.group(1)}"
                  f"{' ' if m.group(1) == 'distance' else ''}{m.group(2)} units", text)


def agree_window(r: pd.Series) -> tuple[float, float] | None:
    """The onset interval that counts as agreeing with the PSS prediction (pss.campaign.tables rule)."""
    tol = float(r.get("tolerance_deg", 2.0))
    fold, multi = r.get("pss_fold_da_deg"), r.get("pss_multi_stable_da_deg")
    crit = r.get("pss_critical_da_deg", fold)  # a table written before the critical control: the fold
    lo_p = r.get("pss_band_lo_da_deg", 0.0 if bool(r.get("autorotation", False)) else multi)
    if _isnum(crit):
        lo = min(abs(float(v)) for v in (lo_p, crit) if _isnum(v))
        return lo - tol, abs(float(crit)) + tol
    if _isnum(lo_p):
        return abs(float(lo_p)) - tol, math.inf
    return None


def loosened_by_autorotation(r: pd.Series) -> bool:
    """True when a stable autorotation at da = 0 (not the first other stable branch's own aileron) sets
    the lower end of the agreement window, so that any onset from -tol upwards agrees."""
    return bool(r.get("autorotation", False)) and _isnum(r.get("pss_fold_da_deg"))


def _tri(v) -> str:
    if _missing(v):
        return ""
    return "yes" if bool(v) else "no"


#: the grades of :func:`pss.campaign.tables.grade` in words (``agrees``: a table written before them)
GRADE_TEXT = {"sharp": "sharp", "inside_band": "inside the band", "disagrees": "disagrees",
              "unresolved": "unresolved", "agrees": "agrees"}
GRADE_CLASS = {"sharp": "ok", "inside_band": "band", "disagrees": "bad", "unresolved": "warn", "agrees": "ok"}


def outcome_words(outcome: str, onset_da_deg=None, onset_s=None, n_intervals=None, where: str = "",
                  reason: str = "") -> str:
    """The one text of what a run or an onset search came to (HTML), for every cell of the report.

    Parameters
    ----------
    outcome : str
        ``jump``, ``jump_after_window``, ``no_jump``, ``unresolved`` (:func:`pss.campaign.tables.case_outcome`,
        :func:`~pss.campaign.tables.search_outcome`), or a failure (``diverged``, ``no_verdict``, ...).
    onset_da_deg : float, optional
        An onset search's first onset, aileron deg (none for a single run).
    onset_s : float, optional
        Time of the jump, s.
    n_intervals : int, optional
        Number of aileron intervals in which an onset search jumps; "several intervals" is said only
        when there are at least two, and never beside "no jump".
    where : str
        Where a single run arrived (the detector's text; p shown in deg/s).
    reason : str
        Why a run gave no verdict or stayed unresolved.
    """
    n = None if _missing(n_intervals) else int(n_intervals)
    if outcome == "jump" and _isnum(onset_da_deg):
        text = f"<b>{deg(onset_da_deg)}</b>" + (f" at {float(onset_s):.1f}\u00a0s" if _isnum(onset_s) else "")
        if n is not None and n > 1:
            text += f"<br><span class=warn>jumps in {n} separate intervals</span>"
        return text
    if outcome in ("jump", "jump_after_window"):
        text = "jump" if outcome == "jump" else "jump after the window"
        if _isnum(onset_s):
            text += f" at {float(onset_s):.1f}\u00a0s"
        if where:
            text += f" \u2192 {_e(rates_in_degps(where))}"
        return text
    if outcome == "no_jump":
        return "no jump in the range" if n is not None else "no jump"
    if outcome == "unresolved":
        return "<span class=warn>unresolved</span>" + (f": {_e(rates_in_degps(reason))}" if reason else "")
    return f"<span class=bad>{_e(str(outcome).replace('_', ' ') or chr(0x2013))}</span>" + (
        f": {_e(reason)}" if reason else "")


def plain(text_html: str) -> str:
    """An HTML fragment of this module as plain text (line breaks as "; ", tags dropped)."""
    return html.unescape(re.sub(r"<[^>]+>", "", str(text_html).replace("<br>", "; ")))


def _outcome(r: pd.Series, m: str) -> str:
    """Simulator ``m``'s outcome on an agreement-table row (``<m>_outcome``, written by
    :func:`pss.campaign.tables.search_outcome`); a table without that column (written before it) is
    read from its status: ``no jump``, or ``ok`` with an onset."""
    o = r.get(f"{m}_outcome")
    if isinstance(o, str) and o:
        return o
    status = r.get(f"{m}_status", "")
    if status == "no jump":
        return "no_jump"
    return "jump" if status == "ok" and _isnum(r.get(f"{m}_onset_da_deg")) else (status or "no_verdict")


def row_grade(r: pd.Series, m: str):
    """Simulator ``m``'s grade on an agreement-table row (``<m>_grade``, written by
    :func:`pss.campaign.tables.grade`); on a table without grades, ``agrees`` or ``disagrees`` from its
    ``<m>_agrees`` (None without either)."""
    g = r.get(f"{m}_grade")
    if isinstance(g, str) and g:
        return g
    if f"{m}_grade" in r:
        return None
    a = r.get(f"{m}_agrees")
    return None if _missing(a) else ("agrees" if bool(a) else "disagrees")


def grade_words(g) -> str:
    """A grade as the report shows it, linked to its entry in the glossary."""
    if g is None:
        return "<span class=note>no verdict</span>"
    anchor = "unresolved" if g == "unresolved" else "grades"
    return f'<a href="#g-{anchor}" class={GRADE_CLASS.get(g, "note")}>{GRADE_TEXT.get(g, _e(g))}</a>'


def _verdict_cell(r: pd.Series, m: str) -> str:
    outcome = _outcome(r, m)
    n_iv = r.get(f"{m}_jump_intervals") if f"{m}_jump_intervals" in r else (1 if outcome == "jump" else 0)
    lines = [outcome_words(outcome, r.get(f"{m}_onset_da_deg"), r.get(f"{m}_onset_s"), n_iv)]
    lines.append("PSS: " + grade_words(row_grade(r, m)))
    mp = r.get(f"{m}_matches_paper")
    if not _missing(mp):
        lines.append("paper: " + ("<span class=ok>matches</span>" if bool(mp) else "<span class=bad>differs</span>"))
    return "<br>".join(lines)


def _short(text: str, n: int = 110) -> str:
    text = " ".join(str(text or "").split())
    if len(text) <= n:
        return _e(text)
    cut = text[:n].rsplit(" ", 1)[0]
    return f'<span title="{_e(text)}">{_e(cut)}\u2026</span>'


def _short_plain(text: str, n: int) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[:n].rsplit(" ", 1)[0] + "\u2026"


def pss_cell(r: pd.Series) -> str:
    """What the PSS method says for one row (HTML): where a jump must happen (the critical control,
    within the tolerance: *sharp*), where it may (the band, with its width), and the whole window of
    agreement (the band and the sharp interval together)."""
    tol = float(r.get("tolerance_deg", 2.0))
    fold, multi = r.get("pss_fold_da_deg"), r.get("pss_multi_stable_da_deg")
    crit = r.get("pss_critical_da_deg", fold)
    kind = r.get("pss_critical_kind") or ("fold" if _isnum(fold) else "")
    auto = bool(r.get("autorotation", False))
    lines = []
    cycle = r.get("pss_cycle_da_deg")
    cycle_kind = r.get("pss_cycle_kind") or ""
    if _isnum(crit):
        if kind == "hopf_subcritical":
            what = ("branch I loses stability at a subcritical Hopf point" + (
                f" (its unstable cycle is born at {deg(cycle)}, {cycle_kind})" if _isnum(cycle) else ""))
        elif str(kind).startswith("cycle_"):
            what = f"the stable cycle of branch I's supercritical Hopf point ends ({str(kind)[6:]})"
        elif kind == "fold":
            what = "branch I ends (fold)"
        else:
            what = "branch I stops being an attractor"
        lines.append(f"jump must happen: {what} at {deg(crit)}; <b>sharp</b> within {deg(crit)}\u00a0\u00b1\u00a0{tol:g}\u00b0")
    else:
        lines.append("<span class=note>no fold of branch I in the range, and it stays an attractor: no jump "
                     "is certain</span>")
    band_lo = r.get("pss_band_lo_da_deg", 0.0 if auto else multi)
    if _isnum(band_lo):
        width = r.get("pss_band_width_deg")
        src = ("stable autorotation at \u03b4a = 0" if auto and float(band_lo) == 0.0 else
               f"another stable branch from {deg(multi)}" if _isnum(multi) and float(band_lo) == float(multi) else
               f"the unstable cycle bounding branch I's basin from {deg(band_lo)}")
        end = deg(crit) if _isnum(crit) else "the end of the range"
        lines.append(f"jump possible: {src}; <b>band</b> from {deg(band_lo)} to {end}"
                     + (f", {float(width):.1f}\u00b0 wide" if _isnum(width) else ""))
    elif not _isnum(crit):
        lines.append("no other stable branch: no jump predicted in the range")
    w = agree_window(r)
    if w is not None:
        lo, hi = w
        lines.append("agrees: " + (f"an onset in [{lo:.1f}, {hi:.1f}]\u00b0" if math.isfinite(hi) else
                                   f"no jump, or an onset \u2265 {lo:.1f}\u00b0"))
    if loosened_by_autorotation(r):
        lines.append('<span class=flag title="The PSS solution has a stable autorotation at \u03b4a = 0, so the '
                     'band starts at 0: any onset below the fold agrees, inside the band.">\u2691 autorotation '
                     'at \u03b4a = 0</span>')
    return "<br>".join(lines)


def critical_table(agr: pd.DataFrame, studies: dict) -> str:
    """HTML of the compact critical-aileron summary (``id=summary-critical``): one row per setting; the
    PSS prediction in one cell, then each simulator's onset in words (:func:`outcome_words`), its grade
    and whether it matches the paper."""
    models = models_of_agreement(agr)
    has_claims = any(f"{m}_matches_paper" in agr for m in models) or "paper_claim" in agr
    head = ["Setting (\u03b4e, \u03b4r in deg)", "PSS prediction (\u03b4a, deg)", "Paper's claim"]
    head += [f"{model_name(m)}: onset \u03b4a, deg; verdict" for m in models]
    head += ["Matches paper"]
    gravity = "gravity_dominated" in agr
    if gravity:
        head += ["Gravity dominance"]
    rows = []
    for _, r in agr.iterrows():
        s = studies.get(r["study"], {})
        claim = r.get("paper_claim") if "paper_claim" in r and not _missing(r.get("paper_claim")) else s.get("paper", "")
        sign = "" if int(r.get("side", 1)) > 0 else " (negative \u03b4a)"
        cells = [f'<a href="#study-{_e(r["study"])}">{_e(r["study"])}</a>{sign}<br>airplane {_e(r["airplane"])}, '
                 f"\u03b4e = {float(r['de_deg']):g}, \u03b4r = {float(r['dr_deg']):g}", pss_cell(r), _short(claim, 90)]
        cells += [_verdict_cell(r, m) for m in models]
        mps = [r.get(f"{m}_matches_paper") for m in models if f"{m}_matches_paper" in r]
        known = [bool(v) for v in mps if not _missing(v)]
        if known:
            k = sum(known)
            cells.append(f"<span class={'ok' if k == len(known) else 'bad'}>{k} of {len(known)}</span>")
        else:
            cells.append('<span class=note>no structured claim</span>')
        if gravity:
            cells.append(gravity_cell(r))
        rows.append("<tr>" + "".join(f'<td data-h="{_e(h)}">{c}</td>' for h, c in zip(head, cells)) + "</tr>")
    note = "" if has_claims else (
        "<p class=note>This run's campaign carries no structured paper claims, so \u201cmatches paper\u201d is "
        "not assessed; each simulator is compared with the PSS prediction only.</p>")
    return (note + '<table id=summary-critical class=summary><thead><tr>'
            + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr></thead><tbody>" + "".join(rows)
            + "</tbody></table>")


def grades_table(agr: pd.DataFrame) -> str:
    """HTML of the headline count (``id=summary-grades``): per simulator, how many settings are graded
    sharp, inside the band, disagrees and unresolved (each apart), and beside it how many of the same
    rows meet the paper's stated critical range."""
    rows = []
    for m in models_of_agreement(agr):
        g = agr[f"{m}_grade"] if f"{m}_grade" in agr else pd.Series([None] * len(agr))
        n = {k: int((g == k).sum()) for k in ("sharp", "inside_band", "disagrees", "unresolved")}
        none = len(agr) - sum(n.values())
        mp = agr[f"{m}_matches_paper"].dropna() if f"{m}_matches_paper" in agr else pd.Series([], dtype=bool)
        paper = f"{int(mp.astype(bool).sum())} of {len(mp)}" if len(mp) else "\u2013"
        rows.append(f"<tr><td class=t>{_e(model_name(m))}</td><td>{n['sharp']}</td><td>{n['inside_band']}</td>"
                    f"<td>{n['disagrees']}</td><td>{n['unresolved']}</td><td>{none}</td><td>{paper}</td></tr>")
    return ("<table id=summary-grades><thead><tr><th>simulator</th><th>sharp</th><th>inside the band</th>"
            "<th>disagrees</th><th>unresolved</th><th>no verdict</th><th>paper's critical range met</th></tr>"
            f"</thead><tbody>{''.join(rows)}</tbody></table>")


def case_outcome_of(r: pd.Series) -> str:
    """A cases-table row's outcome (``outcome``, written by :func:`pss.campaign.tables.case_outcome`);
    a table without that column is read from its status and verdict."""
    o = r.get("outcome")
    if isinstance(o, str) and o:
        return o
    status = r.get("status", "")
    if status not in ("ok", "no jump"):
        return status or "no_verdict"
    v = r.get("verdict")
    if isinstance(v, str) and v:
        return v
    j = r.get("jumped")
    return "no_verdict" if _missing(j) else ("jump" if bool(j) else "no_jump")


def _case_verdict(r: pd.Series) -> str:
    outcome = case_outcome_of(r)
    where = r.get("arrived") if isinstance(r.get("arrived"), str) else ""
    if not where and outcome != "no_jump":
        where = r.get("branch") if isinstance(r.get("branch"), str) else ""
    reason = ""
    if outcome not in ("jump", "jump_after_window", "no_jump"):
        t = r.get("t_fail_s")
        reason = (r.get("reason") or "") + (f" at {float(t):.1f} s" if _isnum(t) else "")
    text = outcome_words(outcome, onset_s=r.get("onset_s"), where=where, reason=reason.strip())
    mp = r.get("matches_paper") if "matches_paper" in r else None
    if not _missing(mp):
        text += " \u00b7 paper: " + ("<span class=ok>matches</span>" if bool(mp) else "<span class=bad>differs</span>")
    return text


def cases_table(cases: pd.DataFrame, man_cases: list, studies: dict) -> str:
    """HTML of the compact summary of the explicit time-history cases (``id=summary-cases``)."""
    cs = cases[cases["role"] == "case"] if "role" in cases else cases
    models = list(dict.fromkeys(cs["model"]))
    head = ["Case (\u03b4a, \u03b4e, \u03b4r in deg)", "Aileron input", "Paper says"]
    head += [f"{model_name(m)}" for m in models]
    rows = []
    for c in man_cases:
        sub = cs[cs["case_id"] == c["case_id"]]
        pj = None
        if "paper_jump" in sub and sub["paper_jump"].notna().any():
            pj = bool(sub["paper_jump"].dropna().iloc[0])
        paper = "jump" if pj is True else ("no jump" if pj is False else "\u2013")
        if "assumption" in sub:
            ass = [a for a in sub["assumption"].dropna().astype(str) if a.strip()]
            if ass:  # what the claim had to assume beyond the paper's text
                paper += f' <span class=flag title="{_e(ass[0])}">\u2691 assumes: {_e(_short_plain(ass[0], 60))}</span>'
        inp = "constant" if c.get("pulse_s") is None else f"pulse {float(c['pulse_s']):g} s"
        cells = [f'<a href="#case-{_e(c["case_id"])}">{_e(c["study"])}</a><br>airplane '
                 f'{_e(studies.get(c["study"], {}).get("airplane_name", c["airplane"]))}, \u03b4a = '
                 f"{float(c['da_deg']):g}, \u03b4e = {float(c['de_deg']):g}, \u03b4r = {float(c['dr_deg']):g}",
                 inp, paper]
        for m in models:
            rr = sub[sub["model"] == m]
            cells.append(_case_verdict(rr.iloc[0]) if len(rr) else "\u2013")
        rows.append("<tr>" + "".join(f'<td data-h="{_e(h)}">{x}</td>' for h, x in zip(head, cells)) + "</tr>")
    return ('<table id=summary-cases class=summary><thead><tr>' + "".join(f"<th>{_e(h)}</th>" for h in head)
            + "</tr></thead><tbody>" + "".join(rows) + "</tbody></table>")


def gravity_words(text: str) -> str:
    """The gravity-dominance reason with units: its end states (``p 0.722 (gravity-free) vs 0.514
    (Appendix A)``, rates in rad/s, alpha and beta in deg, :func:`pss.gravity_dominance.end_difference`) as
    the report shows them (p in deg/s)."""
    def conv(m):
        col, g, a = m.group(1), float(m.group(2)), float(m.group(3))
        if col in ("p", "q", "r"):
            return f"{col} {g * R2D:.0f} deg/s (gravity-free) vs {a * R2D:.0f} deg/s (Appendix A)"
        name = col.removesuffix("_deg").replace("_", " ")
        return f"{name} {g:.3g} deg (gravity-free) vs {a:.3g} deg (Appendix A)"
    return re.sub(r"\b(p|q|r|alpha_deg|beta_deg) (-?[0-9.eE+-]+) \(gravity-free\) vs (-?[0-9.eE+-]+) "
                  r"\(Appendix A\)", conv, str(text))


def gravity_cell(r: pd.Series) -> str:
    """The gravity-dominance flag (pss.campaign.gravity): where the weight drives the motion, the PSS
    method does not apply, whatever a simulator's verdict says."""
    g, why = r.get("gravity_dominated"), _e(gravity_words(r.get("gravity_reason") or ""))
    if _missing(g):
        return f'<span class=note title="{why}">not assessed</span>'
    if bool(g):
        return (f'<span class=bad title="{why}">gravity-dominated from |\u03b4a| = {deg(r.get("gravity_da_deg"))}: '
                f'the PSS method does not apply</span>')
    return f'<span class=ok title="{why}">no</span>'


# --- words with units for the downloadable wide tables and the per-case tables ---------------------
_WORDS = {"study": "study", "airplane": "airplane", "de_deg": "elevator \u03b4e, deg",
          "dr_deg": "rudder \u03b4r, deg", "da_deg": "aileron \u03b4a, deg", "model": "simulator",
          "status": "status", "reason": "reason", "jumped": "jumped", "onset_s": "onset time, s",
          "branch": "reached (PSS state)", "t_fail_s": "failed at, s", "verdict": "verdict",
          "arrived": "arrived at", "left_s": "left basic branch, s", "bank_at_onset_deg": "bank at onset, deg",
          "matches_paper": "matches paper", "paper_jump": "paper: jump", "agrees": "agrees with PSS",
          "agree": "every simulator agrees with PSS", "side": "aileron side (+1 or -1)",
          "matches_paper_": "matches paper", "single_interval": "jumps in one aileron interval only",
          "grade": "grade against PSS (sharp, inside_band, disagrees, unresolved)",
          "outcome": "outcome (jump, no_jump, unresolved, ...)",
          "jump_intervals": "number of aileron intervals with a jump",
          "destination": "reached, kind (steady state, cycle, toward, beyond envelope, diverged)"}


_UNITLESS_RATES = {"p_max": "largest p, rad/s", "p_final": "final p, rad/s", "bank_360_s": "time to 360 deg bank, s",
                   "pss_fold_da_deg": "PSS basic-branch fold, aileron deg",
                   "pss_basic_loss_da_deg": "PSS: branch I stops being an attractor, aileron deg",
                   "pss_critical_da_deg": "PSS critical control (a jump must happen), aileron deg",
                   "pss_critical_kind": "PSS critical control: subcritical Hopf point, end of the stable cycle "
                                        "past a supercritical one, fold, or branch I no longer an attractor",
                   "pss_hopf_da_deg": "PSS: branch I loses stability at a Hopf point, aileron deg",
                   "pss_hopf_criticality": "PSS Hopf point of branch I: subcritical or supercritical (sign of l1)",
                   "pss_cycle_da_deg": "PSS: where the unstable cycle bounding branch I's basin is born "
                                       "(subcritical) or the stable cycle ends (supercritical), aileron deg",
                   "pss_cycle_kind": "PSS cycle family of branch I's Hopf point: fold, homoclinic, ... (how it ends)",
                   "pss_attractor": "PSS post-jump attractor at the critical control (steady state, cycle)",
                   "lyapunov1": "first Lyapunov coefficient (> 0 subcritical)",
                   "criticality": "Hopf point: subcritical or supercritical",
                   "omega": "Hopf frequency, rad/s", "p": "roll rate p, rad/s",
                   "period_max_s": "longest period of the family, s", "end_da_deg": "family's end, aileron deg",
                   "hopf_da_deg": "Hopf point, aileron deg", "da_min_deg": "family's smallest aileron, deg",
                   "da_max_deg": "family's largest aileron, deg", "p_min": "smallest p on the family, rad/s",
                   "pss_band_lo_da_deg": "PSS band's lower end (a jump first possible), aileron deg",
                   "pss_band_width_deg": "PSS band width (jump allowed, not pinned), deg",
                   "pss_multi_stable_da_deg": "PSS first other stable branch, aileron deg",
                   "tolerance_deg": "agreement tolerance, deg", "pulse_s": "aileron pulse length, s",
                   "paper_critical_lo_deg": "paper's critical aileron, low end, deg",
                   "paper_critical_hi_deg": "paper's critical aileron, high end, deg",
                   "gravity_dominated": "gravity-dominated (PSS method does not apply)",
                   "gravity_da_deg": "gravity-dominated from aileron, deg",
                   "gravity_reason": "gravity dominance: why"}


def header(col: str) -> str:
    """A column name in words with its unit (``onset_s`` -> ``onset time, s``); a simulator's prefix
    (``jsbsim_onset_da_deg``) becomes its name (``JSBSim: onset aileron, deg``)."""
    if col in _WORDS:
        return _WORDS[col]
    if col in _UNITLESS_RATES:
        return _UNITLESS_RATES[col]
    for m in sorted(MODEL_NAMES, key=len, reverse=True):
        if col.startswith(m + "_") and col != m:
            rest = col[len(m) + 1:]
            return f"{model_name(m)}: {header(rest) if rest in _WORDS else _plain(rest)}"
    return _plain(col)


def _plain(col: str) -> str:
    col = {"onset_da_deg": "onset aileron_deg", "minus_fold_deg": "onset minus PSS fold_deg",
           "minus_multi_deg": "onset minus PSS first other stable_deg",
           "minus_appendix_a_deg": "onset minus Appendix A onset_deg"}.get(col, col)
    w = col.replace("_", " ")
    for suf, unit in ((" deg", ", deg"), (" s", ", s")):
        if w.endswith(suf):
            return w[: -len(suf)] + unit
    return w

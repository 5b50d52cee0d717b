"""The run's tables, assembled from persisted job results in plan order (never completion order).

Agreement in three grades (documented tolerance)
------------------------------------------------
For one (airplane, de, dr, candidate) the PSS analysis names two controls on each side:

- the *critical control*, where the method says a jump **must** happen (:func:`critical_of`): a
  subcritical Hopf point of branch I before its fold (``pss_hopf_da_deg``, kind ``hopf_subcritical``:
  the basic state loses stability and no small stable cycle takes over); past a supercritical one, where
  the stable cycle born there stops being stable or ends (``pss_cycle_da_deg``, kind ``cycle_<event>``);
  else the basic-branch fold (``pss_fold_da_deg``, where branch I ceases to exist), or, where branch I has
  no fold in the scanned range, the first aileron at which it stops being an attractor
  (``pss_basic_loss_da_deg``, read from the sampled branch table, so to its sampling step);
- the *band's lower end*, where a jump first becomes possible: the first other stable branch
  (``pss_multi_stable_da_deg``), or 0 with a stable autorotation at da = 0, or, past a subcritical Hopf
  point, the aileron where the unstable cycle bounding the basic state's basin is born (its fold of
  cycles or homoclinic end, ``pss_cycle_da_deg``), whichever is nearer 0 (:func:`band_lo_of`).

A simulator's onset is graded (:func:`grade`, the one function that does it)

- ``sharp``: within ``tol`` of the critical control (this takes precedence where the band overlaps it);
  where the method predicts no jump at all in the range (no critical control, no other stable branch),
  a run without a jump is sharp as well: the method pinned that outcome;
- ``inside_band``: between the band's lower end (minus ``tol``) and the critical control: the method
  allows a jump there but does not pin it; with no critical control the band runs to the end of the
  range, and a run without a jump lies inside it too (a jump possible, not certain);
- ``disagrees``: anything else; no jump at all where the critical control lies in the range disagrees;
- ``unresolved``: the simulator's run left the basic state and arrived nowhere by its end; never counted
  as agreement, counted apart.

``<model>_agrees`` is ``grade in (sharp, inside_band)`` (None without a verdict or when unresolved); it
is the rule of the tables before the grades, unchanged wherever branch I folds or never stops being an
attractor.

For a JSBSim study with ``predictor: [file, full]`` the row also holds the full model's prediction
(``pss_full_fold_da_deg``, ``pss_full_critical_da_deg`` with ``pss_full_critical_kind``: its basic fold, or
where the basic branch loses stability without one, ``pss_full_multi_stable_da_deg``), and the original
model (``jsbsim_native``) is graded against it (``jsbsim_native_judged_against`` = "full",
``jsbsim_native_minus_full_critical_deg``); the integrators of the file stay graded against the file's.

``tol`` is the campaign's ``agreement_tol_deg`` (default 2 deg): the paper's own PSS-versus-time-history
differences are 1 deg (airplane A: fold near 6 deg, time-history onset near 5 deg) and 2 deg (airplane C
at de = 3 deg: -4 deg predicted, -6 deg in the time history), so a tolerance below 2 deg would fail the
paper itself.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from .gravity import PAIR, gravity_flag, limit_deg
from .plan import Plan, setting_id
from .store import CaseStore, atomic_write

CASE_COLUMNS = ["study", "airplane", "de_deg", "dr_deg", "da_deg", "pulse_s", "model", "role", "case_id",
                "key", "status", "reason", "t_fail_s", "jumped", "verdict", "outcome", "onset_s", "left_s", "arrived",
                "destination", "branch", "bank_at_onset_deg", "paper_jump", "matches_paper", "claim_role", "assumption",
                "p_max", "p_final", "bank_360_s", "note"]
JUMP_SET_COLUMNS = ["study", "airplane", "de_deg", "dr_deg", "model", "side", "low_deg", "high_deg"]


def models_of(plan: Plan) -> list[str]:
    """The simulators ("checks") of a run, in the order the campaign names them (read from the plan,
    never a fixed list: a new check appears in every table by itself)."""
    seen = {}
    for c in plan.cases:
        for m in c.keys:
            seen.setdefault(m, None)
    for s in plan.searches:
        seen.setdefault(s.model, None)
    return list(seen)


def case_claim(plan: Plan, study: str, de: float, da: float):
    """The case claim of ``study`` about the case at (de, da), or None."""
    for c in plan.claims:
        if c.study == study and c.kind == "case" and c.applies(de) and abs(c.da_deg - da) < 1e-9:
            return c
    return None


def critical_claim(plan: Plan, study: str, de: float):
    for c in plan.claims:
        if c.study == study and c.kind == "critical" and c.applies(de):
            return c
    return None


def critical_matches(claim, onset_deg: float, below_deg: float, status: str):
    """A critical claim [lo, hi] holds when the simulator's first change to jumping can lie in it: the
    search brackets that change in (below, onset] (``below``: the largest |da| under the onset that did
    not jump, within the tolerance; NaN when it jumps from the range's start), so the claim holds when
    that bracket overlaps [lo, hi]. No jump at all contradicts it; None without a verdict."""
    if status not in ("ok", "no jump"):
        return None
    if status == "no jump" or not math.isfinite(onset_deg):
        return False
    hi = abs(onset_deg)
    lo = abs(below_deg) if math.isfinite(below_deg) else hi
    return hi >= claim.critical_lo_deg and (lo < claim.critical_hi_deg or hi == claim.critical_hi_deg)


def _num(x) -> float:
    try:
        return math.nan if x is None else float(x)
    except (TypeError, ValueError):
        return math.nan


def cases_table(plan: Plan, store: CaseStore, names: dict | None = None) -> pd.DataFrame:
    """Every simulated case: the explicit cases, then every scan point and refinement step, in plan order.

    ``names`` maps the campaign's airplane reference (name or path) to the airplane's own name."""
    rows = []
    names = names or {}

    def row(study, spec, res, role, cid, key, claim=None):
        jumped = res.get("jumped")
        if case_outcome(res) == "unresolved":  # neither jump nor no jump: never a match with the paper
            jumped = None
        paper = None if claim is None else bool(claim.jump)
        rows.append({"study": study, "airplane": names.get(spec["airplane"], spec["airplane"]), "de_deg": spec["de_deg"],
                     "dr_deg": spec["dr_deg"], "da_deg": spec["da_deg"], "pulse_s": _num(spec["pulse_s"]),
                     "model": spec["model"], "role": role, "case_id": cid, "key": key,
                     "status": res["status"], "reason": res.get("reason") or "",
                     "t_fail_s": _num(res.get("t_fail_s")),
                     "jumped": jumped, "verdict": res.get("verdict") or "", "outcome": case_outcome(res),
                     "onset_s": _num(res.get("onset_s")), "left_s": _num(res.get("left_s")),
                     "arrived": res.get("arrived") or "", "destination": res.get("destination") or "",
                     "branch": res.get("branch") or "", "bank_at_onset_deg": _num(res.get("bank_at_onset_deg")),
                     "paper_jump": paper,
                     "matches_paper": None if paper is None or jumped is None else bool(jumped) == paper,
                     "claim_role": "" if claim is None else claim.role,
                     "assumption": "" if claim is None else claim.assumption,
                     "p_max": _num(res.get("p_max")), "p_final": _num(res.get("p_final")),
                     "bank_360_s": _num(res.get("bank_360_s")), "note": res.get("note") or ""})

    for c in plan.cases:
        for model, key in c.keys.items():
            rec = store.get(key)
            row(c.study, rec["spec"], rec["result"], "case", c.case_id, key,
                case_claim(plan, c.study, c.de_deg, c.da_deg))
    for s in plan.searches:
        rec = store.get(s.key)
        for it in rec["result"].get("iterates", []):
            row(s.study, it["spec"], it, f"scan side {s.side:+d}", "", it["key"])
    df = pd.DataFrame(rows, columns=CASE_COLUMNS)
    for col in ("jumped", "paper_jump", "matches_paper"):
        df[col] = df[col].astype("boolean")
    return df


def jump_sets_table(plan: Plan, store: CaseStore, names: dict | None = None) -> pd.DataFrame:
    """One row per interval of |da| in which a simulator jumps within the window (per study, setting,
    model and side); ``low_deg``/``high_deg`` signed like the side (low: nearer zero)."""
    names = names or {}
    rows = []
    for s in plan.searches:
        res = store.get(s.key)["result"]
        for lo, hi in res.get("intervals_deg", []):
            rows.append({"study": s.study, "airplane": names.get(s.airplane, s.airplane), "de_deg": s.de_deg,
                         "dr_deg": s.dr_deg, "model": s.model, "side": s.side, "low_deg": lo, "high_deg": hi})
    return pd.DataFrame(rows, columns=JUMP_SET_COLUMNS)


#: the grades of :func:`grade`, in the order the report counts them
GRADES = ("sharp", "inside_band", "disagrees", "unresolved")
#: what a search or a case can come to (:func:`search_outcome`, :func:`case_outcome`); anything else
#: (``diverged``, ``no_verdict``) gives no grade
OUTCOMES = ("jump", "jump_after_window", "no_jump", "unresolved")


def search_outcome(res: dict) -> str:
    """What an onset search came to: ``jump`` (a first onset in the range), ``no_jump``, ``unresolved``
    (its runs left the basic state and arrived nowhere) or ``no_verdict``."""
    status = res.get("status", "")
    if status == "unresolved" or res.get("verdict") == "unresolved":
        return "unresolved"
    if status == "ok" and math.isfinite(_num(res.get("onset_da_deg"))):
        return "jump"
    if status == "no jump":
        return "no_jump"
    return "no_verdict"


def case_outcome(res: dict) -> str:
    """What one time-history case came to: its verdict (``jump``, ``jump_after_window``, ``no_jump``,
    ``unresolved``), else its status (``diverged`` after the window, ``unavailable``, ...)."""
    status = res.get("status", "")
    v = res.get("verdict") or ""
    if status == "unresolved" or v == "unresolved":
        return "unresolved"
    if status not in ("ok", "no jump"):
        return status or "no_verdict"
    if v in OUTCOMES:
        return v
    j = res.get("jumped")
    return "no_verdict" if j is None else ("jump" if bool(j) else "no_jump")


#: A branch-table row whose largest real part is within this (1/s) of zero is a fold's own end point
#: (its zero eigenvalue comes out as +-1e-15 by rounding), not a loss of the attractor.
FOLD_END_EIG = 1e-9


def basic_loss_da_deg(branches: pd.DataFrame | None, side: int) -> float:
    """The first aileron (signed like ``side``, deg) at which the basic branch I stops being an
    attractor, from the sampled branch table (rows of branch ``I`` with ``attractor``); NaN when it stays
    one over the whole table, or without a table. To the table's sampling step, not refined. The row at a
    fold itself (largest real part within :data:`FOLD_END_EIG` of zero) is the fold, its own candidate,
    and does not count: its sign is rounding's."""
    if branches is None or not len(branches) or "attractor" not in branches:
        return math.nan
    sel = branches["basic"].astype(bool) if "basic" in branches else branches["branch"].astype(str) == "I"
    b = branches[sel & (branches["da_deg"] * side >= 0)]
    lost = ~b["attractor"].astype(bool)
    if "max_real_eig" in b:
        lost &= ~(b["max_real_eig"].abs() <= FOLD_END_EIG)
    lost = b[lost]
    if not len(lost):
        return math.nan
    return float(side * (lost["da_deg"] * side).min())


def grade(outcome: str, onset_deg: float, critical_deg: float, band_lo_deg: float, tol: float):
    """The grade of one simulator's onset against the PSS prediction (module docstring), or None when
    the simulator gave no verdict.

    Parameters
    ----------
    outcome : {"jump", "no_jump", "unresolved", ...}
        :func:`search_outcome` (a case's ``jump_after_window`` counts as no jump).
    onset_deg : float
        The first onset, deg (either sign; NaN without one).
    critical_deg : float
        Where the method says a jump must happen (the basic fold, else where branch I stops being an
        attractor), deg; NaN when it does neither in the range.
    band_lo_deg : float
        Where a jump first becomes possible (the first other stable branch, 0 with autorotation), deg;
        NaN when never.
    tol : float
        The agreement tolerance, deg.
    """
    if outcome == "unresolved":
        return "unresolved"
    if outcome not in ("jump", "no_jump", "jump_after_window"):
        return None
    found = outcome == "jump" and math.isfinite(onset_deg)
    a = abs(onset_deg)
    if math.isfinite(critical_deg):
        crit = abs(critical_deg)
        if not found:
            return "disagrees"
        if abs(a - crit) <= tol:
            return "sharp"
        lo = min(abs(band_lo_deg), crit) if math.isfinite(band_lo_deg) else crit
        return "inside_band" if lo - tol <= a <= crit + tol else "disagrees"
    if math.isfinite(band_lo_deg):
        return "inside_band" if (not found or a >= abs(band_lo_deg) - tol) else "disagrees"
    return "disagrees" if found else "sharp"


def agrees(g) -> bool | None:
    """``<model>_agrees`` from a grade: True for sharp or inside the band, False where it disagrees,
    None without a verdict or when unresolved (never agreement)."""
    return None if g in (None, "unresolved") else g != "disagrees"


def _agree(onset: float, status: str, multi: float, fold: float, auto: bool, tol: float):
    """Agreement flag (see module docstring) for a fold or its absence; None when the simulator gave no
    answer. A thin form of :func:`grade` for callers holding a search's status."""
    outcome = search_outcome({"status": status, "onset_da_deg": onset})
    return agrees(grade(outcome, onset, fold, 0.0 if auto else multi, tol))


def band_width_deg(critical_deg: float, band_lo_deg: float, da_end_deg: float) -> float:
    """Width of the band (deg) in which the method allows a jump without pinning it: from its lower end
    to the critical control, or to the end of the scanned range where there is none; NaN without a band."""
    if not math.isfinite(band_lo_deg):
        return math.nan
    hi = abs(critical_deg) if math.isfinite(critical_deg) else abs(da_end_deg)
    return max(hi - abs(band_lo_deg), 0.0)


def critical_of(fold: float, loss: float, hopf: float, hopf_kind: str, cycle: float, cycle_kind: str):
    """(critical control deg, its kind) of one side (module docstring): where the method says a jump
    must happen. A subcritical Hopf point of the basic branch (before its fold, where the basic state
    loses stability with no small stable cycle to take over) is ``hopf_subcritical``; past a
    supercritical one the airplane rides the small stable cycle born there until that cycle stops
    being stable or ends (``cycle_<kind>``: fold, period_doubling, torus, homoclinic), so that is the
    critical control; else the basic fold (``fold``), else where branch I stops being an attractor
    (``basic_not_attractor``); (NaN, "") when none."""
    if math.isfinite(hopf) and hopf_kind == "subcritical":
        return hopf, "hopf_subcritical"
    if math.isfinite(hopf) and hopf_kind == "supercritical" and math.isfinite(cycle):
        return cycle, f"cycle_{cycle_kind}"
    if math.isfinite(fold):
        return fold, "fold"
    if math.isfinite(loss):
        return loss, "basic_not_attractor"
    return math.nan, ""


def band_lo_of(band_lo: float, hopf_kind: str, cycle: float) -> float:
    """The band's lower end: where a jump first becomes possible, the first other stable branch (0
    with autorotation), or, past a subcritical Hopf point, where the unstable cycle that bounds the
    basic state's basin is born (a finite disturbance can then leave it), whichever is nearer 0."""
    vals = [v for v in (band_lo, cycle if hopf_kind == "subcritical" else math.nan) if math.isfinite(v)]
    return min(vals, key=abs) if vals else math.nan


def predicted_attractor(crit: float, band_lo: float, steady_lo: float, orbits: pd.DataFrame | None,
                        tol: float) -> str:
    """What the PSS analysis says a jump at the critical control (else at the band's lower end) goes to:
    "steady" (another stable or attractor PSS state exists there: the first other stable branch
    ``steady_lo`` lies within ``tol`` of it or below), "cycle" (a stable periodic orbit exists there:
    two consecutive stable orbits of one family of the setting's cycles table bracket it), "steady+cycle",
    "none"; "" when there is neither a critical control nor a band."""
    da = crit if math.isfinite(crit) else band_lo
    if not math.isfinite(da):
        return ""
    a = abs(da)
    steady = math.isfinite(steady_lo) and abs(steady_lo) <= a + tol
    cycle = False
    if orbits is not None and len(orbits) and {"family", "da_deg", "stable"} <= set(orbits.columns):
        for _, g in orbits.groupby("family", sort=False):
            d, st = g["da_deg"].abs().to_numpy(), g["stable"].astype(bool).to_numpy()
            if any(st[i] and st[i + 1] and min(d[i], d[i + 1]) <= a <= max(d[i], d[i + 1])
                   for i in range(len(d) - 1)):
                cycle = True
                break
    return "steady+cycle" if steady and cycle else "steady" if steady else "cycle" if cycle else "none"


def agreement_table(plan: Plan, store: CaseStore, campaign, names: dict | None = None,
                    branches: dict | None = None, cycles: dict | None = None) -> pd.DataFrame:
    """One row per (airplane, de, dr, candidate): PSS critical controls against every simulator's onset.

    ``branches`` maps a setting id to its PSS branch table (``pss/branches__<sid>.parquet``): where the
    basic branch has no fold, the first aileron at which it stops being an attractor is read from it
    (:func:`basic_loss_da_deg`); without it only the fold counts as the critical control. ``cycles``
    maps a setting id to its orbits (``pss/cycles__<sid>.parquet``): the predicted post-jump attractor
    (``pss_attractor``, :func:`predicted_attractor`) is read from it and the candidates; each simulator's
    is ``<model>_destination`` (what the run at its first onset reached: steady, cycle, toward, beyond,
    diverged; :attr:`pss.core.simulate.jump.Verdict.destination`)."""
    names = names or {}
    branches = branches or {}
    cycles = cycles or {}
    models = models_of(plan)
    by = {}
    for s in plan.searches:
        by[(setting_id(s.study, s.de_deg, s.dr_deg), s.side, s.model)] = store.get(s.key)["result"]
    rows = []
    for study in campaign.studies:
        st = plan.settings[study.name]
        for de in study.de_deg:
            for dr in study.dr_deg:
                sid = setting_id(study.name, de, dr)
                if sid not in plan.candidates:
                    continue
                for _, cand in plan.candidates[sid].iterrows():
                    side = int(cand["side"]) if math.isfinite(_num(cand["side"])) else 1
                    fold = _num(cand.get("basic_fold_da_deg"))
                    multi = _num(cand.get("first_other_stable_da_deg"))
                    auto = bool(cand.get("autorotation")) if cand.get("autorotation") is not None else False
                    loss = basic_loss_da_deg(branches.get(sid), side)
                    hopf = _num(cand.get("hopf_da_deg"))
                    hopf_kind = str(cand.get("hopf_criticality") or "none")
                    cycle = _num(cand.get("cycle_da_deg"))
                    cycle_kind = str(cand.get("cycle_kind") or "none")
                    crit, crit_kind = critical_of(fold, loss, hopf, hopf_kind, cycle, cycle_kind)
                    band_lo = band_lo_of(0.0 if auto else multi, hopf_kind, cycle)
                    da_end = study.da_range_deg[1] if side > 0 else study.da_range_deg[0]
                    claim = critical_claim(plan, study.name, de)
                    full = _full_row(plan.candidates_full.get(sid), side)
                    row = {"study": study.name, "airplane": names.get(study.airplane, study.airplane), "de_deg": de, "dr_deg": dr,
                           "candidate": int(cand["candidate"]), "side": side,
                           "pss_fold_da_deg": fold, "pss_multi_stable_da_deg": multi, "autorotation": auto,
                           "pss_basic_loss_da_deg": loss, "pss_critical_da_deg": crit,
                           "pss_critical_kind": crit_kind,
                           "pss_hopf_da_deg": hopf, "pss_hopf_criticality": hopf_kind,
                           "pss_cycle_da_deg": cycle, "pss_cycle_kind": cycle_kind,
                           "pss_attractor": predicted_attractor(crit, band_lo, 0.0 if auto else multi,
                                                                cycles.get(sid), st.agreement_tol_deg),
                           "pss_band_lo_da_deg": band_lo,
                           "pss_band_width_deg": band_width_deg(crit, band_lo, da_end),
                           "tolerance_deg": st.agreement_tol_deg,
                           "paper_claim": "" if claim is None else claim.text,
                           "paper_critical_lo_deg": math.nan if claim is None else claim.critical_lo_deg,
                           "paper_critical_hi_deg": math.nan if claim is None else claim.critical_hi_deg,
                           "claim_role": "" if claim is None else claim.role}
                    if full is not None:
                        row.update({f"pss_full_{k}": v for k, v in full.items()})
                    flags = []
                    for model in models:
                        res = by.get((sid, side, model))
                        if res is None:
                            continue
                        onset = _num(res["onset_da_deg"])
                        row[f"{model}_onset_da_deg"] = onset
                        row[f"{model}_onset_s"] = _num(res["onset_s"])
                        row[f"{model}_branch"] = res.get("branch") or ""
                        row[f"{model}_destination"] = res.get("destination") or ""
                        row[f"{model}_status"] = res["status"]
                        row[f"{model}_minus_fold_deg"] = onset - fold
                        row[f"{model}_minus_multi_deg"] = onset - multi
                        outcome = search_outcome(res)
                        m_crit, m_band = crit, band_lo
                        if full is not None and model == "jsbsim_native":  # judged against the full model
                            m_crit = full["critical_da_deg"]
                            m_band = 0.0 if full["autorotation"] else full["multi_stable_da_deg"]
                            row[f"{model}_judged_against"] = "full"
                            row[f"{model}_minus_full_critical_deg"] = onset - m_crit
                        g = grade(outcome, onset, m_crit, m_band, st.agreement_tol_deg)
                        a = agrees(g)
                        n_iv = len(res.get("intervals_deg") or [])
                        row[f"{model}_outcome"] = outcome
                        row[f"{model}_grade"] = g
                        row[f"{model}_agrees"] = a
                        row[f"{model}_jump_intervals"] = n_iv
                        # one interval or several: a question only where it jumps at all
                        row[f"{model}_single_interval"] = (bool(res.get("single_interval", False)) if n_iv
                                                           else None)
                        row[f"{model}_matches_paper"] = (None if claim is None else critical_matches(
                            claim, onset, _num(res.get("lo_deg")), res["status"]))
                        flags.append(g)
                    for m in [m for m in models if m != "appendix_a"]:
                        if f"{m}_onset_da_deg" in row and "appendix_a_onset_da_deg" in row:
                            row[f"{m}_minus_appendix_a_deg"] = (row[f"{m}_onset_da_deg"]
                                                               - row["appendix_a_onset_da_deg"])
                    known = [f for f in flags if f is not None]  # unresolved counts against
                    row["agree"] = bool(known) and all(f in ("sharp", "inside_band") for f in known)
                    lo, hi = study.da_range_deg
                    row.update(gravity_flag(store, by.get((sid, side, PAIR[0])), by.get((sid, side, PAIR[1])),
                                            limit_deg(crit, band_lo, False, hi if side > 0 else -lo,
                                                      st.agreement_tol_deg)))
                    rows.append(row)
    df = pd.DataFrame(rows)
    for c in [c for c in df.columns if c.endswith(("_agrees", "_matches_paper", "_single_interval"))
              or c == "gravity_dominated"]:
        df[c] = df[c].astype("boolean")
    return df


def _full_row(cands: pd.DataFrame | None, side: int) -> dict | None:
    """The full model's prediction on one side (deg; keys become ``pss_full_*`` columns), or None."""
    if cands is None or not len(cands):
        return None
    sub = cands[cands["side"] == side]
    if not len(sub):
        return None
    c = sub.iloc[0]
    return {"fold_da_deg": _num(c["basic_fold_da_deg"]), "critical_da_deg": _num(c["critical_da_deg"]),
            "critical_kind": str(c["critical_kind"] or ""), "critical_p": _num(c["critical_p"]),
            "loss_of_stability_da_deg": _num(c["loss_of_stability_da_deg"]),
            "multi_stable_da_deg": _num(c["first_other_stable_da_deg"]),
            "multi_stable_branch": str(c["first_other_stable_branch"] or ""),
            "autorotation": bool(c["autorotation"])}


GRADE_WORDS = {"sharp": "sharp", "inside_band": "inside the band", "disagrees": "disagrees",
               "unresolved": "unresolved"}


def grade_counts(agr: pd.DataFrame, models: list[str]) -> dict:
    """{model: {grade: n for each of GRADES, "no_verdict": n, "paper": {"k", "n"}}}: the headline count of
    each grade apart, per simulator, with how many of the same rows match the paper's critical claim."""
    out = {}
    for m in models:
        if f"{m}_grade" not in agr:
            continue
        g = agr[f"{m}_grade"]
        d = {k: int((g == k).sum()) for k in GRADES}
        d["no_verdict"] = int(len(agr) - sum(d.values()))
        mp = agr[f"{m}_matches_paper"].dropna() if f"{m}_matches_paper" in agr else pd.Series([], dtype=bool)
        d["paper"] = {"k": int(mp.astype(bool).sum()), "n": int(len(mp))}
        out[m] = d
    return out


def summary_rows(agr: pd.DataFrame, models: list[str]) -> tuple[list[str], list[list[str]]]:
    """The console summary's table: (column names, rows of cells, every cell a plain string). A
    simulator's cell is its onset (deg, ``*`` when it jumps in several intervals, ``x`` where it lies
    outside the paper's critical range) and its grade in one letter (S sharp, B inside the band, D disagrees,
    U unresolved), short enough for an 80-column console."""
    f = lambda x: "-" if x is None or x is pd.NA or (isinstance(x, float) and math.isnan(x)) else f"{x:.1f}"
    short = {"sharp": "S", "inside_band": "B", "disagrees": "D", "unresolved": "U"}
    grav = "gravity_dominated" in agr
    cols = (["airplane", "de", "dr", "side", "fold", "multi", "paper"] + [m[:7] for m in models] + ["agree"]
            + (["gravity"] if grav else []))

    def onset(r, m):
        outcome = r.get(f"{m}_outcome")
        if outcome == "unresolved":
            text = "-"
        elif outcome == "no_jump":
            text = "none"
        else:
            text = f(r[f"{m}_onset_da_deg"])
        n_iv = r.get(f"{m}_jump_intervals")
        mark = "*" if n_iv is not None and not pd.isna(n_iv) and int(n_iv) > 1 else ""
        match = r.get(f"{m}_matches_paper")
        miss = "x" if match is not None and not pd.isna(match) and not match else ""
        g = r.get(f"{m}_grade")
        return text + mark + miss + (f" {short[g]}" if isinstance(g, str) and g in short else "")

    def paper(r):
        lo, hi = r.get("paper_critical_lo_deg"), r.get("paper_critical_hi_deg")
        return "-" if lo is None or pd.isna(lo) else f"{lo:g}-{hi:g}"

    def gravity(r):
        g = r.get("gravity_dominated")
        return "-" if g is None or pd.isna(g) else (f"from {r['gravity_da_deg']:g}" if g else "no")

    rows = []
    for _, r in agr.iterrows():
        rows.append([str(r["airplane"]), f(r["de_deg"]), f(r["dr_deg"]), f"{int(r['side']):+d}",
                     f(r["pss_fold_da_deg"]) if math.isfinite(_num(r["pss_fold_da_deg"])) else "none",
                     f(r["pss_multi_stable_da_deg"]), paper(r),
                     *[onset(r, m) for m in models], "yes" if r["agree"] else "no",
                     *([gravity(r)] if grav else [])])
    return cols, rows


def claims_list(plan: Plan, store: CaseStore) -> list[dict]:
    """Every (claim, simulator) pair: what the paper says, what the simulator did, whether they match.

    A case claim is checked against the case's verdict (jump within the window or not); a critical
    claim against the bracket of the first onset of the onset search on each scanned side
    (:func:`critical_matches`)."""
    models = models_of(plan)
    out = []
    for cl in plan.claims:
        if cl.kind == "case":
            for c in plan.cases:
                if c.study != cl.study or not cl.applies(c.de_deg) or abs(c.da_deg - cl.da_deg) > 1e-9:
                    continue
                for m in models:
                    if m not in c.keys:
                        continue
                    res = store.get(c.keys[m])["result"]
                    j = res.get("jumped")
                    out.append({"study": cl.study, "case_id": c.case_id, "claim_index": cl.index, "model": m,
                                "claim": cl.text, "paper_jump": cl.jump, "verdict": res.get("verdict") or "",
                                "outcome": case_outcome(res),
                                "onset_s": _num(res.get("onset_s")),
                                "matches": (None if j is None or case_outcome(res) == "unresolved"
                                            else bool(j) == cl.jump), "role": cl.role,
                                "assumption": cl.assumption, "airplane_set": cl.airplane_set})
        else:
            for s in plan.searches:
                if s.study != cl.study or not cl.applies(s.de_deg):
                    continue
                res = store.get(s.key)["result"]
                onset = _num(res.get("onset_da_deg"))
                below = _num(res.get("lo_deg"))
                verdict = ((f"first onset {abs(onset):.2f} deg" + (f" (no jump at {abs(below):.2f} deg)"
                                                                  if math.isfinite(below) else ""))
                           if math.isfinite(onset) else (res.get("reason") or res["status"]))
                out.append({"study": cl.study, "case_id": None, "claim_index": cl.index, "model": s.model,
                            "claim": cl.text, "paper_jump": None, "verdict": verdict,
                            "paper_critical_deg": [cl.critical_lo_deg, cl.critical_hi_deg],
                            "side": s.side, "de_deg": s.de_deg, "outcome": search_outcome(res),
                            "matches": critical_matches(cl, onset, _num(res.get("lo_deg")), res["status"]),
                            "role": cl.role, "assumption": cl.assumption, "airplane_set": cl.airplane_set})
    return out


def claims_summary(claims: list[dict]) -> dict:
    """{model: {"held_out": {"k", "n"}, "fitted": {"k", "n"}}}: k claims reproduced of n with a verdict."""
    out: dict = {}
    for c in claims:
        d = out.setdefault(c["model"], {"held_out": {"k": 0, "n": 0}, "fitted": {"k": 0, "n": 0}})
        if c["matches"] is None:
            continue
        d[c["role"]]["n"] += 1
        d[c["role"]]["k"] += int(bool(c["matches"]))
    return out


def unresolved_claims(claims: list[dict]) -> dict:
    """{model: number of claims whose simulator run ended unresolved} (counted apart from k of n: such a
    claim has no verdict, so it is neither reproduced nor contradicted)."""
    out: dict = {}
    for c in claims:
        if c.get("outcome") == "unresolved":
            out[c["model"]] = out.get(c["model"], 0) + 1
    return out


def claims_summary_by_set(claims: list[dict]) -> dict:
    """{airplane_set: claims_summary of its claims}, in the order the sets first appear; {} when no study of
    the campaign names an airplane_set (the report then shows the one count of :func:`claims_summary`)."""
    sets = list(dict.fromkeys(c.get("airplane_set") or "" for c in claims))
    if sets in ([], [""]):
        return {}
    return {s: claims_summary([c for c in claims if (c.get("airplane_set") or "") == s]) for s in sets}


def write_table(df: pd.DataFrame, stem) -> None:
    """CSV + Parquet, each written to a temporary name and moved into place."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    for ext, writer in ((".csv", lambda p: df.to_csv(p, index=False)),
                        (".parquet", lambda p: df.to_parquet(p, index=False))):
        atomic_write(stem.with_name(stem.name + ext), writer)

"""The cross-validated pick: re-choose a shipped airplane from its accepted ensemble members by stated claims,
holding the others out.

Rule (one per airplane, :data:`PLAN`): among the accepted members that reproduce every *fitted* time-history
claim in the Appendix-A model (the paper's own simulation: full equations with weight; criterion: jump inside
the manoeuvre window; gravity-free and JSBSim verdicts are reported, not fitted), take
the one nearest to the shipped calibration (Euclidean distance of the sampled coefficients, each scaled by
its prior width), so the pick changes the shipped airplane as little as the fitted claims require. If no
member reproduces the fitted claims, the pick falls back to PSS statements only and says so. Every claim is
then re-run on the pick with the ordinary :func:`pss.simulate` (both models), the held-out claims are
reported, and for A the shortest aileron pulse reproducing Fig. 1 is searched (the text gives no length).
The pick is written as a new built-in file ``pss/airplanes/<X>_xv.yaml``; the shipped A-D are not touched.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from ..airplane_file import airplane_to_dict, load_airplane, write_airplane_file
from ..calibration import COEFFICIENTS, SPECS, TABLE1
from .accept import accept, feature_name
from .claims import SIM_MODELS, claims_for, figures_of
from ..prior_file import load_prior
from .sample import member_airplane
from ..simulation import detect_jump, simulate, simulate_batch

#: fitted figures per airplane (the rest are held out)
PLAN = {"A": ("fig3",), "B": ("fig5",), "C": (), "D": ()}
FIT_MODEL = "appendix_a"
PULSES_S = tuple(np.round(np.arange(1.0, 8.01, 0.5), 2))


def shipped_coefficients(airplane: str) -> dict:
    """Non-dimensional coefficients of the shipped airplane (inverse of pss.calibrate.build_airplane)."""
    ap = load_airplane(airplane)
    t, g, d = TABLE1[airplane], SPECS[airplane].geometry, ap.derivatives
    S, b, c, W = g["wing_area_ft2"], g["span_ft"], g["chord_ft"], g["weight_lb"]
    m = W / 32.174
    V, qS = t.speed_fps, t.qbar_psf * S
    lat, lon = qS * b * b / (2 * V), qS * c * c / (2 * V)
    C = dict(CYb=d.y_beta * m * V / qS, CYdr=d.y_dr * m * V / qS, CLa=-d.z_alpha * m * V / qS,
             CLde=-d.z_de * m * V / qS, Clb=d.L_beta * t.Ix / (qS * b), Clp=d.L_p * t.Ix / lat,
             Clr=d.L_r * t.Ix / lat, Clda=d.L_da * t.Ix / (qS * b), Cldr=d.L_dr * t.Ix / (qS * b),
             Cmq=d.M_q * t.Iy / lon, Cmad=d.M_alphadot * t.Iy / lon, Cmde=d.M_de * t.Iy / (qS * c),
             Cnp=d.N_p * t.Iz / lat, Cnr=d.N_r * t.Iz / lat, Cnda=d.N_da * t.Iz / (qS * b),
             Cndr=d.N_dr * t.Iz / (qS * b))
    C = {k: float(v) for k, v in C.items()}
    C["alpha0_deg"] = math.degrees(ap.alpha0)
    return C


def _verdicts(ap, claims, models=SIM_MODELS, t_end: float = 10.0) -> dict:
    """{(case, model): (jump in window, jumped, onset_s)} with the ordinary pss.simulate, one run at a time."""
    out = {}
    for c in claims:
        for m in models:
            sched = c.schedule()
            df = simulate(ap, t_end=t_end, model=m, schedule=sched)
            j = detect_jump(df, ap, schedule=sched)
            jump = (j["verdict"] == "jump") if "verdict" in j else bool(j["in_window"])
            out[(c.id, m)] = (bool(jump), bool(j["jumped"]), float(j["onset_s"]))
    return out


def shortest_fig1_pulse(ap, pulses=PULSES_S, model: str = "appendix_a") -> float:
    """Shortest pulse (s) at which both Fig. 1 cases match the paper (5 deg: no jump; 10 deg: jump); NaN if none."""
    fig1 = [c for c in claims_for("A") if c.figure == "fig1"]
    cases = [c.with_pulse(float(p)) for p in pulses for c in fig1]
    scheds = [c.schedule() for c in cases]
    br = simulate_batch(ap, scheds, t_end=10.0, model=model)
    ok = {}
    for k, c in enumerate(cases):
        j = detect_jump(br.trajectories.case(k), ap, schedule=scheds[k])
        jump = (j["verdict"] == "jump") if "verdict" in j else bool(j["in_window"])
        ok.setdefault(c.case.pulse_s, []).append(jump == c.paper_jump)
    good = [p for p in pulses if all(ok[p])]
    return float(min(good)) if good else math.nan


def pick(airplane: str, ens_dir, out_dir=None, write: bool = True) -> dict:
    """Choose, verify and (``write``) save the cross-validated airplane; returns the summary (also xv.json)."""
    ens = Path(ens_dir)
    man = json.loads((ens / "ensemble.json").read_text())
    members = pd.read_parquet(ens / "members.parquet")
    claims = claims_for(airplane)
    figs = figures_of(claims)
    fitted = [f for f in PLAN[airplane] if f in figs]
    held = [f for f in figs if f not in fitted]
    acc = members[members["accepted"].astype(bool)]
    ok = pd.Series(True, index=acc.index)
    for f in fitted:
        for cid in figs[f]:
            ok &= acc[f"{cid}__{FIT_MODEL}__match"].fillna(False).astype(bool)
    n_fit = int(ok.sum())
    note = ""
    cands = acc[ok]
    if fitted and not len(cands):
        note = (f"no accepted member (of {len(acc)}) reproduces {', '.join(fitted)} in Appendix A: the pick "
                "falls back to the PSS statements only")
        cands, fitted_used = acc, []
    else:
        fitted_used = fitted
    if not len(cands):  # nothing to pick: say so, write no file
        summary = dict(airplane=airplane, name=f"{airplane}_xv", member=None, ensemble=man["identity"],
                       accepted=0, samples=int(len(members)), fitted=[], held_out=list(figs), file=None,
                       note=f"no member of {len(members)} samples meets every PSS statement: no pick, no file "
                            f"(rejected by: {members['rejected_by'].value_counts().to_dict()})")
        (ens / "xv.json").write_text(json.dumps(summary, indent=1, default=float))
        return summary
    pr = load_prior(airplane, _prior_of(man))
    ship = shipped_coefficients(airplane)
    names = [k for k in pr.names if k in ship]
    X = cands[names].to_numpy(float)
    s = np.array([ship[k] for k in names])
    w = np.array([pr.ranges[k].hi - pr.ranges[k].lo for k in names])
    dist = np.sqrt((((X - s) / w) ** 2).sum(axis=1))
    i = int(np.argmin(dist))
    row = cands.iloc[i]
    mid = int(row["member"])
    sample_row = {"member": mid, **{k: float(row[k]) for k in pr.names}}
    ap = member_airplane(airplane, sample_row)
    v_pick = _verdicts(ap, claims)
    v_ship = _verdicts(load_airplane(airplane), claims)
    pss_ok = accept(airplane, ap)
    pss_rows = _pss_rows(airplane, pss_ok)
    pulse = shortest_fig1_pulse(ap) if airplane == "A" else math.nan
    pulse_gf = shortest_fig1_pulse(ap, model="gravity_free") if airplane == "A" else math.nan
    rows = []
    for c in claims:
        for m in SIM_MODELS:
            rows.append(dict(claim=c.id, figure=c.figure, model=m, role=("held_out" if c.figure not in fitted_used else
                                   "fitted" if m == FIT_MODEL else "reported"), paper="jump" if c.paper_jump else "no jump",
                             pick_jump=v_pick[(c.id, m)][0], pick_matches=v_pick[(c.id, m)][0] == c.paper_jump,
                             members_table_jump=bool(row[f"{c.id}__{m}__jump"]),
                             shipped_jump=v_ship[(c.id, m)][0],
                             shipped_matches=v_ship[(c.id, m)][0] == c.paper_jump))
    summary = dict(airplane=airplane, name=f"{airplane}_xv", member=mid, ensemble=man["identity"],
                   prior_file=Path(man["prior_file"]).name, accepted=int(len(acc)), samples=int(len(members)),
                   fitted=fitted_used, held_out=[f for f in figs if f not in fitted_used],
                   n_reproducing_fitted=n_fit, note=note, distance_to_shipped=float(dist[i]),
                   pss_statements_met=bool(pss_ok["accepted"]), pss_statements=pss_rows,
                   figure_text=_figure_texts(claims), shortest_fig1_pulse_s=pulse,
                   shortest_fig1_pulse_gravity_free_s=pulse_gf, pulses_tried_s=list(map(float, PULSES_S)),
                   coefficients={k: float(row[k]) for k in pr.names + list(pr.derived)}, verdicts=rows)
    (ens / "xv.json").write_text(json.dumps(summary, indent=1, default=float))
    if write:
        summary["file"] = str(write_pick(summary, ap, out_dir))
        (ens / "xv.json").write_text(json.dumps(summary, indent=1, default=float))
    return summary


def _prior_of(man: dict) -> str:
    """The ensemble's prior file: its recorded path, else the built-in of that name (a moved worktree)."""
    p = Path(man["prior_file"])
    return str(p) if p.is_file() else p.stem


def _pss_rows(airplane: str, values: dict) -> list[dict]:
    """The pick's PSS statements (pss.calibration targets) with their achieved values (pss.ensemble.accept)."""
    rows = []
    for t in SPECS[airplane].targets:
        v = values.get(feature_name(t.key), math.nan)
        rows.append(dict(key=t.key, statement=t.statement, goal=t.goal_text(), value=float(v),
                         met=bool(t.met(v if t.kind != "check" else bool(v) and math.isfinite(v))),
                         info=t.kind == "info", check=t.kind == "check"))
    return rows


def _shown(r: dict) -> str:
    if r.get("check"):
        return "true" if r["met"] else "false"
    return f"{r['value']:.4g}"


def _figure_texts(claims) -> dict:
    """{figure: 'fig3_A_da4 (4 deg: no jump), ...'}: the cases of each figure with the paper's verdicts."""
    out: dict = {}
    for c in claims:
        out.setdefault(c.figure, []).append(f"{c.id} ({'jump' if c.paper_jump else 'no jump'})")
    return {f: ", ".join(v) for f, v in out.items()}


def target_lines(summary: dict) -> list[str]:
    """The pick's claim roles in the calibration-target format that pss.campaign.plan.fitted_targets reads
    (``[met; fitted] A.fig3: ...``): every PSS statement the ensemble's acceptance required is fitted (info
    statements are recorded), each fitted time-history figure is a fitted target ``<airplane>.<figure>``, and
    each held-out figure is listed as ``[held out] <airplane>.<figure>`` (never read as fitted). A campaign
    claim names these in ``calibrated_by``."""
    X = summary["airplane"]
    L = ["TARGETS (claim roles of this pick, the format of pss.calibrate; a campaign claim's calibrated_by names "
         "the fitted ones):"]
    for r in summary.get("pss_statements", []):
        tag = "info" if r["info"] else "fitted"
        L.append(f"  [{'met' if r['met'] else 'NOT MET'}; {tag}] {r['key']}: {r['statement']}; goal {r['goal']}; "
                 f"achieved {_shown(r)} (acceptance of the ensemble)")
    texts = summary.get("figure_text", {})
    for f in summary["fitted"]:
        L.append(f"  [met; fitted] {X}.{f}: the time histories of {f} ({texts.get(f, '')}) in Appendix A, jump "
                 f"inside the manoeuvre window; {summary['n_reproducing_fitted']} of {summary['accepted']} accepted "
                 "members reproduce it, this pick among them (gravity-free and JSBSim verdicts not fitted)")
    for f in summary["held_out"]:
        L.append(f"  [held out] {X}.{f}: the time histories of {f} ({texts.get(f, '')}) were not used to choose "
                 "this pick")
    return L


def provenance(summary: dict) -> str:
    e = summary["ensemble"]
    L = [f"Cross-validated pick from an ensemble (pss.ensemble.xv; regenerate: pss ensemble {summary['airplane']} "
         f"--n {e['n']} --seed {e['seed']} --chunk {e['chunk']} --jsbsim {e['jsbsim']} --critical "
         f"{e.get('critical', 16)} --pick). Member "
         f"{summary['member']} of {summary['samples']} samples ({summary['accepted']} meet every PSS statement of "
         f"pss.calibrate), prior file {summary['prior_file']}. The shipped airplane {summary['airplane']} is unchanged.",
         "FIXED: Table 1 (qbar, V, Ix, Iy, Iz) exactly; M_alpha and N_beta solved from omega_theta and omega_psi "
         "exactly (pss.calibrate.build_airplane); geometry and weight of pss.calibrate.",
         "CHOSEN: among the accepted members (every PSS statement of pss.calibrate met)" + (
             " that reproduce the time histories " + ", ".join(summary["fitted"]) + " (every case, Appendix A, "
             "jump inside the manoeuvre window)" if summary["fitted"] else "") +
         (f" ({summary['n_reproducing_fitted']} members)" if summary["fitted"] else "") +
         f", the one nearest to the shipped calibration (prior-width-scaled distance "
         f"{summary['distance_to_shipped']:.3g}).",
         *target_lines(summary),
         ]
    if summary["note"]:
        L.append("NOTE: " + summary["note"] + ".")
    if summary["airplane"] == "A":
        L.append(f"Fig. 1 pulse length (not in the text): shortest pulse reproducing both Fig. 1 cases, searched "
                 f"over {summary['pulses_tried_s'][0]:g}-{summary['pulses_tried_s'][-1]:g} s in 0.5-s steps: "
                 f"{summary['shortest_fig1_pulse_s']:g} s (Appendix A), "
                 f"{summary['shortest_fig1_pulse_gravity_free_s']:g} s (gravity-free); nan = none.")
    L.append("VERDICTS (pss.simulate, paper | pick | shipped): " + "; ".join(
        f"{r['claim']} {r['model']} [{r['role']}]: {r['paper']} | {'jump' if r['pick_jump'] else 'no jump'} | "
        f"{'jump' if r['shipped_jump'] else 'no jump'}" for r in summary["verdicts"]))
    L.append("COEFFICIENTS (per rad; alpha0 in deg): " + ", ".join(f"{k} = {v:.6g}" for k, v in
                                                                   summary["coefficients"].items()))
    return "\n".join(L)


def write_pick(summary: dict, ap, out_dir=None) -> Path:
    """Write the pick as ``<out_dir>/<X>_xv.yaml`` (default: the package's ``pss/airplanes/``)."""
    out_dir = Path(out_dir) if out_dir is not None else Path(__file__).resolve().parent.parent / "airplanes"
    name = summary["name"]
    ap = replace(ap, name=name, title=f"Airplane {summary['airplane']} of Schy & Hannah (1977), cross-validated "
                                        f"ensemble pick (member {summary['member']})", provenance=provenance(summary))
    d = airplane_to_dict(ap)
    d["flight_condition"] = {k: float(f"{v:.12g}") for k, v in d["flight_condition"].items()}
    d["derivatives"] = {k: float(f"{v:.12g}") for k, v in d["derivatives"].items()}
    return write_airplane_file(d, out_dir / f"{name}.yaml",
                               f"{name}: generated by pss.ensemble.xv; do not edit by hand (see provenance).")

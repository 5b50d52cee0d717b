"""The report page of one ``pss ensemble`` run: ``OUT/report.html`` and ``OUT/critical_aileron.png``.

Built only from the run's own files: ``members.parquet``, ``claims.parquet``, ``separation.csv`` and
``ensemble.json`` (which holds what the run computed for the page besides the tables: the critical-aileron
grid, the paper's values, the shipped airplane's values, the samplers tried); the simulators shown are the
models present in the claims table. If ``OUT/xv.json`` exists (``pss.ensemble.xv``), the cross-validated
pick is shown with its fitted and held-out claims. Nothing here simulates or asks the predictor.
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from ..paths import atomic_write_text  # noqa: E402

CSS = ("body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;color:#222;line-height:1.4}"
       "table{border-collapse:collapse;font-size:12px;margin:.5em 0}th,td{border:1px solid #ccc;padding:2px 6px;"
       "text-align:right}th{background:#f0f0f0}td.t{text-align:left}img{max-width:100%}.note{color:#665}")


def _e(x) -> str:
    return html.escape(str(x))


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "<td></td>"
    if isinstance(v, (float, np.floating)):
        return f"<td>{v:.3g}</td>"
    if isinstance(v, (int, np.integer)):
        return f"<td>{v}</td>"
    return f"<td class=t>{_e(v)}</td>"


def _table(df: pd.DataFrame) -> str:
    head = "".join(f"<th>{_e(c)}</th>" for c in df.columns)
    body = "".join("<tr>" + "".join(_cell(v) for v in r) + "</tr>" for r in df.itertuples(index=False))
    return f"<table><tr>{head}</tr>{body}</table>"


def critical_plot(path: Path, airplane: str, members: pd.DataFrame, crit: dict) -> Path:
    """The simulated critical aileron (Appendix A, on the grid of ``crit``) over the members of its subsample,
    with the paper's time-history value, the paper's PSS value and the shipped airplane marked.

    ``crit`` is the manifest's ``critical_aileron`` (:func:`pss.ensemble.run.critical_aileron_facts`):
    ``de_deg``, ``grid_deg``, ``paper_pss_da_deg``, ``paper_time_history_range_deg`` (or None) and
    ``shipped_simulated_da_deg`` (NaN: no jump on the grid; None: not computed).

    The members' PSS critical aileron is drawn as a rug: it is the statement the sampling is conditioned on, so
    its spread is only that statement's tolerance. Members with no jump on the whole grid sit in a bar at the
    right ("none").
    """
    acc = members[members["accepted"].astype(bool)]
    de, grid = crit["de_deg"], crit["grid_deg"]
    step = grid[1] - grid[0]
    paper = crit["paper_pss_da_deg"]
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    none_x = grid[-1] + 2 * step
    done = acc["t_critical_s"].notna().to_numpy() if "t_critical_s" in acc else np.zeros(len(acc), bool)
    x = acc["sim_critical_da_deg"].to_numpy(float)[done] if done.any() else np.array([])
    bins = np.arange(grid[0] - step / 2, none_x + step, step)
    ax.hist(np.where(np.isfinite(x), x, none_x), bins=bins, color="#888888",
            label="members (App. A, subsample): first jump on the grid; 'none' at right")
    ax.axvline(paper, color="k", ls="--", label=f"paper PSS critical: {paper:g} deg")
    rng = crit.get("paper_time_history_range_deg")
    if rng is not None:
        ax.axvspan(*rng, color="#1f77b4", alpha=0.15, label=f"paper time histories: {rng[0]:g}-{rng[1]:g} deg")
    s = crit.get("shipped_simulated_da_deg")
    if s is not None:  # None: the shipped airplane's value was not computed (no marker)
        ax.axvline(s if np.isfinite(s) else none_x, color="#2ca02c", lw=2,
                   label=f"shipped {airplane} (App. A): {s:g} deg" if np.isfinite(s) else f"shipped {airplane}: none")
    pc = acc["pss_critical_da_deg"].to_numpy(float)
    ax.plot(pc, np.zeros_like(pc), "|", color="#d62728", ms=14, label="members' PSS critical (conditioned)")
    ticks = [t for t in np.linspace(grid[0], grid[-1], 5)] + [none_x]
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{t:g}" for t in ticks[:-1]] + ["none"])
    ax.set_xlim(grid[0] - step, none_x + step)
    ax.set_xlabel(f"critical aileron, deg (de = {de:g} deg)")
    ax.set_ylabel("members")
    ax.set_ylim(bottom=0, top=max(1.0, ax.get_ylim()[1]))  # no negative counts when nothing was accepted
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # counts of members
    ns = int(done.sum())
    ax.set_title(f"Airplane {airplane}: {len(acc)} accepted of {len(members)} samples; simulated critical "
                 f"aileron on {ns} of them", fontsize=10)
    ax.legend(fontsize=7, loc="best", framealpha=0.7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


#: What the model lacks that might explain a claim no member reproduces (hypotheses, not measurements).
LACKS = {
    "fig9": "the model keeps the speed constant, while a 10-s pitch-down (de = 3 deg) at 269 ft/s loses speed; "
            "its aerodynamics are linear in alpha (the paper's airplane C at this low speed is probably not); and the "
            "paper's trim (alpha0, the inclination of the principal axis) is unknown",
    "fig7": "constant speed at 269 ft/s, aerodynamics linear in alpha, unknown trim",
    "fig1": "the pulse length is not in the text (1 s assumed here; see the cross-validated pick for the shortest "
            "pulse that reproduces Fig. 1)",
    "fig5": "linear aerodynamics: with Table 1's omegas the branch B jumps to does not reach large positive alpha "
            "(pss.calibrate NOTE)",
}


def not_reproduced(claims_tab: pd.DataFrame, airplane: str | None = None, tried: str = "") -> list[str]:
    """One sentence per (claim, model) that no accepted member reproduces (window criterion); with no accepted
    member at all, one per figure: no member reproduces it, how many were tried, what else was tried
    (``tried``: the manifest's ``samplers_tried``, from :data:`pss.ensemble.accept.SAMPLERS_TRIED`) and what
    the model lacks (:data:`LACKS`)."""
    out = []
    pss = claims_tab[claims_tab["model"] == "pss"]
    if len(pss) and int(pss["k"].iloc[0]) == 0:
        n = int(pss["n"].iloc[0])
        out.append(f"No sample of {n} meets every PSS statement, so no time-history claim "
                   "could be run on this ensemble (see the rejected_by column of members.parquet).")
        if tried:
            out.append(f"Samplers tried to reach the PSS statements of {airplane}: {tried}.")
        figs = [f for f in dict.fromkeys(claims_tab["figure"].dropna()) if f]
        for f in figs:
            why = LACKS.get(f, "")
            out.append(f"{f}: no member reproduces it: none of the {n} samples tried meets the PSS statements"
                       + (" (nor any member of the samplers above)" if tried else "")
                       + (f"; what the model lacks that might explain it: {why}" if why else "") + ".")
    c = claims_tab[(claims_tab["criterion"] == "window") & (claims_tab["n"] > 0) & (claims_tab["k"] == 0)]
    for r in c.itertuples(index=False):
        why = LACKS.get(r.figure, "")
        out.append(f"{r.claim} ({r.model}): no member of {r.n} accepted reproduces it"
                   + (f"; possible reasons: {why}" if why else "") + ".")
    return out


def read_run(out) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, dict]:
    """The files of an ensemble run folder: members, claims and separation tables, and the manifest."""
    out = Path(out)
    members = pd.read_parquet(out / "members.parquet")
    claims_tab = pd.read_parquet(out / "claims.parquet")
    try:  # pandas' default float parser reads back exactly what to_csv wrote (shortest repr)
        sep = pd.read_csv(out / "separation.csv")
    except pd.errors.EmptyDataError:  # no separation rows: the file holds no columns
        sep = pd.DataFrame()
    manifest = json.loads((out / "ensemble.json").read_text())
    return members, claims_tab, sep, manifest


def write_report(out) -> Path:
    """Write ``OUT/report.html`` and ``OUT/critical_aileron.png`` from the files of the run folder ``OUT``.

    Parameters
    ----------
    out : the folder of one ensemble run (``pss ensemble ... --out OUT``).

    Returns
    -------
    pathlib.Path
        The page.
    """
    out = Path(out)
    members, claims_tab, sep, manifest = read_run(out)
    ident = manifest["identity"]
    airplane = ident["airplane"]
    png = critical_plot(out / "critical_aileron.png", airplane, members, manifest["critical_aileron"])
    parts = [f"<!doctype html><meta charset=utf-8><title>Ensemble {airplane}</title><style>{CSS}</style>",
             f"<h1>Airplane {_e(airplane)} as an ensemble</h1>",
             f"<p>{ident['n']} samples (seed {ident['seed']}) from <code>{_e(ident['prior'])}</code>; "
             f"{manifest['n_accepted']} meet every PSS statement of pss.calibrate; models: "
             f"{_e(', '.join(manifest['models']))}; JSBSim subsample: {len(manifest.get('jsbsim_members', []))} "
             "members chosen at random with the seed.</p>",
             (f"<p class=note>Conditioned sampling: {_e(manifest['solved']['coefficient'])} is not drawn but solved "
              f"within its prior range so that the statement {_e(manifest['solved']['statement'])} holds (members "
              "without such a root are rejected by it). Table 1 and omega_theta, omega_psi are exact in every "
              "member.</p>" if manifest.get("solved") else ""),
             f"<img src='{png.name}' alt='critical aileron'>",
             "<h2>Claims</h2><p class=note>fraction of accepted members reproducing each claim, Wilson 95% "
             "interval. criterion <i>window</i>: jump inside the paper's 360-deg manoeuvre window; <i>run_end</i>: "
             "a jump anywhere in the 10-s run. Fig. 1 uses a 1-s pulse (the text gives no length).</p>",
             _table(claims_tab)]
    miss = not_reproduced(claims_tab, airplane, manifest.get("samplers_tried", ""))
    if miss:
        parts += ["<h2>Claims no member reproduces</h2><ul>"] + [f"<li>{_e(x)}</li>" for x in miss] + ["</ul>"]
    if len(sep) and "n_yes" in sep:
        sep = sep[(sep["n_yes"] > 0) & (sep["n_no"] > 0)]
        top = sep.groupby(["criterion", "claim", "model"], sort=False).head(4)
        parts += ["<h2>What separates reproducing members</h2><p class=note>AUC of each coefficient as a "
                  "classifier of 'reproduces' (0.5 = no separation; Mann-Whitney p-value); the four strongest "
                  "per claim (claims every member reproduces, or none, are left out).</p>", _table(top)]
    xv = out / "xv.json"
    d = json.loads(xv.read_text()) if xv.is_file() else None
    if d is not None and d.get("member") is None:
        parts += ["<h2>Cross-validated pick</h2>", f"<p>{_e(d['note'])}</p>"]
    elif d is not None:
        pulse = (f" Shortest pulse reproducing Fig. 1: {d['shortest_fig1_pulse_s']} s (Appendix A), "
                 f"{d['shortest_fig1_pulse_gravity_free_s']} s (gravity-free), searched "
                 f"{d['pulses_tried_s'][0]}-{d['pulses_tried_s'][-1]} s." if d["airplane"] == "A" else "")
        parts += ["<h2>Cross-validated pick</h2>",
                  f"<p>Member {d['member']} written as <code>{_e(d['name'])}.yaml</code>. Fitted: "
                  f"{_e(', '.join(['PSS statements'] + d['fitted']))} ({d['n_reproducing_fitted']} accepted members "
                  f"reproduce the fitted figures); held out: {_e(', '.join(d['held_out']) or 'none')}. "
                  f"{_e(d['note'])}{_e(pulse)}</p><p class=note>Verdicts of the pick and of the shipped airplane, "
                  "each claim re-run with pss.simulate; members_table_jump is the batched run of the ensemble.</p>",
                  _table(pd.DataFrame(d["verdicts"]))]
    path = out / "report.html"
    atomic_write_text(path, "\n".join(parts))
    return path


def campaign_block(man: dict) -> str:
    """HTML for a campaign report: each ensemble of the campaign's ``ensemble:`` block, its acceptance and
    claims (fraction of accepted members reproducing each claim, criterion window) and a link to its own page."""
    parts = ["<h2 id=ensembles>Ensembles</h2><p class=note>Declared in the campaign's <code>ensemble:</code> block "
             "and run by <code>pss run</code> (pss.ensemble): derivative sets sampled from the prior, the PSS "
             "statements as acceptance, every time-history claim of the airplane on each accepted member. "
             "Wilson 95% intervals.</p>"]
    for e in man["ensembles"]:
        rows = pd.DataFrame(e["claims"])
        cols = [c for c in ("claim", "model", "paper", "n", "k", "fraction", "ci_low", "ci_high") if c in rows]
        parts.append(f"<h3 id=\"ensemble-{_e(e['name'])}\">{_e(e['name'])}: airplane {_e(e['airplane'])}</h3>"
                     f"<p>{e['n']} samples (seed {e['seed']}), {e['n_accepted']} meet every PSS statement; JSBSim "
                     f"subsample {e['jsbsim']}. <a href=\"{_e(e['report'])}\">Ensemble page</a> (critical aileron "
                     "across members, what separates the members that reproduce a claim).</p>"
                     + (_table(rows[cols]) if len(rows) else ""))
    return "\n".join(parts)

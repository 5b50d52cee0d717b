"""The jump map drawn as a map (altitude vs Mach) and its report section (:mod:`pss.campaign.jump_map`).

One panel per elevator value. Each condition is a cell of the altitude x Mach grid, coloured by the
predicted critical aileron (deg; the basic fold, or the basic branch's loss of stability), by the
map's predictor (the full model by default), with the extracted file's in a second row where the
table has it beside (``predictor: both``). Marked on
top: ``//`` hatching where that aileron lies past the stop (not reachable), a red ``\\`` cell where the
basic state is unstable already at da = 0 (no critical aileron), a grey cell with ``xx``
where the aircraft does not trim (or the import refused it), ``..`` where gravity dominates (no PSS
verdict applies), an empty cell where no critical aileron lies in the range; each checked condition
carries a black ring with the native onset's error (native minus predicted, deg) or what the original
model did instead.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np
import pandas as pd


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges around sorted grid values (midpoints; half a step beyond the ends)."""
    v = np.asarray(values, float)
    if len(v) == 1:
        d = max(abs(v[0]) * 0.1, 0.05 if v[0] < 10 else 1000.0)
        return np.array([v[0] - d, v[0] + d])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


#: The rows of the map: (title, critical aileron, reachable, kind, native minus it) columns of the table.
VIEWS = (("critical_da_deg", "reachable", "critical_kind", "native_minus_predicted_deg"),
         ("file_critical_da_deg", "file_reachable", "file_critical_kind", "native_minus_file_deg"))


def predictor_label(name: str) -> str:
    """A predictor's name as the map's panel titles say it.

    Parameters
    ----------
    name : the predictor's qualified name (the table's ``predictor`` column).

    Returns
    -------
    str: "full model (...)", "extracted file (Appendix B)", or the function's own name.
    """
    if name.endswith("full_model_predictor"):
        return "full model (JSBSim evaluates the PSS equations)"
    if name.endswith("extracted_predictor"):
        return "extracted file (Appendix B)"
    return name.rsplit(".", 1)[-1] or "predictor"


def figure(df: pd.DataFrame, path: str | Path, title: str) -> Path:
    """Draw the map of one block's table as a PNG.

    One panel per elevator value; a second row with the extracted file's prediction where the table
    has it beside the map's (``predictor: both``), on the same colour scale.

    Parameters
    ----------
    df : the block's table (:func:`pss.campaign.jump_map.run_block`).
    path : the PNG to write (its folder is made).
    title : the figure's title.

    Returns
    -------
    Path: ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    des = sorted(df["de_deg"].unique())
    alts = np.array(sorted(df["altitude_ft"].unique()))
    machs = np.array(sorted(df["mach"].unique()))
    xe, ye = _edges(machs), _edges(alts)
    name = str(df["predictor"].iloc[0]) if "predictor" in df and len(df) else ""
    views = [(predictor_label(name), VIEWS[0])]
    if "file_critical_da_deg" in df and pd.to_numeric(df["file_critical_da_deg"], errors="coerce").notna().any():
        views.append((predictor_label("extracted_predictor"), VIEWS[1]))
    crit = np.concatenate([pd.to_numeric(df[v[0]], errors="coerce").to_numpy(float) for _, v in views])
    finite = crit[np.isfinite(crit)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if len(finite) else (0.0, 1.0)
    if vmax - vmin < 1e-6:
        vmin, vmax = vmin - 1.0, vmax + 1.0
    n, nr = len(des), len(views)
    # cells about 0.95 in wide and 0.62 in high at least, so that their labels do not overlap
    pw, ph = max(4.6, 0.95 * len(machs)), max(4.6, 0.62 * len(alts))
    fig, axes = plt.subplots(nr, n, figsize=(1.6 + pw * n, 0.6 + ph * nr), squeeze=False, constrained_layout=True)
    limits = pd.to_numeric(df["da_limit_deg"], errors="coerce").dropna().unique()
    one_stop = len(limits) == 1  # one stop for every condition: in the panel titles, not in each cell
    cmap = plt.get_cmap("viridis")
    mesh = None
    for row, (label, (c_crit, c_reach, c_kind, c_err)) in enumerate(views):
        for ax, de in zip(axes[row], des):
            sub = df[df["de_deg"] == de]
            Z = np.full((len(alts), len(machs)), np.nan)
            for _, r in sub.iterrows():
                i, j = int(np.searchsorted(alts, r["altitude_ft"])), int(np.searchsorted(machs, r["mach"]))
                Z[i, j] = r[c_crit]
            mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(Z), cmap=cmap, vmin=vmin, vmax=vmax)
            for _, r in sub.iterrows():
                i, j = int(np.searchsorted(alts, r["altitude_ft"])), int(np.searchsorted(machs, r["mach"]))
                x0, w, y0, h = xe[j], xe[j + 1] - xe[j], ye[i], ye[i + 1] - ye[i]
                cx, cy = x0 + w / 2, y0 + h / 2
                if r["status"] != "ok":
                    ax.add_patch(Rectangle((x0, y0), w, h, facecolor="0.8", edgecolor="0.4", hatch="xx", lw=0.5))
                    ax.text(cx, cy, "no trim" if r["status"] == "no_trim" else r["status"], ha="center",
                            va="center", fontsize=8, color="0.1")
                    continue
                cval = float(r[c_crit]) if pd.notna(r[c_crit]) else math.nan
                if pd.notna(r[c_reach]) and not bool(r[c_reach]):
                    ax.add_patch(Rectangle((x0, y0), w, h, fill=False, edgecolor="white", hatch="//", lw=0))
                if pd.notna(r["gravity_dominated"]) and bool(r["gravity_dominated"]):
                    ax.add_patch(Rectangle((x0, y0), w, h, fill=False, edgecolor="orange", hatch="..", lw=1.5))
                unstable_trim = str(r[c_kind]) == "unstable at trim"
                if unstable_trim:  # the basic state departs without aileron: no critical aileron
                    ax.add_patch(Rectangle((x0, y0), w, h, facecolor="mistyrose", edgecolor="red", hatch="\\\\",
                                           lw=0.5))
                kind = str(r[c_kind])
                text = (f"{cval:.1f}" if math.isfinite(cval) else "unstable\nat trim" if unstable_trim else
                        kind.replace("trace stops at ", "trace stops\n").replace(" deg", "") + "\n(no prediction)"
                        if kind.startswith("trace stops") else "none in range")
                if str(r[c_kind]).startswith("loss of stability"):
                    text += "\n(unstable)"

                if math.isfinite(r["da_limit_deg"]) and not one_stop:
                    text += f"\nstop {r['da_limit_deg']:.1f}"
                ax.text(cx, cy + 0.22 * h, text, ha="center", va="center", fontsize=7,
                        color="black" if not math.isfinite(cval) else "white",
                        bbox=dict(boxstyle="round,pad=0.15", fc=(0, 0, 0, 0.35), lw=0))
                if bool(r["checked"]):
                    err = r[c_err] if c_err in r.index else math.nan
                    if pd.notna(err) and math.isfinite(err):
                        lab = f"{err:+.1f}"
                    elif math.isfinite(r["native_onset_da_deg"]):
                        lab = f"onset {r['native_onset_da_deg']:.1f}"
                    else:
                        lab = (r["native_status"] or "?").replace(" ", "\n")
                    ax.plot([cx], [cy - 0.2 * h], "o", ms=17, mfc="white", mec="black", mew=1.5)
                    ax.text(cx, cy - 0.2 * h, lab, ha="center", va="center", fontsize=6, color="black")
            ax.set_xlim(xe[0], xe[-1])
            ax.set_ylim(ye[0], ye[-1])
            ax.set_xticks(machs)
            ax.set_yticks(alts)
            ax.set_xlabel("Mach number")
            ax.set_ylabel("altitude, ft")
            stop = f", aileron stop {limits[0]:.1f} deg" if one_stop else ""
            ax.set_title(f"{label}, \u03b4e = {de:g} deg{stop}", fontsize=9)
    cb = fig.colorbar(mesh, ax=axes.ravel().tolist(), shrink=0.9)
    cb.set_label("predicted critical aileron \u03b4a, deg")
    handles = [Patch(facecolor="0.5", edgecolor="white", hatch="//", label="past the stop: not reachable"),
               Patch(facecolor="0.8", edgecolor="0.4", hatch="xx", label="no trim / refused"),
               Patch(facecolor="white", edgecolor="orange", hatch="..", label="gravity dominates"),
               Patch(facecolor="mistyrose", edgecolor="red", hatch="\\\\",
                     label="basic state unstable at trim (departs without aileron)"),
               plt.Line2D([], [], marker="o", ls="", ms=10, mfc="white", mec="black",
                          label="native onset checked: native \u2212 predicted, deg")]
    fig.legend(handles=handles, loc="outside lower center", ncol=2 if n == 1 else 3, fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def summary_text(s: dict) -> str:
    """One sentence of a map's counts (pss.campaign.jump_map.summary)."""
    med, worst = s["native_abs_error_median_deg"], s["native_abs_error_worst_deg"]
    native = (f"native onset checked on {s['checked']} rows, compared on {s['native_compared']}: |native "
              f"\u2212 predicted| median {med:.2f} deg, worst {worst:.2f} deg" if s["native_compared"] else
              f"native onset checked on {s['checked']} rows, none with both an onset and a prediction")
    if s.get("pss_compared", 0) != s["native_compared"]:
        native += (f"; where gravity does not dominate ({s['pss_compared']} rows): median "
                   f"{s['pss_abs_error_median_deg']:.2f} deg, worst {s['pss_abs_error_worst_deg']:.2f} deg"
                   if s.get("pss_compared") else "; none where gravity does not dominate")
    if "file_predicted" in s:
        native += (f"; the extracted file beside it: {s['file_predicted']} predicted, {s['file_reachable']} "
                   "reachable" + (f", |native \u2212 file| median {s['file_abs_error_median_deg']:.2f} deg, worst "
                                  f"{s['file_abs_error_worst_deg']:.2f} deg" if s.get("file_compared") else ""))
    return (f"{s['conditions']} conditions: {s['trimmed']} trimmed, {s['no_trim']} without trim, {s['refused']} "
            f"refused, {s['errors']} internal errors; of {s['rows']} rows (conditions x \u03b4e) {s['predicted']} "
            f"with a predicted critical aileron, {s['reachable']} of them reachable within the stop, "
            f"{s['gravity_dominated']} gravity-dominated, {s.get('unstable_at_trim', 0)} unstable at trim; {native}.")


def section(out: Path, man: dict) -> str:
    """The report's jump-map section (empty when the run has no jump_map: block); draws the figures."""
    maps = man.get("jump_maps") or []
    if not maps:
        return ""
    parts = ["<h2 id=jump-maps>Jump maps over the flight envelope</h2><p class=note>Each cell is one flight "
             "condition of the JSBSim aircraft, imported (trimmed and extracted) there; its colour is the "
             "predicted critical aileron (the basic branch's fold, or where it first loses stability), by the "
             "map's predictor (the full model, JSBSim evaluating the pseudosteady equations, unless the block "
             "says <code>predictor: file</code>; with <code>both</code> the extracted file's in a second row), "
             "with the aileron stop beside it: hatched <code>//</code> past the stop (not reachable: no jump "
             "the pilot can command), grey <code>xx</code> where the aircraft does not trim, orange dots where "
             "the gravity-free and Appendix-A runs end apart (the weight drives the motion; no PSS verdict "
             "applies), red where the basic state is unstable already without aileron (the open-loop airframe "
             "departs by itself; no critical aileron). Ringed cells: the original JSBSim model's onset "
             "search, native minus predicted, deg. "
             "One side (\u03b4a &gt; 0).</p>"]
    for m in maps:
        df = pd.read_parquet(out / m["table"])
        png = figure(df, out / "figures" / f"jump_map__{m['name']}.png",
                     f"{m['aircraft']}: predicted critical aileron over the flight envelope ({m['name']})")
        rel = png.relative_to(out).as_posix()
        csv = m["table"].removesuffix(".parquet") + ".csv"
        parts.append(f"<h3 id=\"jump-map-{html.escape(m['name'])}\">{html.escape(m['aircraft'])}: "
                     f"{html.escape(m['name'])}</h3><img src=\"{html.escape(rel)}\" alt=\"jump map "
                     f"{html.escape(m['name'])}\" style=\"max-width:100%\"><p>{html.escape(summary_text(m['summary']))}"
                     f" Table: <a href=\"{html.escape(csv)}\">{html.escape(csv)}</a> (one row per condition and "
                     "\u03b4e, the trim's reason where there is none).</p>")
        bad = df[df["status"] != "ok"].drop_duplicates(["altitude_ft", "mach"])
        if len(bad):
            parts.append("<ul class=note>" + "".join(
                f"<li>{r['altitude_ft']:g} ft, Mach {r['mach']:g}: {html.escape(r['status'])}: "
                f"{html.escape(str(r['reason']))}</li>" for _, r in bad.iterrows()) + "</ul>")
    return "\n".join(parts)

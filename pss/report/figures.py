"""Matplotlib figures of the report, in the paper's style (stable solid, attractor long-dashed, unstable
dotted) and the paper's units: roll rate p in deg/s in every figure (the tables and the API keep rad/s).

Every function reads plain DataFrames (the run's parquet files) and writes one PNG. Legends sit outside
the axes (below the panels) so that they never cover data.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import matplotlib.patches  # noqa: E402,F401

from ..core.simulate.jump import bank_times  # noqa: E402
from ..simulators import SIMULATORS, base_of  # noqa: E402

R2D = 180.0 / math.pi

# Simulators: the registered ones (pss.simulators) get their fixed styles; any other name found in the
# data gets the next free colour.
SIM_STYLE = {s.name: s.mpl_style() for s in SIMULATORS}
_SPARE = ["tab:orange", "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
# the paper: "Solid lines and long dashed lines should be considered to be potential attractor states"
STYLE = {"stable": dict(ls="-", lw=1.6), "attractor": dict(ls=(0, (8, 3)), lw=1.3),
         "unstable": dict(ls=(0, (2, 2)), lw=1.0)}
#: (column, axis label, scale) of the three panels; p is plotted in deg/s as in the paper
PANELS = (("p", "p, deg/s", R2D), ("alpha_deg", "alpha, deg", 1.0), ("beta_deg", "beta, deg", 1.0))


def sim_style(name: str, order: list[str] | None = None) -> dict:
    """Line style of a simulator (``appendix_a_onset`` etc. use their base model's colour)."""
    sim = base_of(name)
    base = sim.name if sim is not None else name
    if base in SIM_STYLE:
        st = dict(SIM_STYLE[base])
        if base != name:
            st["label"] = f"{st['label']} {name[len(base) + 1:].replace('_', ' ')}"
        return st
    i = (order or [name]).index(name) if order and name in order else 0
    return dict(color=_SPARE[i % len(_SPARE)], label=name.replace("_", " "), lw=1.3, ls="-", zorder=3)


def _kind(df: pd.DataFrame) -> np.ndarray:
    st = df["stable"].astype(bool).to_numpy() if "stable" in df else np.zeros(len(df), bool)
    at = df["attractor"].astype(bool).to_numpy() if "attractor" in df else np.zeros(len(df), bool)
    return np.where(st, "stable", np.where(at, "attractor", "unstable"))


def _segments(x: np.ndarray, y: np.ndarray, kind: np.ndarray):
    """Split one branch into runs of equal stability (the joins overlap by one point)."""
    if not len(x):
        return
    start = 0
    for i in range(1, len(x) + 1):
        if i == len(x) or kind[i] != kind[start]:
            j = min(i + 1, len(x))
            yield x[start:j], y[start:j], kind[start]
            start = i


def _stability_handles(color="k"):
    return [Line2D([], [], color=color, label=k, **st) for k, st in STYLE.items()]


#: the certified no-jump region: a shaded band per certificate level (unique lies inside
#: basic, so it shows darker); the verdict just beyond the band marked by its kind
CERT_COLOR = "#2ca02c"
CERT_ALPHA = 0.2
LEVEL_STYLE = {"basic": dict(color=CERT_COLOR, alpha=CERT_ALPHA),
               "unique": dict(color=CERT_COLOR, alpha=0.25)}  # drawn over basic (unique implies basic)
LEVEL_TEXT = {"basic": "certified no-jump (basic): branch I cannot be lost",
              "unique": "certified no-jump (unique): the only PSS solution"}
END_STYLE = {"refuted": dict(marker="X", color="tab:red", ms=8, ls="none", zorder=6),
             "undecided": dict(marker="D", mfc="white", mec="tab:orange", mew=1.6, ms=7, ls="none", zorder=6)}
END_TEXT = {"refuted": "refuted just beyond (counterexample found)",
            "undecided": "undecided beyond (proof budget ran out)"}


def _levels(envelope: pd.DataFrame) -> list[str]:
    lv = list(dict.fromkeys(envelope["level"])) if "level" in envelope else ["basic"]
    return sorted(lv, key=lambda x: list(LEVEL_STYLE).index(x) if x in LEVEL_STYLE else 9)


def _envelope_handles(envelope: pd.DataFrame) -> list:
    hs, seen = [], 1.0  # a legend patch shows what the band looks like: this level over the outer ones
    for lv in _levels(envelope):
        st = LEVEL_STYLE.get(lv, LEVEL_STYLE["basic"])
        seen *= 1.0 - st["alpha"]
        hs.append(matplotlib.patches.Patch(label=LEVEL_TEXT.get(lv, lv), color=st["color"], alpha=1.0 - seen))
    for st in ("refuted", "undecided"):
        if (envelope["status"] == st).any():
            hs.append(Line2D([], [], label=END_TEXT[st], **END_STYLE[st]))
    return hs


def _shade_envelope(ax, envelope: pd.DataFrame) -> None:
    """|da| <= A shaded for each level's row (both signs, inside the axes); the verdict just beyond A
    marked near the bottom of the axes (the outer level lowest)."""
    trans = ax.get_xaxis_transform()
    for k, lv in enumerate(_levels(envelope)):
        r = envelope[envelope["level"] == lv].iloc[0] if "level" in envelope else envelope.iloc[0]
        A = float(r["da_max_certified_deg"])
        if math.isfinite(A):
            ax.axvspan(-A, A, lw=0, zorder=0, **LEVEL_STYLE.get(lv, LEVEL_STYLE["basic"]))
        st = str(r["status"])
        if st in END_STYLE:
            ax.plot([A if math.isfinite(A) else 0.0], [0.03 + 0.06 * k], transform=trans, clip_on=False,
                    **END_STYLE[st])


#: Limit cycles in the branch diagrams: the envelope (largest and smallest value along each orbit) of
#: every family, stable solid and unstable dashed, in one colour apart from the branches' black.
CYCLE_COLOR = "tab:purple"
CYCLE_STYLE = {True: dict(ls="-", lw=1.4), False: dict(ls=(0, (5, 2)), lw=1.1)}
#: (min column, max column) of the cycles table for each panel's column
CYCLE_COLUMNS = {"p": ("p_min", "p_max"), "alpha_deg": ("alpha_min_deg", "alpha_max_deg"),
                 "beta_deg": ("beta_min_deg", "beta_max_deg")}


def _draw_cycles(ax, cycles: pd.DataFrame, col: str, scale: float) -> bool:
    """The envelope of each family of periodic orbits (rows in order along it) on one panel: its max and
    min curves over da, split where the stability changes (stable solid, unstable dashed); orbits whose
    Floquet self-test failed (``floquet_ok`` False, near a homoclinic end) are drawn dashed: no
    stability is claimed for them. Returns whether any was drawn."""
    lo_c, hi_c = CYCLE_COLUMNS[col]
    if not {lo_c, hi_c, "da_deg", "family"} <= set(cycles.columns):
        return False
    drew = False
    for _, g in cycles.groupby("family", sort=False):
        x = g["da_deg"].to_numpy(float)
        st = g["stable"].astype(bool).to_numpy() if "stable" in g else np.zeros(len(g), bool)
        if "floquet_ok" in g:
            st = st & g["floquet_ok"].astype(bool).to_numpy()
        kind = np.where(st, "stable", "unstable")
        for c in (lo_c, hi_c):
            y = g[c].to_numpy(float) * scale
            for xs, ys, kk in _segments(x, y, kind):
                ax.plot(xs, ys, color=CYCLE_COLOR, **CYCLE_STYLE[kk == "stable"])
                drew = True
    return drew


def _cycle_handles() -> list:
    return [Line2D([], [], color=CYCLE_COLOR, label=f"limit cycle, {w} (max/min along the orbit)", **st)
            for w, st in (("stable", CYCLE_STYLE[True]), ("unstable", CYCLE_STYLE[False]))]


def branch_diagram(branches: pd.DataFrame, path: Path, title: str,
                   envelope: pd.DataFrame | None = None, cycles: pd.DataFrame | None = None) -> Path:
    """p (deg/s), alpha, beta against da for every branch; labels I, II, III at each branch's middle.
    ``envelope``: one row of the study's certified envelope at this de, shaded on every panel.
    ``cycles``: the setting's families of periodic orbits (the run's ``pss/cycles__<sid>.parquet``:
    family, da_deg, stable, p_min, p_max, alpha_/beta_min/max_deg), drawn as their envelopes."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.3), constrained_layout=True)
    any_cycle = False
    for ax, (col, ylab, scale) in zip(axes, PANELS):
        if cycles is not None and len(cycles):
            any_cycle |= _draw_cycles(ax, cycles, col, scale)
        key = "segment" if "segment" in branches else "branch"
        for _, g in branches.groupby(key, sort=True):
            b = g["branch"].iloc[0]
            if key == "branch":
                g = g.sort_values("da_deg")  # without segment ids the rows' order is unknown
            x, y, k = g["da_deg"].to_numpy(float), g[col].to_numpy(float) * scale, _kind(g)
            for xs, ys, kk in _segments(x, y, k):
                ax.plot(xs, ys, color="k", **STYLE[kk])
            if len(x):
                m = len(x) // 2
                ax.annotate(str(b), (x[m], y[m]), textcoords="offset points", xytext=(4, 4),
                            fontsize=10, fontweight="bold", family="serif")
        ax.set_xlabel("aileron da, deg")
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
        if envelope is not None and len(envelope):
            lim = ax.get_xlim()
            _shade_envelope(ax, envelope)
            ax.set_xlim(lim)
    handles = _stability_handles() + (_cycle_handles() if any_cycle else []) + (
        _envelope_handles(envelope) if envelope is not None and len(envelope) else [])
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 5), fontsize=8,
               title="PSS branch (I = basic); line style = stability", title_fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _envelope_bars(ax, envelope: pd.DataFrame, colours: dict | None = None):
    """On (da, de) axes: at each de a band over |da| <= the certified value (inner levels narrower,
    inside), edged in that de's colour, and the verdict just beyond. Returns (de values, band height,
    levels)."""
    env = envelope.sort_values("de_deg")
    edes = np.unique(env["de_deg"].to_numpy(float))
    h = 0.75 * (float(np.min(np.diff(edes))) if len(edes) > 1 else 1.0)
    levels = _levels(env)
    for k, lv in enumerate(levels):
        hk = h * (1.0 if k == 0 else 0.45)
        for _, r in (env[env["level"] == lv] if "level" in env else env).iterrows():
            de = float(r["de_deg"])
            col = (colours or {}).get(de, "0.4")
            A = float(r["da_max_certified_deg"])
            if math.isfinite(A):
                ax.barh(de, 2 * A, left=-A, height=hk, edgecolor=col if k == 0 else "none", lw=1.5, zorder=1,
                        **LEVEL_STYLE.get(lv, LEVEL_STYLE["basic"]))
            st = str(r["status"])
            if st in END_STYLE:
                ax.plot([A if math.isfinite(A) else 0.0], [de],
                        **{**END_STYLE[st], "ms": END_STYLE[st]["ms"] * (1.0 if k == 0 else 0.7)})
    return edes, h, levels


def elevator_summary(summary: pd.DataFrame, path: Path, title: str,
                     envelope: pd.DataFrame | None = None) -> Path:
    """Fig. 10 style: positive-p PSS solutions (deg/s) against da, one colour per elevator setting.
    ``envelope`` (the study's certified envelope) adds a strip below, sharing the da axis: at each de
    a band over the certified |da|, in that de's colour, and the verdict just beyond it."""
    has_env = envelope is not None and len(envelope)
    if has_env:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8.5, 7.0), sharex=True, constrained_layout=True,
                                      height_ratios=(3.2, 1.4))
    else:
        fig, ax = plt.subplots(figsize=(8.5, 5.2), constrained_layout=True)
    des = sorted(summary["de_deg"].unique())
    cmap = plt.get_cmap("viridis", max(len(des), 2))
    handles = []
    for i, de in enumerate(des):
        sub = summary[summary["de_deg"] == de]
        for _, g in sub.groupby("segment" if "segment" in sub else "branch", sort=True):
            if "segment" not in sub:
                g = g.sort_values("da_deg")
            x, y, k = g["da_deg"].to_numpy(float), g["p"].to_numpy(float) * R2D, _kind(g)
            y = np.where(y >= 0, y, np.nan)  # the paper: "for simplicity, the negative solutions are not shown"
            for xs, ys, kk in _segments(x, y, k):
                ax.plot(xs, ys, color=cmap(i), **STYLE[kk])
        handles.append(Line2D([], [], color=cmap(i), lw=2, label=f"de = {de:g} deg"))
    ax.set_xlabel("aileron da, deg")
    ax.set_ylabel("p, deg/s (p >= 0 shown)")
    ax.grid(alpha=0.3)
    ax.legend(handles=handles + _stability_handles("0.3"), fontsize=8, loc="center left",
              bbox_to_anchor=(1.01, 0.5), title="elevator; stability", title_fontsize=8)
    ax.set_title(title)
    if has_env:
        lim = ax.get_xlim()
        edes, h, levels = _envelope_bars(ax2, envelope, {de: cmap(i) for i, de in enumerate(des)})
        for _, r in envelope[envelope["level"] == levels[0]].iterrows() if "level" in envelope else envelope.iterrows():
            A, de = float(r["da_max_certified_deg"]), float(r["de_deg"])
            if math.isfinite(A):
                ax.plot([A], [0], marker="|", color=cmap(des.index(de)) if de in des else "0.4", ms=14, mew=2.5,
                        clip_on=False, zorder=5)
        ax.set_xlim(lim)
        ax2.set_ylim(edes.min() - h, edes.max() + h)
        ax2.set_yticks(edes)
        ax2.set_ylabel("elevator de, deg")
        ax2.set_xlabel("aileron da, deg")
        ax2.grid(alpha=0.3)
        ax.tick_params(labelbottom=True)
        ax2.set_title(f"certified no-jump |da| at each de ({levels[0]}"
                      + (f"; inner bar: {', '.join(levels[1:])}" if len(levels) > 1 else "")
                      + f"); | above: the {levels[0]} limit", fontsize=9)
        ax2.legend(handles=_envelope_handles(envelope), fontsize=8, loc="center left",
                   bbox_to_anchor=(1.01, 0.5))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def break_at_jumps(p: np.ndarray, da: np.ndarray, de: np.ndarray, box: tuple[float, float, float, float],
                   frac: float = 0.4):
    """The boundary curve as pieces (lists of index arrays), cut where it leaves the box (NaN) and
    where two successive samples lie further apart than ``frac`` of the box's size in either axis
    (a pole of the parametrisation in p: the curve runs to infinity and returns from the other side)."""
    da_lo, da_hi, de_lo, de_hi = box
    ok = np.isfinite(da) & np.isfinite(de)
    big = np.zeros(len(p), bool)
    if len(p) > 1:
        jump = ((np.abs(np.diff(da)) > frac * (da_hi - da_lo)) | (np.abs(np.diff(de)) > frac * (de_hi - de_lo)))
        big[1:] = jump
    pieces, cur = [], []
    for i in range(len(p)):
        if not ok[i] or big[i]:
            if len(cur) > 1:
                pieces.append(np.array(cur))
            cur = [i] if ok[i] else []
            continue
        cur.append(i)
    if len(cur) > 1:
        pieces.append(np.array(cur))
    return pieces


def boundary(bnd: pd.DataFrame, path: Path, title: str, envelope: pd.DataFrame | None = None) -> Path:
    """The (de, da) boundary of the multiple-solution region: V = 0 and dV/dp = 0 (a fold) at each p.

    The curve is drawn piece by piece, never across a pole of its parametrisation, and coloured by the
    roll rate of the fold (deg/s), so the basic-branch fold (small |p|) is told apart from folds of
    outer branches (large |p|), which run out along nearly straight asymptotes."""
    fig, ax = plt.subplots(figsize=(8.0, 5.2), constrained_layout=True)
    if len(bnd):
        da, de = bnd["da_deg"].to_numpy(float), bnd["de_deg"].to_numpy(float)
        p = bnd["p"].to_numpy(float) * R2D if "p" in bnd else np.zeros(len(bnd))
        fin = np.isfinite(da) & np.isfinite(de)
        if fin.any():
            box = (np.nanmin(da), np.nanmax(da), np.nanmin(de), np.nanmax(de))
            pmax = max(float(np.nanmax(np.abs(p[fin]))), 1e-9)
            norm = matplotlib.colors.Normalize(0.0, pmax)
            cmap = plt.get_cmap("plasma")
            for idx in break_at_jumps(p, da, de, box):
                pc = float(np.median(np.abs(p[idx])))
                ax.plot(da[idx], de[idx], "-", lw=1.4, color=cmap(norm(pc) * 0.85))
            sc = ax.scatter(da[fin], de[fin], c=np.abs(p[fin]), cmap=cmap, norm=matplotlib.colors.Normalize(
                0.0, pmax / 0.85), s=3, zorder=3)
            fig.colorbar(sc, ax=ax, label="|p| at the fold, deg/s")
    if envelope is not None and len(envelope):
        lim = ax.get_xlim(), ax.get_ylim()
        _envelope_bars(ax, envelope)
        if len(bnd) and fin.any():
            ax.set_xlim(lim[0])
            ax.set_ylim(min(lim[1][0], envelope["de_deg"].min() - 0.5),
                        max(lim[1][1], envelope["de_deg"].max() + 0.5))
        fig.legend(handles=_envelope_handles(envelope), fontsize=8, loc="outside lower center", ncols=2,
                   title="bands at the certified elevator values only (each de a separate proof)",
                   title_fontsize=8)
    ax.set_xlabel("aileron da, deg")
    ax.set_ylabel("elevator de, deg (positive = pitch-down)")
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=10)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _pss_label(r: pd.Series) -> str:
    br = r.get("branch")
    name = str(br) if br is not None and str(br) not in ("", "nan", "None") else "?"
    kind = "stable" if bool(r.get("stable", False)) else ("attractor" if bool(r.get("attractor", False))
                                                          else "unstable")
    at = r.get("at", "held")
    return f"{name} {kind}" + ("" if at in ("held", None) else f" ({at})")


def _join_labels(texts: list[str]) -> str:
    """Labels of one level joined: the same branch and stability held and after a pulse said once
    (``III stable (held, after pulse)``), different ones separated by "; "."""
    order, ats = [], {}
    for t in texts:
        base, _, at = t.partition(" (")
        if base not in ats:
            order.append(base)
            ats[base] = []
        ats[base].append(at.rstrip(")") if at else "held")
    out = []
    for base in order:
        a = list(dict.fromkeys(ats[base]))
        out.append(base if a == ["held"] else f"{base} ({', '.join(a)})")
    return "; ".join(out)


def _label_right(ax, labels: list[tuple[float, str]], gap: float = 0.09) -> None:
    """Text labels just right of the axes at the given y values: labels closer than ``gap`` (axes
    fraction) are joined into one ("I stable; II unstable"), then pushed apart so that none overlap (a
    thin leader line joins a moved label to its level)."""
    lo, hi = ax.get_ylim()
    if not labels or hi <= lo:
        return
    items = sorted(((y - lo) / (hi - lo), text) for y, text in labels if lo <= y <= hi)
    groups: list[list] = []  # [[fractions], [texts]]
    for f, text in items:
        if groups and f - groups[-1][0][-1] < gap:
            groups[-1][0].append(f)
            if text not in groups[-1][1]:
                groups[-1][1].append(text)
        else:
            groups.append([[f], [text]])
    items = [(sum(fs) / len(fs), _join_labels(ts)) for fs, ts in groups]
    placed: list[float] = []
    for f, _ in items:
        placed.append(max(f, placed[-1] + gap) if placed else f)
    over = (placed[-1] - 1.0) if placed else 0.0
    if over > 0:  # shift down, but not below the axes
        placed = [max(p - over, i * gap) for i, p in enumerate(placed)]
    for (f, text), fp in zip(items, placed):
        ax.annotate(text, xy=(1.0, f), xytext=(1.02, fp), xycoords="axes fraction", textcoords="axes fraction",
                    fontsize=7.5, family="serif", color="0.25", va="center", annotation_clip=False,
                    arrowprops=dict(arrowstyle="-", color="0.6", lw=0.5) if abs(fp - f) > 1e-3 else None)


def time_history(hist: dict[str, pd.DataFrame], pss_states: pd.DataFrame | None, path: Path, title: str,
                 window_s: float | None = None, onsets: dict[str, float] | None = None) -> Path:
    """p (deg/s), alpha, beta over time, stacked; the simulators overlaid.

    Grey horizontal lines are the PSS states at the held controls (and, after a pulse, at da = 0), labelled at the right edge with their
    branch and stability (solid: stable or attractor; dotted: unstable). Vertical ticks on the p curves
    mark 90/180/270/360 deg of bank, triangles each simulator's jump onset, the dashed vertical line the
    end of the manoeuvre window."""
    onsets = onsets or {}
    fig, axes = plt.subplots(3, 1, figsize=(9.5, 8.2), sharex=True, constrained_layout=True)
    order = list(hist)
    held = pss_states if pss_states is not None and len(pss_states) else None  # held, and after a pulse
    t_end = max([float(df["t"].iloc[-1]) for df in hist.values() if len(df)] or [window_s or 1.0])
    for ax, (col, ylab, scale) in zip(axes, PANELS):
        labels = []
        if held is not None and col in held:
            for _, r in held.iterrows():
                good = bool(r.get("stable", False)) or bool(r.get("attractor", False))
                y = float(r[col]) * scale
                ax.axhline(y, color="0.45" if good else "0.6", lw=0.9, ls="-" if good else (0, (1, 1.5)),
                           zorder=1)
                labels.append((y, _pss_label(r)))
        for sim, df in hist.items():
            st = sim_style(sim, order)
            y = df[col].to_numpy(float) * scale
            t = df["t"].to_numpy(float)
            ax.plot(t, y, **st)
            if col == "p" and "phi_deg" in df:  # the paper's bank-angle tics, at the interpolated times
                for tm in bank_times(t, np.radians(df["phi_deg"].to_numpy(float))).values():
                    if np.isfinite(tm):
                        ax.plot(tm, np.interp(tm, t, y), "|", ms=10, mew=1.5, color=st["color"], zorder=5)
            ts = onsets.get(sim)
            if ts is not None and np.isfinite(ts) and len(t):
                ax.plot(ts, np.interp(ts, t, y), "v", ms=8, color=st["color"], mec="k", mew=0.6, zorder=6)
        if window_s and window_s < t_end + 1e-9:
            ax.axvline(window_s, color="k", lw=0.8, ls="--", zorder=1)
        _label_right(ax, labels)
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t, s")
    handles = [Line2D([], [], **{k: v for k, v in sim_style(s, order).items() if k != "zorder"})
               for s in order]
    handles.append(Line2D([], [], color="0.6", lw=0.9, label="PSS state at the case's da (label: branch, stability)"))
    handles.append(Line2D([], [], color="0.6", lw=0.9, ls=":", label="PSS state, unstable"))
    handles.append(Line2D([], [], color="0.3", ls="none", marker="|", ms=10, mew=1.5,
                          label="bank 90/180/270/360 deg"))
    if any(np.isfinite(v) for v in onsets.values() if v is not None):
        handles.append(Line2D([], [], color="0.5", ls="none", marker="v", mec="k", label="jump onset"))
    if window_s and window_s < t_end + 1e-9:
        handles.append(Line2D([], [], color="k", lw=0.8, ls="--", label=f"end of window ({window_s:g} s)"))
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path

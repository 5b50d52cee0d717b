"""Matplotlib figures of the report, in the paper's style (black lines; stable solid, unstable dashed).

Every function reads plain DataFrames (the run's parquet files) and writes one PNG.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from ..core.jump import bank_times

SIM_STYLE = {"appendix_a": dict(color="tab:blue", label="Appendix A (gravity)"),
             "gravity_free": dict(color="tab:green", label="gravity-free"),
             "jsbsim": dict(color="tab:red", label="JSBSim 6-DOF")}
# the paper: "Solid lines and long dashed lines should be considered to be potential attractor states"
STYLE = {"stable": dict(ls="-", lw=1.6), "attractor": dict(ls=(0, (8, 3)), lw=1.3),
         "unstable": dict(ls=(0, (2, 2)), lw=1.0)}
PANELS = (("p", "p, rad/s"), ("alpha_deg", "alpha, deg"), ("beta_deg", "beta, deg"))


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


def _branch_label(b) -> str:
    return str(b)


def branch_diagram(branches: pd.DataFrame, path: Path, title: str) -> Path:
    """p, alpha, beta against da for every branch; labels I, II, III at each branch's middle."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.0), constrained_layout=True)
    for ax, (col, ylab) in zip(axes, PANELS):
        key = "segment" if "segment" in branches else "branch"
        for _, g in branches.groupby(key, sort=True):
            b = g["branch"].iloc[0]
            if key == "branch":
                g = g.sort_values("da_deg")  # without segment ids the rows' order is unknown
            x, y, k = g["da_deg"].to_numpy(float), g[col].to_numpy(float), _kind(g)
            for xs, ys, kk in _segments(x, y, k):
                ax.plot(xs, ys, color="k", **STYLE[kk])
            if len(x):
                m = len(x) // 2
                ax.annotate(_branch_label(b), (x[m], y[m]), textcoords="offset points", xytext=(4, 4),
                            fontsize=10, fontweight="bold")
        ax.set_xlabel("aileron da, deg")
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
    for kk, st in STYLE.items():
        axes[0].plot([], [], color="k", label=kk, **st)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def elevator_summary(summary: pd.DataFrame, path: Path, title: str) -> Path:
    """Fig. 10 style: positive-p PSS solutions against da, one colour per elevator setting."""
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    des = sorted(summary["de_deg"].unique())
    cmap = plt.get_cmap("viridis", max(len(des), 2))
    for i, de in enumerate(des):
        sub = summary[summary["de_deg"] == de]
        for _, g in sub.groupby("segment" if "segment" in sub else "branch", sort=True):
            if "segment" not in sub:
                g = g.sort_values("da_deg")
            x, y, k = g["da_deg"].to_numpy(float), g["p"].to_numpy(float), _kind(g)
            y = np.where(y >= 0, y, np.nan)  # the paper: "for simplicity, the negative solutions are not shown"
            for xs, ys, kk in _segments(x, y, k):
                ax.plot(xs, ys, color=cmap(i), **STYLE[kk])
        ax.plot([], [], color=cmap(i), label=f"de = {de:g} deg")
    ax.set_xlabel("aileron da, deg")
    ax.set_ylabel("p, rad/s (p >= 0 shown)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def boundary(bnd: pd.DataFrame, path: Path, title: str) -> Path:
    """The (de, da) boundary of the multiple-solution region."""
    fig, ax = plt.subplots(figsize=(6.5, 5), constrained_layout=True)
    if len(bnd):
        groups = bnd.groupby("curve") if "curve" in bnd else [("", bnd)]
        for name, g in groups:
            ax.plot(g["da_deg"], g["de_deg"], ".-", ms=2, lw=1, label=str(name) if name != "" else None)
    ax.set_xlabel("aileron da, deg")
    ax.set_ylabel("elevator de, deg (positive = pitch-down)")
    ax.grid(alpha=0.3)
    if "curve" in bnd:
        ax.legend(fontsize=8)
    ax.set_title(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def time_history(hist: dict[str, pd.DataFrame], pss_states: pd.DataFrame | None, path: Path, title: str,
                 window_s: float | None = None) -> Path:
    """p, alpha, beta over time, the simulators overlaid; PSS stable states as thin grey lines."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), constrained_layout=True)
    for ax, (col, ylab) in zip(axes, PANELS):
        if pss_states is not None and col in pss_states:
            for _, r in pss_states.iterrows():
                good = bool(r.get("stable", False)) or bool(r.get("attractor", False))
                ax.axhline(float(r[col]), color="0.55", lw=0.8, ls="-" if good else ":")
        for sim, df in hist.items():
            base = sim.split("_onset")[0].split("_below")[0]
            st = dict(SIM_STYLE.get(base, dict(color="k", label=sim)))
            st["label"] = st["label"] if base == sim else sim
            ax.plot(df["t"], df[col], lw=1.3, **st)
            if col == "p" and "phi_deg" in df:  # the paper's bank-angle tics, at the interpolated times
                t = df["t"].to_numpy(float)
                for tm in bank_times(t, np.radians(df["phi_deg"].to_numpy(float))).values():
                    if np.isfinite(tm):
                        ax.plot(tm, np.interp(tm, t, df["p"].to_numpy(float)), "|", ms=10, color=st["color"])
        if window_s:
            ax.axvline(window_s, color="k", lw=0.6, ls="--")
        ax.set_xlabel("t, s")
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path

"""The time-history cases of Schy & Hannah (1977), Figs. 1, 3, 5, 7, 9 and 12, as data, and their replay.

Each case quotes what the paper says about it. The paper prints no numbers for its figures'
curves, so the claims are the text's: jumped or not, a rough onset time or bank-angle interval,
and the critical aileron. Where the text does not fix an input (pulse length, which "several"
aileron values), the case states the assumption made here (``assumption``).

Sign convention: our da > 0 always gives a positive rolling moment. Airplane C's paper cases use
negative da for positive roll, so they appear mirrored (paper -24 deg is our +24 deg); the
``paper_da_deg`` field keeps the paper's number.

The paper's verdicts are data in one place only: the claims of the paper campaign
(``campaigns/schy_hannah_1977.yaml``), which ``pss run`` and its alias ``pss validate-paper`` check for
every simulator (cases, onset scans, "the paper's claims reproduced: k of n"). The cases here are the
same time histories for quick single-run checks in tests; a test keeps their verdicts equal to the
campaign's claims. :func:`run_cases` replays them (one table row per case and model: our detector's
verdict beside the paper's), :func:`plot_cases` draws p(t) (and alpha, beta where the paper discusses
them) to PNG files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..airplane_file import builtin_names, load_airplane
from ..core.inputs import Schedule
from ..core.jump import Window
from ..simulation import judged, run


@dataclass(frozen=True)
class PaperCase:
    """One time history of the paper.

    Attributes
    ----------
    case : id, e.g. ``"fig3_A_da5"``.
    figure : figure number.
    airplane : built-in airplane name.
    da_deg, de_deg : our controls, deg (da mirrored for airplane C).
    paper_da_deg : the paper's aileron, deg.
    pulse_s : s, aileron pulse length (None: constant from t = 0).
    paper_jumped : the paper's verdict (None where the text gives none).
    paper_onset_s : (low, high) s, the paper's onset interval, or None.
    claim : the paper's words about this case.
    assumption : what we had to assume (empty if nothing).
    plot_alpha_beta : the paper discusses alpha and beta for this figure.
    """

    case: str
    figure: int
    airplane: str
    da_deg: float
    de_deg: float
    paper_da_deg: float
    pulse_s: float | None = None
    paper_jumped: bool | None = None
    paper_onset_s: tuple[float, float] | None = None
    claim: str = ""
    assumption: str = ""
    plot_alpha_beta: bool = False
    t_end: float = 10.0


_FIG1 = ('"Even for the 5 deg aileron, the calculated response is substantially different; whereas for '
         'the 10 deg pulse the roll rate does not even return to zero, but \'jumps\' into an '
         'autorotational state." (Fig. 1)')
_PULSE = ("pulse length not stated in the text (the figure is not reproduced in our copy): 1.0 s "
          "assumed")
_FIG3 = ('"the jumps predicted for all three variables are seen to occur, although the critical '
         'aileron magnitude is near 5 deg, rather than 6 deg." (Fig. 3)')
_FIG3_VALUES = ("the three aileron values are not stated in the text: 4, 5 and 6 deg assumed "
                "(around the critical ~5 deg); verdicts at 4 and 6 follow from 'critical near 5'")
_FIG5 = ('"The time histories for 4 deg and 5 deg aileron are shown in Fig. 5, and they confirm the '
         'existence and nature of the jump phenomena at the predicted critical control input values." '
         '"a jump in the response can be expected at aileron values above 4 deg or 5 deg" (Fig. 5)')
_FIG7 = ('"responses are shown for da = -10, -20 and -24 deg. For da = -24 deg, a violent jump in the '
         'response occurs between 3 and 4 sec. Roll rate jumps to very large positive values ... a large, '
         'irregular oscillation appears near 200 deg/sec." (Fig. 7)')
_FIG9 = ('"The responses in Fig. 9 show that the jump occurs for da = -6 deg, rather than at da = -4 deg. '
         'During the time interval roughly between 4 and 6 sec, as the airplane banks from 180 deg to '
         '360 deg, the roll rate jumps to large positive values." (Fig. 9)')
_FIG12 = ('"both the PSS solutions and the time histories show that, while there are significant '
          'nonlinear coupling effects at large da, no sudden jump in the response occurs ... Multiple '
          'PSS solutions actually appear at da = 56 deg" (Fig. 12)')
_FIG12_VALUES = "the aileron values are not stated in the text: 10, 20 and 30 deg assumed"

CASES: tuple[PaperCase, ...] = (
    PaperCase("fig1_A_pulse5", 1, "A", 5.0, 0.0, 5.0, 1.0, False, None, _FIG1, _PULSE),
    PaperCase("fig1_A_pulse10", 1, "A", 10.0, 0.0, 10.0, 1.0, True, None, _FIG1, _PULSE),
    PaperCase("fig3_A_da4", 3, "A", 4.0, 0.0, 4.0, None, False, None, _FIG3, _FIG3_VALUES, True),
    PaperCase("fig3_A_da5", 3, "A", 5.0, 0.0, 5.0, None, True, None, _FIG3, _FIG3_VALUES, True),
    PaperCase("fig3_A_da6", 3, "A", 6.0, 0.0, 6.0, None, True, None, _FIG3, _FIG3_VALUES, True),
    PaperCase("fig5_B_da4", 5, "B", 4.0, 2.0, 4.0, None, True, None, _FIG5,
              "the text reads as a jump at both 4 and 5 deg", True),
    PaperCase("fig5_B_da5", 5, "B", 5.0, 2.0, 5.0, None, True, None, _FIG5,
              "the text reads as a jump at both 4 and 5 deg", True),
    PaperCase("fig7_C_da10", 7, "C", 10.0, 0.0, -10.0, None, False, None, _FIG7,
              "no jump at -10 and -20 deg is implied (the new stable branch III appears at -24 deg)"),
    PaperCase("fig7_C_da20", 7, "C", 20.0, 0.0, -20.0, None, False, None, _FIG7,
              "no jump at -10 and -20 deg is implied (the new stable branch III appears at -24 deg)"),
    PaperCase("fig7_C_da24", 7, "C", 24.0, 0.0, -24.0, None, True, (3.0, 4.0), _FIG7),
    PaperCase("fig9_C_de3_da4", 9, "C", 4.0, 3.0, -4.0, None, False, None, _FIG9, "", True),
    PaperCase("fig9_C_de3_da6", 9, "C", 6.0, 3.0, -6.0, None, True, (4.0, 6.0), _FIG9, "", True),
    PaperCase("fig12_D_da10", 12, "D", 10.0, 0.0, 10.0, None, False, None, _FIG12, _FIG12_VALUES),
    PaperCase("fig12_D_da20", 12, "D", 20.0, 0.0, 20.0, None, False, None, _FIG12, _FIG12_VALUES),
    PaperCase("fig12_D_da30", 12, "D", 30.0, 0.0, 30.0, None, False, None, _FIG12, _FIG12_VALUES),
)

MODELS = ("appendix_a", "gravity_free")


@dataclass(frozen=True)
class PaperCritical:
    """One of the paper's critical-aileron claims, as the paper campaign states it (read from there)."""

    study: str
    airplane: str
    de_deg: float
    paper_range_deg: tuple[float, float]  # the range the text allows, our sign (deg)
    text: str

    @property
    def paper_da_crit_deg(self) -> float:
        """The middle of the range the text allows (deg)."""
        return 0.5 * (self.paper_range_deg[0] + self.paper_range_deg[1])


def critical_claims() -> tuple[PaperCritical, ...]:
    """The paper's critical-aileron claims, from ``campaigns/schy_hannah_1977.yaml`` (the one place
    where the paper's verdicts are written)."""
    from ..campaign.runner import find_default_campaign
    from ..campaign.schema import load_campaign

    lc = load_campaign(find_default_campaign())
    out = []
    for s in lc.campaign.studies:
        for c in s.claims:
            if c.critical_da_deg is not None:
                de = c.de_deg if c.de_deg is not None else s.de_deg[0]
                out.append(PaperCritical(s.name, s.airplane, float(de), tuple(c.critical_da_deg), c.text))
    return tuple(out)


def available(cases=CASES) -> list:
    """The cases whose airplane file exists (built-in names)."""
    have = set(builtin_names())
    return [c for c in cases if c.airplane in have]


def _difference(c: PaperCase, j: dict) -> str:
    if c.paper_jumped is None:
        return "paper gives no verdict"
    if j["verdict"] == "unresolved":
        return f"UNRESOLVED: paper {'jump' if c.paper_jumped else 'no jump'}, ours neither ({j['reason']})"
    if bool(j["in_window"]) != c.paper_jumped:
        ours = (f"jump at {j['onset_s']:.2f} s" if j["in_window"] else
                (f"jump only after the window (at {j['onset_s']:.2f} s)" if j["jumped"] else "no jump"))
        return f"DIFFERS: paper {'jump' if c.paper_jumped else 'no jump'}, ours {ours}"
    if c.paper_jumped and c.paper_onset_s is not None:
        lo, hi = c.paper_onset_s
        o = j["onset_s"]
        if o < lo:
            return f"verdict agrees; onset {lo - o:.2f} s before the paper's {lo:g}-{hi:g} s"
        if o > hi:
            return f"verdict agrees; onset {o - hi:.2f} s after the paper's {lo:g}-{hi:g} s"
        return f"agrees (onset inside the paper's {lo:g}-{hi:g} s)"
    return "agrees"


def run_cases(cases=None, models=MODELS, keep_runs: bool = False, progress=None):
    """Replay the cases; one row per (case, model).

    Returns
    -------
    pandas.DataFrame (and, with ``keep_runs``, a dict {(case, model): time-history DataFrame})
        Columns: case, figure, airplane, model, da_deg, paper_da_deg, de_deg, pulse_s, jumped,
        in_window, onset_s, window_end_s, bank_at_onset_deg, branch, final_p, paper_jumped,
        paper_onset_s, paper_claim, assumption, difference.
        ``progress``: optional callable, called once after each run.
    """
    cases = available() if cases is None else cases
    rows, runs = [], {}
    for c in cases:
        for m in models:
            ap = load_airplane(c.airplane)
            sched = Schedule.from_deg(c.da_deg, c.de_deg, 0.0, c.pulse_s)
            res = run(ap, sched, c.t_end, m)
            # the paper states a bank limit only for Fig. 9 ("as the airplane banks from 180 deg to
            # 360 deg"); Figs. 1, 3, 5, 7 and 12 are judged over the plotted run (an unresolved one
            # extended up to three times its length; the plot keeps the plotted run)
            _, v = judged(ap, sched, c.t_end, m, window=Window(None, 360.0 if c.figure == 9 else None), first=res)
            j = v.to_dict()
            df = res.to_frame()
            runs[(c.case, m)] = df
            if progress is not None:
                progress()
            rows.append({
                "case": c.case, "figure": c.figure, "airplane": c.airplane, "model": m,
                "da_deg": c.da_deg, "paper_da_deg": c.paper_da_deg, "de_deg": c.de_deg,
                "pulse_s": c.pulse_s, "jumped": j["jumped"], "in_window": j["in_window"],
                "verdict": j["verdict"], "left_s": j["left_s"], "arrived": j["arrived"],
                "onset_s": j["onset_s"], "window_end_s": j["window_end_s"],
                "bank_at_onset_deg": j["bank_at_onset_deg"], "branch": v.final_state(),
                "final_p": float(df["p"].iloc[-1]), "paper_jumped": c.paper_jumped,
                "paper_onset_s": (f"{c.paper_onset_s[0]:g}-{c.paper_onset_s[1]:g}"
                                  if c.paper_onset_s else ""),
                "paper_claim": c.claim, "assumption": c.assumption, "difference": _difference(c, j),
            })
    table = pd.DataFrame(rows)
    return (table, runs) if keep_runs else table


def plot_cases(runs: dict, out_dir, cases=None) -> list[Path]:
    """One PNG per (figure, model): p(t) in deg/s, with alpha and beta panels where the paper
    discusses them; bank-angle tics (90, 180, 270, 360 deg) on the p curves as in Fig. 3."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cases = available() if cases is None else cases
    by_fig: dict = {}
    for c in cases:
        for (cid, m), df in runs.items():
            if cid == c.case:
                by_fig.setdefault((c.figure, c.airplane, m), []).append((c, df))
    files = []
    for (fig_no, apname, m), items in sorted(by_fig.items()):
        ab = any(c.plot_alpha_beta for c, _ in items)
        fig, axes = plt.subplots(3 if ab else 1, 1, figsize=(7, 7 if ab else 3.5), sharex=True,
                                 squeeze=False)
        axes = axes[:, 0]
        for c, df in items:
            lab = f"paper da = {c.paper_da_deg:g} deg" + (f", {c.pulse_s:g} s pulse" if c.pulse_s else "")
            line, = axes[0].plot(df["t"], np.degrees(df["p"]), label=lab)
            for mark, tm in df.attrs["bank_times"].items():
                if np.isfinite(tm):
                    pv = np.degrees(np.interp(tm, df["t"], df["p"]))
                    axes[0].plot([tm], [pv], "|", ms=12, color=line.get_color())
            if ab:
                axes[1].plot(df["t"], df["alpha_deg"], color=line.get_color())
                axes[2].plot(df["t"], df["beta_deg"], color=line.get_color())
        axes[0].set_ylabel("p, deg/s (ours)")
        axes[0].legend(fontsize=8)
        if ab:
            axes[1].set_ylabel("alpha, deg")
            axes[2].set_ylabel("beta, deg")
        axes[-1].set_xlabel("t, s")
        de = items[0][0].de_deg
        axes[0].set_title(f"Fig. {fig_no}: airplane {Path(apname).stem}, de = {de:g} deg, {m} "
                          "(tics: 90/180/270/360 deg bank)", fontsize=9)
        fig.tight_layout()
        path = out / f"fig{fig_no}_{Path(apname).stem}_{m}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    return files

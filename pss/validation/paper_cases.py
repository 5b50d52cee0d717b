"""The paper's claims (Schy & Hannah 1977), read from the paper campaign, and the replay of its time histories.

The paper's verdicts are data in one place only: the claims of the paper campaign
(``campaigns/schy_hannah_1977.yaml``, :data:`PAPER_CAMPAIGN`), which ``pss run`` and its alias
``pss validate-paper`` check for every simulator. This module reads them from there (through the
campaign schema, the one reader of campaign files) into :data:`CASES` (one :class:`PaperCase` per case
claim: a time history with the paper's verdict) and :func:`critical_claims` (the critical-aileron
claims); the ensembles (:mod:`pss.ensemble.claims`) and the quick single-run checks use them. What
the campaign file does not hold is presentation, kept here per study (:data:`FIGURES`): the case ids
of the tables, the figure number, the paper's words quoted and whether the paper discusses alpha and
beta.

Sign convention: our da > 0 always gives a positive rolling moment. Airplane C's paper cases use
negative da for positive roll, so they appear mirrored (paper -24 deg is our +24 deg); the
``paper_da_deg`` field keeps the paper's number (:data:`PAPER_AILERON_SIGN`).

:func:`run_cases` replays the cases (one table row per case and model: our detector's verdict beside
the paper's), :func:`plot_cases` draws p(t) (and alpha, beta where the paper discusses them) to PNG files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..airplane_file import builtin_names, load_airplane
from ..campaign.schema import load_campaign
from ..core.model.inputs import Schedule
from ..core.simulate.jump import Window
from ..simulation import judged, run
from ..simulators import BATCHABLE

#: The paper campaign: the one file holding the paper's claims (of the source tree this package is in).
PAPER_CAMPAIGN = Path(__file__).resolve().parents[2] / "campaigns" / "schy_hannah_1977.yaml"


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
    t_end : s, length of the run.
    study : the paper campaign's study holding the claim.
    text : the claim's own text in the campaign.
    window_s, window_bank_deg : the study's manoeuvre window, s and deg of bank (None: not limited).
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
    study: str = ""
    text: str = ""
    window_s: float | None = None
    window_bank_deg: float | None = None


_FIG1 = ('"Even for the 5 deg aileron, the calculated response is substantially different; whereas for '
         'the 10 deg pulse the roll rate does not even return to zero, but \'jumps\' into an '
         'autorotational state." (Fig. 1)')
_FIG3 = ('"the jumps predicted for all three variables are seen to occur, although the critical '
         'aileron magnitude is near 5 deg, rather than 6 deg." (Fig. 3)')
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


@dataclass(frozen=True)
class Figure:
    """How the case claims of one study of the paper campaign are presented.

    Attributes
    ----------
    figure : the figure of the time histories.
    case_prefix : the case id is this followed by our aileron in deg (``fig3_A_da`` -> ``fig3_A_da5``).
    quote : the paper's words about the figure.
    plot_alpha_beta : the paper discusses alpha and beta for this figure.
    """

    figure: int
    case_prefix: str
    quote: str
    plot_alpha_beta: bool = False


#: Presentation of each study of the paper campaign that has case claims (by study name).
FIGURES = {
    "fig1_A_pulse": Figure(1, "fig1_A_pulse", _FIG1),
    "fig2_3_A": Figure(3, "fig3_A_da", _FIG3, True),
    "fig4_5_B": Figure(5, "fig5_B_da", _FIG5, True),
    "fig6_7_C": Figure(7, "fig7_C_da", _FIG7),
    "fig8_9_C": Figure(9, "fig9_C_de3_da", _FIG9, True),
    "fig11_12_D": Figure(12, "fig12_D_da", _FIG12),
}

#: The sign of the paper's aileron against ours (airplane C rolls positive for negative da in the paper).
PAPER_AILERON_SIGN = {"C": -1.0}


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


def _read(path: Path = PAPER_CAMPAIGN) -> tuple[tuple[PaperCase, ...], tuple[PaperCritical, ...]]:
    """The case and critical-aileron claims of the paper campaign, in the campaign's order."""
    lc = load_campaign(path)
    cases, crit = [], []
    for s in lc.campaign.studies:
        st = s.settings(lc.campaign.settings)
        for c in s.claims:
            de = float(c.de_deg if c.de_deg is not None else s.de_deg[0])
            if c.critical_da_deg is not None:
                crit.append(PaperCritical(s.name, s.airplane, de, tuple(c.critical_da_deg), c.text))
                continue
            f = FIGURES.get(s.name)
            if f is None:
                raise ValueError(f"{path}: study {s.name!r} has case claims but no presentation in "
                                 "pss.validation.paper_cases.FIGURES (its figure, case ids and quote)")
            da = float(c.da_deg)
            cases.append(PaperCase(
                case=f"{f.case_prefix}{da:g}", figure=f.figure, airplane=s.airplane, da_deg=da, de_deg=de,
                paper_da_deg=PAPER_AILERON_SIGN.get(s.airplane, 1.0) * da, pulse_s=st.input.pulse_s,
                paper_jumped=c.jump, paper_onset_s=c.onset_s, claim=f.quote, assumption=c.assumption,
                plot_alpha_beta=f.plot_alpha_beta, t_end=float(st.t_end_s), study=s.name, text=c.text,
                window_s=st.window.time_s, window_bank_deg=st.window.bank_deg))
    return tuple(cases), tuple(crit)


#: Every case claim of the paper campaign (the paper's time histories with the paper's verdict).
CASES, _CRITICAL = _read()

MODELS = BATCHABLE  # the simulators the paper cases run on


def critical_claims() -> tuple[PaperCritical, ...]:
    """The paper's critical-aileron claims, from the paper campaign (:data:`PAPER_CAMPAIGN`)."""
    return _CRITICAL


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

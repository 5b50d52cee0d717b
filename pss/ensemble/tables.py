"""The claims table (fraction of accepted members reproducing each claim, binomial CI) and the separation
table (which coefficients tell reproducing members from the others).

Separation measure: for a claim and a coefficient, the area under the ROC curve of the coefficient as a
classifier of "reproduces", AUC = U / (n_yes n_no) with U the Mann-Whitney statistic (ties count 1/2).
It is what a rank correlation with a binary outcome measures, but with a direct meaning -- the probability
that a reproducing member has the larger value (0.5: no separation; 0 or 1: complete) -- invariant to any
monotone rescaling of the coefficient and with an exact/asymptotic test (scipy.stats.mannwhitneyu, two-sided).
It looks at one coefficient at a time: a claim that needs a combination shows only through its marginals.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .claims import figures_of

CLAIMS_COLUMNS = ("claim", "figure", "model", "criterion", "paper", "n", "k", "fraction", "ci_low", "ci_high")


def wilson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (scipy.stats.binomtest); NaN for n = 0."""
    if n == 0:
        return math.nan, math.nan
    from scipy.stats import binomtest

    ci = binomtest(int(k), int(n)).proportion_ci(confidence, method="wilson")
    return float(ci.low), float(ci.high)


def _row(claim, figure, model, criterion, paper, ok: pd.Series) -> dict:
    ok = ok.dropna().astype(bool)
    n, k = int(len(ok)), int(ok.sum())
    lo, hi = wilson(k, n)
    return dict(claim=claim, figure=figure, model=model, criterion=criterion, paper=paper, n=n, k=k,
                fraction=k / n if n else math.nan, ci_low=lo, ci_high=hi)


def _figure_ok(acc: pd.DataFrame, ids, model: str, col: str) -> pd.Series:
    cols = [f"{i}__{model}__{col}" for i in ids]
    if any(c not in acc for c in cols):
        return pd.Series(dtype=float)
    sub = acc[cols]
    done = sub.notna().all(axis=1)
    return sub[done].astype(bool).all(axis=1)


def claims_table(members: pd.DataFrame, claims, models) -> pd.DataFrame:
    """One row per (claim, model, criterion) plus the PSS acceptance row (model ``pss``).

    criterion ``window``: jump inside the manoeuvre window (the paper's 360 deg of bank); ``run_end``: a jump
    anywhere in the 10-s run. Figure rows (claim ``fig3``) need every case of the figure.
    """
    rows = [_row("PSS statements (all)", "", "pss", "", "", members["accepted"].astype(bool))]
    acc = members[members["accepted"].astype(bool)]
    for m in models:
        for fig, ids in figures_of(claims).items():
            for crit, col in (("window", "match"), ("run_end", "match_run_end")):
                for c in claims:
                    if c.figure != fig:
                        continue
                    key = f"{c.id}__{m}__{col}"
                    if key in acc:
                        rows.append(_row(c.id, fig, m, crit, "jump" if c.paper_jump else "no jump", acc[key]))
                if len(ids) > 1:
                    ok = _figure_ok(acc, ids, m, col)
                    if len(ok):
                        rows.append(_row(fig, fig, m, crit, "all cases", ok))
    return pd.DataFrame(rows, columns=list(CLAIMS_COLUMNS))


def add_run_end(members: pd.DataFrame, claims, models) -> pd.DataFrame:
    """Columns ``<case>__<model>__match_run_end`` (a jump anywhere in the run == the paper's verdict)."""
    m2 = members.copy()
    for c in claims:
        for m in models:
            col = f"{c.id}__{m}__jumped"
            if col in m2:
                v = m2[col]
                m2[f"{c.id}__{m}__match_run_end"] = v.where(v.isna(), v == c.paper_jump)
    return m2


def separation(members: pd.DataFrame, claims, coefficients, models=("appendix_a",)) -> pd.DataFrame:
    """AUC of every coefficient for every figure-level claim (and case) among accepted simulated members."""
    from scipy.stats import mannwhitneyu

    acc = members[members["accepted"].astype(bool)]
    rows = []
    for m in models:
        targets = [(fig, ids) for fig, ids in figures_of(claims).items()]
        targets += [(c.id, [c.id]) for c in claims if len(figures_of(claims)[c.figure]) > 1]
        for (name, ids), (crit, col) in [(t, c) for c in (("window", "match"), ("run_end", "match_run_end"))
                                          for t in targets]:
            ok = _figure_ok(acc, ids, m, col)
            if not len(ok):
                continue
            y = ok.to_numpy(bool)
            n1, n0 = int(y.sum()), int((~y).sum())
            for k in coefficients:
                x = acc.loc[ok.index, k].to_numpy(float)
                if n1 == 0 or n0 == 0:
                    auc, p = math.nan, math.nan
                else:
                    r = mannwhitneyu(x[y], x[~y], alternative="two-sided")
                    auc, p = float(r.statistic) / (n1 * n0), float(r.pvalue)
                rows.append(dict(claim=name, model=m, criterion=crit, coefficient=k, n_yes=n1, n_no=n0, auc=auc, p_value=p,
                                 median_yes=float(np.median(x[y])) if n1 else math.nan,
                                 median_no=float(np.median(x[~y])) if n0 else math.nan))
    df = pd.DataFrame(rows)
    if len(df):
        df["strength"] = (df["auc"] - 0.5).abs()
        df = df.sort_values(["criterion", "claim", "model", "strength"],
                            ascending=[False, True, True, False]).drop(columns="strength")
    return df.reset_index(drop=True)

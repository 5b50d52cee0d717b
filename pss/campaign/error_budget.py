"""The error budgets a campaign asks for (``error_budget: true`` on a JSBSim study with ``predictor: [file,
full]``): one per elevator of the study, by :func:`pss.jsbsim_bridge.full_model_budget.error_budget`, with
the original model's jump-rule onset taken from the campaign's own onset search (judged against the full
model) rather than searched again. The runner writes them to ``tables/error_budget.{csv,parquet}``; the
report only reads that table (:mod:`pss.report.error_budget`).
"""

from __future__ import annotations

import math

import pandas as pd


def requests(lc, agreement: pd.DataFrame) -> list[dict]:
    """The budgets a run asks for.

    Parameters
    ----------
    lc : the loaded campaign (:class:`~pss.campaign.schema.LoadedCampaign`).
    agreement : the run's agreement table (:func:`pss.campaign.tables.agreement_table`).

    Returns
    -------
    list of dict
        One per (study with ``error_budget``, elevator): study, airplane key, de_deg, da_max_deg, t_end_s
        (the study's window) and native_jump_deg (the campaign's jsbsim_native onset on the da > 0 side, NaN
        where it found no jump; None when the study does not run that check: the budget searches it then).
    """
    out = []
    for study in lc.campaign.studies:
        if not study.error_budget:
            continue
        st = study.settings(lc.campaign.settings)
        for de in study.de_deg:
            nj = None
            if "jsbsim_native_onset_da_deg" in agreement:
                sel = agreement[(agreement["study"] == study.name) & ((agreement["de_deg"] - de).abs() < 1e-9)
                                & (agreement["dr_deg"].abs() < 1e-9) & (agreement["side"] == 1)]
                if len(sel) and "jsbsim_native" in st.checks:
                    v = float(sel["jsbsim_native_onset_da_deg"].iloc[0])
                    nj = v if math.isfinite(v) else math.nan  # NaN: searched, no jump in the range
            out.append(dict(study=study.name, airplane=study.airplane, de_deg=float(de),
                            da_max_deg=float(study.da_range_deg[1]), t_end_s=float(st.window_time_s),
                            native_jump_deg=nj))
    return out


def compute(lc, reqs: list[dict], progress=None) -> pd.DataFrame:
    """The budgets of ``reqs``.

    Parameters
    ----------
    lc : the loaded campaign (its imported airplanes).
    reqs : :func:`requests`.
    progress : called with a line of text at each stage (None: silent).

    Returns
    -------
    pandas.DataFrame
        The budgets stacked: study and airplane name, then the columns of
        :meth:`~pss.jsbsim_bridge.full_model_budget.ErrorBudget.to_frame`.
    """
    from ..jsbsim_bridge.full_model import FullModel
    from ..jsbsim_bridge.full_model_budget import error_budget

    frames, models = [], {}
    try:
        for r in reqs:
            ap = lc.airplanes[r["airplane"]]
            if r["airplane"] not in models:
                models[r["airplane"]] = FullModel.from_airplane(ap)
            b = error_budget(models[r["airplane"]], ap, r["de_deg"], r["da_max_deg"],
                             native_jump_deg=r["native_jump_deg"], t_end=r["t_end_s"], progress=progress)
            df = b.to_frame()
            df.insert(0, "airplane", ap.name)
            df.insert(0, "study", r["study"])
            frames.append(df)
    finally:
        for m in models.values():
            m.close()
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()

"""Thin adapters between the campaign and the predictor's public layer (degrees, DataFrames).

Every predictor call the campaign makes goes through one function here, so that an interface change
is fixed in one place. Simulations and their verdicts are run by :mod:`pss.campaign.jobs`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import api, predictors


# --- predictor ---------------------------------------------------------------------------------------
def _api():
    return api


def branches(ap, de_deg: float, dr_deg: float, da_range_deg, degree: int) -> pd.DataFrame:
    """``pss.branches``: columns branch, basic, da_deg, p, q, r, beta_deg, alpha_deg, stable, attractor."""
    return _api().branches(ap, de_deg=de_deg, dr_deg=dr_deg, da_deg=tuple(da_range_deg), degree=degree).to_frame()


def solve(ap, da_deg: float, de_deg: float, dr_deg: float, degree: int, label: bool = False) -> pd.DataFrame:
    """``pss.solve``: every PSS solution at one control setting (``label``: first a ``branch`` column)."""
    return _api().solve(ap, da_deg=da_deg, de_deg=de_deg, dr_deg=dr_deg, degree=degree, label=label).to_frame()


def critical_controls(ap, de_deg: float, dr_deg: float, da_range_deg, degree: int) -> pd.DataFrame:
    """``pss.critical_controls``: one row per candidate, with (at least) side, basic_fold_da_deg,
    first_other_stable_da_deg, autorotation. Missing columns are added as NaN so the tables keep shape."""
    df = _api().critical_controls(ap, de_deg=de_deg, dr_deg=dr_deg, da_deg=tuple(da_range_deg),
                                  degree=degree).to_frame()
    for col, fill in (("side", np.nan), ("basic_fold_da_deg", np.nan),
                      ("first_other_stable_da_deg", np.nan), ("autorotation", False)):
        if col not in df:
            df[col] = fill
    return df


def cycles(ap, de_deg: float, dr_deg: float, da_range_deg, degree: int) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """``pss.cycles``: (orbits, events, hopf) DataFrames of the families of periodic orbits from every
    Hopf point in the range (memoised per airplane and setting by the predictor, so the critical
    controls of the same setting share the computation)."""
    res = _api().cycles(ap, de_deg=de_deg, dr_deg=dr_deg, da_deg=tuple(da_range_deg), degree=degree)
    return res.orbits, res.events, res.hopf


#: Columns of :func:`full_critical_controls` (degrees as named, rad/s).
FULL_CANDIDATE_COLUMNS = ["side", "basic_fold_da_deg", "first_other_stable_da_deg", "autorotation",
                          "critical_da_deg", "critical_kind", "critical_p", "loss_of_stability_da_deg",
                          "first_other_stable_branch", "n_solutions_at_zero"]


def full_critical_controls(ap, de_deg: float, dr_deg: float, da_range_deg) -> pd.DataFrame:
    """``pss.predictor(ap, model="full").critical_controls``: one row per side, columns
    :data:`FULL_CANDIDATE_COLUMNS` (the full model of the JSBSim aircraft ``ap`` was imported from)."""
    pr = predictors.predictor(ap, model="full")
    rows = pr.critical_controls(np.radians(de_deg), np.radians(dr_deg), tuple(np.radians(da_range_deg)))
    deg = np.degrees
    return pd.DataFrame([{"side": c["side"], "basic_fold_da_deg": deg(c["basic_fold_da"]),
                          "first_other_stable_da_deg": deg(c["first_other_stable_da"]),
                          "autorotation": bool(c["autorotation"]), "critical_da_deg": deg(c["critical_da"]),
                          "critical_kind": c["critical_kind"], "critical_p": c["critical_p"],
                          "loss_of_stability_da_deg": deg(c["loss_of_stability_da"]),
                          "first_other_stable_branch": c["first_other_stable_branch"],
                          "n_solutions_at_zero": c["n_solutions_at_zero"]} for c in rows],
                        columns=FULL_CANDIDATE_COLUMNS)


def critical_boundary(ap, de_range_deg, dr_deg: float) -> pd.DataFrame:
    """``pss.critical_boundary``: columns de_deg, da_deg, p (the (de, da) multiple-solution boundary).

    The boundary is fifth-degree by design; a campaign asking for it with ``degree: 9`` is refused
    when it is loaded (:func:`pss.campaign.schema.load_campaign`)."""
    return _api().critical_boundary(ap, de_deg=tuple(de_range_deg), dr_deg=dr_deg)

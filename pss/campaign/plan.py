"""From a validated campaign to work: the explicit cases, the PSS tables, and the onset searches."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import adapters
from .jobs import airplane_fingerprint, job_key, onset_spec, sim_spec
from .schema import CampaignError, LoadedCampaign, Settings, Study


def _fmt(x: float) -> str:
    s = f"{x:g}".replace("-", "m").replace(".", "p")
    return s


def setting_id(study: str, de: float, dr: float) -> str:
    return f"{study}__de{_fmt(de)}_dr{_fmt(dr)}"


def case_id(study: str, de: float, dr: float, da: float) -> str:
    return re.sub(r"[^A-Za-z0-9_\-]", "_", f"{setting_id(study, de, dr)}_da{_fmt(da)}")


@dataclass
class Case:
    """One explicit control setting simulated by every selected check (one .rrd)."""

    case_id: str
    study: str
    airplane: str
    de_deg: float
    dr_deg: float
    da_deg: float
    pulse_s: float | None
    t_end_s: float
    keys: dict[str, str] = field(default_factory=dict)  # model -> job key


@dataclass
class OnsetSearch:
    study: str
    airplane: str
    de_deg: float
    dr_deg: float
    side: int
    model: str
    key: str
    hint_deg: float | None


@dataclass
class PaperClaim:
    """A study's claim with its role: "fitted" when one of the airplane's calibration targets states the
    same thing (so reproducing it is no independent evidence), else "held_out"."""

    study: str
    index: int          # position in the study's claims (anchor: claim-<study>-<index>)
    kind: str           # "case" or "critical"
    text: str
    role: str
    assumption: str
    da_deg: float | None
    de_deg: float | None
    jump: bool | None
    critical_lo_deg: float | None
    critical_hi_deg: float | None
    onset_s: tuple | None
    airplane_set: str = ""  # the study's airplane_set label ("" when the campaign has none)

    def applies(self, de: float) -> bool:
        return self.de_deg is None or abs(self.de_deg - de) < 1e-9


def fitted_targets(provenance: str) -> set[str]:
    """Names of the calibration targets an airplane file's provenance marks as fitted
    (lines such as ``[met; fitted] A.fold_de0: ...``, written by :mod:`pss.calibrate`)."""
    return set(re.findall(r"\[[^\]]*\bfitted\]\s+([A-Za-z0-9_.\-]+):", provenance or ""))


def paper_claims(lc: LoadedCampaign) -> list[PaperClaim]:
    """Every study's claims with their role; a ``calibrated_by`` name that the airplane's provenance does
    not list as a fitted target is an error (it would silently make a fitted claim look held out)."""
    out = []
    for i, study in enumerate(lc.campaign.studies):
        # an airplane not loaded yet (a jsbsim: source, imported at plan time) has no fitted targets
        fitted = fitted_targets(getattr(lc.airplanes.get(study.airplane), "provenance", ""))
        for k, c in enumerate(study.claims):
            unknown = [n for n in c.calibrated_by if n not in fitted]
            if unknown:
                raise CampaignError(f"{lc.source}: studies[{i}].claims[{k}].calibrated_by: {unknown} not among the "
                                    f"fitted calibration targets of airplane {study.airplane} "
                                    f"({sorted(fitted) or 'none'})")
            lo, hi = c.critical_da_deg if c.critical_da_deg else (None, None)
            out.append(PaperClaim(study.name, k, c.kind, c.text, "fitted" if c.calibrated_by else "held_out",
                                  c.assumption, c.da_deg, c.de_deg, c.jump, lo, hi, c.onset_s,
                                  study.airplane_set or ""))
    return out


def unnamed_fitted_figures(lc: LoadedCampaign) -> list[str]:
    """Notes for fitted time-history targets (``<airplane>.fig<N>``, as a cross-validated pick's provenance lists
    them) that no claim of the airplane's studies names in ``calibrated_by``: the claims about that figure would
    silently count as held out although the airplane was chosen on them."""
    notes = []
    for name in dict.fromkeys(s.airplane for s in lc.campaign.studies if s.claims):
        fitted = fitted_targets(getattr(lc.airplanes.get(name), "provenance", ""))
        named = {n for s in lc.campaign.studies if s.airplane == name for c in s.claims for n in c.calibrated_by}
        for t in sorted(fitted):
            if re.search(r"\.fig\d+$", t) and t not in named:
                notes.append(f"airplane {name} was fitted on {t} (its provenance), but no claim of its studies names "
                             f"it in calibrated_by: its claims about that figure count as held out")
    return notes


@dataclass
class Plan:
    cases: list[Case]
    searches: list[OnsetSearch]
    jobs: list[tuple[str, dict, object]]      # explicit simulations
    search_jobs: list[tuple[str, dict, object]]  # onset searches (driven by the engine)
    candidates: dict[str, pd.DataFrame]  # setting_id -> critical_controls table (with context columns)
    settings: dict[str, Settings]        # study name -> effective settings
    notes: list[str]
    claims: list[PaperClaim] = field(default_factory=list)
    #: setting_id -> the full model's critical controls (one row per side), for studies with predictor: [file, full]
    candidates_full: dict[str, pd.DataFrame] = field(default_factory=dict)


def _sides(da_range) -> list[int]:
    lo, hi = da_range
    return [s for s, ok in ((1, hi > 0), (-1, lo < 0)) if ok]


def candidates_for(lc: LoadedCampaign, study: Study, st: Settings, de: float, dr: float,
                   notes: list[str]) -> pd.DataFrame:
    """The predictor's candidate critical controls, or one placeholder per side if it returns none."""
    ap = lc.airplanes[study.airplane]
    df = adapters.critical_controls(ap, de, dr, study.da_range_deg, st.degree)
    df = df[df["side"].isin(_sides(study.da_range_deg))].reset_index(drop=True)  # scanned sides only
    if len(df):
        return df
    notes.append(f"{study.name} de={de:g} dr={dr:g}: the predictor returned no candidates")
    return pd.DataFrame({"side": _sides(study.da_range_deg), "basic_fold_da_deg": np.nan,
                         "first_other_stable_da_deg": np.nan, "autorotation": False})


def _hint(cands: pd.DataFrame, side: int) -> float | None:
    sub = cands[cands["side"] == side] if "side" in cands else cands
    for col in ("basic_fold_da_deg", "first_other_stable_da_deg"):
        if col in sub:
            vals = pd.to_numeric(sub[col], errors="coerce").abs().dropna()
            if len(vals):
                return float(vals.min())
    return None


#: The candidate columns whose values an onset search scans beside its grid: the basic fold, the first
#: other stable branch, the basic branch's Hopf point and the end of the cycle family born there.
CANDIDATE_COLUMNS = ("basic_fold_da_deg", "first_other_stable_da_deg", "hopf_da_deg", "cycle_da_deg")


def _candidate_values(cands: pd.DataFrame, side: int, cols=CANDIDATE_COLUMNS) -> list[float]:
    sub = cands[cands["side"] == side] if "side" in cands else cands
    vals = []
    for col in cols:
        if col in sub:
            vals += [float(v) for v in pd.to_numeric(sub[col], errors="coerce").abs().dropna()]
    return vals


def build_plan(lc: LoadedCampaign) -> Plan:
    camp = lc.campaign
    claims = paper_claims(lc)  # first: a bad claim fails before the predictor runs
    cases, searches, jobs, sjobs, cands_all, settings, notes = [], [], {}, {}, {}, {}, unnamed_fitted_figures(lc)
    full_all = {}
    for study in camp.studies:
        st = study.settings(camp.settings)
        settings[study.name] = st
        ap = lc.airplanes[study.airplane]
        fp = airplane_fingerprint(ap)
        common = dict(airplane=study.airplane, fingerprint=fp, t_end_s=st.t_end_s,
                      window_s=st.window_time_s, window_bank_deg=st.window_bank_deg,
                      dt_out_s=st.dt_out_s, degree=st.degree, pulse_s=st.input.pulse_s)
        full = "full" in study.predictor

        def refs(model):  # the original JSBSim model is judged against the full model's states
            return "full" if full and model == "jsbsim_native" else "file"
        for de in study.de_deg:
            for dr in study.dr_deg:
                for da in study.cases_da_deg:
                    c = Case(case_id(study.name, de, dr, da), study.name, study.airplane, de, dr, da,
                             st.input.pulse_s, st.t_end_s)
                    for model in st.checks:
                        spec = sim_spec(model=model, da_deg=da, de_deg=de, dr_deg=dr, references=refs(model),
                                        **common)
                        k = job_key(spec)
                        c.keys[model] = k
                        jobs.setdefault(k, (k, spec, ap))
                    cases.append(c)
                if not study.critical:
                    continue
                cands = candidates_for(lc, study, st, de, dr, notes)
                cands = cands.copy()
                cands.insert(0, "candidate", range(len(cands)))
                cands_all[setting_id(study.name, de, dr)] = cands
                if full:
                    full_all[setting_id(study.name, de, dr)] = adapters.full_critical_controls(
                        ap, de, dr, study.da_range_deg)
                lo, hi = study.da_range_deg
                for side in _sides(study.da_range_deg):
                    hint = _hint(cands, side)
                    # scan points beside the grid: the PSS candidates of this side, and the explicit
                    # cases of this side, so that every case is one of its search's own evaluations
                    extra = _candidate_values(cands, side) + [abs(da) for da in study.cases_da_deg
                                                              if da * side > 0]
                    full_extra = _candidate_values(full_all[setting_id(study.name, de, dr)], side,
                                                   ("critical_da_deg", "first_other_stable_da_deg")) if full else []
                    for model in st.checks:
                        # the run judged against the full model also scans the full model's candidates
                        spec = onset_spec(side=side, da_max_deg=hi if side > 0 else -lo,
                                          tol_deg=st.bisection_tol_deg, step_deg=st.scan_step_deg,
                                          extra_deg=extra + (full_extra if refs(model) == "full" else []),
                                          model=model, de_deg=de, dr_deg=dr, references=refs(model), **common)
                        k = job_key(spec)
                        sjobs.setdefault(k, (k, spec, ap))
                        searches.append(OnsetSearch(study.name, study.airplane, de, dr, side, model, k, hint))
    return Plan(cases, searches, list(jobs.values()), list(sjobs.values()), cands_all, settings, notes, claims,
                full_all)

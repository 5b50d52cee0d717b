"""The gravity-dominance flag of each study's setting and side, from runs the campaign already made.

:mod:`pss.gravity_dominance` says the PSS method does not apply where the gravity-free and the
Appendix-A runs of the same input *end* in different places (the weight, not a pseudosteady state,
drives the motion). The onset searches of the two checks evaluate the same |da| grid (the scan and the
PSS candidates), so the flag needs no new simulation: at every |da| both searches ran, below the
aileron where the PSS analysis allows a jump at all (the first other stable branch or the basic fold,
whichever is smaller, minus the agreement tolerance; the whole range when it predicts none), the two
stored runs are compared by :func:`pss.gravity_dominance.end_difference` (or one diverged and the
other did not). Above that aileron a difference may be a jump timed differently in the two models,
which is no gravity dominance. The first |da| where they differ raises the flag.
"""

from __future__ import annotations

import math

from ..gravity_dominance import end_difference
from ..simulators import GRAVITY_PAIR
from .plan import Plan, setting_id
from .store import CaseStore

PAIR = GRAVITY_PAIR  # (without, with) the weight terms


def _runs(res: dict) -> dict[float, dict]:
    return {round(abs(it["spec"]["da_deg"]), 9): it for it in res.get("iterates", [])}


def gravity_flag(store: CaseStore, res_gf: dict | None, res_aa: dict | None, limit_deg: float) -> dict:
    """{gravity_dominated: bool | None, gravity_da_deg: float, gravity_reason: str} of one side."""
    if res_gf is None or res_aa is None:
        return {"gravity_dominated": None, "gravity_da_deg": math.nan,
                "gravity_reason": "needs both the gravity_free and the appendix_a checks"}
    gf, aa = _runs(res_gf), _runs(res_aa)
    common = sorted(d for d in set(gf) & set(aa) if d <= limit_deg + 1e-9)
    for d in common:
        a, b = gf[d], aa[d]
        div_a, div_b = a["status"] == "diverged", b["status"] == "diverged"
        if div_a != div_b:
            why = "gravity-free " + ("diverged" if div_a else "ok") + ", Appendix A " + ("diverged" if div_b else "ok")
        elif div_a:
            continue
        else:
            ha, hb = store.histories(a["key"]).get("case"), store.histories(b["key"]).get("case")
            if ha is None or hb is None:
                continue
            differs, why = end_difference(ha, hb)
            if not differs:
                continue
        return {"gravity_dominated": True, "gravity_da_deg": d,
                "gravity_reason": f"at |da| = {d:g} deg, below the PSS jump region ({limit_deg:.2f} deg), the "
                                  f"gravity-free and Appendix-A runs end apart: {why}; the PSS method does not "
                                  "apply here"}
    if not common:
        return {"gravity_dominated": None, "gravity_da_deg": math.nan,
                "gravity_reason": f"no |da| below {limit_deg:.2f} deg run by both checks"}
    return {"gravity_dominated": False, "gravity_da_deg": math.nan,
            "gravity_reason": f"the gravity-free and Appendix-A runs end together at every |da| up to "
                              f"{max(common):g} deg ({len(common)} values)"}


def limit_deg(fold: float, multi: float, auto: bool, da_max: float, tol: float) -> float:
    """Largest |da| at which the PSS analysis allows no jump (the comparison's upper end)."""
    vals = [abs(v) for v in ((0.0 if auto else multi), fold) if math.isfinite(v)]
    return (min(vals) - tol) if vals else da_max


def search_results(plan: Plan, store: CaseStore) -> dict:
    """(setting_id, side, model) -> the onset search's result."""
    return {(setting_id(s.study, s.de_deg, s.dr_deg), s.side, s.model): store.get(s.key)["result"]
            for s in plan.searches}

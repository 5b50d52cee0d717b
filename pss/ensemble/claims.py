"""The paper's time-history claims of one airplane (pss.validation.paper_cases.CASES) run on one member.

A claim is one case of Figs. 1, 3, 5, 7, 9, 12 with a verdict in the text (``paper_jumped``). A member
reproduces it when the verdict (:func:`pss.core.simulate.jump.verdict`) equals the paper's: "jump" means a jump
inside the manoeuvre window (the whole run). A figure-level claim
(``fig3``) is reproduced when every case of the figure is. The per-case columns of the members table:

``<case>__<model>__jump`` (bool, jump inside the window), ``__jumped`` (a jump anywhere in the run),
``__onset_s``, ``__match`` (bool, ``jump == paper``), ``__verdict`` (the outcome's name).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..core.model.airplane import Airplane
from ..core.model.inputs import Schedule
from ..core.simulate.jump import EXTEND, Outcome, References, Verdict, Window, verdict
from ..simulation import judged, simulate_batch
from ..simulators import BATCHABLE
from ..validation.paper_cases import CASES, PaperCase

SIM_MODELS = BATCHABLE  # the claims run in batches


@dataclass(frozen=True)
class Claim:
    case: PaperCase

    @property
    def id(self) -> str:
        return self.case.case

    @property
    def figure(self) -> str:
        return f"fig{self.case.figure}"

    @property
    def paper_jump(self) -> bool:
        return bool(self.case.paper_jumped)

    def schedule(self) -> Schedule:
        return Schedule.from_deg(self.case.da_deg, self.case.de_deg, 0.0, self.case.pulse_s)

    def with_pulse(self, pulse_s: float) -> "Claim":
        return Claim(replace(self.case, pulse_s=pulse_s, case=f"{self.case.case}_pulse{pulse_s:g}s"))


def claims_for(airplane: str) -> list[Claim]:
    """Every case of the airplane with a verdict in the paper's text, in the paper's order."""
    return [Claim(c) for c in CASES if c.airplane == airplane and c.paper_jumped is not None]


def figures_of(claims) -> dict:
    """{figure: [claim ids]} in order."""
    out: dict = {}
    for c in claims:
        out.setdefault(c.figure, []).append(c.id)
    return out


def _verdict_columns(prefix: str, v: Verdict, paper_jump: bool) -> dict:
    return {f"{prefix}__jump": v.in_window, f"{prefix}__jumped": v.jumped,
            f"{prefix}__onset_s": float(v.onset_s), f"{prefix}__match": v.in_window == paper_jump,
            f"{prefix}__verdict": v.verdict}


def _judged_batch(ap: Airplane, scheds, t_end: float, model: str) -> list[Verdict]:
    """The one verdict on each run of a batch (the requested run is the window, the predictor's
    references); the unresolved runs run again together, up to EXTEND times as long (the rule of
    :func:`pss.core.simulate.jump.extend_until_resolved`, batched)."""
    refs, window = References(ap), Window(float(t_end))
    br = simulate_batch(ap, scheds, t_end=t_end, model=model)
    vs = [verdict(br.trajectories.case(k), s, window, refs) for k, s in enumerate(scheds)]
    for f in range(2, EXTEND + 1):
        todo = [k for k, v in enumerate(vs) if v.outcome is Outcome.UNRESOLVED]
        if not todo:
            break
        longer = simulate_batch(ap, [scheds[k] for k in todo], t_end=f * t_end, model=model)
        for j, k in enumerate(todo):
            vs[k] = verdict(longer.trajectories.case(j), scheds[k], window, refs)
    return vs


def run_claims(ap: Airplane, claims, models=SIM_MODELS, t_end: float = 10.0) -> dict:
    """All claims on one member with the batched integrator (one batch per model); verdict columns."""
    out = {}
    scheds = [c.schedule() for c in claims]
    for m in models:
        for c, v in zip(claims, _judged_batch(ap, scheds, t_end, m)):
            out.update(_verdict_columns(f"{c.id}__{m}", v, c.paper_jump))
    return out


def run_claims_jsbsim(ap: Airplane, claims, t_end: float = 10.0) -> dict:
    """The same claims in JSBSim (one run at a time: JSBSim is not batched)."""
    out = {}
    for c in claims:
        _, v = judged(ap, c.schedule(), t_end, "jsbsim")
        out.update(_verdict_columns(f"{c.id}__jsbsim", v, c.paper_jump))
    return out


def nan_columns(claims, models) -> dict:
    """The verdict columns of a member that was not simulated (rejected, or outside the JSBSim subsample)."""
    out = {}
    for c in claims:
        for m in models:
            p = f"{c.id}__{m}"
            out.update({f"{p}__jump": None, f"{p}__jumped": None, f"{p}__onset_s": math.nan, f"{p}__match": None})
    return out


#: Aileron grid (deg) and elevator (deg) of the simulated critical aileron per airplane: the paper's
#: figure-level critical value (A Fig. 3 ~5, B Fig. 5 4-5 at de = 2, C Fig. 7 ~24, D none below 56).
CRITICAL_GRID = {"A": (0.0, tuple(x / 4 for x in range(8, 41))),        # 2..10 deg by 0.25
                 "B": (2.0, tuple(x / 4 for x in range(4, 41))),        # 1..10 deg by 0.25
                 "C": (0.0, tuple(float(x) for x in range(10, 41))),    # 10..40 deg by 1
                 "D": (0.0, tuple(2.5 * x for x in range(4, 25)))}      # 10..60 deg by 2.5


def simulated_critical(ap: Airplane, airplane: str, model: str = "appendix_a", t_end: float = 10.0) -> float:
    """Smallest aileron of :data:`CRITICAL_GRID` whose constant-aileron run jumps inside the window (deg; NaN if
    none): the time-history critical aileron at the grid's resolution, batched (one batch per member)."""
    de, grid = CRITICAL_GRID[airplane]
    scheds = [Schedule.from_deg(da, de, 0.0, None) for da in grid]
    for da, v in zip(grid, _judged_batch(ap, scheds, t_end, model)):
        if v.in_window:
            return float(da)
    return math.nan

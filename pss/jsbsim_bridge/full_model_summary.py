"""The full model's PSS of one imported JSBSim airplane, as text: the entry of ``pss full-model``.

:func:`run_full_model` loads an imported airplane file, builds its full-model predictor
(:class:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor`: JSBSim's own forces and moments,
seeded from the file's solutions and a multi-start) and prints, per elevator:

1. the construction checks (the trim as a root of the equations, the Jacobian at trim beside the file's
   derivatives);
2. every traced branch (basic or not, its aileron and roll-rate extent, how much of it is stable, how
   its ends stopped);
3. the folds (and corners) and Hopf points;
4. the critical controls of each side (basic fold, loss of stability, first other stable state).

Degrees at this edge (names say so), rad/s for rates.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import TextIO

import numpy as np
import pandas as pd

from ..airplane_file import load_airplane
from ..core.errors import NotSupported, PssError
from .full_model_predictor import FullModelPredictor


@dataclass(frozen=True)
class FullModelSummary:
    """What :func:`run_full_model` printed, as tables (degrees as named, rad/s).

    Attributes: ``checks`` the construction checks' text; ``branches`` one row per traced branch and
    elevator; ``bifurcations`` folds, corners and Hopf points; ``critical`` one row per side and elevator;
    ``text`` all of it as printed.
    """

    checks: str
    branches: pd.DataFrame
    bifurcations: pd.DataFrame
    critical: pd.DataFrame
    text: str


def _branch_rows(pr: FullModelPredictor, de: float, rng: tuple[float, float]) -> pd.DataFrame:
    fb = pr.branches(de, 0.0, rng)
    rows = []
    for i, b in enumerate(fb.traced.branches):
        segs = [s for s, (bi, _, _) in enumerate(fb.curve.segments) if bi == i]
        names = sorted({fb.labels[s] for s in segs if s in fb.labels})
        rows.append(dict(de_deg=math.degrees(de), branch=i, labels=",".join(names), basic=b.basic,
                         da_min_deg=math.degrees(b.da.min()), da_max_deg=math.degrees(b.da.max()),
                         p_min=float(b.x[:, 0].min()), p_max=float(b.x[:, 0].max()),
                         stable_fraction=float(np.mean(b.stable)), ends="/".join(b.ends), points=len(b.da)))
    return pd.DataFrame(rows)


def run_full_model(path, de_deg=0.0, da_deg=(0.0, 45.0), *, multistart: bool = True,
                   out: TextIO | None = sys.stdout) -> FullModelSummary:
    """Print the full model's construction checks, branches, folds/Hopf points and critical controls.

    Parameters
    ----------
    path : an airplane file imported from JSBSim (``pss import-jsbsim``).
    de_deg : elevator (deg from trim), one value or several.
    da_deg : (low, high) aileron range (deg); each side of 0 it holds gets its critical controls.
    multistart : also seed the continuation from a grid over the box of states (slower, misses less).
    out : where to print (None: nothing).

    Returns
    -------
    FullModelSummary

    Raises
    ------
    PssError
        A bad range, or an airplane that was not imported from JSBSim (:class:`NotSupported`).
    """
    lo_deg, hi_deg = (float(v) for v in da_deg)
    if not lo_deg < hi_deg:
        raise PssError(f"full-model: the aileron range must be low:high with low < high, got {lo_deg:g}:{hi_deg:g}")
    des = [float(v) for v in np.atleast_1d(np.asarray(de_deg, float))]
    ap = load_airplane(path)
    if "jsbsim-source: " not in (getattr(ap, "provenance", "") or ""):
        raise NotSupported(f"{path}: the full model needs an airplane imported from JSBSim (pss import-jsbsim); "
                           "this file has no 'jsbsim-source:' line in its provenance")
    pr = FullModelPredictor.from_airplane(ap, multistart=multistart)
    rng = (math.radians(lo_deg), math.radians(hi_deg))
    lines = [f"{ap.name}: full model of {pr.model.adapter.aircraft} at {pr.model.altitude_ft:g} ft, "
             f"Mach {pr.model.mach:g} (JSBSim's own forces and moments)", "", "construction checks",
             pr.checks.to_text()]
    branch_frames, bif_frames, crit_rows = [], [], []
    for de_v in des:
        de = math.radians(de_v)
        br = _branch_rows(pr, de, rng)
        bif = pr.trace(de, 0.0, rng).bifurcation_frame()
        if len(bif):
            bif.insert(0, "de_deg", de_v)
        crit = [dict(de_deg=de_v, **{k: v for k, v in c.to_dict().items() if k not in ("de_deg", "dr_deg")},
                     first_other_stable_branch=c.branch_other_stable)
                for c in pr.critical_controls(de, 0.0, rng)]
        branch_frames.append(br)
        bif_frames.append(bif)
        crit_rows += crit
        with pd.option_context("display.width", 160, "display.max_columns", 20, "display.float_format", "{:.4g}".format):
            lines += ["", f"de = {de_v:g} deg: branches for da in [{lo_deg:g}, {hi_deg:g}] deg",
                      br.drop(columns="de_deg").to_string(index=False) if len(br) else "(none)",
                      "", "folds and Hopf points",
                      bif.drop(columns="de_deg").to_string(index=False) if len(bif) else "(none)",
                      "", "critical controls (deg)",
                      pd.DataFrame(crit).drop(columns="de_deg").to_string(index=False) if crit else "(none)"]
    text = "\n".join(lines)
    if out is not None:
        print(text, file=out)
    cat = [f for f in bif_frames if len(f)]
    return FullModelSummary(pr.checks.to_text(), pd.concat(branch_frames, ignore_index=True),
                            pd.concat(cat, ignore_index=True) if cat else pd.DataFrame(),
                            pd.DataFrame(crit_rows), text)

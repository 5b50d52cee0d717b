"""How the paper cases' jump verdicts move when each number of the jump rule is halved and doubled.

``python -m pss.validation.detector_sensitivity [--jsbsim] [--out FILE.csv]``

Every explicit time history of the paper (:data:`pss.validation.paper_cases.CASES`) is simulated
once per model (Appendix A and gravity-free; JSBSim with ``--jsbsim``), then judged by
:func:`pss.core.simulate.jump.verdict` with the rule's defaults and with each of ``leave``, ``arrive``,
``envelope``, ``dwell`` and ``average_s`` halved and doubled (the others at their defaults). The
window is the one :func:`pss.validation.paper_cases.run_cases` uses (360 deg of bank for Fig. 9,
the plotted run otherwise). The table has one row per (case, model): the default verdict and, per
variant, the verdict where it differs ("." where it does not); then one line per variant: how
many verdicts moved and how many agree with the paper's claim (``paper_jumped``).

It also prints the evidence for ``ENVELOPE``: the largest averaged and raw distance from the basic
reference in Appendix-A runs of each airplane at half the paper's critical aileron (clearly
sub-critical by the paper's own numbers), after the response first came within ``LEAVE`` of it.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from rich.progress import Progress

from ..airplane_file import builtin_names, load_airplane
from ..core import predictor
from ..core.simulate import jump
from ..core.model.inputs import Schedule
from ..core.simulate.integrate import integrate
from ..paths import atomic_write
from ..simulation import run
from ..simulators import BATCHABLE
from . import paper_cases

PARAMS = ("leave", "arrive", "envelope", "dwell", "average_s")
DEFAULTS = {"leave": jump.LEAVE, "arrive": jump.ARRIVE, "envelope": jump.ENVELOPE,
            "dwell": jump.DWELL, "average_s": jump.AVERAGE_S}
SHORT = {"jump": "J", "jump_after_window": "A", "no_jump": "N", "unresolved": "U"}


def variants() -> list[tuple[str, dict]]:
    """("default", {}) and ("leave x0.5", {"leave": 0.5}), ... for every number of the rule."""
    out = [("default", {})]
    for k in PARAMS:
        for f in (0.5, 2.0):
            out.append((f"{k} x{f:g}", {k: DEFAULTS[k] * f}))
    return out


def _runs(models, progress=None):
    out = []
    for c in paper_cases.available():
        ap = load_airplane(c.airplane)
        sched = Schedule.from_deg(c.da_deg, c.de_deg, 0.0, c.pulse_s)
        for m in models:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                tr = run(ap, sched, c.t_end, m).trajectory
            out.append((c, m, ap, sched, tr))
            if progress:
                progress()
    return out


def table(models=BATCHABLE, progress=None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(per-case table, per-variant summary) as described in the module docstring."""
    rows = []
    vs = variants()
    for c, m, ap, sched, tr in _runs(models, progress):
        row = {"case": c.case, "model": m, "paper_jumped": c.paper_jumped}
        refs = jump.References(ap, name_branches=False)
        window = jump.Window(None, 360.0 if c.figure == 9 else None)
        for name, kw in vs:
            r = jump.verdict(tr, sched, window, refs, jump.Rule(**kw))
            row[name] = r.verdict
            if name == "default":
                row["onset_s"] = r.onset_s
        rows.append(row)
    df = pd.DataFrame(rows)
    summ = []
    known = df["paper_jumped"].notna()
    for name, _ in vs:
        moved = int((df[name] != df["default"]).sum())
        agree = int(((df[name] == "jump") == df["paper_jumped"].astype(bool))[known].sum())
        summ.append({"variant": name, "verdicts_moved": moved, "agree_with_paper": agree,
                     "claims": int(known.sum())})
    return df, pd.DataFrame(summ)


def envelope_evidence() -> pd.DataFrame:
    """Largest distances from the basic reference (scaled units) of Appendix-A runs at half the
    paper's critical aileron (the middle of the range the text allows), per critical claim of the
    paper campaign (:func:`paper_cases.critical_claims`)."""
    rows = []
    have = set(builtin_names())
    for c in paper_cases.critical_claims():
        if c.airplane not in have:
            continue
        ap = load_airplane(c.airplane)
        da = 0.5 * c.paper_da_crit_deg
        sched = Schedule.from_deg(da, c.de_deg)
        tr = integrate(ap, sched, 10.0, "appendix_a")
        r = jump.verdict(tr, sched, jump.Window(), jump.References(ap, name_branches=False))

        # after the first capture (the initial transient from trim to the new basic state is
        # not what the envelope bounds)
        cap = np.flatnonzero(r.distance < jump.LEAVE)
        k0 = int(cap[0]) if cap.size else r.distance.size
        d = r.distance[k0:][np.isfinite(r.distance[k0:])]
        b = predictor.basic_state(ap, math.radians(da), math.radians(c.de_deg), 0.0, 9)
        raw = (jump.scaled_distance(tr.x[0, k0:], tr.x[3, k0:], tr.x[4, k0:], (b[0], b[3], b[4]))
               if b is not None and k0 < tr.t.size else np.full(1, np.nan))
        rows.append({"airplane": c.airplane, "de_deg": c.de_deg, "da_deg": da,
                     "max_averaged_distance": float(d.max()) if d.size else math.nan,
                     "max_raw_distance": float(np.max(raw)), "captured_s": float(tr.t[min(k0, tr.t.size - 1)]),
                     "verdict": r.verdict})
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pss.validation.detector_sensitivity",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--jsbsim", action="store_true", help="also judge JSBSim runs (slow)")
    ap.add_argument("--out", help="write the per-case table to this CSV file")
    args = ap.parse_args(argv)
    models = BATCHABLE + (("jsbsim",) if args.jsbsim else ())

    with Progress(transient=True) as bar:
        task = bar.add_task("paper cases", total=len(paper_cases.available()) * len(models))
        df, summ = table(models, progress=lambda: bar.advance(task))
    show = df.copy()
    for name, _ in variants():
        if name == "default":
            continue
        show[name] = np.where(df[name] == df["default"], ".", df[name].map(SHORT))
    show["default"] = df["default"].map(SHORT)
    show["paper"] = df["paper_jumped"].map({True: "J", False: "N"}).fillna("-")
    cols = ["case", "model", "paper", "default"] + [n for n, _ in variants() if n != "default"]
    with pd.option_context("display.width", 250, "display.max_columns", 50):
        print("verdicts: J jump (in the window), A jump after the window, N no jump, U unresolved at the "
              "run's end (not extended here); '.' = as default")
        print(show[cols].to_string(index=False))
        print()
        print(summ.to_string(index=False))
        print()
        print("ENVELOPE evidence: Appendix-A runs at half the paper's critical aileron")
        print(envelope_evidence().to_string(index=False, float_format="{:.2f}".format))
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(out, lambda tmp: df.to_csv(tmp, index=False))
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

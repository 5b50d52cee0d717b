"""Benchmark: every PSS branch of a JSBSim aircraft's full model for one (aircraft, condition, de), beside
the extracted file's.

Side by side, in one process, CPU time (``time.process_time``: the machine is shared), min over
``--repeats``, each repeat cold (a new predictor, so nothing is memoised):

- full model: :meth:`pss.jsbsim_bridge.full_model_predictor.FullModelPredictor.trace` over the da
  range: seeds from the trim, from the extracted file's branches and from the box multi-start,
  pseudo-arclength continuation with JSBSim as the evaluator, folds and Hopf points located and
  verified. The FGFDMExec is built once, outside the timing (one per process, reused);
- extracted file: :func:`pss.core.appendix_b.predictor.branches` (degree 9, the same equations with the q r term)
  on the imported Appendix-B file, from a cold memo.

The aircraft is imported in the run (``import_jsbsim(AIRCRAFT, ALT, MACH, step_checks=False)``, the
shipped adapter, whose authority extension for the f16 removes the aileron stop, flagged there as an experiment).
Printed: CPU seconds of each, their ratio, the number of JSBSim evaluations (and CPU per evaluation),
branches, folds and Hopf points found by each, and the full model's basic fold / loss of stability.

Measured 2026-12-22 on the shared 2-core machine (load 12-18), min of 2 cold runs, CPU s:

    aircraft, de, da range        full model   evaluations   extracted file   ratio
    f16, de -2, 0 .. 45 deg          2.37         20813          0.363          6.5
    f16, de  0, 0 .. 45 deg          2.08         15751          0.376          5.5
    f16, de +2, 0 .. 45 deg          1.76         13480          0.415          4.2

(``python benchmarks/bench_full_model.py --repeats 2 --de=D``). The import takes 0.12-0.13 s of CPU
(0.5-0.6 s wall) and 1.2-1.4 s with its step checks; the full model's FGFDMExec load and trim 0.02 s.
The full model's time includes its seeds from the extracted file (about 0.4 s of Appendix-B tracing).
Against main before the continuation kept its Jacobians (same machine, alternating runs, de 0, min of
2 cold runs each, three pairs): 1.87-1.95 s against 2.01-2.10 s, a ratio of 0.93; the folds agree to
1e-9 deg. Earlier figures (load 11-13): 2.61 / 1.98 / 1.93 s, f15 (stop removed, 0 .. 70 deg) 2.63 s
with the f15 and ``--adapter`` a copy of the shipped one with ``experiment: extend_authority:
[fcs/left-aileron-pos-rad]``.

Run:  python benchmarks/bench_full_model.py [--aircraft f16] [--altitude-ft 20000] [--mach 1.2] [--de 0]
      [--range 45] [--repeats 3] [--adapter FILE]
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from pss.core.appendix_b import predictor as B
from pss.jsbsim_bridge.full_model import FullModel
from pss.jsbsim_bridge.full_model_predictor import FullModelPredictor
from pss.jsbsim_bridge.importer import import_jsbsim


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--aircraft", default="f16")
    ap_.add_argument("--adapter", default=None)
    ap_.add_argument("--altitude-ft", type=float, default=20000.0)
    ap_.add_argument("--mach", type=float, default=1.2)
    ap_.add_argument("--de", type=float, default=0.0, help="elevator, deg")
    ap_.add_argument("--range", type=float, default=45.0, help="da from 0 to this, deg")
    ap_.add_argument("--repeats", type=int, default=3)
    args = ap_.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench-full-model-"))
    t_imp = {}
    for checks in (False, True):  # the import alone, and with its step checks (as the jump map imports)
        c0 = time.process_time()
        res = import_jsbsim(args.aircraft, args.altitude_ft, args.mach, adapter=args.adapter,
                            out=tmp / f"ap{int(checks)}.yaml", step_checks=checks)
        t_imp[checks] = time.process_time() - c0
    ap = res.airplane
    de, rng = math.radians(args.de), (0.0, math.radians(args.range))
    c0 = time.process_time()
    model = FullModel.from_import(res)
    t_build = time.process_time() - c0
    t_full, t_ext = [], []
    for _ in range(args.repeats):
        pr = FullModelPredictor(model, extracted=ap)
        B._trace.cache_clear()  # its extracted-file seeds start cold too
        B._search_region.cache_clear()
        t0 = time.process_time()
        bs = pr.trace(de, 0.0, rng)
        crit = pr.critical_controls(de, 0.0, rng)[0]  # from the memoised branch set: no new evaluations
        t_full.append(time.process_time() - t0)
        B._trace.cache_clear()  # the Appendix-B curve's memos (functools.lru_cache): a cold run
        B._search_region.cache_clear()
        t0 = time.process_time()
        eb = B.branches(ap, de, 0.0, rng, 9)
        t_ext.append(time.process_time() - t0)
    tf, te = min(t_full), min(t_ext)
    n_ext = len(np.unique(eb.points["segment"])) if len(eb.points["segment"]) else 0
    print(f"{args.aircraft} {args.altitude_ft:g} ft, Mach {args.mach:g}, de {args.de:g} deg, da 0 .. {args.range:g} deg "
          f"(min of {args.repeats} cold runs, CPU s)")
    print(f"  full model      {tf:7.3f} s  {bs.n_evaluations} JSBSim evaluations "
          f"({1e3 * tf / max(bs.n_evaluations, 1):.3f} ms each, all included); {len(bs.branches)} branches, "
          f"{len(bs.folds)} folds/corners, {len(bs.hopf)} Hopf points; seeds {bs.seeds}")
    print(f"  extracted file  {te:7.3f} s  {n_ext} segments, {len(eb.folds['da'])} folds, {len(eb.hopf['da'])} Hopf points")
    print(f"  ratio full / extracted: {tf / te:.2f}")
    print(f"  import {t_imp[False]:.2f} s CPU ({t_imp[True]:.2f} s with its step checks); the full model's "
          f"FGFDMExec load and trim {t_build:.2f} s")
    print(f"  full model critical: {crit.critical_kind} at {math.degrees(crit.da_critical):.3f} deg "
          f"(basic fold {math.degrees(crit.da_fold):.3f} deg, loss of stability "
          f"{math.degrees(crit.da_loss_of_stability):.3f} deg), first other stable {math.degrees(crit.da_other_stable):.3f} deg")


if __name__ == "__main__":
    main()

"""Benchmark: trace every PSS branch of a nonlinear-in-alpha airplane for one (de, dr) over a da range.

Side by side, in one run:
- pss: :func:`pss.core.appendix_b.predictor.branches` (every real root in p of each row alpha = const, an
  exact polynomial; rows joined into lines and bisected where the root matching needs it; folds
  and Hopf points Newton-refined on the exact system), from a cold cache;
- plain: what a user would write: ``scipy.optimize.fsolve`` on the five equations (A1)-(A5)
  (q r term included), natural-parameter continuation in da with a warm start from the previous
  solution, in both directions, started from the trim solution and from a few seeds
  (p = +/-1, +/-2, +/-3 rad/s, dalpha in {0, -0.2} rad, at the ends and the middle of the range).
  A run stops where fsolve fails or the solution jumps (> 0.05 in any state, a fold passed).

Counted for each: distinct branches (segments of the Appendix B curve between folds) on which
solutions were found, folds in the range (plain: a continuation that stopped within two steps of
a fold of the traced curve), and the coverage: the fraction of all known solutions on the 0.25 deg
da grid that each approach found. Known solutions: the union of both approaches' solutions on the
grid (appendix_b.solve_grid over the grid, and every fsolve point), each checked to satisfy all
five equations, so either approach can show a solution the other missed.

Before/after, in the same run: previous implementations (git commits ``--baseline``, comma
separated, via ``git archive`` into a temp dir; default: eadec1c, the fixed box |p| <= 6, and
734822e, the 2-D grid over the derived region) and this worktree's, each timed cold in a fresh
process (CPU time, ``time.process_time``: the machine is shared), interleaved, min over
``--repeats``; each reports the folds, Hopf points and the largest |p| of its branch points.

``--f16`` adds JSBSim's f16 at 20,000 ft, Mach 1.2, imported in the run (``pss import-jsbsim f16
--altitude-ft 20000 --mach 1.2 --no-step-check --out TMP/f16.yaml``, about 1-2 s) for de = -2, 0, 2 deg.

Run:  python benchmarks/bench_appendix_b.py [AIRPLANE_FILE ...] [--range DEG] [--repeats 3] [--f16]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.optimize import fsolve

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.appendix_a import rates5

DEFAULT = Path(__file__).resolve().parents[1] / "tests" / "data" / "nonlinear_fighter.yaml"
ROOT = Path(__file__).resolve().parents[1]
BASELINE = "eadec1c,734822e"

CHILD = r"""
import json, math, sys, time, warnings
warnings.simplefilter("ignore")
import numpy as np
from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
ap = load_airplane(sys.argv[1])
rng, de = float(sys.argv[2]), math.radians(float(sys.argv[3]))
t0 = time.process_time()
bs = B.branches(ap, de, 0.0, (-math.radians(rng), math.radians(rng)), 9)
t = time.process_time() - t0
import pss
print(json.dumps(dict(src=pss.__file__, cpu=t, folds=len(bs.folds["da"]), hopf=len(bs.hopf["da"]),
                      pmax=float(np.max(np.abs(bs.points["p"]))) if len(bs.points["p"]) else 0.0,
                      corners=len(getattr(bs.curve, "corners", [])),
                      fold_eig=[float(v) for v in bs.folds["min_abs_eig"]])))
"""


def before_after(airplane, rng, de, baselines, repeats):
    """Cold CPU time of appendix_b.branches, previous (git baselines) vs now, fresh processes."""
    res = {b: [] for b in baselines}
    res["now"] = []
    with tempfile.TemporaryDirectory() as tmp:
        paths = {}
        for b in baselines:
            d = Path(tmp) / b
            d.mkdir()
            arch = subprocess.run(["git", "-C", str(ROOT), "archive", b, "pss"], capture_output=True,
                                  check=True).stdout
            subprocess.run(["tar", "-x", "-C", str(d)], input=arch, check=True)
            paths[b] = str(d)
        paths["now"] = str(ROOT)
        for _ in range(repeats):
            for side, path in paths.items():
                env = dict(os.environ, PYTHONPATH=path)
                out = subprocess.run([sys.executable, "-c", CHILD, str(Path(airplane).resolve()), str(rng), str(de)],
                                     env=env, capture_output=True, text=True, check=True,
                                     cwd=path)  # python -c puts the cwd first on sys.path
                r = json.loads(out.stdout.strip().splitlines()[-1])
                assert r["src"].startswith(str(path)), (side, r["src"])  # the intended pss was timed
                res[side].append(r)
    return {k: min(v, key=lambda r: r["cpu"]) for k, v in res.items()}


def plain(ap, das, de, dr):
    """Natural-parameter continuation with fsolve; returns the list of runs [(i_da, x), ...]."""
    def f(x, da):
        return np.array(rates5(ap, *x, da, de, dr, 1.0))

    seeds = [np.zeros(5)]
    for p in (1.0, -1.0, 2.0, -2.0, 3.0, -3.0):
        for a in (0.0, -0.2):
            seeds.append(np.array([p, 0.0, 0.0, a, 0.0]))
    n = len(das)
    runs = []
    for seed in seeds:
        for start in (0, n // 2, n - 1):
            for step in (+1, -1):
                x, info, ok, _ = fsolve(f, seed, args=(das[start],), full_output=True, xtol=1e-13)
                if ok != 1:
                    continue
                run = [(start, x)]
                i = start + step
                while 0 <= i < n:
                    xn, info, ok, _ = fsolve(f, x, args=(das[i],), full_output=True, xtol=1e-13)
                    if ok != 1 or np.max(np.abs(xn - x)) > 0.05:
                        break
                    run.append((i, xn))
                    x = xn
                    i += step
                runs.append(run)
    return runs


def compare(airplane, args, baselines):
    ba = before_after(airplane, args.range, args.de, baselines, args.repeats)
    ap = load_airplane(airplane)
    print(f"\n== {ap.name} ({airplane}), de = {args.de} deg, dr = 0, da in +/-{args.range} deg")
    print(f"before/after (cold, fresh process, CPU s, min of {args.repeats}), appendix_b.branches:")
    print(f"{'side':<28}{'cpu s':>8}{'folds':>7}{'hopf':>6}{'corners':>9}{'max |p|':>9}  folds' smallest |eig| (max)")
    for k in list(baselines) + ["now"]:
        r = ba[k]
        name = "now (this worktree)" if k == "now" else f"previous ({k})"
        print(f"{name:<28}{r['cpu']:>8.3f}{r['folds']:>7}{r['hopf']:>6}{r['corners']:>9}{r['pmax']:>9.2f}"
              f"  {max(r['fold_eig'], default=0.0):.2e}")
    for k in baselines:
        print(f"ratio previous ({k}) / now: {ba[k]['cpu'] / ba['now']['cpu']:.1f}")
    lo, hi = -math.radians(args.range), math.radians(args.range)
    de, dr = math.radians(args.de), 0.0
    das = np.radians(np.arange(-args.range, args.range + 1e-9, 0.25))

    B._trace.cache_clear()
    t0 = time.process_time()
    bs = B.branches(ap, de, dr, (lo, hi), 9)
    t_pss = time.process_time() - t0
    segs_pss = set(int(s) for s in np.unique(bs.points["segment"]))
    folds = bs.folds["da"]

    t0 = time.process_time()
    runs = plain(ap, das, de, dr)
    t_plain = time.process_time() - t0

    # known solutions on the grid (not timed): the union of both, each checked against the equations
    t0 = time.process_time()
    g = B.solve_grid(ap, das, np.array([de]), dr, 9)
    t_grid = time.process_time() - t0
    truth = []  # (i_da, x, found by pss, found by plain, segment)
    for i, sols in enumerate(B._crossings_many(B.trace(ap, de, dr, 9), das)):
        for s_ in sols:
            x = s_["x"]
            assert B.scaled_residual(ap, x, float(das[i]), de, dr) < 1e-10
            truth.append([i, x, True, False, s_["segment"]])
    assert len(truth) == len(g["p"])  # solve_grid: the same solutions
    ends = []
    for run in runs:
        for i, x in run:
            hit = [t for t in truth if t[0] == i and np.max(np.abs(t[1] - x)) < 1e-6]
            if hit:
                hit[0][3] = True
            elif B.scaled_residual(ap, x, float(das[i]), de, dr) < 1e-8:
                truth.append([i, x, False, True, -1])  # a solution appendix_b did not report
        ends.append(das[run[-1][0]])
    step = das[1] - das[0]
    folds_plain = sum(any(abs(e - fda) <= 2 * step for e in ends) for fda in folds)
    covered_pss = sum(t[2] for t in truth)
    found_plain = [t for t in truth if t[3]]
    missed_by_pss = [t for t in truth if not t[2]]
    pmax, alo, ahi = B.search_region(ap, de, dr, 9, max(abs(lo), abs(hi)))
    in_alpha = [t for t in truth if alo <= t[1][3] <= ahi]
    print(f"plain alternative (same process, CPU s); alpha range searched {np.degrees(ap.alpha0 + alo):.0f}.."
          f"{np.degrees(ap.alpha0 + ahi):.0f} deg, every real p; reference frozen Fujiwara bound "
          f"p_max = {pmax:.2f} rad/s (largest |p| of a grid solution: "
          f"{max((abs(t[1][0]) for t in truth), default=0.0):.2f})")
    print(f"{'method':<34}{'cpu s':>9}{'branches':>10}{'folds':>7}{'coverage':>10}")
    print(f"{'appendix_b.branches (row roots)':<34}{t_pss:>9.3f}{len(segs_pss):>10}{len(folds):>7}"
          f"{covered_pss / max(len(truth), 1):>10.1%}")
    segs_plain = {t[4] for t in truth if t[3] and t[4] >= 0}
    print(f"{'fsolve continuation (' + str(len(runs)) + ' runs)':<34}{t_plain:>9.3f}{len(segs_plain):>10}"
          f"{folds_plain:>7}{len(found_plain) / max(len(truth), 1):>10.1%}")
    print(f"ratio plain / pss time: {t_plain / t_pss:.1f}; appendix_b.solve_grid over the {len(das)} da values "
          f"(same traced curve, cached): {t_grid:.3f} s; grid solutions (ground truth): {len(truth)} "
          f"({len(missed_by_pss)} found only by fsolve"
          + (f", at |p| up to {max(abs(t[1][0]) for t in missed_by_pss):.2f} rad/s" if missed_by_pss else "")
          + f"; {len(truth) - len(in_alpha)} outside the alpha range); folds of the traced curve in range: "
          f"{np.round(np.degrees(folds), 4).tolist()} deg")


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("airplane", nargs="*", default=[str(DEFAULT)])
    ap_.add_argument("--range", type=float, default=30.0, help="da range +/- DEG")
    ap_.add_argument("--de", type=float, default=0.0, help="elevator, deg")
    ap_.add_argument("--repeats", type=int, default=3)
    ap_.add_argument("--baseline", default=BASELINE, help="previous commits, comma separated")
    ap_.add_argument("--f16", action="store_true", help="add JSBSim's f16 (20,000 ft, M 1.2), de -2, 0, 2 deg")
    args = ap_.parse_args()
    baselines = [b for b in args.baseline.split(",") if b]
    for airplane in args.airplane:
        compare(airplane, args, baselines)
    if args.f16:
        with tempfile.TemporaryDirectory() as tmp:
            f16 = Path(tmp) / "f16.yaml"
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "pss.cli", "import-jsbsim", "f16", "--altitude-ft", "20000",
                            "--mach", "1.2", "--no-step-check", "--out", str(f16)], check=True, cwd=str(ROOT),
                           env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True)
            print(f"\nimported JSBSim f16 (20,000 ft, M 1.2) in {time.perf_counter() - t0:.1f} s wall")
            de0 = args.de
            for de in (-2.0, 0.0, 2.0):
                args.de = de
                compare(str(f16), args, baselines)
            args.de = de0


if __name__ == "__main__":
    main()

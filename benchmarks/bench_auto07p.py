"""Benchmark: pss against AUTO-07p (continuation, the field's standard) on the same equations, in one run.

Cases: airplanes A-D, PSS degrees 5 and 9, de in {-3, 0, 2, 3} deg (32 cases), and the Appendix-B
airplane tests/data/nonlinear_fighter.yaml (aerodynamics polynomial and tabulated in alpha), degree 9,
five elevator values; da over +-40 deg, dr = 0.

- AUTO-07p: for each case a model is generated from the pss airplane (benchmarks/auto07p/model.py:
  the gravity-free (A1)-(A5) exactly as pss.core.model.appendix_a.rates5, every coefficient at full double
  precision, exact DFDU/DFDP), checked against rates5 and pss's complex-step Jacobian at random
  states by running the compiled Fortran, compiled (time reported, not counted) and continued in da
  with peers.md's constants (benchmarks/auto07p/run.py) from starting points given by pss.solve at
  every 5 deg of da, in both directions. Three ways: every start continued ("every start", the
  peers.md set-up); a start already on a computed branch skipped ("skip"); from da = 0 alone
  ("da=0 only": what AUTO finds without pss's starting points; known branches skipped too). For the Appendix-B airplane every
  AUTO run also stops where |alpha| reaches 90 deg (pss searches that stated range only).
- pss: pss.bifurcations(ap, de, 0, (-40, 40), degree) for the same cases, in a fresh process; and
  "pss batch": one call per (airplane, degree) with the elevator values as a list (its points must
  equal the single calls', bit for bit, or the script stops).
Times: CPU (user + sys of the AUTO processes; time.process_time of the pss process, its imports and pandas' first-frame set-up done before the clock as in bench_bifurcations.py) and wall, each
the min over --repeats interleaved repeats. Points: folds (AUTO's LP) and Hopf points (HB) of both
sides in |da| <= 40 deg, matched within --tol in both da (rad) and p (rad/s); every point that is
on one side only is listed with its state, the smallest |eigenvalue| of the exact Jacobian there
(zero at a genuine fold) and, for a Hopf point, the complex pair nearest the imaginary axis.
Each side's error is measured against a 300-bit Newton referee (benchmarks/auto07p/referee.py).
Coverage (--coverage DEG, default 0.5): every solution on AUTO's branches at every DEG of da,
Newton-polished, must be one of pss.solve's there (listed when missing or inaccurate).

The pss measured is the one on PYTHONPATH (or --pss-root): its git commit is printed. Nothing in
pss/ depends on AUTO, and CI does not run this. Without AUTO-07p installed it says how to install
it and exits 0.

Run:  python benchmarks/bench_auto07p.py [--repeats 5] [--pss-root DIR] [--only linear|nonlinear]
          [--nonlinear FILE] [--de DEG ...] [--range 40] [--start-step 5] [--coverage 0.5] [--alpha-max-deg 90 (0: no alpha stop)] [--tol 1e-8]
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

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(HERE)
LINEAR = [(n, deg, de) for n in "ABCD" for deg in (5, 9) for de in (-3.0, 0.0, 2.0, 3.0)]
NONLINEAR_FILE = os.path.join("tests", "data", "nonlinear_fighter.yaml")
NONLINEAR_DE = (-3.0, -1.0, 0.0, 2.0, 3.0)
DA_RANGE_DEG = 40.0
START_STEP_DEG = 5.0

CHILD = r"""
import json, math, sys, time, warnings
warnings.simplefilter("ignore")
import pss
from pss.airplane_file import load_airplane
pss.folds, pss.hopf  # imports (pandas, scipy) before the clock starts, as in bench_bifurcations.py
import pss.core.appendix_b.predictor, pss.core.appendix_b.rows
import pandas as pd
pd.DataFrame({"s": ["a"], "x": [1.0]}).sort_values("x")  # pandas' one-off first-frame set-up, likewise
import gc
gc.collect()  # the first full collection of the import heap, likewise (bench_bifurcations.py)
cases = json.loads(sys.argv[1])
aps = {n: load_airplane(n) for n in sorted({c[0] for c in cases})}
rng = float(sys.argv[2])
batch = len(sys.argv) > 3 and sys.argv[3] == "batch"
t0, w0 = time.process_time(), time.perf_counter()
if batch:  # one call per (airplane, degree) for all its elevator values, split by the de_deg column
    groups = {}
    for n, deg, de in cases:
        groups.setdefault((n, deg), []).append(de)
    tabs = {}
    for (n, deg), des in groups.items():
        b = pss.bifurcations(aps[n], des, 0.0, (-rng, rng), deg)
        for de in des:
            tabs[(n, deg, de)] = {k: v[v["de_deg"] == de] for k, v in b.items()}
    out = [tabs[(n, deg, de)] for n, deg, de in cases]
else:
    out = [pss.bifurcations(aps[n], de, 0.0, (-rng, rng), deg) for n, deg, de in cases]
cpu, wall = time.process_time() - t0, time.perf_counter() - w0
pts = []
for (n, deg, de), b in zip(cases, out):
    a0 = aps[n].alpha0
    rows = []
    for kind, df in (("LP", b["folds"]), ("HB", b["hopf"])):
        for _, x in df.iterrows():
            rows.append([kind, math.radians(x.da_deg), x.p, x.q, x.r, math.radians(x.alpha_deg) - a0,
                         math.radians(x.beta_deg)])
    pts.append(rows)
print(json.dumps(dict(cpu=cpu, wall=wall, pts=pts, pss=pss.__file__)))
"""


def pss_root(arg: str | None) -> str:
    """The directory holding the pss package to measure: --pss-root, else the first PYTHONPATH entry
    with a pss/ package, else this repository."""
    if arg:
        root = os.path.abspath(arg)
    else:
        root = next((os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
                     if p and os.path.isfile(os.path.join(p, "pss", "__init__.py"))), DEFAULT_ROOT)
    if not os.path.isfile(os.path.join(root, "pss", "__init__.py")):
        print(f"--pss-root {root}: no pss package there (pss/__init__.py)", file=sys.stderr)
        sys.exit(2)
    return root


def git_commit(root: str) -> str:
    try:
        h = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True,
                           text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--", "pss"], capture_output=True,
                               text=True, check=True).stdout.strip()
        last = subprocess.run(["git", "-C", root, "log", "-1", "--format=%h", "--", "pss"], capture_output=True,
                              text=True, check=True).stdout.strip()
        return h + f" (pss/ last changed in {last})" + (" (pss/ has uncommitted changes)" if dirty else "")
    except (subprocess.CalledProcessError, FileNotFoundError):
        return "unknown (not a git checkout)"


def run_pss(cases, root: str, cwd: str, da_range_deg: float, batch: bool = False) -> dict:
    env = dict(os.environ, PYTHONPATH=root)
    # cwd: a directory holding no pss package (python -c puts the cwd first on sys.path)
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(cases), str(da_range_deg)]
                         + (["batch"] if batch else []), env=env, capture_output=True, text=True, cwd=cwd)
    if out.returncode != 0:
        sys.exit(f"pss child failed:\n{out.stderr[-3000:]}")
    r = json.loads(out.stdout.strip().splitlines()[-1])
    if not os.path.abspath(r["pss"]).startswith(os.path.join(root, "pss") + os.sep):
        sys.exit(f"the pss child imported {r['pss']}, not the pss of {root}")
    return r


def starts_for(pss, ap, deg: int, de_deg: float, das_deg) -> list:
    """pss.solve's solutions at each da (deg) as AUTO starting points (da rad, state rad)."""
    import numpy as np

    out = []
    for da in das_deg:
        s = pss.solve(ap, float(da), de_deg, 0.0, deg)
        for _, x in s.iterrows():
            out.append((math.radians(da), np.array([x.p, x.q, x.r, math.radians(x.dalpha_deg),
                                                    math.radians(x.beta_deg)])))
    return out


def match(a: list, b: list, tol: float):
    """Greedy nearest matching of two point lists (kind, da, p, ...) within tol in da and p, per kind.
    Returns (pairs (i, j, diff), only_a indices, only_b indices)."""
    cand = []
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            if x[0] == y[0]:
                d = max(abs(x[1] - y[1]), abs(x[2] - y[2]))
                if d <= tol:
                    cand.append((d, i, j))
    cand.sort()
    used_a, used_b, pairs = set(), set(), []
    for d, i, j in cand:
        if i not in used_a and j not in used_b:
            used_a.add(i)
            used_b.add(j)
            pairs.append((i, j, d))
    return (pairs, [i for i in range(len(a)) if i not in used_a], [j for j in range(len(b)) if j not in used_b])


def coverage(pss, ap, deg: int, de_deg: float, res, step_deg: float, rng_deg: float):
    """Solutions on AUTO's branches that pss.solve does not list, on a grid of da every step_deg.

    At each grid da, every AUTO branch crossing it is interpolated linearly between its steps and
    polished by Newton on the five equations (pss.core.appendix_b.predictor.polish; accepted at a scaled
    residual below 1e-10). Each distinct solution x is compared with pss.solve's there: "ok" if one
    is within 1e-6 in every state; else, where the exact Jacobian at x has an eigenvalue below
    1e-4 in magnitude (x next to a fold: both sides ill-conditioned), "near fold", not counted;
    else "inaccurate" if pss.solve lists one within 1e-3 (its state is off), else "missing".
    Returns (solutions checked, [(status, da_deg, x, distance to pss's nearest, pss's residual)])."""
    import numpy as np
    from pss.core.appendix_b.predictor import jacobian, polish, scaled_residual

    qr = 1.0 if deg == 9 else 0.0
    de = math.radians(de_deg)
    checked, bad = 0, []
    for g in np.arange(-rng_deg, rng_deg + 1e-9, step_deg):
        da = math.radians(g)
        sols, seen = [], []
        for br in res.branches:
            d = br.da
            if len(d) < 2:
                continue
            lo, hi = d[:-1], d[1:]
            for i in np.nonzero((np.minimum(lo, hi) <= da) & (da <= np.maximum(lo, hi)))[0]:
                w = 0.0 if hi[i] == lo[i] else (da - lo[i]) / (hi[i] - lo[i])
                x0 = (1 - w) * br.u[i] + w * br.u[i + 1]
                # runs of the same branch (every start) give the same crossing: polish it once
                if any(np.max(np.abs(x0 - y)) < 1e-4 for y in seen):
                    continue
                seen.append(x0)
                x = polish(ap, x0, da, de, 0.0, qr, iters=12)
                if (np.all(np.isfinite(x)) and scaled_residual(ap, x, da, de, 0.0, qr) < 1e-10
                        and not any(np.max(np.abs(x - y)) < 1e-6 for y in sols)):
                    sols.append(x)
        if not sols:
            continue
        s = pss.solve(ap, float(g), de_deg, 0.0, deg)
        P = (np.column_stack([s.p, s.q, s.r, np.radians(s.dalpha_deg), np.radians(s.beta_deg)])
             if len(s) else np.zeros((0, 5)))
        for x in sols:
            dist = np.max(np.abs(P - x), axis=1) if len(P) else np.array([np.inf])
            k = int(np.argmin(dist))
            if dist[k] <= 1e-6:
                checked += 1
                continue
            ev = np.linalg.eigvals(jacobian(ap, *x, da, de, 0.0, qr))
            if np.min(np.abs(ev)) < 1e-4:
                continue
            checked += 1
            status = "inaccurate" if dist[k] <= 1e-3 else "missing"
            r = scaled_residual(ap, P[k], da, de, 0.0, qr) if len(P) else float("nan")
            bad.append((status, float(g), x, float(dist[k]), r))
    return checked, bad


def referee(ap, deg: int, de: float, pt):
    """The point (kind, da, p, q, r, dalpha, beta) refined at high precision: (da*, p*) or None."""
    from auto07p.referee import refine

    return refine(ap, deg, de, 0.0, pt[0], pt[1], pt[2:7])


def describe(ap, deg: int, de: float, pt, others) -> str:
    """One line about a point found by one side only: state, eigenvalues, nearest point of the other side."""
    import numpy as np
    from pss.core.appendix_b.predictor import jacobian, scaled_residual

    kind, da, p, q, r, dal, beta = pt[:7]
    qr = 1.0 if deg == 9 else 0.0
    J = jacobian(ap, p, q, r, dal, beta, da, de, 0.0, qr)
    ev = np.linalg.eigvals(J)
    res = scaled_residual(ap, np.array([p, q, r, dal, beta]), da, de, 0.0, qr)
    s = (f"{kind} da={math.degrees(da):+.9f} deg p={p:+.9f} q={q:+.6f} r={r:+.6f} "
         f"alpha={math.degrees(ap.alpha0 + dal):+.4f} deg beta={math.degrees(beta):+.4f} deg; "
         f"scaled residual {res:.1e}; min|eig| {np.min(np.abs(ev)):.2e}")
    cx = ev[np.abs(ev.imag) > 1e-9]
    if len(cx):
        k = np.argmin(np.abs(cx.real))
        s += f"; complex pair nearest the axis {cx[k].real:+.2e} +/- {abs(cx[k].imag):.4f}i"
    ref = referee(ap, deg, de, pt)
    if ref is None:
        s += f"; the {kind} referee (Newton at 300 bits) does not converge from it"
    else:
        s += (f"; the {kind} referee converges to da {math.degrees(float(ref[0].mid())):+.12f} deg, "
              f"p {float(ref[1].mid()):+.12f}")
    same = [o for o in others if o[0] == kind]
    if same:
        d = min(same, key=lambda o: max(abs(o[1] - da), abs(o[2] - p)))
        s += f"; nearest on the other side: da {math.degrees(d[1]):+.9f} deg, p {d[2]:+.9f}"
    return s


def main() -> int:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--repeats", type=int, default=5)
    ap_.add_argument("--pss-root", default=None, help="directory holding the pss package to measure "
                     "(default: the first PYTHONPATH entry with pss/, else this repository)")
    ap_.add_argument("--only", choices=("linear", "nonlinear"), default=None)
    ap_.add_argument("--tol", type=float, default=1e-8, help="match tolerance in da (rad) and p (rad/s)")
    ap_.add_argument("--nonlinear", default=None, metavar="FILE",
                     help=f"the Appendix-B airplane file (default {NONLINEAR_FILE})")
    ap_.add_argument("--de", type=float, nargs="+", default=None,
                     help=f"elevator values (deg) of the Appendix-B airplane (default {list(NONLINEAR_DE)})")
    ap_.add_argument("--range", type=float, default=DA_RANGE_DEG, help="da range +- this (deg)")
    ap_.add_argument("--start-step", type=float, default=START_STEP_DEG,
                     help="spacing (deg) of the da values whose pss.solve solutions start AUTO")
    ap_.add_argument("--alpha-max-deg", type=float, default=90.0,
                     help="Appendix-B airplane: AUTO runs stop at |alpha| = this (pss's stated range; 0: no stop)")
    ap_.add_argument("--coverage", type=float, default=0.5, metavar="DEG",
                     help="check that pss.solve lists every solution on AUTO's branches, every DEG of da "
                          "(0: no check)")
    ap_.add_argument("--workdir", default=None, help="where models are built and run (default: a temp dir)")
    a = ap_.parse_args()

    root = pss_root(a.pss_root)
    # the pss measured is root's, for the child process and for this one (models, starting points)
    sys.path.insert(0, root)
    sys.path.insert(0, HERE)
    from auto07p import run as R

    why = R.missing()
    if why:
        print(f"bench_auto07p: {why}\nNo measurement made.")
        return 0
    import numpy as np
    import pss
    if os.path.dirname(os.path.dirname(os.path.abspath(pss.__file__))) != root:
        sys.exit(f"imported pss from {pss.__file__}, not from {root}")
    from pss.airplane_file import load_airplane
    from auto07p.model import check_model
    from auto07p.referee import PREC_BITS, error, refine

    print(f"pss measured: {os.path.dirname(pss.__file__)} at git commit {git_commit(root)}")
    print(f"AUTO-07p: {R.auto_dir()}")
    groups = []
    if a.only in (None, "linear"):
        groups.append(("linear", LINEAR))
    if a.only in (None, "nonlinear"):
        if a.nonlinear:
            nl = os.path.abspath(a.nonlinear)
        else:
            nl = os.path.join(root, NONLINEAR_FILE)
            if not os.path.isfile(nl):
                nl = os.path.join(DEFAULT_ROOT, NONLINEAR_FILE)
        groups.append(("nonlinear", [(nl, 9, de) for de in (a.de or NONLINEAR_DE)]))
    rl = (-math.radians(a.range), math.radians(a.range))
    every = np.arange(-a.range, a.range + 1e-9, a.start_step)
    alpha_max = math.radians(a.alpha_max_deg) if a.alpha_max_deg > 0 else None

    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as empty:
        work = a.workdir or tmp
        aps, models, starts, zero_starts = {}, {}, {}, {}
        worst = {"f": 0.0, "dfdu": 0.0, "dfdp": 0.0}
        compile_s = 0.0
        t_starts = {}
        for gname, cases in groups:
            for n, deg, de in cases:
                ap = aps.setdefault(n, load_airplane(n))
                if (n, deg) not in models:
                    d = os.path.join(work, f"{ap.name}_{deg}")
                    w = check_model(ap, deg, os.path.join(d, "check"))
                    for k in worst:
                        worst[k] = max(worst[k], w[k])
                    # F must equal rates5 to rounding; DFDU the complex-step Jacobian
                    if w["f"] > 1e-15 or w["dfdu"] > 1e-13 or w["dfdp"] > 1e-13:
                        sys.exit(f"generated model of {ap.name} degree {deg} disagrees with pss: {w}")
                    models[(n, deg)] = R.compile_model(ap, deg, d)
                    compile_s += models[(n, deg)][1]
                t0 = time.process_time()
                starts[(n, deg, de)] = starts_for(pss, ap, deg, de, every)
                t_starts[gname] = t_starts.get(gname, 0.0) + time.process_time() - t0
                zero_starts[(n, deg, de)] = starts_for(pss, ap, deg, de, [0.0])
        print(f"models: {len(models)} generated; F against rates5 at 200 random states each: max relative "
              f"difference {worst['f']:.1e}; DFDU against the complex-step Jacobian {worst['dfdu']:.1e}; "
              f"DFDP {worst['dfdp']:.1e}")
        print(f"compile (gfortran + AUTO's objects): {compile_s:.2f} s wall for {len(models)} models (not counted)")
        print(f"starting points (pss.solve every {a.start_step:g} deg of da, and at da = 0): "
              f"{sum(len(v) for v in starts.values())} + {sum(len(v) for v in zero_starts.values())} "
              f"solutions; pss.solve at every {a.start_step:g} deg took "
              + ", ".join(f"{t:.1f} s CPU ({g})" for g, t in t_starts.items()) + " (not counted in AUTO's time)")

        modes = ("every", "skip", "zero")
        times = {g: {m: [] for m in ("pss", "pss batch") + modes} for g, _ in groups}
        auto_pts = {}
        cov = {}
        runs = {}
        pss_pts = {}
        for rep in range(a.repeats):
            for gname, cases in groups:
                r = run_pss(cases, root, empty, a.range)
                times[gname]["pss"].append((r["cpu"], r["wall"]))
                rb = run_pss(cases, root, empty, a.range, batch=True)
                times[gname]["pss batch"].append((rb["cpu"], rb["wall"]))
                if rb["pts"] != r["pts"]:  # the batch must give the single calls' points, bit for bit
                    sys.exit(f"{gname}: pss.bifurcations with a list of elevator values differs from one call each")
                if rep == 0:
                    for c, rows in zip(cases, r["pts"]):
                        pss_pts[tuple(c)] = [tuple(x) for x in rows if abs(x[1]) <= rl[1] * (1 + 1e-12)]
                for mode in modes:
                    cpu = wall = 0.0
                    for n, deg, de in cases:
                        ap = aps[n]
                        exe = models[(n, deg)][0]
                        st = zero_starts[(n, deg, de)] if mode == "zero" else starts[(n, deg, de)]
                        res = R.run_case(exe, os.path.dirname(exe), st, math.radians(de), 0.0, rl,
                                         skip=(mode != "every"),
                                         alpha_max=None if ap.is_linear else alpha_max)
                        cpu += res.cpu
                        wall += res.wall
                        if rep == 0:
                            pts = []
                            for kind in ("LP", "HB"):
                                for da, u in R.special_points(res, kind):
                                    if abs(da) <= rl[1] * (1 + 1e-12):
                                        pts.append((kind, da, *u))
                            auto_pts[(mode, n, deg, de)] = pts
                            if mode == "every" and a.coverage > 0:
                                cov[(n, deg, de)] = coverage(pss, ap, deg, de, res, a.coverage, a.range)
                            runs[(mode, n, deg, de)] = (res.runs, res.skipped, res.failures,
                                                        sum(1 for b in res.branches for s in b.special if s[0] == "BP"))
                    times[gname][mode].append((cpu, wall))
            print(f"repeat {rep + 1}/{a.repeats} done", flush=True)

        details = []
        for gname, cases in groups:
            print(f"\n== {gname}: {len(cases)} cases, da over +-{a.range:g} deg; points = folds (LP) + "
                  f"Hopf (HB); matched within {a.tol:g} in da (rad) and p (rad/s)")
            hdr = (f"{'case':22s} {'pss':>7s} {'AUTO':>7s} {'matched':>7s} {'only-pss':>8s} {'only-AUTO':>9s} "
                   f"{'max|diff|':>9s} {'err pss':>8s} {'err AUTO':>8s} {'runs':>5s} {'skip':>9s} {'da=0 only':>13s} "
                   f"{'not in solve':>14s}")
            print(hdr)
            tot = dict(p=0, a=0, m=0, op=0, oa=0, z=0, zm=0, cc=0, cm=0, ci=0)
            mx_all = err_p = err_a = 0.0
            ref_fail = 0
            for c in cases:
                n, deg, de = c
                ap = aps[n]
                P = pss_pts[tuple(c)]
                A = auto_pts[("every", n, deg, de)]
                pairs, op, oa = match(P, A, a.tol)
                mx = max((d for _, _, d in pairs), default=0.0)
                mx_all = max(mx_all, mx)
                # the 90-digit referee: error of each side's (da, p), max over the matched points
                ep = ea = 0.0
                for i, j, _ in pairs:
                    ref = referee(ap, deg, math.radians(de), P[i])
                    if ref is None:
                        ref_fail += 1
                        continue
                    ep = max(ep, error(ref[0], P[i][1]), error(ref[1], P[i][2]))
                    ea = max(ea, error(ref[0], A[j][1]), error(ref[1], A[j][2]))
                err_p, err_a = max(err_p, ep), max(err_a, ea)
                S = auto_pts[("skip", n, deg, de)]
                sp, sop, soa = match(A, S, a.tol)
                Z = auto_pts[("zero", n, deg, de)]
                zp, zop, zoa = match(A, Z, a.tol)
                nruns, _, fails, nbp = runs[("every", n, deg, de)]
                sruns, sskip, _, _ = runs[("skip", n, deg, de)]
                nlp_p, nhb_p = sum(x[0] == "LP" for x in P), sum(x[0] == "HB" for x in P)
                nlp_a, nhb_a = sum(x[0] == "LP" for x in A), sum(x[0] == "HB" for x in A)
                name = f"{ap.name} deg{deg} de{de:+g}"
                skip_note = f"{sruns}" + ("" if not (sop or soa) else f" ({len(sop)} lost)")
                print(f"{name:22s} {nlp_p:>3d}+{nhb_p:<3d} {nlp_a:>3d}+{nhb_a:<3d} {len(pairs):7d} {len(op):8d} "
                      f"{len(oa):9d} {mx:9.1e} {ep:8.1e} {ea:8.1e} {nruns:5d} {skip_note:>9s} {len(Z):4d} ({len(zop)} missed)"
                      + (f" {sum(b[0] == 'missing' for b in cov[tuple(c)][1]):3d}+"
                         f"{sum(b[0] == 'inaccurate' for b in cov[tuple(c)][1]):<2d}/{cov[tuple(c)][0]:<5d}"
                         if tuple(c) in cov else "")
                      + (f"  [{fails} AUTO runs ended MX]" if fails else "") + (f"  [{nbp} BP]" if nbp else ""))
                tot["p"] += len(P); tot["a"] += len(A); tot["m"] += len(pairs)
                tot["op"] += len(op); tot["oa"] += len(oa); tot["z"] += len(Z); tot["zm"] += len(zop)
                for i in op:
                    details.append(f"{name}: only pss:  " + describe(ap, deg, math.radians(de), P[i], A))
                for j in oa:
                    details.append(f"{name}: only AUTO: " + describe(ap, deg, math.radians(de), A[j], P))
                if tuple(c) in cov:
                    tot["cc"] += cov[tuple(c)][0]
                    tot["cm"] += sum(b[0] == "missing" for b in cov[tuple(c)][1])
                    tot["ci"] += sum(b[0] == "inaccurate" for b in cov[tuple(c)][1])
                    for st_, g, x, dist, rp in cov[tuple(c)][1]:
                        what = ("not in pss.solve" if st_ == "missing" else
                                f"pss.solve's nearest is {dist:.1e} away (its scaled residual {rp:.1e})")
                        details.append(f"{name}: on an AUTO branch, {what}: da={g:+.2f} deg p={x[0]:+.9f} "
                                       f"q={x[1]:+.6f} r={x[2]:+.6f} alpha={math.degrees(ap.alpha0 + x[3]):+.4f} deg "
                                       f"beta={math.degrees(x[4]):+.4f} deg (Newton-polished, scaled residual < 1e-10)")
                for j in zop:
                    details.append(f"{name}: AUTO from da=0 alone misses: {A[j][0]} da={math.degrees(A[j][1]):+.6f} deg "
                                   f"p={A[j][2]:+.6f}")
            print(f"{'total':22s} {tot['p']:7d} {tot['a']:7d} {tot['m']:7d} {tot['op']:8d} {tot['oa']:9d} "
                  f"{mx_all:9.1e} {err_p:8.1e} {err_a:8.1e} {'':5s} {'':9s} {tot['z']:4d} ({tot['zm']} missed)"
                  + (f" {tot['cm']:3d}+{tot['ci']:<2d}/{tot['cc']:<5d}" if cov else ""))
            if cov:
                print(f"not in solve: solutions on AUTO's branches (every start), every {a.coverage:g} deg of da, "
                      f"Newton-polished: missing from pss.solve + listed inaccurately (off by 1e-6..1e-3) / checked "
                      f"(next to a fold, |eig| < 1e-4, not counted)")
            print(f"err pss / err AUTO: max over the matched points of |da - da*| (rad) and |p - p*| (rad/s), "
                  f"(da*, p*) by Newton at {PREC_BITS} bits on pss's equations (benchmarks/auto07p/referee.py)"
                  + (f"; the referee did not converge at {ref_fail} points" if ref_fail else ""))
            t = {m: (min(x[0] for x in v), min(x[1] for x in v)) for m, v in times[gname].items()}
            print(f"\ntimes ({gname}, min of {a.repeats} interleaved repeats; AUTO: its processes only, compile excluded)")
            print(f"{'side':34s} {'cpu s':>8s} {'wall s':>8s} {'AUTO/pss cpu':>13s} {'AUTO/pss wall':>14s}")
            labels = {"pss": "pss.bifurcations, one call per case", "pss batch": "pss.bifurcations, de as a list",
                      "every": "AUTO, every start (peers.md)",
                      "skip": "AUTO, skip starts on known branches", "zero": "AUTO, from da=0 alone (skip)"}
            for m in ("pss", "pss batch") + modes:
                rc = "" if m == "pss" else f"{t[m][0] / t['pss'][0]:13.2f}"
                rw = "" if m == "pss" else f"{t[m][1] / t['pss'][1]:14.2f}"
                print(f"{labels[m]:34s} {t[m][0]:8.3f} {t[m][1]:8.3f} {rc:>13s} {rw:>14s}")
        if details:
            print("\npoints on one side only (and what AUTO misses from da = 0 alone):")
            for line in details:
                print("  " + line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

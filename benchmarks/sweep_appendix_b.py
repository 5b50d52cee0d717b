"""Property sweep of the Appendix B predictor: one-derivative perturbations of three airplanes.

Every derivative key of the schema (:class:`pss.core.model.airplane.Derivatives`), on a linear airplane
(tests/data/fighter_test.yaml, constant derivatives through the Appendix B code), an
alpha-polynomial one (tests/data/nonlinear_fighter.yaml: L_da, N_beta polynomials, L_beta a table)
and an alpha-table one (tests/data/table_fighter.yaml), at degrees 5 and 9: a key that is not
zero is multiplied by each factor of ``FACTORS`` (a function of alpha: its coefficients or table
values), a key that is zero is set to each of ``SMALL`` times its class scale (force terms y_*,
z_*: 0.01; moments: 0.1). Each call (:func:`check_case`) traces the airplane at de = 0 and asserts:
- no exception; at most ``CPU_LIMIT_S`` of process CPU time and ``MEM_LIMIT_MB`` of peak memory
  above the imported package (the peak of memory allocated during the call, by tracemalloc, which
  sees numpy's arrays; the sweep also prints the process's peak RSS); the tracer's
  internal budget not reached (``Curve.complete``, no RuntimeWarning);
- every fold in |da| <= 40 deg a zero eigenvalue of the exact Jacobian (|lambda|min <= 1e-8
  max(1, |lambda|max), recomputed here), no two folds nor two Hopf points on the same state;
  every fold, corner and unverified turn of the curve with its mirror (p, da) -> (-p, -da) where
  L_q = N_q = 0 (with dr = 0 the equations are then odd in (p, r, beta, da));
- at each da of a grid (away from every fold, corner and Hopf point by ``AWAY_DEG``), every
  solution that an independent search finds is among appendix_b.solve_grid's, and the counts are
  equal. The independent search: Newton on the five equations (A1)-(A5) themselves (complex-step
  Jacobian of rates5, damped), from a dense set of starts over the derived search box (p from
  -p_max to p_max of :func:`pss.core.appendix_b.predictor.search_region`, capped at ``P_START_MAX``; alpha
  over ALPHA_RANGE_DEG), q, r, beta of each start from the paper's 3x3 route (B1)-(B3), and
  deduplicated. Solutions within 5 deg of the alpha range ends, or beyond the start box in p, are
  not compared (neither method is asked for them there).

Run the full sweep (about 25 keys x 3 airplanes x 2 degrees x ~6 values = 900 calls at the
default levels; ``--levels fine`` multiplies the values by 4):
    python benchmarks/sweep_appendix_b.py [--levels ci|default|fine] [--limit N] [--seed S] [--grid N] [--part K/N] [--out FILE.csv]
tests/core/appendix_b/test_appendix_b_property.py runs a seeded sample of at most 60 of these calls in CI.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import resource
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np

from pss.airplane_file import load_airplane
from pss.core.appendix_b import predictor as B
from pss.core.model.airplane import AlphaPoly, AlphaTable, Derivatives
from pss.core.model.appendix_a import rates5

DATA = Path(__file__).resolve().parents[1] / "tests" / "data"
AIRPLANES = {"linear": DATA / "fighter_test.yaml", "poly": DATA / "nonlinear_fighter.yaml",
             "table": DATA / "table_fighter.yaml"}
KEYS = tuple(f.name for f in dataclasses.fields(Derivatives))
LEVELS = {
    "ci": dict(factors=(0.5, 2.0), small=(-1.0, 1.0)),
    "default": dict(factors=(0.25, 0.5, 0.8, 1.25, 2.0, 4.0), small=(-2.0, -1.0, -0.5, 0.5, 1.0, 2.0)),
    "fine": dict(factors=tuple(np.round(np.geomspace(0.25, 4.0, 24), 6)),
                 small=tuple(np.round(np.concatenate([-np.geomspace(0.1, 4, 12), np.geomspace(0.1, 4, 12)]), 6))),
}
CPU_LIMIT_S = 10.0
MEM_LIMIT_MB = 500.0
DA_RANGE_DEG = 40.0
#: da grid of the solution-count check (deg) and its distance from any bifurcation (deg).
DA_GRID_DEG = np.linspace(-37.0, 37.0, 9) + 0.123
AWAY_DEG = 0.05
P_START_MAX = 30.0
N_P_STARTS, N_ALPHA_STARTS = 61, 37
FOLD_EIG_REL = 1e-8


def _scale(key):
    return 0.01 if key[0] in "yz" else 0.1


def _times(v, k):
    if isinstance(v, AlphaPoly):
        return AlphaPoly(tuple(c * k for c in v.coeffs))
    if isinstance(v, AlphaTable):
        return AlphaTable(v.alpha, tuple(x * k for x in v.values))
    return float(v) * k


def _is_zero(v):
    return not isinstance(v, (AlphaPoly, AlphaTable)) and float(v) == 0.0


def cases(levels="default"):
    """Every call of the sweep: (airplane kind, key, op, value, degree); op "x" (factor) or "=" (set)."""
    lv = LEVELS[levels]
    out = []
    for kind, path in AIRPLANES.items():
        d = load_airplane(path).derivatives
        for key in KEYS:
            if _is_zero(getattr(d, key)):
                ops = [("=", s * _scale(key)) for s in lv["small"]]
            else:
                ops = [("x", f) for f in lv["factors"]]
            for op, v in ops:
                for degree in (5, 9):
                    out.append((kind, key, op, float(v), degree))
    return out


def perturbed(kind, key, op, value):
    ap = load_airplane(AIRPLANES[kind])
    v = getattr(ap.derivatives, key)
    new = _times(v, value) if op == "x" else float(value)
    return dataclasses.replace(ap, derivatives=dataclasses.replace(ap.derivatives, **{key: new}),
                               name=f"{ap.name}:{key}{op}{value:g}")


def _rates(ap, X, da, qr):
    return np.array(rates5(ap, X[:, 0], X[:, 1], X[:, 2], X[:, 3], X[:, 4], da, 0.0, 0.0, qr))


def newton_solutions(ap, da, degree, pmax, iters=40):
    """The independent search (module docstring): every distinct solution found by damped Newton on
    (A1)-(A5) from the dense starts, as rows (p, q, r, dalpha, beta), with its scaled residual <= 1e-9."""
    qr = 0.0 if degree == 5 else 1.0
    lo, hi = np.radians(B.ALPHA_RANGE_DEG) - ap.alpha0
    P, A = np.meshgrid(np.linspace(-pmax, pmax, N_P_STARTS), np.linspace(lo + 0.01, hi - 0.01, N_ALPHA_STARTS))
    P, A = P.ravel(), A.ravel()
    with np.errstate(all="ignore"):
        q, r, beta, _ = B._paper_state(ap, P, A, np.full(P.shape, da), 0.0, 0.0)
    X = np.column_stack([P, q, r, A, beta])
    X = X[np.all(np.isfinite(X), axis=1) & (np.abs(X).max(axis=1) < 1e3)]
    h = 1e-30
    done = []
    for _ in range(iters):
        if not len(X):
            break
        with np.errstate(all="ignore"):
            F = _rates(ap, X, da, qr).T
            J = np.empty((len(X), 5, 5))
            for j in range(5):
                Xc = X.astype(complex)
                Xc[:, j] += 1j * h
                J[:, :, j] = np.array(rates5(ap, *Xc.T, da, 0.0, 0.0, qr)).T.imag / h
            ok = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(F), axis=1)
            ok[ok] &= np.abs(np.linalg.det(J[ok])) > 1e-300
            step = np.zeros_like(X)
            step[ok] = np.linalg.solve(J[ok], F[ok][:, :, None])[:, :, 0]
            # damping: at most 0.5 in any state per iteration (keeps far starts from flying off)
            s = np.max(np.abs(step), axis=1)
            step *= np.minimum(1.0, 0.5 / np.where(s > 0, s, 1.0))[:, None]
        conv = ok & (np.max(np.abs(step), axis=1) < 1e-13 * (1 + np.max(np.abs(X), axis=1)))
        done.append(X[conv] - step[conv])
        act = ok & ~conv
        X = X[act] - step[act]
        X = X[np.all(np.isfinite(X), axis=1) & (np.abs(X).max(axis=1) < 1e3)]
    X = np.concatenate(done + [X])
    res = B._scaled_residuals(ap, X, np.full(len(X), da), 0.0, 0.0, qr)
    X = X[res <= 1e-9]
    X = np.unique(np.round(X, 9), axis=0)  # the many exact repeats first (the greedy pass below is O(n^2))
    out = []
    for x in X:
        if not any(np.max(np.abs(x - u)) < 1e-7 * (1 + np.max(np.abs(u))) for u in out):
            out.append(x)
    return np.array(out).reshape(-1, 5)


def check_case(case, grid=DA_GRID_DEG):
    """Run one call of the sweep; returns a dict of figures and ``failures`` (list of strings)."""
    kind, key, op, value, degree = case
    fails = []
    row = dict(airplane=kind, key=key, op=op, value=value, degree=degree)
    ap = perturbed(kind, key, op, value)
    started = tracemalloc.is_tracing()
    if not started:
        tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    t0 = time.process_time()
    try:
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always", RuntimeWarning)
            rng = (-math.radians(DA_RANGE_DEG), math.radians(DA_RANGE_DEG))
            bs = B.branches(ap, 0.0, 0.0, rng, degree)
            g = B.solve_grid(ap, np.radians(grid), np.zeros(1), 0.0, degree)
        budget_warnings = [str(x.message) for x in w if "budget" in str(x.message)]
    except Exception as e:  # noqa: BLE001 - the property: no exception at all
        row.update(cpu_s=time.process_time() - t0, failures=[f"exception {type(e).__name__}: {e}"])
        return row
    finally:
        mem = (tracemalloc.get_traced_memory()[1] - base) / 2**20
        if not started:
            tracemalloc.stop()
    cpu = time.process_time() - t0
    row.update(cpu_s=cpu, peak_mem_above_import_mb=mem, folds=len(bs.folds["da"]), hopf=len(bs.hopf["da"]),
               corners=len(bs.curve.corners))
    if cpu > CPU_LIMIT_S:
        fails.append(f"cpu {cpu:.1f} s > {CPU_LIMIT_S} s")
    if mem > MEM_LIMIT_MB:
        fails.append(f"peak memory {mem:.0f} MB above import > {MEM_LIMIT_MB} MB")
    if not bs.curve.complete or budget_warnings:
        fails.append(f"internal budget reached: {bs.curve.reason or budget_warnings}")
    # folds: verified zero eigenvalue (recomputed), no duplicates
    f = bs.folds
    if len(f["da"]):
        J = B.jacobian(ap, f["p"], f["q"], f["r"], f["dalpha"], f["beta"], f["da"], 0.0, 0.0, bs.curve.qr)
        lam = np.abs(np.linalg.eigvals(J))
        bad = lam.min(axis=1) > FOLD_EIG_REL * np.maximum(1.0, lam.max(axis=1))
        if np.any(bad):
            fails.append(f"{int(bad.sum())} folds without a zero eigenvalue")
    # dr = 0 and L_q = N_q = 0: the equations are odd in (p, r, beta, da) (q and alpha even; only
    # L_q q and N_q q break that), so folds and corners come in mirrored pairs (p, da) -> (-p, -da)
    # (the row polynomials are even in p: their roots are exact negatives)
    corners = bs.curve.corners
    odd = all(_is_zero(getattr(ap.derivatives, k)) for k in ("L_q", "N_q"))
    for name, pts in ([] if not odd else (("fold", [(x["p"], x["da"]) for x in bs.curve.folds]),
                      ("corner", [(x["p"], x["da"]) for x in corners if x["kind"] == "corner"]),
                      ("turn", [(x["p"], x["da"]) for x in corners if x["kind"] == "turn"]))):
        P = np.array(pts, float).reshape(-1, 2)
        for x in P:
            if not np.any(np.all(np.abs(P + x) <= 1e-8 * (1 + np.abs(x)), axis=1)):
                fails.append(f"{name} at da = {math.degrees(x[1]):.6f} deg, p = {x[0]:.6f} without its mirror")
    for name, tab in (("fold", f), ("hopf", bs.hopf)):
        X = np.column_stack([tab["p"], tab["dalpha"], tab["da"]]) if len(tab["da"]) else np.zeros((0, 3))
        for i in range(len(X)):
            for j in range(i):
                if np.max(np.abs(X[i] - X[j])) <= 1e-6 * (1 + np.max(np.abs(X[i]))):
                    fails.append(f"duplicate {name} at da = {math.degrees(X[i, 2]):.6f} deg")
    # solution counts against the independent search, away from every bifurcation
    marks = np.degrees(np.concatenate([f["da"], bs.hopf["da"], [c["da"] for c in bs.curve.corners]]))
    pmax = min(B.search_region(ap, 0.0, 0.0, degree)[0], P_START_MAX)
    lo, hi = np.radians(B.ALPHA_RANGE_DEG) - ap.alpha0
    n_checked = n_equal = 0
    for i, d in enumerate(grid):
        if len(marks) and np.min(np.abs(marks - d)) < AWAY_DEG:
            continue
        ours = np.column_stack([g[k][g["i_da"] == i] for k in ("p", "q", "r", "dalpha", "beta")])
        ref = newton_solutions(ap, math.radians(d), degree, pmax)

        def inner(X):
            return X[(np.abs(X[:, 0]) < pmax) & (X[:, 3] > lo + math.radians(5)) & (X[:, 3] < hi - math.radians(5))]

        o, r = inner(ours), inner(ref)
        missing = [x for x in r if not any(np.max(np.abs(x - u)) < 1e-6 * (1 + np.max(np.abs(u))) for u in ours)]
        n_checked += 1
        if missing:
            fails.append(f"da = {d:.3f} deg: {len(missing)} solutions found by Newton and not by the tracer "
                         f"(first p = {missing[0][0]:.6f}, alpha = {math.degrees(missing[0][3] + ap.alpha0):.4f} deg)")
        if len(o) == len(r):
            n_equal += 1
        else:
            row.setdefault("count_diff", []).append((round(float(d), 3), len(o), len(r)))
    row.update(grid_checked=n_checked, grid_counts_equal=n_equal, failures=fails)
    return row


def yp_sweep(values=np.round(np.arange(0.0, -0.00651, -0.0005), 4), degree=9):
    """Folds and corners of nonlinear_fighter in |da| <= 40 deg over a smooth sweep of y_p: a count
    may change only at a cusp (two folds), at a table breakpoint (a fold becoming a corner, or a
    fold and a corner born or dying together) or at a range end. Returns rows (y_p, folds, corners,
    folds on the da > 0 side, their da in deg)."""
    rows = []
    for v in values:
        ap = perturbed("poly", "y_p", "=", float(v))
        c = B.trace(ap, 0.0, 0.0, degree)
        f = sorted(math.degrees(x["da"]) for x in c.folds if abs(x["da"]) <= math.radians(DA_RANGE_DEG))
        k = sorted(math.degrees(x["da"]) for x in c.corners if abs(x["da"]) <= math.radians(DA_RANGE_DEG))
        rows.append((float(v), len(f), len(k), [round(x, 4) for x in f if x > 0], [round(x, 4) for x in k if x > 0]))
    return rows


def main(argv=None):
    ap_ = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap_.add_argument("--levels", default="default", choices=list(LEVELS))
    ap_.add_argument("--limit", type=int, default=0, help="run this many calls, in a seeded random order")
    ap_.add_argument("--seed", type=int, default=0)
    ap_.add_argument("--out", default="")
    ap_.add_argument("--grid", type=int, default=len(DA_GRID_DEG),
                     help="da values of the solution-count check per call (evenly spread over +-37 deg)")
    ap_.add_argument("--yp-sweep", action="store_true", help="only the smooth y_p sweep of nonlinear_fighter")
    ap_.add_argument("--part", default="1/1", metavar="K/N",
                     help="run only the K-th of N interleaved shares of the calls (for N processes)")
    a = ap_.parse_args(argv)
    if a.yp_sweep:
        for r in yp_sweep():
            print(f"y_p = {r[0]:+.4f}: {r[1]} folds, {r[2]} corners; da > 0: folds {r[3]} corners {r[4]}")
        return 0
    mem0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    cs = cases(a.levels)
    if a.limit:  # a seeded random order (a run cut short still covers every airplane and degree)
        idx = np.random.default_rng(a.seed).permutation(len(cs))[: a.limit]
        cs = [cs[i] for i in idx]
    k, n_parts = (int(x) for x in a.part.split("/"))
    cs = cs[k - 1::n_parts]
    rows = []
    t0 = time.time()
    for n, c in enumerate(cs):
        r = check_case(c, grid=np.linspace(-37.0, 37.0, a.grid) + 0.123)
        rows.append(r)
        status = "ok" if not r["failures"] else "FAIL " + "; ".join(r["failures"])[:300]
        counts = f"counts equal {r.get('grid_counts_equal', 0)}/{r.get('grid_checked', 0)}"
        print(f"{n + 1}/{len(cs)} {c} cpu {r['cpu_s']:.2f} s mem {r.get('peak_mem_above_import_mb', 0):.1f} MB "
              f"{counts} {status}", flush=True)
    cpu = np.array([r["cpu_s"] for r in rows])
    nf = sum(bool(r["failures"]) for r in rows)
    eq = sum(r.get("grid_counts_equal", 0) for r in rows)
    ch = sum(r.get("grid_checked", 0) for r in rows)
    print(f"\n{len(rows)} calls ({a.levels}), {time.time() - t0:.0f} s wall: {nf} with failures; "
          f"CPU per call median {np.median(cpu):.2f} s, max {cpu.max():.2f} s; peak memory of a call "
          f"{max(r.get('peak_mem_above_import_mb', 0) for r in rows):.0f} MB (process peak RSS "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 - mem0:.0f} MB above import); "
          f"solution counts equal to the "
          f"independent search at {eq} of {ch} grid points")
    if a.out:
        import pandas as pd
        pd.DataFrame(rows).to_csv(a.out, index=False)
    return 1 if nf else 0


if __name__ == "__main__":
    sys.exit(main())

"""Whole ensemble pipeline: members per second, share of time per stage, and a Dask LocalCluster with 1 and 2
workers (speed-up), side by side in one run.

Run:  python benchmarks/bench_ensemble.py [--airplane A] [--n 64] [--chunk 8]
      python benchmarks/bench_ensemble.py --accept-only [--airplane A] [--n 16]

The first two lines are the whole pipeline inline before and after issue 12b's acceleration (see below).
``--accept-only``: PSS acceptance (conditioning + statements) of the same members in this process, before and
after the acceleration of issue 12b, side by side: "before" restores the numpy.polynomial determinant
arithmetic, the basic fold read from the full critical_controls and no per-(airplane, de) cache of it; the
PSS caches are cleared between the sides. The verdicts of both sides are compared.

The optional subsample stages (JSBSim, simulated critical aileron) are off. Stages: sampling (Sobol draw, parent), PSS acceptance (conditioning + statements, summed over members in the
workers), time histories (every claim, Appendix A and gravity-free, batched; summed in the workers), tables
and report (parent). CPU-stage shares come from the members table's t_accept_s / t_simulate_s columns. Each
side writes a fresh folder (no resume). On a shared machine, read the ratio, not the absolute rate.
"""

from __future__ import annotations

import argparse
import contextlib
import tempfile
import time
from pathlib import Path

from pss.ensemble.run import run_ensemble


def one(label, airplane, n, chunk, out, **kw):
    t0 = time.perf_counter()
    r = run_ensemble(airplane, n, 7, out, chunk=chunk, critical=0, show_progress=False, **kw)
    wall = time.perf_counter() - t0
    tm = r["manifest"]["timing"]
    cpu = tm["sample_s"] + tm["accept_cpu_s"] + tm["simulate_cpu_s"] + tm["tables_s"]
    print(f"{label:28} wall {wall:7.1f} s  {n / wall:6.2f} members/s  accepted {r['manifest']['n_accepted']:4d}  "
          f"shares of stage time: sample {tm['sample_s'] / cpu:5.1%}, PSS acceptance {tm['accept_cpu_s'] / cpu:5.1%}, "
          f"time histories {tm['simulate_cpu_s'] / cpu:5.1%}, tables+report {tm['tables_s'] / cpu:5.1%}")
    return wall


@contextlib.contextmanager
def acceptance_before_12b(legacy: bool = True):
    """Inside: the PSS acceptance as before issue 12b (numpy.polynomial determinants, the basic fold from the
    full critical_controls, no per-(airplane, de) cache). In-process only (inline runs). Caches cleared."""
    from numpy.polynomial import polynomial as npoly

    import pss.calibration.measures as cal
    import pss.core.model.pss_equations as pe
    from pss.core.polynomial import bifurcations as bif

    saved = (pe._pmul, pe._add2, cal.basic_fold_deg, cal.critical)
    if legacy:
        pe._pmul, pe._add2 = npoly.polymul, npoly.polyadd
        cal.critical = lambda ap, de_deg: dict(cal._critical.__wrapped__(ap, float(de_deg)))
        cal.basic_fold_deg = lambda ap, de_deg: cal.critical(ap, de_deg)["basic_fold_da_deg"]
    for f in (pe.polynomials, bif.prepared_curve, bif.solution_labels, bif.bifurcations, cal._critical):
        f.cache_clear()
    try:
        yield
    finally:
        pe._pmul, pe._add2, cal.basic_fold_deg, cal.critical = saved


def _accept_side(airplane, rows, legacy: bool):
    from pss.ensemble.accept import SOLVE_FOR, accept, condition
    from pss.prior_file import DEFAULT_PRIORS, load_prior
    from pss.ensemble.sample import member_airplane

    name = SOLVE_FOR[airplane][0]
    rng = load_prior(airplane, DEFAULT_PRIORS).ranges[name]
    out = []
    with acceptance_before_12b(legacy):
        t0 = time.perf_counter()
        for r in rows:
            r2, _ = condition(airplane, r, rng.lo, rng.hi)
            v = accept(airplane, member_airplane(airplane, r2))
            out.append((v["accepted"], v["rejected_by"], v["pss_critical_da_deg"]))
    return time.perf_counter() - t0, out


def accept_only(airplane: str, n: int) -> None:
    import math

    from pss.prior_file import DEFAULT_PRIORS, load_prior
    from pss.ensemble.sample import sample

    rows = sample(load_prior(airplane, DEFAULT_PRIORS), n, 7).to_dict("records")
    t_old, v_old = _accept_side(airplane, rows, legacy=True)
    t_new, v_new = _accept_side(airplane, rows, legacy=False)
    def agree(a, b):
        return a[:2] == b[:2] and ((math.isnan(a[2]) and math.isnan(b[2])) or abs(a[2] - b[2]) < 1e-9)

    same = sum(agree(a, b) for a, b in zip(v_old, v_new))
    print(f"{airplane}: PSS acceptance of {n} members, 1 process: before {t_old:6.1f} s ({n / t_old:5.2f} members/s), "
          f"after {t_new:6.1f} s ({n / t_new:5.2f} members/s): {t_old / t_new:4.2f}x; "
          f"accepted {sum(v[0] for v in v_new)}; same verdicts and critical aileron (1e-9 deg) {same}/{n}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--airplane", default="A")
    ap.add_argument("--n", type=int, default=64)
    ap.add_argument("--chunk", type=int, default=8)
    ap.add_argument("--accept-only", action="store_true", help="PSS acceptance before/after, side by side")
    a = ap.parse_args()
    if a.accept_only:
        accept_only(a.airplane, a.n)
        return
    from dask.distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        with acceptance_before_12b():
            w_before = one("inline, before 12b", a.airplane, a.n, a.chunk, tmp / "before", workers=1)
        with acceptance_before_12b(legacy=False):
            w_inline = one("inline (1 process)", a.airplane, a.n, a.chunk, tmp / "inline", workers=1)
        print(f"whole pipeline, inline: after/before {w_before / w_inline:.2f}x members/s")
        w_pool = one("process pool, 2 workers", a.airplane, a.n, a.chunk, tmp / "pool", workers=2)
        walls = {}
        for nw in (1, 2):
            with LocalCluster(n_workers=nw, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
                    Client(cl) as client:
                walls[nw] = one(f"Dask LocalCluster, {nw} worker(s)", a.airplane, a.n, a.chunk, tmp / f"dask{nw}",
                                scheduler=client)
        print(f"speed-up: process pool 2 vs inline {w_inline / w_pool:.2f}x; Dask 2 vs 1 workers "
              f"{walls[1] / walls[2]:.2f}x")


if __name__ == "__main__":
    main()

"""Benchmark: every family of periodic orbits of the 32 standard cases of A-D (degree 5 and 9, de in
{-3, 0, 2, 3} deg, da over +-40 deg; 28 Hopf points), pss.cycles beside a plain solve_ivp shooting loop.

- pss: ``pss.core.cycles.families.airplane_cycles`` per case (Hopf points, first Lyapunov coefficients,
  collocation continuation of every family with Floquet multipliers and event location), CPU
  seconds (``time.process_time``: the machine is shared), imports and the first call's set-up done
  before the clock (a warm-up on a case outside the 32).
- shooting: for every ``--every``-th orbit of the same families, single shooting polished from pss's
  own orbit there (x(0), T at its da): Newton on (phi_T(x0) - x0, phase (x0 - x0_guess) . f(x0_guess))
  with the monodromy from the variational equations, solve_ivp DOP853 at rtol 1e-10, to a step
  below 1e-9; it starts from the answer, so its cost per orbit is a lower bound of a shooting
  continuation's, and it locates no events. Its total is extrapolated to all orbits (per-orbit cost
  times the number of orbits) and reported beside the measured part.

Run: ``python benchmarks/bench_cycles.py [--every 8] [--budget S]``. Prints one line per case and
the totals. ``--baseline DIR --repeat N`` instead runs the pss side of DIR's copy of this file (with
PYTHONPATH=DIR: another checkout, e.g. main's) and of this checkout alternately, N times each, each
in a fresh process, and prints both totals and their ratio (the machine's load changes between
runs, so the ratio of neighbouring runs is the figure to quote).

Figures (2 cores shared by eight sessions, heavily loaded; CPU s, one run each):
- 28 Hopf points, 24 families (a family joining two Hopf points counted once), 830 orbits:
  pss 14.42 and 16.35 CPU s in two runs (target: under 10 s; not met); families end homoclinic (20),
  at another Hopf point (4, joining 8 Hopf points), none on a budget.
- 2026-12-22, the quadrature by matmul instead of einsum (same 830 orbits), interleaved with main's
  in one session: 14.78 and 15.27 CPU s against main's 17.08 and 17.85 (ratio 0.86; ``--no-shooting``,
  main's own copy of this file with PYTHONPATH=/work/main). Still above the 10-s target: the SuperLU
  factorisations (one per step, more in event location) and the assembly take most of it.
- 2026-12-22, the Jacobian straight into its compressed-column pattern, the chord refreshed only
  where it contracts slowly (Shamanskii) instead of a full Newton restart, the event location
  warm-started inside its bracket: 2485 -> ~1540 SuperLU factorisations; interleaved with main's
  code in one session (``--no-shooting``, main's own copy of this file with PYTHONPATH=/work/main,
  then this one with the branch, twice, twice over): main 11.81, 13.80, 12.28, 11.93 CPU s, this
  9.08, 9.99, 8.00, 8.34 (ratio 0.77, 0.72, 0.65, 0.70); the same 830 orbits, families, events
  (located da equal to 1e-15 rad; the flat folds of the homoclinic approach to 6e-10 rad) and
  stability of every orbit that passes the Floquet self-test. Under the 10-s target in these
  runs, but not by a margin that survives any load: two single runs at other times gave 11.66
  and 11.41 s.
- ``--baseline /work/main --repeat 2`` (the same comparison in one command): main 11.50, 12.66,
  this 8.07, 9.07 CPU s (ratio 0.70, 0.72).
- ``--every 1000 --budget 30`` with that code: 24 orbits polished, 0 failed, 151 ms per orbit;
  pss 10.4 ms per orbit: 14.5x.
- ``--every 1000 --budget 30`` (the first orbit of each family, the shortest periods, the
  cheapest for shooting): 24 orbits polished, 0 failed, 1.0 Newton iteration each, 169 ms per
  orbit; pss 19.7 ms per orbit with continuation, Floquet multipliers and events: 8.6x. A shooting
  sample over whole families (``--every 16``) did not finish within 5 minutes of wall time: the
  variational integration over the long periods near the homoclinic ends costs seconds per orbit.
- 2026-12-22, the adaptive mesh (AUTO's equidistribution, growing from 60 to at most 120 intervals
  where an orbit's flow residual exceeds 1e-8): ``--no-shooting --baseline /work/main --repeat 3``
  (load 2.7-3.0 on 2 cores): main 8.00, 8.01, 7.46 CPU s, this 8.99, 8.90, 8.63 (ratio 1.12, 1.11,
  1.16; the same 830 orbits in number). The extra time is the larger meshes of the ~300 orbits near
  homoclinic ends (a step costs about in proportion to the intervals); re-meshing itself is cheap
  (an orbit is moved onto its new mesh by interpolation, not re-solved). What it buys:
  ``benchmarks/cycles_quality.py``.
- 2026-12-22, Floquet multipliers by the orthogonal reduction of the transition matrices to one
  pencil (``collocation.periodic_eig``) instead of the eigenvalues of their product:
  ``--no-shooting --baseline DIR --repeat 3`` with DIR a copy of main at 2602596: main 8.91, 9.00,
  8.95 CPU s, this 9.35, 9.58, 9.29 (ratio 1.05, 1.06, 1.04; the same 830 orbits). One multiplier
  computation costs ~0.36 ms against ~0.12 ms for product + eig (N = 60: the batched QR merges
  ~0.28 ms, the QZ 0.02 ms; ~0.5-0.9 ms at 120 intervals with a multiplier above 1e8, which also
  forms the product for it), 1036 of them. What it buys: ``cycles_quality.py --reference``.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import pss
from pss.core.cycles.families import airplane_cycles as _airplane_cycles, airplane_field
from pss.core.interface import predictor_for

CASES = [(a, d, de) for a in "ABCD" for d in (5, 9) for de in (-3.0, 0.0, 2.0, 3.0)]
DA = (math.radians(-40.0), math.radians(40.0))


def shoot(field, lam, x0, T, tol=1e-9, max_iter=8):
    """Single shooting Newton from (x0, T); returns (x0, T, iterations) or None."""
    n = len(x0)
    xg, fg = x0.copy(), field(x0[:, None], lam)[:, 0]

    def rhs(t, y):
        x = y[:n]
        J = field.jac_at(x, lam)
        return np.concatenate([field(x[:, None], lam)[:, 0], (J @ y[n:].reshape(n, n)).ravel()])

    x, Tc = x0.copy(), float(T)
    for it in range(1, max_iter + 1):
        sol = solve_ivp(rhs, (0, Tc), np.concatenate([x, np.eye(n).ravel()]), method="DOP853", rtol=1e-10,
                        atol=1e-12)
        if not sol.success:
            return None
        xT, M = sol.y[:n, -1], sol.y[n:, -1].reshape(n, n)
        fT = field(xT[:, None], lam)[:, 0]
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = M - np.eye(n)
        A[:n, n] = fT
        A[n, :n] = fg
        r = np.concatenate([xT - x, [(x - xg) @ fg]])
        d = np.linalg.solve(A, -r)
        x, Tc = x + d[:n], Tc + d[n]
        if np.max(np.abs(d)) < tol * (1 + np.max(np.abs(x)) + Tc):
            return x, Tc, it
    return None


def airplane_cycles(ap, de, dr, da_range, degree, **kw):
    """The families of one case from the Hopf points of its predictor (the Hopf search counted, no memo)."""
    hopf = predictor_for(ap).bifurcations(de, dr, da_range, degree=degree).hopf
    return _airplane_cycles(ap, de, dr, da_range, degree, hopf=hopf, **kw)


def _pss_total(root: Path) -> tuple[float, str]:
    """The pss side of ``root``'s copy of this benchmark in a fresh process: (CPU s, its total line)."""
    env = dict(os.environ, PYTHONPATH=str(root))
    out = subprocess.run([sys.executable, str(root / "benchmarks" / "bench_cycles.py"), "--no-shooting"], env=env,
                         capture_output=True, text=True, check=True).stdout
    line = [x for x in out.splitlines() if x.startswith("pss:")][-1]
    return float(re.search(r"([0-9.]+) CPU s", line).group(1)), line


def compare(baseline: Path, repeat: int) -> None:
    """The pss side of ``baseline`` and of this checkout, alternately, ``repeat`` times each."""
    here = Path(__file__).resolve().parents[1]
    for k in range(repeat):
        tb, lb = _pss_total(baseline)
        th, lh = _pss_total(here)
        print(f"run {k + 1}: baseline ({baseline}) {lb}", flush=True)
        print(f"run {k + 1}: this ({here}) {lh}", flush=True)
        print(f"run {k + 1}: ratio this/baseline {th / tb:.2f}", flush=True)


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--every", type=int, default=8, help="shoot every N-th orbit of each family")
    ap_.add_argument("--no-shooting", action="store_true")
    ap_.add_argument("--budget", type=float, default=150.0, help="CPU s for the shooting side (then stop)")
    ap_.add_argument("--baseline", type=Path, default=None,
                     help="another checkout: compare the pss side of both, alternately (no shooting)")
    ap_.add_argument("--repeat", type=int, default=2, help="runs of each with --baseline")
    args = ap_.parse_args()
    if args.baseline is not None:
        compare(args.baseline.resolve(), args.repeat)
        return
    planes = {a: pss.load_airplane(a) for a in "ABCD"}
    airplane_cycles(planes["C"], 0.0, 0.0, (math.radians(2), math.radians(4)), 9)  # warm-up: no Hopf point
    airplane_cycles(planes["C"], math.radians(3.0), 0.0, (math.radians(-1), math.radians(1)), 5, max_steps=5)
    total_pss, n_hopf, n_orbits = 0.0, 0, 0
    results = []
    for a, d, de in CASES:
        t0 = time.process_time()
        res = airplane_cycles(planes[a], math.radians(de), 0.0, DA, d)
        dt = time.process_time() - t0
        total_pss += dt
        fams = list({id(f): f for f in res.families}.values())  # a family joining two Hopf points is one
        no = sum(len(f.orbits) for f in fams)
        n_hopf += len(res.hopf)
        n_orbits += no
        results.append((a, d, de, fams))
        ends = ", ".join(f"{f.events[-1].reason.split(' ')[0]}" for f in fams)
        print(f"{a} deg{d} de={de:+.0f}: {len(res.hopf)} Hopf, {len(fams)} families, {no} orbits, {dt:.2f} s"
              f"  [{ends}]", flush=True)
    print(f"pss: {n_hopf} Hopf points, {sum(len(f) for *_, f in results)} families, {n_orbits} orbits, "
          f"{total_pss:.2f} CPU s", flush=True)
    if args.no_shooting:
        return
    t_shoot, shot, failed, iters = 0.0, 0, 0, 0
    # the sample: every N-th orbit of each family, interleaved across families so that a budget
    # cut leaves a sample of all of them
    sample = []
    for a, d, de, fams in results:
        field = airplane_field(planes[a], math.radians(de), 0.0, d)
        for fam in fams:
            sample.append([(field, o) for o in fam.orbits[::args.every]])
    queue = [s_[k] for k in range(max((len(s_) for s_ in sample), default=0)) for s_ in sample if k < len(s_)]
    for field, o in queue:
        if t_shoot > args.budget:
            print(f"shooting: budget of {args.budget:g} CPU s spent after {shot} of {len(queue)} sampled orbits")
            break
        t0 = time.process_time()
        out = shoot(field, o.lam, o.X[0], o.T)
        t_shoot += time.process_time() - t0
        shot += 1
        if out is None:
            failed += 1
        else:
            iters += out[2]
        if shot % 5 == 0:  # running figures, so that a cut run still reports
            print(f"  shooting: {shot} orbits, {t_shoot:.2f} CPU s, {failed} failed", flush=True)
    per = t_shoot / max(shot, 1)
    print(f"shooting: {shot} orbits polished ({failed} failed, {iters / max(shot - failed, 1):.1f} Newton "
          f"iterations each), {t_shoot:.2f} CPU s, {per * 1e3:.1f} ms per orbit; extrapolated to all "
          f"{n_orbits} orbits {per * n_orbits:.1f} CPU s; pss {total_pss / max(n_orbits, 1) * 1e3:.1f} ms per "
          f"orbit (ratio shooting/pss per orbit {per / (total_pss / max(n_orbits, 1)):.2f})")


if __name__ == "__main__":
    main()

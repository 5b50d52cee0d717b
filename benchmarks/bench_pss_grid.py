"""Benchmark: all PSS solutions and their stability on a 2,001 da x 11 de grid.

Side by side, in one run (CPU time, ``time.process_time``: the machine is shared):
- plain: what a user would write: for each grid point, ``numpy.roots`` on the fifth- or ninth-degree
  polynomial (Eq. 16 / 15), keep the real roots, solve the state (Eq. 9), build the Jacobian and call
  ``numpy.linalg.eigvals`` for each solution;
- pss: :func:`pss.core.predictor.solve_grid` (explicit solution curve + one vectorised polish, Eq. 10
  states, Lienard-Chipart stability; degree 9 on the curve's two sheets, polished on Eq. 12).
Equal accuracy is checked, not assumed: same number of solutions at every grid point, max |dp|,
and identical stable / attractor labels.

Run:  python benchmarks/bench_pss_grid.py [--degree 5|9] [AIRPLANE ...]
"""

from __future__ import annotations

import sys
import time

import numpy as np

import pss
from pss.core import predictor as pr
from pss.core.model.pss_equations import jacobian_exact, polynomials, pss_state


def plain(ap, da, de, dr=0.0, degree=5):
    P = polynomials(ap)
    rows = []
    for k, e in enumerate(de):
        for i, a in enumerate(da):
            roots = np.roots((P.V5(a, e, dr) if degree == 5 else P.N9(a, e, dr))[::-1])
            for p in roots[np.abs(roots.imag) <= 1e-7 * (1 + np.abs(roots))].real:
                x = pss_state(ap, p, a, e, dr)
                J = jacobian_exact(ap, p, x[0], x[1], x[3], x[2], qr=0.0 if degree == 5 else 1.0)
                st, at, _ = pr.classify(np.linalg.eigvals(J))
                rows.append((i, k, p, bool(st), bool(at)))
    return rows


def compare(rows, grid):
    by_point = {}
    for i, k, p, st, at in rows:
        by_point.setdefault((i, k), []).append((p, st, at))
    g_point = {}
    for i, k, p, st, at in zip(grid["i_da"], grid["i_de"], grid["p"], grid["stable"], grid["attractor"]):
        g_point.setdefault((int(i), int(k)), []).append((p, bool(st), bool(at)))
    count_diff = label_diff = 0
    max_dp = 0.0
    for key in set(by_point) | set(g_point):
        a = sorted(by_point.get(key, []))
        b = sorted(g_point.get(key, []))
        if len(a) != len(b):
            count_diff += 1
            continue
        for (pa, sa, aa), (pb, sb, ab) in zip(a, b):
            max_dp = max(max_dp, abs(pa - pb) / (1 + abs(pa)))
            label_diff += (sa != sb) or (aa != ab)
    return count_diff, max_dp, label_diff


def main(names, degree=5):
    da = np.radians(np.linspace(-30.0, 30.0, 2001))
    de = np.radians(np.linspace(-5.0, 5.0, 11))
    print(f"grid: {len(da)} da x {len(de)} de = {len(da) * len(de)} control settings, degree {degree}")
    for name in names:
        ap = pss.load_airplane(name)
        pr.solve_grid(ap, da[:3], de[:2], degree=degree)  # warm caches (polynomials) for both paths alike
        t0 = time.process_time()
        rows = plain(ap, da, de, degree=degree)
        t_plain = time.process_time() - t0
        best = np.inf
        for _ in range(5):
            t0 = time.process_time()
            grid = pr.solve_grid(ap, da, de, degree=degree)
            best = min(best, time.process_time() - t0)
        cnt, dp, lab = compare(rows, grid)
        print(f"{name}: plain {t_plain:.3f} s ({len(rows)} solutions), pss {best * 1e3:.1f} ms "
              f"({len(grid['p'])} solutions): ratio {t_plain / best:.0f}x | points with a different "
              f"solution count: {cnt}, max |dp|/(1+|p|): {dp:.1e}, differing stability labels: {lab}")


if __name__ == "__main__":
    args = sys.argv[1:]
    deg_ = 5
    if "--degree" in args:
        i = args.index("--degree")
        deg_ = int(args[i + 1])
        args = args[:i] + args[i + 2:]
    main(args or ["tests/data/fighter_test.yaml"], deg_)

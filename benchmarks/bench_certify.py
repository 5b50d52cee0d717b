"""Benchmark: the no-jump certificate (ball arithmetic) beside dense sampling of the same box.

Side by side, in one run, for each box:
- certify: :func:`pss.certify` (a proof over every point of the box, or a witness);
- sampling: :func:`pss.core.predictor.solve` on a grid of the box (``--n`` points per active
  control), checking the same statement at the grid points only (basic branch present and an
  attractor; for 'unique' also a single solution).
The two verdicts are printed together: a certified box must show no failure on the grid, and a
refuted box's witness is a point where solve shows the failure. Ratios are what to read: the
machine is shared, so absolute times move with the load.

Run:  python benchmarks/bench_certify.py [--n 41]
"""

from __future__ import annotations

import argparse
import itertools
import math
import time

import numpy as np

import pss
from pss.core import predictor
from pss.core.certify.certificate import failure_at

BOXES = [  # airplane, da_deg, de_deg, dr_deg, degree, level
    ("A", (-5, 5), (-1, 1), 0.0, 5, "basic"),
    ("A", (-5, 5), (-1, 1), 0.0, 9, "basic"),
    ("A", (-3, 3), 0.0, 0.0, 5, "unique"),
    ("B", (-3, 3), (-2, 2), 0.0, 5, "basic"),
    ("C", (-20, 20), (-3, 3), (-2, 2), 5, "unique"),
    ("C", (-10, 10), (-1, 1), (-1, 1), 5, "unique"),
    ("C", (-10, 10), (-1, 1), (-1, 1), 9, "unique"),
    ("D", (-50, 50), (-3, 3), 0.0, 5, "unique"),
    ("D", (-55, 55), 0.0, 0.0, 9, "unique"),
    ("D", (-58, 58), 0.0, 0.0, 5, "unique"),
]


def _axis(v, n):
    return np.linspace(v[0], v[1], n) if isinstance(v, tuple) else np.array([v])


def sample(ap, da, de, dr, degree, level, n):
    """Dense sampling with the predictor: (failures found, points)."""
    fails, count = 0, 0
    for a, e, r in itertools.product(_axis(da, n), _axis(de, max(5, n // 8)), _axis(dr, max(5, n // 8))):
        count += 1
        if failure_at(ap, math.radians(a), math.radians(e), math.radians(r), degree, level):
            fails += 1
    return fails, count


def main():
    ap_ = argparse.ArgumentParser()
    ap_.add_argument("--n", type=int, default=41, help="grid points along da (de, dr get n/8, at least 5)")
    args = ap_.parse_args()
    print(f"{'box':58s} {'certify':>10s} {'t_cert s':>9s} {'pieces':>7s} {'grid fails':>11s} {'t_grid s':>9s} "
          f"{'ratio':>6s}")
    for name, da, de, dr, degree, level in BOXES:
        ap = pss.load_airplane(name)
        predictor.prepared_curve.cache_clear()
        t0 = time.perf_counter()
        res = pss.certify(ap, da, de, dr, degree=degree, level=level)
        t1 = time.perf_counter()
        predictor.prepared_curve.cache_clear()
        fails, count = sample(ap, da, de, dr, degree, level, args.n)
        t2 = time.perf_counter()
        label = f"{name} da={da} de={de} dr={dr} deg={degree} {level}"
        print(f"{label:58s} {res.status:>10s} {t1 - t0:9.2f} {res.cells_examined:7d} {fails:5d}/{count:<5d} "
              f"{t2 - t1:9.2f} {(t1 - t0) / (t2 - t1):6.2f}")
        if res.witness:
            w = res.witness
            print(f"{'':4s}witness da={w['da_deg']:.6g} de={w['de_deg']:.6g} dr={w['dr_deg']:.6g}: {w['reason']}")
        if res.status == "certified" and fails:
            print(f"{'':4s}!! certified box with {fails} failing grid points")


if __name__ == "__main__":
    main()

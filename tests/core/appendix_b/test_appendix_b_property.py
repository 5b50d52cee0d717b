"""Property test of the Appendix B predictor (CI sample of benchmarks/sweep_appendix_b.py).

A seeded random sample of the sweep's one-derivative perturbations (every derivative key of the
schema is in the population; linear, alpha-polynomial and alpha-table airplanes; degrees 5 and 9;
x0.5 / x2 of non-zero keys, +-small values of zero keys). Each call must: raise nothing; stay
within 10 s of CPU and 500 MB of peak memory above the imported package without reaching the
tracer's internal budget; give folds that are verified zero eigenvalues (recomputed), no duplicate
fold or Hopf point; and at each da of a grid, away from bifurcations, contain every solution that
an independent search finds (damped Newton on the five equations (A1)-(A5) from a dense set of
starts over the derived search box), with equal counts. See that module for the details.

The sample: 30 calls (at most 60 by the project's CI budget), 3 da values each (the sweep uses 9),
about 30 s of CPU on an idle machine.
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "benchmarks"))

import sweep_appendix_b as S  # noqa: E402

N_SAMPLE = 30
SEED = 20261222
GRID_DEG = np.array([-23.877, 3.123, 31.123])

_ALL = S.cases("ci")
_PICK = sorted(np.random.default_rng(SEED).choice(len(_ALL), N_SAMPLE, replace=False))
SAMPLE = [_ALL[i] for i in _PICK]


def test_the_population_covers_every_key_airplane_and_degree():
    assert {c[1] for c in _ALL} == set(S.KEYS)
    assert {c[0] for c in _ALL} == {"linear", "poly", "table"}
    assert {c[4] for c in _ALL} == {5, 9}
    assert len(SAMPLE) <= 60


@pytest.mark.parametrize("case", SAMPLE, ids=[f"{c[0]}-{c[1]}{c[2]}{c[3]:g}-deg{c[4]}" for c in SAMPLE])
def test_appendix_b_property(case):
    row = S.check_case(case, grid=GRID_DEG)
    assert row["failures"] == []
    assert row["grid_checked"] >= 1
    assert row["grid_counts_equal"] == row["grid_checked"], row.get("count_diff")

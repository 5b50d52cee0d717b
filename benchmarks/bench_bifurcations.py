"""Benchmark: every fold and Hopf point of A-D, degrees 5 and 9, de in {-3, 0, 2, 3} deg, da over +-40 deg.

Side by side, in one run (interleaved repeats, each in a fresh process so that no cache is warm;
imports, and pandas' one-off set-up of its first DataFrame, are done before the clock starts, as
AUTO-07p's compile is excluded from its figure):
- previous: before issue 14 (``pss.folds`` + ``pss.hopf``, each building the whole branch set again),
  from git commit ``PREVIOUS`` (``git archive``) into a temp dir;
- main: ``pss.bifurcations`` as merged before this branch (commit ``MAIN``), likewise;
- pss: ``pss.bifurcations`` (one branch computation for folds, Hopf points and labels), this worktree,
  one call per case;
- pss batch: the same, one call per (airplane, degree) with the four elevator values as a list
  (``pss.bifurcations(ap, [-3, 0, 2, 3], ...)``: their curves are built, refined, labelled and
  searched together; the per-case point counts must equal the single calls', and
  tests/core/polynomial/test_bifurcations_batch.py checks every array bit for bit);
- plain: the plain alternative, a dense aileron sweep (0.1 deg) with ``numpy.roots`` of Eq. (16) /
  (15) at every point, a fold being a change in the number of real roots (located to 0.1 deg only;
  it finds no Hopf points and cannot tell a fold from a root crossing a root of Q).
Each side reports the CPU time of the 32 cases (``time.process_time``: the machine is shared, and
wall time on it measures the other users as much as the code), min over repeats, and the points
found. AUTO-07p's figure for the same 32 cases is 2 s (peers.md: 2 cores, compile excluded, min of 5
interleaved repeats); it is cited, not rerun here (benchmarks/bench_auto07p.py does).

The child runs ``gc.collect()`` before the clock (``--no-gc-collect``: not): otherwise the first
full collection of the import heap (pandas, pyarrow, scipy: 35-71 ms measured with gc.callbacks)
falls inside the timed loop, wherever the allocation count happens to cross the threshold.

Figures (2 cores shared with other sessions; min of 5 interleaved, CPU s, 56 folds and 28 Hopf points
on every side but previous; per-case counts identical to main):
- branch issue-14-batch, main = 3c37894, without the gc.collect (as measured before): previous 3.683,
  main 0.332, pss 0.292 (1.14x main), plain 1.060;
- the same with the gc.collect: previous 3.556, main 0.296, pss 0.232 (1.28x main), plain 0.957.
  The issue's target (under 0.2 s) is not reached.
- this session, main = 52f2569 (the end of the last one), after batching (one run each, min of 5,
  load 1.1-1.3): with the gc.collect previous 3.389, main 0.234, pss 0.211 (1.11x main), pss batch
  0.148 (1.58x main), plain 0.960; without it (--no-gc-collect) previous 3.330, main 0.282, pss 0.248,
  pss batch 0.184 (1.53x main), plain 0.999. The target is met by the batched call only.
- after the ninth-degree nodes became exact breakpoints (fewer sliver pieces on B at degree 9; two
  runs, load 0.9-1.2): with the gc.collect main 0.226 / 0.233, pss 0.193 / 0.193, pss batch
  0.138 / 0.145; without it main 0.259, pss 0.223, pss batch 0.168. Both ways of calling meet the
  target with the gc.collect; without it, the batched call.

Run:  python benchmarks/bench_bifurcations.py [--repeats 5] [--previous 5a89786] [--main 52f2569]
      [--no-gc-collect]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

PREVIOUS = "5a89786"
MAIN = "52f2569"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CHILD = r"""
import json, math, sys, time, warnings
warnings.simplefilter("ignore")
import numpy as np
import pss
from pss.airplane_file import load_airplane
mode = sys.argv[1]
aps = [load_airplane(n) for n in "ABCD"]
pss.folds, pss.hopf  # imports (pandas, scipy) before the clock starts
import pandas as pd
pd.DataFrame({"s": ["a"], "x": [1.0]}).sort_values("x")  # pandas' one-off first-frame set-up, likewise
import gc
if "--no-gc-collect" not in sys.argv:
    gc.collect()  # the import heap's first full collection (~70 ms with pandas/pyarrow/scipy), likewise
if mode == "plain":
    from pss.core.model.pss_equations import polynomials
    sweep = np.radians(np.arange(-40.0, 40.0 + 1e-9, 0.1))
t0, w0 = time.process_time(), time.perf_counter()
folds = hopf = 0
pts = []
DES = (-3.0, 0.0, 2.0, 3.0)
for ap in aps:
    for degree in (5, 9):
        if mode == "batch":  # one call for the four elevator values
            b = pss.bifurcations(ap, list(DES), 0.0, (-40.0, 40.0), degree)
            f, h = b["folds"], b["hopf"]
            folds += len(f); hopf += len(h)
            for de in DES:
                fd = f[f["de_deg"] == de]
                pts.append([ap.name, degree, de, len(fd), int(fd["near_q0"].sum()), int((h["de_deg"] == de).sum())])
            continue
        for de in DES:
            if mode == "plain":
                P = polynomials(ap)
                n = []
                for da in sweep:
                    c = P.V5(da, math.radians(de), 0.0) if degree == 5 else P.N9(da, math.radians(de), 0.0)
                    r = np.roots(c[::-1])
                    n.append(int(np.sum(np.abs(r.imag) <= 1e-7 * (1 + np.abs(r)))))
                nf = int(np.sum(np.abs(np.diff(n)) // 2))
                folds += nf
                pts.append([ap.name, degree, de, nf, 0, 0])
                continue
            if mode == "new":
                b = pss.bifurcations(ap, de, 0.0, (-40.0, 40.0), degree)
                f, h = b["folds"], b["hopf"]
            else:
                f = pss.folds(ap, de, 0.0, (-40.0, 40.0), degree)
                h = pss.hopf(ap, de, 0.0, (-40.0, 40.0), degree)
            folds += len(f); hopf += len(h)
            false = int(f["near_q0"].sum()) if "near_q0" in f else 0
            pts.append([ap.name, degree, de, len(f), false, len(h)])
cpu, wall = time.process_time() - t0, time.perf_counter() - w0
print(json.dumps(dict(cpu=cpu, wall=wall, folds=folds, hopf=hopf, pts=pts)))
"""


def run(mode: str, path: str, cwd: str, gc_collect: bool = True) -> dict:
    env = dict(os.environ, PYTHONPATH=path)
    # cwd: a directory holding no pss package (python -c puts the cwd first on sys.path)
    args = [sys.executable, "-c", CHILD, mode] + ([] if gc_collect else ["--no-gc-collect"])
    out = subprocess.run(args, env=env, capture_output=True, text=True, check=True, cwd=cwd)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _archive(commit: str, dest: str) -> None:
    arch = subprocess.run(["git", "-C", ROOT, "archive", commit, "pss"], capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", dest], input=arch, check=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--previous", default=PREVIOUS)
    ap.add_argument("--main", default=MAIN)
    ap.add_argument("--no-gc-collect", action="store_true",
                    help="leave the import heap's first full garbage collection inside the clock (as before)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as prev, tempfile.TemporaryDirectory() as mainw, \
            tempfile.TemporaryDirectory() as empty:
        _archive(a.previous, prev)
        _archive(a.main, mainw)
        sides = {"previous": ("old", prev), "main": ("new", mainw), "pss": ("new", ROOT),
                 "pss batch": ("batch", ROOT), "plain": ("plain", ROOT)}
        res = {s: [] for s in sides}
        for _ in range(a.repeats):
            for s, (mode, path) in sides.items():
                res[s].append(run(mode, path, empty, not a.no_gc_collect))
    print(f"32 cases (A-D x degree 5, 9 x de -3, 0, 2, 3 deg), da +-40 deg; min of {a.repeats} interleaved; "
          f"previous = {a.previous}, main = {a.main}")
    print(f"{'side':10s} {'cpu s':>8s} {'wall s':>8s} {'folds':>6s} {'near-Q0 folds':>14s} {'Hopf':>5s}")
    best = {}
    for side, rs in res.items():
        cpu = min(r["cpu"] for r in rs)
        wall = min(r["wall"] for r in rs)
        false = sum(p[4] for p in rs[0]["pts"])
        best[side] = cpu
        print(f"{side:10s} {cpu:8.3f} {wall:8.3f} {rs[0]['folds']:6d} {false:14d} {rs[0]['hopf']:5d}")
    same = res["pss"][0]["pts"] == res["main"][0]["pts"] == res["pss batch"][0]["pts"]
    print(f"speed-up (cpu): pss vs previous {best['previous'] / best['pss']:.1f}x, vs main "
          f"{best['main'] / best['pss']:.2f}x; pss batch vs main {best['main'] / best['pss batch']:.2f}x; "
          f"per-case counts identical to main (pss, pss batch): {same}; "
          f"AUTO-07p (peers.md): 2 s wall for the same cases")


if __name__ == "__main__":
    main()

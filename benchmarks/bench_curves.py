"""Benchmark: building the 32 solution curves (A-D, degrees 5 and 9, de in {-3, 0, 2, 3} deg, dr = 0).

Only ``SolutionCurve`` construction (breakpoints, verified folds, pieces), the part of the linear
predictor that :meth:`SolutionCurve.many` batches. Side by side, interleaved repeats, each in a fresh
process; CPU time (``time.process_time``), min over repeats:
- main, one by one: ``SolutionCurve(ap, de, 0, degree)`` at git commit ``--main`` (``git archive``
  into a temp dir);
- pss, one by one: the same call in this worktree;
- pss, batched: ``SolutionCurve.many(ap, [(de, 0, degree) for de in des])``, one call per (airplane,
  degree), 4 curves each;
- pss, per airplane: one ``SolutionCurve.many`` call per airplane, both degrees (8 curves).
Before the clock: the airplanes' polynomials (``pss.core.model.pss_equations.polynomials``) are built and
two unrelated curves constructed (first-call costs), then the memoised root caches are emptied
(``_real_roots_cached``, ``_sign_changes_cached``: polynomials that do not depend on the controls
are computed once per airplane inside the timed loop, as in a cold run) and ``gc.collect()`` run.

Run:  python benchmarks/bench_curves.py [--repeats 5] [--main 52f2569]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import gc, math, sys, time, warnings
warnings.simplefilter("ignore")
from pss.airplane_file import load_airplane
import pss.core.polynomial.curve as C
try:  # the root caches: pss.core.polynomial.roots since the curve module was split by concept, pss.core.polynomial.curve before
    import pss.core.polynomial.roots as RT
except ImportError:
    RT = C
from pss.core.model.pss_equations import polynomials
mode = sys.argv[1]
aps = [load_airplane(n) for n in "ABCD"]
des = [math.radians(d) for d in (-3.0, 0.0, 2.0, 3.0)]
for ap in aps:
    polynomials(ap)
C.SolutionCurve(aps[0], 0.01, 0.0, 5), C.SolutionCurve(aps[1], 0.01, 0.0, 9)
RT._real_roots_cached.cache_clear()
RT._sign_changes_cached.cache_clear()
gc.collect()
t = time.process_time()
n = 0
for ap in aps:
    for degree in (5, 9):
        if mode == "batch":
            cs = C.SolutionCurve.many(ap, [(de, 0.0, degree) for de in des])
        elif mode == "single":
            cs = [C.SolutionCurve(ap, de, 0.0, degree) for de in des]
        else:  # "airplane": both degrees of an airplane in one batch
            cs = C.SolutionCurve.many(ap, [(de, 0.0, degree) for degree in (5, 9) for de in des]) if degree == 5 else []
        n += sum(len(c.verified["p"]) for c in cs)
print(time.process_time() - t, n)
"""


def _run(path: Path, mode: str) -> tuple[float, int]:
    env = dict(os.environ, PYTHONPATH=str(path))
    out = subprocess.run([sys.executable, "-c", CHILD, mode], env=env, capture_output=True, text=True, check=True)
    t, n = out.stdout.split()
    return float(t), int(n)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--main", default="52f2569", help="git commit of the one-by-one reference")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "main"
        ref.mkdir()
        tar = Path(tmp) / "main.tar"
        subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(tar), a.main, "pss"], check=True)
        with tarfile.open(tar) as tf:
            tf.extractall(ref)
        sides = {"main, one by one": (ref, "single"), "pss, one by one": (ROOT, "single"),
                 "pss, batched": (ROOT, "batch"), "pss, per airplane": (ROOT, "airplane")}
        best = {k: float("inf") for k in sides}
        folds = {}
        for _ in range(a.repeats):
            for k, (path, mode) in sides.items():
                t, n = _run(path, mode)
                best[k] = min(best[k], t)
                folds[k] = n
    m = best["main, one by one"]
    for k, t in best.items():
        print(f"{k:18s} {t * 1000:7.1f} ms CPU  ({t / m:.2f} x main)  {folds[k]} verified folds")


if __name__ == "__main__":
    main()

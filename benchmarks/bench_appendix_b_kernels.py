"""Benchmark: the small-batch kernels of the Appendix-B predictor, this worktree beside a base commit.

The Appendix-B predictor spends most of its time in a few kernels called on small batches (a
Newton step evaluates 3..200 points at once), where numpy's per-call overhead dominates:

- ``derivatives_at``: :meth:`pss.core.model.airplane.Airplane.derivatives_at` (every derivative at alpha);
- ``rates5``: :func:`pss.core.model.appendix_a.rates5`, real and complex states;
- ``affine``: :func:`pss.core.appendix_b.equations._affine_system` (4 unknowns, with the q r coefficient);
  ``affine_rows`` the same as the row tracer calls it (p = 0, 1, -2.5 against n rows of alpha);
- ``jacobian``: :func:`pss.core.appendix_b.predictor.jacobian` (complex step, Eq. (17) order);
- ``reduce_pa``: :func:`pss.core.appendix_b.predictor.reduce_pa` with and without the q r term;
- ``polish``: :func:`pss.core.appendix_b.predictor.polish` (one point, Newton on (A1)-(A5)).

Side by side in one process: the base commit's ``pss`` (``git archive BASE pss`` into a temp dir,
imported as the package ``pss_base``; ``pss/core`` imports only relatively) and this worktree's.
Both sides get the same airplane (rebuilt from the base's own classes) and the same random states
(p in [-4, 4] rad/s, dalpha in [-0.5, 0.7] rad, q, r, beta, da of a PSS's size). Each timing is the
minimum per call over ``--repeats`` blocks, base and new blocks interleaved (the machine is shared:
compare the ratio, not the microseconds). The table also shows the largest relative difference of
the outputs (``0`` = bit-identical; NaN in the same places counts as equal).

Run:  python benchmarks/bench_appendix_b_kernels.py [--base 3b41918] [--sizes 1,18,54,500,5000]
      [--airplane FILE ...] [--repeats 7] [--only affine,jacobian]
Not run in CI.
"""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

import numpy as np

import pss.core.appendix_b.equations as E
import pss.core.appendix_b.predictor as P
import pss.core.model.airplane as M
import pss.core.model.appendix_a as AA
from pss.airplane_file import load_airplane

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
DEFAULT_AIRPLANES = (str(DATA / "nonlinear_fighter.yaml"), str(DATA / "table_fighter.yaml"), "A")
KERNELS = ("derivatives_at", "rates5", "rates5c", "affine", "affine_rows", "jacobian", "reduce_pa", "reduce_pa0",
           "polish")


def load_base(commit: str, where: Path):
    """The base commit's ``pss`` package, imported as ``pss_base`` from ``where``."""
    tar = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "pss"], check=True,
                         capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(tar)) as t:
        t.extractall(where, filter="data")
    (where / "pss").rename(where / "pss_base")
    sys.path.insert(0, str(where))
    mods = {n: importlib.import_module(f"pss_base.core.{n}") for n in
            ("model.airplane", "model.appendix_a", "appendix_b.equations", "appendix_b.predictor")}
    return mods


def to_base(ap, Mb):
    """The same airplane built from the base's classes (``Mb``: its pss.core.model.airplane)."""
    def conv(v):
        if isinstance(v, M.AlphaPoly):
            return Mb.AlphaPoly(v.coeffs)
        if isinstance(v, M.AlphaTable):
            return Mb.AlphaTable(v.alpha, v.values)
        return v
    d = Mb.Derivatives(**{k: conv(v) for k, v in ap.derivatives.as_dict().items()})
    return Mb.Airplane(name=ap.name, speed_fps=ap.speed_fps, qbar_psf=ap.qbar_psf, alpha0=ap.alpha0,
                       theta0=ap.theta0, Ix=ap.Ix, Iy=ap.Iy, Iz=ap.Iz, derivatives=d)


def states(n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    p = rng.uniform(-4, 4, n)
    a = rng.uniform(-0.5, 0.7, n)
    q, r, beta = rng.normal(0, 0.1, n) * p, rng.normal(0, 0.3, n) * p, rng.normal(0, 0.05, n)
    da = rng.uniform(-0.3, 0.3, n)
    return p, q, r, a, beta, da


def calls(ap, mods, n):
    """kernel -> zero-argument callable for one side (mods: airplane, appendix_a, equations, predictor)."""
    _, A, Eq, Pr = mods
    p, q, r, a, beta, da = states(n)
    de, dr = 0.02, 0.01
    ca = a + 1e-30j
    x0 = np.array([p[0], q[0], r[0], a[0], beta[0]])
    ps = np.array([0.0, 1.0, -2.5])[:, None]  # the row tracer's call: 3 values of p against n rows
    return {
        "derivatives_at": lambda: ap.derivatives_at(a),
        "rates5": lambda: A.rates5(ap, p, q, r, a, beta, da, de, dr),
        "rates5c": lambda: A.rates5(ap, p, q, r, ca, beta, da, de, dr),
        "affine": lambda: Eq._affine_system(ap, p, a, de, dr, Eq._UNKNOWNS, with_qr=True),
        "affine_rows": lambda: Eq._affine_system(ap, ps, a[None, :], de, dr, Eq._UNKNOWNS, with_qr=True),
        "jacobian": lambda: Pr.jacobian(ap, p, q, r, a, beta, da, de, dr, 1.0),
        "reduce_pa": lambda: Pr.reduce_pa(ap, p, a, de, dr, 1.0),
        "reduce_pa0": lambda: Pr.reduce_pa(ap, p, a, de, dr, 0.0),
        "polish": lambda: Pr.polish(ap, x0, da[0], de, dr, 1.0, iters=4),
    }


def _flat(out):
    if isinstance(out, dict):
        return [np.asarray(out[k]) for k in sorted(out)]
    if isinstance(out, (tuple, list)):
        return [np.asarray(v) for v in out]
    if hasattr(out, "as_dict"):
        return [np.asarray(v) for v in out.as_dict().values()]
    return [np.asarray(out)]


def rel_diff(old, new) -> float:
    """Largest |new - old| / |old| over every output element (NaN where both are NaN: equal)."""
    worst = 0.0
    for o, w in zip(_flat(old), _flat(new)):
        o, w = np.broadcast_arrays(o, w)
        same = (o == w) | (np.isnan(o) & np.isnan(w))
        if np.all(same):
            continue
        d = np.abs(w - o)[~same] / np.abs(o)[~same]
        worst = max(worst, float(np.nanmax(np.where(np.isnan(d), np.inf, d))))
    return worst


def per_call(f, budget: float = 0.02) -> tuple[int, float]:
    k, t = 1, 0.0
    while True:
        t0 = time.perf_counter()
        for _ in range(k):
            f()
        t = time.perf_counter() - t0
        if t > budget or k > 1 << 16:
            return k, t / k
        k *= 4


def main() -> int:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--base", default="3b41918")
    ap_.add_argument("--sizes", default="1,18,54,500,5000")
    ap_.add_argument("--airplane", nargs="*", default=list(DEFAULT_AIRPLANES))
    ap_.add_argument("--repeats", type=int, default=7)
    ap_.add_argument("--only", default=",".join(KERNELS))
    args = ap_.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    only = args.only.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        base = load_base(args.base, Path(tmp))
        new = (M, AA, E, P)
        bm = tuple(base[k] for k in ("model.airplane", "model.appendix_a", "appendix_b.equations",
                                     "appendix_b.predictor"))
        print(f"base {args.base} vs worktree {ROOT}; per call, min of {args.repeats} interleaved blocks")
        print(f"{'airplane':<18} {'kernel':<15} {'n':>5} {'base us':>9} {'new us':>9} {'ratio':>6}  max rel diff")
        for f in args.airplane:
            apn = load_airplane(f)
            apb = to_base(apn, base["model.airplane"])
            for kern in only:
                for n in sizes:
                    if kern == "polish" and n != sizes[0]:
                        continue
                    fb, fn = calls(apb, bm, n)[kern], calls(apn, new, n)[kern]
                    diff = rel_diff(fb(), fn())
                    kb, _ = per_call(fb)
                    kn, _ = per_call(fn)
                    tb = tn = np.inf
                    for _ in range(args.repeats):
                        t0 = time.perf_counter()
                        for _ in range(kb):
                            fb()
                        tb = min(tb, (time.perf_counter() - t0) / kb)
                        t0 = time.perf_counter()
                        for _ in range(kn):
                            fn()
                        tn = min(tn, (time.perf_counter() - t0) / kn)
                    nn = 1 if kern == "polish" else n
                    print(f"{apn.name:<18} {kern:<15} {nn:>5} {tb * 1e6:9.1f} {tn * 1e6:9.1f} "
                          f"{tb / tn:6.2f}  {diff:.2g}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Batch path against a loop of solve_ivp calls: 500 cases x 10 s of the Appendix-A model.

Run:  python benchmarks/bench_batch_integrate.py [--n 500] [--airplane A] [--single-only]

Second table (issue 14): the single-case path, :func:`pss.core.simulate.integrate.integrate` (what ``pss run``
calls per simulation), against its previous formulation (``ControlTable.values`` at every right-hand
side call, the state as numpy scalars), interleaved, with a bit-for-bit comparison of the outputs.

Both sides use the same tolerances (rtol 1e-10, atol 1e-12: the defaults). "Equal accuracy" is
measured, not assumed: on a subset of cases both are compared with a tight reference
(solve_ivp DOP853, rtol 1e-13, atol 1e-15) and the max state difference of each is printed.
The loop side is :func:`pss.core.simulate.integrate.integrate`, i.e. solve_ivp(DOP853) per case, stopped
at the input breakpoints. Airplane: the built-in A if it exists, else tests/data/fighter_test.yaml
with L_p = -1 (so that many cases jump, the hard part for an integrator).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from pss.airplane_file import builtin_names, load_airplane
from pss.core.model.inputs import Schedule
from scipy.integrate import solve_ivp

from pss.core.model.appendix_a import rhs7
from pss.core.simulate.integrate import (ATOL, RTOL, ControlTable, _diverged, gravity_of, initial_state, integrate,
                                integrate_batch, output_grid)


def integrate_previous(ap, schedule: Schedule, t_end: float = 10.0, model: str = "appendix_a",
                       dt_out: float = 0.01) -> np.ndarray:
    """The single-case path as it was before issue 14's speed-up (states only, successful runs):
    ControlTable.values evaluated inside every right-hand side call, rhs7 on the numpy state."""
    gravity, t_out, table = gravity_of(model), output_grid(t_end, dt_out), ControlTable([schedule])
    x = initial_state(ap)
    edges = [0.0] + [b for b in table.breakpoints[0] if 0 < b < t_end] + [float(t_out[-1])]
    xs = [x[:, None]]
    for a, b in zip(edges[:-1], edges[1:]):
        t_mid = 0.5 * (a + b)

        def f(t, y, t_mid=t_mid):
            da, de, dr = table.values(t, t_mid)
            return rhs7(ap, y, da[0], de[0], dr[0], gravity)

        sel = (t_out > a + 1e-12) & (t_out <= b + 1e-12)
        t_eval = np.clip(t_out[sel], a, b)
        if not (t_eval.size and abs(t_eval[-1] - b) < 1e-12):
            t_eval = np.append(t_eval, b)
        sol = solve_ivp(f, (a, b), x, method="DOP853", t_eval=t_eval, rtol=RTOL, atol=ATOL, events=_diverged)
        xs.append(sol.y[:, np.isin(sol.t, t_eval[:int(sel.sum())])])
        x = sol.y[:, -1]
    return np.concatenate(xs, axis=1)


def single_path(ap, scheds: list[Schedule], repeats: int = 3) -> None:
    """integrate() against integrate_previous(), interleaved, min of ``repeats``; outputs compared bit for bit."""
    t_new, t_old, same, n_ok = [], [], True, 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        new = [integrate(ap, s, 10.0, dt_out=0.02) for s in scheds]
        t_new.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        old = [integrate_previous(ap, s, 10.0, dt_out=0.02) for s in scheds]
        t_old.append(time.perf_counter() - t0)
    for a, b in zip(new, old):
        if a.success:
            n_ok += 1
            same &= a.x.shape == b.shape and bool(np.array_equal(a.x, b))
    print(f"single-case path, {len(scheds)} runs x 10 s (dt_out 0.02 s, as the paper campaign), min of {repeats}:")
    print(f"  previous (ControlTable.values per call): {min(t_old):7.2f} s")
    print(f"  integrate() now:                         {min(t_new):7.2f} s   ratio {min(t_old) / min(t_new):.2f}x")
    print(f"  outputs bit-identical on the {n_ok} successful runs: {same}")


def cases(n: int, rng: np.random.Generator) -> list[Schedule]:
    """Half constant controls, half aileron pulses: da 1-30 deg, de -2..3 deg, dr -2..2 deg."""
    out = []
    for k in range(n):
        da, de, dr = rng.uniform(1, 30), rng.uniform(-2, 3), rng.uniform(-2, 2)
        pulse = None if k % 2 == 0 else round(float(rng.uniform(0.5, 3.0)), 2)
        out.append(Schedule.from_deg(da, de, dr, pulse))
    return out


def main() -> None:
    ap_ = argparse.ArgumentParser()
    ap_.add_argument("--n", type=int, default=500)
    ap_.add_argument("--airplane", default=None)
    ap_.add_argument("--subset", type=int, default=20, help="cases checked against the tight reference")
    ap_.add_argument("--single", type=int, default=40, help="runs of the single-case comparison")
    ap_.add_argument("--single-only", action="store_true", help="only the single-case comparison")
    args = ap_.parse_args()
    if args.airplane:
        ap = load_airplane(args.airplane)
    elif "A" in builtin_names():
        ap = load_airplane("A")
    else:
        ap = load_airplane(Path(__file__).parents[1] / "tests/data/fighter_test.yaml").with_derivatives(L_p=-1.0)
    scheds = cases(args.n, np.random.default_rng(1977))
    print(f"airplane {ap.name}, {args.n} cases x 10 s, model appendix_a, rtol 1e-10, atol 1e-12")
    single_path(ap, scheds[:args.single])
    if args.single_only:
        return

    t0 = time.perf_counter()
    bt = integrate_batch(ap, scheds, 10.0)
    t_batch = time.perf_counter() - t0
    print(f"batch path (vectorised DOP853):  {t_batch:8.2f} s   ({bt.success.sum()} of {args.n} ok)")

    t0 = time.perf_counter()
    loop = [integrate(ap, s, 10.0) for s in scheds]
    t_loop = time.perf_counter() - t0
    print(f"loop of solve_ivp(DOP853) calls: {t_loop:8.2f} s   ({sum(r.success for r in loop)} of {args.n} ok)")

    sub = np.linspace(0, args.n - 1, min(args.subset, args.n)).astype(int)
    e_b, e_l, e_bl = 0.0, 0.0, 0.0
    for j in sub:
        ref = integrate(ap, scheds[j], 10.0, rtol=1e-13, atol=1e-15)
        if not (ref.success and loop[j].success and bt.success[j]):
            continue
        e_b = max(e_b, float(np.max(np.abs(bt.x[:, :, j] - ref.x))))
        e_l = max(e_l, float(np.max(np.abs(loop[j].x - ref.x))))
        e_bl = max(e_bl, float(np.max(np.abs(bt.x[:, :, j] - loop[j].x))))
    print(f"max |state - tight reference| on {sub.size} cases: batch {e_b:.2e}, loop {e_l:.2e} "
          f"(batch vs loop {e_bl:.2e}; rad/s and rad)")
    print(f"speed-up batch / loop: {t_loop / t_batch:.1f}x  (aim: >= 20x)")


if __name__ == "__main__":
    main()

"""Wall and CPU time of a jump map without native checks (issue 23's target: 100 conditions x 1 de <= 10 min
on 2 cores), per predictor side by side, each into a fresh folder.

    python benchmarks/bench_jump_map.py [--aircraft f16] [--altitude-ft 0:45000:5000] [--mach 0.3:1.2:0.1]
                                        [--predictor full,file] [--workers 2] [--no-gravity]

The default grid is 10 altitudes x 10 Mach numbers = 100 conditions (at de = 0). For each predictor
(``full``: the full JSBSim model, the map's default; ``file``: the extracted Appendix-B file; ``both``)
it prints the measured wall time on the pool, the sum of the conditions' own CPU times (each worker
measures its condition with ``time.process_time``: import with its step checks, prediction, gravity
test), hence the time on 2 idle cores (that CPU / 2: the conditions are independent jobs), and the
ratio of the predictors' CPU. On the shared, loaded machine the wall time mostly measures the load;
the CPU figure does not. A grid of other than 100 conditions prints the figure extrapolated to 100,
marked "extrapolated". The counts of the map (trimmed, predicted, reachable, gravity-dominated) are
printed beside the times, since a condition that does not trim costs far less than one that does.

Measured 2026-12-22 (f16, the default 10 x 10 grid, gravity test on, 2 workers, other helpers' load 3-8 on
the 2 cores): full model 424.4 s wall (7.1 min), conditions' CPU 400.4 s (4.00 s per condition, 4.65 s
per trimmed one; 86 trimmed, 14 no trim, 0 errors), i.e. 3.3 min on 2 idle cores (``--predictor full``).
Side by side on 3 x 3 conditions (``--altitude-ft 10000:30000:10000 --mach 0.7:1.1:0.2``): CPU full
34.5 s, file 23.0 s, ratio 1.50 (the import's step checks and the gravity test are common to both).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from pss.campaign.jump_map import run_jump_map


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", default="f16")
    ap.add_argument("--altitude-ft", default="0:45000:5000")
    ap.add_argument("--mach", default="0.3:1.2:0.1")
    ap.add_argument("--predictor", default="full,file", help="comma list of full, file, both, run side by side")
    ap.add_argument("--workers", type=int, default=2, help="local worker processes")
    ap.add_argument("--no-gravity", action="store_true", help="skip the gravity-dominance runs")
    ap.add_argument("--keep", default=None, help="write into this folder (one subfolder per predictor) and keep it")
    args = ap.parse_args()
    rows = {}
    for pred in args.predictor.split(","):
        with tempfile.TemporaryDirectory(prefix="pss-bench-jump-map-") as tmp:
            out = Path(args.keep) / pred if args.keep else Path(tmp) / "out"
            t0 = time.perf_counter()
            df, s = run_jump_map(args.aircraft, args.altitude_ft, args.mach, [0.0], out, workers=args.workers,
                                 predictor_key=pred, gravity=False if args.no_gravity else None, draw=bool(args.keep))
            wall = time.perf_counter() - t0
        n = s["conditions"]
        cond = df.drop_duplicates(["altitude_ft", "mach"])
        cpu = float(cond["condition_cpu_s"].sum())
        ok = cond[cond["status"] == "ok"]
        rows[pred] = cpu
        print(f"predictor {pred}: {n} conditions on {args.workers} workers in {wall:.1f} s wall; conditions' CPU "
              f"{cpu:.1f} s ({cpu / n:.2f} s per condition, {ok['condition_cpu_s'].mean():.2f} s per trimmed one); "
              f"trimmed {s['trimmed']}, no trim {s['no_trim']}, refused {s['refused']}, errors {s['errors']}, "
              f"predicted {s['predicted']}, reachable {s['reachable']}, gravity-dominated {s['gravity_dominated']}")
        scale = 100.0 / n
        tag = "measured" if n == 100 else f"extrapolated from {n}, same mix of trimmed and untrimmed assumed"
        print(f"  100 conditions: {scale * wall / 60:.1f} min wall on this machine, {scale * cpu / 2 / 60:.1f} min "
              f"on 2 idle cores (CPU / 2) ({tag})")
    if "full" in rows and "file" in rows:
        print(f"ratio CPU(full) / CPU(file): {rows['full'] / rows['file']:.2f}")


if __name__ == "__main__":
    main()

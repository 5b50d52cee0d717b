"""Wall time of a jump map without native checks (issue 23's target: 100 conditions x 1 de <= 10 min on
2 cores), on the process pool with 1 and with N workers side by side, each into a fresh folder.

    python benchmarks/bench_jump_map.py [--aircraft f16] [--altitude-ft 0:45000:5000] [--mach 0.3:1.2:0.1]
                                        [--workers 1,2] [--no-gravity]

The default grid is 10 altitudes x 10 Mach numbers = 100 conditions (at de = 0). A smaller grid prints
the per-condition time and the figure extrapolated to 100 conditions, marked "extrapolated"; the
inline run (1 worker) also gives the CPU per condition, hence the figure on 2 idle cores (on a shared,
loaded machine the wall times mostly measure the load). The counts
of the map (trimmed, predicted, reachable, gravity-dominated) are printed beside the times, since a
condition that does not trim costs far less than one that does.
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
    ap.add_argument("--workers", default="1,2", help="comma list of pool sizes to run side by side")
    ap.add_argument("--no-gravity", action="store_true", help="skip the gravity-dominance runs")
    args = ap.parse_args()
    rows = []
    for w in (int(x) for x in args.workers.split(",")):
        with tempfile.TemporaryDirectory(prefix="pss-bench-jump-map-") as tmp:
            t0, c0 = time.perf_counter(), time.process_time()
            df, s = run_jump_map(args.aircraft, args.altitude_ft, args.mach, [0.0], Path(tmp) / "out", workers=w,
                                 gravity=False if args.no_gravity else None, draw=False)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        n = s["conditions"]
        rows.append((w, n, wall, cpu, s))
        print(f"workers {w}: {n} conditions in {wall:.1f} s wall ({wall / n:.2f} s per condition; this process's "
              f"CPU {cpu:.1f} s); trimmed {s['trimmed']}, no trim {s['no_trim']}, refused {s['refused']}, "
              f"errors {s['errors']}, predicted {s['predicted']}, reachable {s['reachable']}, gravity-dominated "
              f"{s['gravity_dominated']}")
        if w == 1:  # inline: this process's CPU is the map's whole CPU
            print(f"  CPU per condition {cpu / n:.2f} s: 100 conditions on 2 idle cores about "
                  f"{100 * cpu / n / 2 / 60:.1f} min (extrapolated from CPU time, perfect sharing assumed)")
        if n != 100:
            print(f"  100 conditions: {100 * wall / n / 60:.1f} min (extrapolated from {n}, same mix of trimmed "
                  "and untrimmed assumed)")
        else:
            print(f"  100 conditions: {wall / 60:.1f} min (measured)")
    if len(rows) > 1:
        base = rows[0]
        for w, n, wall, _, _ in rows[1:]:
            print(f"ratio wall(workers {base[0]}) / wall(workers {w}): {base[2] / wall:.2f}")


if __name__ == "__main__":
    main()

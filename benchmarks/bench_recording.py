"""Benchmark: rerun recording in bulk (``send_columns``) against per-sample ``log``, one run.

One case as pss/recording.py writes it: 3 simulators x 7 series (p, q, r, alpha, beta, phi, theta)
x 501 samples (10 s at 0.02 s). Same data, same entity paths, same .rrd sink; best of 3 each.

Run:  python benchmarks/bench_recording.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
import rerun as rr

T = np.arange(0.0, 10.0 + 1e-9, 0.02)
SIMS = ("appendix_a", "gravity_free", "jsbsim")
SERIES = ("p", "q", "r", "alpha", "beta", "phi", "theta")


def bulk(path: Path) -> None:
    rec = rr.RecordingStream("pss-bench-bulk")
    rec.save(str(path))
    for k, sim in enumerate(SIMS):
        for j, v in enumerate(SERIES):
            rec.send_columns(f"/plots/{v}/{sim}", indexes=[rr.TimeColumn("time", duration=T)],
                             columns=rr.Scalars.columns(scalars=np.sin(T + k + j)))
    rec.flush()
    rec.disconnect()


def per_sample(path: Path) -> None:
    rec = rr.RecordingStream("pss-bench-per-sample")
    rec.save(str(path))
    for k, sim in enumerate(SIMS):
        for j, v in enumerate(SERIES):
            y = np.sin(T + k + j)
            for i in range(len(T)):
                rec.set_time("time", duration=float(T[i]))
                rec.log(f"/plots/{v}/{sim}", rr.Scalars(float(y[i])))
    rec.flush()
    rec.disconnect()


def best(f, path: Path, n: int = 3) -> float:
    out = np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        f(path)
        out = min(out, time.perf_counter() - t0)
    return out


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        tb = best(bulk, Path(d) / "bulk.rrd")
        ts = best(per_sample, Path(d) / "per_sample.rrd")
    n = len(SIMS) * len(SERIES) * len(T)
    print(f"one case, {len(SIMS)} simulators x {len(SERIES)} series x {len(T)} samples = {n} scalars")
    print(f"send_columns (bulk): {tb * 1e3:8.1f} ms")
    print(f"per-sample log     : {ts * 1e3:8.1f} ms")
    print(f"ratio per-sample / bulk: {ts / tb:.0f}x")


if __name__ == "__main__":
    main()

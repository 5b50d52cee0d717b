"""Wall time per simulated second: a bare JSBSim loop against the same run through the pss harness.

Run: ``python benchmarks/bench_jsbsim_overhead.py [AIRPLANE] [--t-end 20] [--repeat 5]``

Both sides load the same exported model, start from the same trim, step JSBSim at the same rate
with the same integrator under a constant 10-deg aileron, and sample the same nine properties
every 0.01 s. The bare loop is written as a JSBSim user would write it (``fdm[name]`` get/set
every step); the harness is :func:`pss.jsbsim_bridge.simulate_jsbsim`, which also builds the
XML, checks the committed model, converts units and returns a DataFrame with bank-angle times.
Both timings include building the FGFDMExec and loading the model. The issue's aim: the
harness adds less than 20 % to the bare loop.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import jsbsim  # noqa: E402

from pss.airplane_file import builtin_names, load_airplane  # noqa: E402
from pss.core.model.inputs import Schedule  # noqa: E402
from pss.jsbsim_bridge import export_jsbsim, simulate_jsbsim  # noqa: E402
from pss.jsbsim_bridge.export import PLANET_RADIUS_FT  # noqa: E402
from pss.jsbsim_bridge.run import DEFAULT_RATE_HZ, INTEGRATOR_CODES, DEFAULT_INTEGRATOR, quiet_jsbsim  # noqa: E402

PROPS = ("velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec", "aero/alpha-rad",
         "aero/beta-rad", "attitude/phi-rad", "attitude/theta-rad", "velocities/vt-fps",
         "position/h-sl-ft")


def bare_loop(root: str, name: str, da_rad: float, t_end: float, rate_hz: float) -> np.ndarray:
    """The plain JSBSim loop: load, set the trim IC by properties, step, read properties."""
    fdm = jsbsim.FGFDMExec(root)
    fdm.set_debug_level(0)
    fdm.load_model(name)
    fdm.set_dt(1.0 / rate_hz)
    code = INTEGRATOR_CODES[DEFAULT_INTEGRATOR]
    for prop in ("rate/rotational", "rate/translational", "position/rotational", "position/translational"):
        fdm[f"simulation/integrator/{prop}"] = code
    V, a, th, h = (fdm[f"pss/trim/{k}"] for k in ("vt-fps", "alpha-rad", "theta-rad", "h-sl-ft"))
    fdm["ic/h-sl-ft"] = h
    fdm["ic/theta-rad"] = th
    fdm["ic/u-fps"] = V * math.cos(a)
    fdm["ic/w-fps"] = V * math.sin(a)
    fdm["ic/q-rad_sec"] = -V / (PLANET_RADIUS_FT + h)
    fdm["fcs/pss-da-rad"] = da_rad
    fdm.run_ic()
    steps_per_out = int(round(0.01 * rate_hz))
    rows = [[fdm[p] for p in PROPS]]
    for i in range(int(round(t_end * rate_hz))):
        fdm["fcs/pss-da-rad"] = da_rad
        fdm.run()
        if (i + 1) % steps_per_out == 0:
            rows.append([fdm[p] for p in PROPS])
    return np.array(rows)


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("airplane", nargs="?", default=None,
                     help="built-in name or YAML path (default: A if built in, else tests/data/fighter_test.yaml)")
    ap_.add_argument("--t-end", type=float, default=20.0)
    ap_.add_argument("--repeat", type=int, default=5)
    args = ap_.parse_args()
    name = args.airplane or ("A" if "A" in builtin_names() else str(REPO / "tests/data/fighter_test.yaml"))
    ap = load_airplane(name)
    da = math.radians(10.0)
    sched = Schedule.from_deg(da_deg=10.0)
    rate = DEFAULT_RATE_HZ
    with tempfile.TemporaryDirectory() as root:
        export_jsbsim([ap], root)
        bare, harness = [], []
        with quiet_jsbsim():
            bare_loop(root, ap.name, da, 1.0, rate)  # warm-up (imports, caches)
        simulate_jsbsim(ap, sched, 1.0)
        for _ in range(args.repeat):
            with quiet_jsbsim():
                t0 = time.perf_counter()
                b = bare_loop(root, ap.name, da, args.t_end, rate)
                bare.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            df = simulate_jsbsim(ap, sched, args.t_end)
            harness.append(time.perf_counter() - t0)
    # same physics on both sides (not a timing, a sanity check that the loops are alike)
    assert np.allclose(b[:, 0], df["p"].to_numpy(), rtol=0, atol=1e-12), "bare and harness runs differ"
    tb, th = statistics.median(bare) / args.t_end, statistics.median(harness) / args.t_end
    print(f"airplane {ap.name}, {args.t_end:g} s simulated, {rate:g} Hz {DEFAULT_INTEGRATOR}, "
          f"median of {args.repeat}")
    print(f"  bare JSBSim loop : {tb * 1e3:8.3f} ms per simulated second")
    print(f"  pss harness      : {th * 1e3:8.3f} ms per simulated second")
    print(f"  harness / bare   : {th / tb:8.3f}   (aim: < 1.20)")


if __name__ == "__main__":
    main()

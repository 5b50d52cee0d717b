"""Where the time of ``pss run`` goes: wall and CPU per stage, side by side with another version of the code.

Run:  python benchmarks/bench_run_stages.py [--base DIR] [--repeats 2] [--workers 1] [--campaign FILE] [--keep DIR]
          [--without-cycles]

Each run is a fresh ``pss run --workers N --out <tmp>`` of the paper campaign in a child process (no
profiler: cProfile inflates small-call code such as matplotlib and the integrators' right-hand sides
by 2-3x and so misstates the shares). The child wraps the campaign's stage functions with timers (plan,
certified envelope, simulations inside the engine, the result store, recordings, HTML report) and
writes their wall and CPU seconds. ``--base DIR`` is another source tree (for example
``git archive <commit> | tar -x -C DIR``): the two sides are run interleaved, base first, on the same
machine, and the load average is printed beside each run because the machine may be shared.
With ``--workers`` above 1 the simulations run in worker processes; the stage CPU seconds then count
the parent only (the wall seconds stay right), and the total CPU line counts the children too.

``--without-cycles`` adds a paired side "nocycles": the same code with the periodic orbits switched off
(:func:`pss.core.cycles.families.cycles_cached` patched to return no family, so the critical controls
carry no cycle of their own, the cycles tables are empty and the jump rule's references hold steady
states only), run interleaved with the others: the difference of the whole command's CPU is what the
cycles cost the campaign, their own computation together with the simulations of the candidates they
add. The patch is made by a ``sitecustomize`` on the children's path, so spawned workers have it too;
both sides get that file (it imports the cycles module early, which every pss process imports anyway).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (module, attribute, label): the stages timed; a name missing in a version is skipped, not an error
STAGES = (
    ("pss.campaign.runner", "build_plan", "plan (predictor candidates)"),
    ("pss.campaign.runner", "_pss_artifacts", "predictor tables"),
    ("pss.campaign.runner", "write_envelopes", "certified envelope"),
    ("pss.campaign.runner", "execute", "engine (simulations + store)"),
    ("pss.campaign.jobs", "run_simulation", "  one simulation + its verdict"),
    ("pss.campaign.jobs", "simulate", "    simulators"),
    ("pss.campaign.jobs", "judge", "    jump detector (the verdict)"),
    ("pss.campaign.store", "CaseStore.put", "  result store"),
    ("pss.campaign.runner", "agreement_table", "agreement table"),
    ("pss.campaign.runner", "write_recordings", "rerun recordings"),
    ("pss.campaign.runner", "build_report", "HTML report (figures)"),
    ("pss.core.cycles.families", "cycles_cached", "periodic orbits (every caller)"),
)


#: the ``sitecustomize`` of --without-cycles: in every process of a run (main and spawned workers),
#: PSS_BENCH_CYCLES=off makes every family request answer "none" (a pss without periodic orbits)
HOOK = '''import os
if os.environ.get("PSS_BENCH_CYCLES") in ("on", "off"):
    from pss.core.cycles import families
    if os.environ["PSS_BENCH_CYCLES"] == "off":
        def no_cycles(ap, de, dr, da_range, degree, hopf_fn, time_budget=families.TIME_BUDGET_S):
            return families.AirplaneCycles([], [], "periodic orbits switched off (bench_run_stages)")
        families.cycles_cached = no_cycles
'''


def child(out_json: str, out_dir: str, workers: int, campaign: str | None) -> None:
    """Run the campaign in this process with timers around :data:`STAGES`; write them to ``out_json``."""
    import importlib

    w0, c0 = time.perf_counter(), time.process_time()
    times: dict[str, list[float]] = {}
    for mod_name, attr, label in STAGES:
        try:
            owner = importlib.import_module(mod_name)
            *path, name = attr.split(".")
            for p in path:
                owner = getattr(owner, p)
            f = getattr(owner, name)
        except (ImportError, AttributeError):
            continue

        def timed(*a, _f=f, _label=label, **k):
            w, c = time.perf_counter(), time.process_time()
            try:
                return _f(*a, **k)
            finally:
                t = times.setdefault(_label, [0.0, 0.0])
                t[0] += time.perf_counter() - w
                t[1] += time.process_time() - c

        setattr(owner, name, timed)
    from pss.cli import main

    sys.argv = ["pss", "run", *([campaign] if campaign else []), "--workers", str(workers), "--out", out_dir]
    try:
        main()
    finally:
        times["total (in process)"] = [time.perf_counter() - w0, time.process_time() - c0]
        Path(out_json).write_text(json.dumps(times))


def run_once(src: Path, workers: int, campaign: str | None, tmp: Path, tag: str, cycles: str = "") -> dict:
    """One fresh run; ``cycles`` "on"/"off": with the --without-cycles hook (see :data:`HOOK`)."""
    out_json, out_dir = tmp / f"{tag}.json", tmp / f"{tag}_out"
    env = dict(os.environ, PYTHONPATH=str(src))
    if cycles:
        hook = tmp / "hook"
        hook.mkdir(exist_ok=True)
        (hook / "sitecustomize.py").write_text(HOOK)
        env.update(PYTHONPATH=f"{hook}{os.pathsep}{src}", PSS_BENCH_CYCLES=cycles)
    load = os.getloadavg()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w = time.perf_counter()
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", str(out_json), str(out_dir), str(workers),
           campaign or ""]
    subprocess.run(cmd, cwd=src, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - w
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    man = out_dir / "manifest.json"
    sims = json.loads(man.read_text()).get("stats", {}).get("sims_run") if man.exists() else None
    return {"wall": wall, "cpu": cpu, "load": load, "stages": json.loads(out_json.read_text()), "out": str(out_dir),
            "sims": sims}


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        child(sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5] or None)
        return
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", type=Path, default=None, help="another source tree, run interleaved (before)")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--campaign", default=None, help="campaign YAML (default: the paper campaign)")
    ap.add_argument("--keep", type=Path, default=None, help="keep the runs' outputs here (to compare tables)")
    ap.add_argument("--without-cycles", action="store_true",
                    help="also run this code with the periodic orbits switched off (paired)")
    args = ap.parse_args()
    sides = ([("base", args.base.resolve())] if args.base else []) + [("this", ROOT)] + (
        [("nocycles", ROOT)] if args.without_cycles else [])
    res: dict[str, list[dict]] = {name: [] for name, _ in sides}
    with tempfile.TemporaryDirectory(prefix="bench_run_stages_") as tmp:
        if args.keep:
            args.keep.mkdir(parents=True, exist_ok=True)
            tmp = str(args.keep)
        for i in range(args.repeats):
            for name, src in sides:
                r = run_once(src, args.workers, args.campaign, Path(tmp), f"{name}{i}", cycles=("off" if name == "nocycles" else "on") if args.without_cycles else "")
                res[name].append(r)
                print(f"{name:8s} run {i + 1}: wall {r['wall']:6.1f} s, CPU {r['cpu']:6.1f} s "
                      f"(load average before: {r['load'][0]:.2f} {r['load'][1]:.2f} {r['load'][2]:.2f})", flush=True)
    print(f"\npss run --workers {args.workers}, min over {args.repeats} interleaved runs:")
    print(f"{'':34s}" + "".join(f"{n + ' wall':>12s}{n + ' CPU':>11s}{'CPU %':>7s}" for n, _ in sides))
    labels = [lab for _, _, lab in STAGES] + ["total (in process)"]
    for lab in labels:
        cells = ""
        for name, _ in sides:
            vals = [r["stages"].get(lab) for r in res[name]]
            vals = [v for v in vals if v is not None]
            if not vals:
                cells += f"{'-':>12s}{'-':>11s}{'':>7s}"
                continue
            tot = min(r["stages"]["total (in process)"][1] for r in res[name])
            cpu = min(v[1] for v in vals)
            cells += f"{min(v[0] for v in vals):12.2f}{cpu:11.2f}{100 * cpu / tot:6.0f}%"
        print(f"{lab:34s}{cells}")
    line = "".join(f"{min(r['wall'] for r in res[n]):12.2f}{min(r['cpu'] for r in res[n]):11.2f}{'':7s}"
                   for n, _ in sides)
    print(f"{'whole command (process + children)':34s}{line}")
    for name in res:
        print(f"{name}: simulations run {sorted({r['sims'] for r in res[name] if r['sims'] is not None})}")
    if args.without_cycles:
        t, n = min(r["cpu"] for r in res["this"]), min(r["cpu"] for r in res["nocycles"])
        print(f"cycles' share of the campaign's CPU (paired): 1 - {n:.2f} / {t:.2f} = {100 * (1 - n / t):.1f} %")
    if args.base:
        b, t = res["base"], res["this"]
        print(f"ratio base/this: wall {min(r['wall'] for r in b) / min(r['wall'] for r in t):.2f}x, "
              f"CPU {min(r['cpu'] for r in b) / min(r['cpu'] for r in t):.2f}x")


if __name__ == "__main__":
    main()

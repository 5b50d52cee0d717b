"""Try `pss import-jsbsim` on every aircraft of the jsbsim wheel, as a new user would, and tabulate.

    python benchmarks/import_wheel.py OUT [--only A,B,...] [--timeout S]
    python benchmarks/import_wheel.py OUT --time F80C,f16     # in-process import times

Each aircraft is imported by the command line in its own process (so a hang or a crash of one
cannot stop the others; a process that outlives ``--timeout`` is killed and reported as hung) at
a cruise-like condition of its class (:data:`CONDITIONS`; the rest at :data:`DEFAULT`), without an
adapter unless the aircraft ships one (f16, f104, F4N, f15 then also run through the generic one,
as ``<name> (generic)``). Written: ``OUT/import_wheel.csv`` with the columns aircraft, condition,
outcome, reason, checks, import_s (the import's own time), wall_s (with the interpreter's start),
exit; the same as a markdown table ``OUT/import_wheel.md``; and a summary on stdout: counts per
outcome, and the distinct aircraft imported without a hand-written adapter with every check passing
(the shipped-adapter aircraft count by their generic import).

Outcomes: ``imported`` (exit 0, every import check passes), ``imported, checks failed`` (exit 0,
some check says NO), ``refused`` (exit 2: a typed error, one line), ``internal error`` (any other
exit, or a traceback), ``hung``. Where the first attempt is a refusal whose advice is
``--throttle 1`` (the engines cannot balance the drag, or the throttle moves nothing: propellers
that JSBSim's trim cannot spin up, gliders; or an afterburner that no throttle lights), the advice is
followed once (replacing ``--afterburner``) and the outcome says so.
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

#: The T38's surfaces are normalised and no JSBSim file states their deflection; its FlightGear
#: model (FGMEMBERS/T38, Models/T38-model.xml) animates the elevator, each aileron and the rudder at
#: 15 deg per unit of their ``surface-positions/*-pos-norm``: a visual factor, the only statement of
#: the mapping in the aircraft's files, applied to the FCS ranges in norm (elevator -1 .. 0.583,
#: left aileron -1 .. 0.75, right aileron -1 .. 0.65, rudder -1 .. 1). The aerodynamics are linear in
#: the norm, so the factor sets the unit of pss's controls, not the checks' agreement.
T38_SURFACE_DEG = ["--surface-deg", "fcs/elevator-pos-norm=-15:8.745", "--surface-deg",
                   "fcs/left-aileron-pos-norm=-15:11.25", "--surface-deg", "fcs/right-aileron-pos-norm=-15:9.75",
                   "--surface-deg", "fcs/rudder-pos-norm=-15:15"]

#: Cruise-like conditions by the aircraft's class: (altitude ft, Mach, extra options). Chosen from
#: the type (airliner cruise, fighter subsonic cruise, light aircraft; gliders and lifting bodies in
#: the unpowered glide of ``--glide``), not tuned until an import passes.
CONDITIONS = {
    "737": (30000, 0.75, []), "787-8": (35000, 0.8, []), "A320": (30000, 0.75, []), "A4": (20000, 0.7, []),
    "B17": (15000, 0.35, []), "B747": (30000, 0.8, []), "Boeing314": (5000, 0.2, []), "C130": (20000, 0.45, []),
    "Camel": (3000, 0.12, []), "Concorde": (40000, 1.5, ["--afterburner"]), "DHC6": (8000, 0.25, []),
    "F450": (500, 0.02, []), "F4N": (20000, 0.8, []), "F80C": (20000, 0.6, []), "J246": (20000, 0.8, []),
    "J3Cub": (3000, 0.1, []), "L17": (3000, 0.15, []), "L410": (10000, 0.3, []), "MD11": (30000, 0.8, []),
    "OV10": (10000, 0.35, []), "Pterosaur": (1000, 0.05, ["--glide"]),
    "SGS": (3000, 0.08, ["--glide"]), "Short_S23": (5000, 0.2, []),
    "Shuttle": (40000, 0.8, ["--glide"]), "Submarine_Scout": (1000, 0.05, []), "T37": (15000, 0.4, []),
    "T38": (20000, 0.8, T38_SURFACE_DEG), "X15": (40000, 2.0, ["--fuel-pct", "50"]), "XB-70": (30000, 1.2, ["--afterburner"]),
    "ZLT-NT": (1000, 0.05, []), "ah1s": (1000, 0.1, []), "ball": (1000, 0.1, []), "ballx": (1000, 0.1, []),
    "blank": (1000, 0.1, []), "c172p": (5000, 0.15, []), "c172r": (5000, 0.15, []), "c172x": (5000, 0.15, []),
    "c182": (5000, 0.17, []), "c310": (8000, 0.25, []), "dr1": (3000, 0.1, []), "f104": (20000, 0.8, []),
    "f15": (20000, 0.8, []), "f16": (20000, 0.8, []), "f22": (30000, 0.9, []), "fokker100": (25000, 0.7, []),
    "fokker50": (15000, 0.4, []), "global5000": (35000, 0.8, []), "minisgs": (3000, 0.08, ["--glide"]),
    "mk82": (10000, 0.6, []), "p51d": (10000, 0.45, []), "pa28": (5000, 0.15, []),
    "paraglider": (1000, 0.03, ["--glide"]), "pc7": (10000, 0.35, []), "pogo-jsbsim": (5000, 0.15, []),
    "sgs126": (3000, 0.08, ["--glide"]), "sgs233": (3000, 0.08, ["--glide"]),
    "t6texan2": (10000, 0.35, []), "weather-balloon": (3000, 0.02, []), "wrightFlyer1903": (100, 0.04, []),
    "x24b": (40000, 0.8, ["--glide"]),
}
DEFAULT = (10000, 0.3, [])
SHIPPED_ADAPTERS = ("f16", "f104", "F4N", "f15")


def wheel_aircraft() -> list[str]:
    import jsbsim

    root = Path(jsbsim.get_default_root_dir()) / "aircraft"
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (p / f"{p.name}.xml").is_file())


def run_one(aircraft: str, out: Path, timeout: float, generic: bool, extra_more=()) -> dict:
    h, m, extra = CONDITIONS.get(aircraft, DEFAULT)
    if "--throttle" in extra_more:  # the advice replaces an afterburner that cannot be lit
        extra = [x for x in extra if x != "--afterburner"]
    extra = [*extra, *extra_more]
    label = aircraft + (" (generic)" if generic else "")
    folder = out / "imports" / (aircraft + ("_generic" if generic else ""))
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "pss.cli", "import-jsbsim", aircraft, "--altitude-ft", str(h), "--mach", str(m),
           *extra, *(["--generic"] if generic else []), "--out", str(folder / f"{aircraft}.yaml")]
    cond = f"{h} ft, Mach {m:g}" + (f" {' '.join(extra)}" if extra else "")
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return dict(aircraft=label, condition=cond, outcome="hung", reason=f"killed after {timeout:g} s", checks="",
                    import_s="", wall_s=f"{time.perf_counter() - t0:.2f}", exit="")
    wall = time.perf_counter() - t0
    (folder / "stdout.txt").write_text(p.stdout)
    (folder / "stderr.txt").write_text(p.stderr)
    failed = [ln[:78].strip() for ln in p.stdout.splitlines() if ln.rstrip().endswith("  NO")]
    n_checks = sum(1 for ln in p.stdout.splitlines() if ln.rstrip().endswith(("  yes", "  NO")))
    m_s = re.search(r"\((\d+\.\d+) s; open-loop", p.stdout)
    err = p.stderr.strip()
    if p.returncode == 0:
        outcome = "imported" if not failed else "imported, checks failed"
        reason = ""
    elif p.returncode == 2 and "Traceback" not in err:
        outcome, reason = "refused", err.splitlines()[-1] if err else ""
        reason = reason.replace("pss import-jsbsim: ", "")
    else:
        outcome, reason = "internal error", (err.splitlines()[-1] if err else f"exit {p.returncode}")
    checks = (f"all {n_checks} pass" if not failed else "failed: " + "; ".join(failed)) if p.returncode == 0 else ""
    return dict(aircraft=label, condition=cond, outcome=outcome, reason=reason, checks=checks,
                import_s=m_s.group(1) if m_s else "", wall_s=f"{wall:.2f}", exit=p.returncode)


def write_markdown(rows, counts, passed, path: Path) -> None:
    """The table as markdown: counts, the aircraft that pass, then one row per attempt."""
    lines = ["| outcome | n |", "|---|---|", *(f"| {k} | {n} |" for k, n in counts.most_common()),
             "", f"Imported without a hand-written adapter, every check passing ({len(passed)}): "
             + ", ".join(passed), "",
             "| aircraft | condition | outcome | reason or checks | import s |", "|---|---|---|---|---|"]
    for r in rows:
        why = (r["reason"] or r["checks"]).replace("|", "/")
        lines.append(f"| {r['aircraft']} | {r['condition']} | {r['outcome']} | {why} | {r['import_s'] or '-'} |")
    path.write_text("\n".join(lines) + "\n")


def time_imports(names, out: Path, repeat: int = 3) -> None:
    """In-process import times (the import's own ``seconds``; interpreter and jsbsim start excluded)
    of each aircraft at its condition, default alpha grid, step checks on: min and median of
    ``repeat`` runs, with and without the step checks (their share of the time)."""
    import statistics

    from pss.jsbsim_bridge import importer as imp

    for a in names:
        h, m, extra = CONDITIONS.get(a, DEFAULT)
        if extra:
            print(f"{a}: skipped for timing (its condition needs {' '.join(extra)})")
            continue
        for steps in (True, False):
            t = [imp.import_jsbsim(a, h, m, root_dir=out / "timing" / a, step_checks=steps).seconds
                 for _ in range(repeat)]
            print(f"{a:<8} {h} ft, Mach {m:g}, step checks {'on ' if steps else 'off'}: min {min(t):.2f} s, "
                  f"median {statistics.median(t):.2f} s over {repeat} runs")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="output folder")
    ap.add_argument("--only", default=None, help="comma-separated aircraft (default: the whole wheel)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds before an import counts as hung")
    ap.add_argument("--time", default=None, help="comma-separated aircraft: time their imports in-process instead")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.time:
        time_imports(args.time.split(","), out)
        return 0
    names = args.only.split(",") if args.only else wheel_aircraft()
    jobs = [(a, False) for a in names] + [(a, True) for a in names if a in SHIPPED_ADAPTERS]
    rows = []
    for a, generic in jobs:
        r = run_one(a, out, args.timeout, generic)
        extra = CONDITIONS.get(a, DEFAULT)[2]
        if r["outcome"] == "refused" and "try --throttle 1" in r["reason"] and "--throttle" not in extra:
            # follow the trim's own advice once (the table says so): a fixed throttle, speed hold on
            first = r["reason"]
            r = run_one(a, out, args.timeout, generic, ["--throttle", "1"])
            r["outcome"] += " (after the trim's advice --throttle 1)"
            if r["outcome"].startswith("refused"):
                r["reason"] += f" [first: {first}]"
        rows.append(r)
        print(f"{r['aircraft']:<22} {r['outcome']:<24} {r['import_s'] or '-':>6} s  {r['reason'][:110]}", flush=True)
    with open(out / "import_wheel.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    counts = Counter(r["outcome"] for r in rows)
    passed = sorted({r["aircraft"].replace(" (generic)", "") for r in rows if r["outcome"].startswith("imported")
                     and "checks failed" not in r["outcome"] and (" (generic)" in r["aircraft"]
                                                                  or r["aircraft"] not in SHIPPED_ADAPTERS)})
    write_markdown(rows, counts, passed, out / "import_wheel.md")
    print()
    for k, n in counts.most_common():
        print(f"{n:>3}  {k}")
    print(f"{len(passed):>3}  distinct aircraft imported without a hand-written adapter, every check passing")
    secs = sorted(float(r["import_s"]) for r in rows if r["import_s"])
    if secs:
        print(f"import time (the import's own): median {secs[len(secs) // 2]:.2f} s, max {secs[-1]:.2f} s "
              f"over {len(secs)} imports")
    print(f"written: {out / 'import_wheel.csv'}, {out / 'import_wheel.md'}")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    sys.exit(main())

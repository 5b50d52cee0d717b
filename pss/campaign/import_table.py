"""The import table of a campaign's ``import_table:`` block: ``pss import-jsbsim`` tried on JSBSim
aircraft (by default every aircraft of the installed jsbsim wheel) as a new user would, one row per
attempt: aircraft, condition, outcome, reason, checks, import_s, wall_s, exit.

Each aircraft is imported by the command line in its own process (``python -m pss.cli import-jsbsim``,
so a hang or a crash of one cannot stop the others; a process that outlives ``timeout_s`` is killed and
reported as ``hung``) at a cruise-like condition of its class (:data:`CONDITIONS`; the rest at
:data:`DEFAULT`; the block may override any), without an adapter unless the aircraft ships one (the
shipped-adapter aircraft :data:`SHIPPED_ADAPTERS` then also run through the generic one, as
``<name> (generic)``).

Outcomes: ``imported`` (exit 0, every import check passes), ``imported, checks failed`` (exit 0, some
check says NO), ``refused`` (exit 2 without a traceback: a typed error, one line), ``internal error``
(any other exit, or a traceback), ``hung``. Where the first attempt is a refusal whose advice is
``--throttle 1``, the advice is followed once (replacing ``--afterburner``) and the outcome says so.

Resumable: each finished row is kept in ``<out>/import_table/rows/<key>.json``, the key a SHA-256 of
the attempt (aircraft, adapter, condition, options, timeout), of the pss code and of the jsbsim version;
a rerun reuses every row whose key it finds and runs the rest. The imports' files (airplane YAML, stdout,
stderr) are under ``<out>/import_table/imports/``. The runner writes the table to
``tables/import_table.{csv,parquet}``; the report only reads it (:mod:`pss.report.import_table`).
"""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd

from .store import _atomic_write_bytes

#: The T38's surfaces are normalised and no JSBSim file states their deflection; its FlightGear
#: model (FGMEMBERS/T38, Models/T38-model.xml) animates the elevator, each aileron and the rudder at
#: 15 deg per unit of their ``surface-positions/*-pos-norm``: a visual factor, the only statement of
#: the mapping in the aircraft's files, applied to the FCS ranges in norm (elevator -1 .. 0.583,
#: left aileron -1 .. 0.75, right aileron -1 .. 0.65, rudder -1 .. 1). The aerodynamics are linear in
#: the norm, so the factor sets the unit of pss's controls, not the checks' agreement.
T38_SURFACE_DEG = ("--surface-deg", "fcs/elevator-pos-norm=-15:8.745", "--surface-deg",
                   "fcs/left-aileron-pos-norm=-15:11.25", "--surface-deg", "fcs/right-aileron-pos-norm=-15:9.75",
                   "--surface-deg", "fcs/rudder-pos-norm=-15:15")

#: Cruise-like conditions by the aircraft's class: (altitude ft, Mach, extra options). Chosen from
#: the type (airliner cruise, fighter subsonic cruise, light aircraft; gliders and lifting bodies in
#: the unpowered glide of ``--glide``), not tuned until an import passes.
CONDITIONS = {
    "737": (30000, 0.75, ()), "787-8": (35000, 0.8, ()), "A320": (30000, 0.75, ()), "A4": (20000, 0.7, ()),
    "B17": (15000, 0.35, ()), "B747": (30000, 0.8, ()), "Boeing314": (5000, 0.2, ()), "C130": (20000, 0.45, ()),
    "Camel": (3000, 0.12, ()), "Concorde": (40000, 1.5, ("--afterburner",)), "DHC6": (8000, 0.25, ()),
    "F450": (500, 0.02, ()), "F4N": (20000, 0.8, ()), "F80C": (20000, 0.6, ()), "J246": (20000, 0.8, ()),
    "J3Cub": (3000, 0.1, ()), "L17": (3000, 0.15, ()), "L410": (10000, 0.3, ()), "MD11": (30000, 0.8, ()),
    "OV10": (10000, 0.35, ()), "Pterosaur": (1000, 0.05, ("--glide",)),
    "SGS": (3000, 0.08, ("--glide",)), "Short_S23": (5000, 0.2, ()),
    "Shuttle": (40000, 0.8, ("--glide",)), "Submarine_Scout": (1000, 0.05, ()), "T37": (15000, 0.4, ()),
    "T38": (20000, 0.8, T38_SURFACE_DEG), "X15": (40000, 2.0, ("--fuel-pct", "50")),
    "XB-70": (30000, 1.2, ("--afterburner",)),
    "ZLT-NT": (1000, 0.05, ()), "ah1s": (1000, 0.1, ()), "ball": (1000, 0.1, ()), "ballx": (1000, 0.1, ()),
    "blank": (1000, 0.1, ()), "c172p": (5000, 0.15, ()), "c172r": (5000, 0.15, ()), "c172x": (5000, 0.15, ()),
    "c182": (5000, 0.17, ()), "c310": (8000, 0.25, ()), "dr1": (3000, 0.1, ()), "f104": (20000, 0.8, ()),
    "f15": (20000, 0.8, ()), "f16": (20000, 0.8, ()), "f22": (30000, 0.9, ()), "fokker100": (25000, 0.7, ()),
    "fokker50": (15000, 0.4, ()), "global5000": (35000, 0.8, ()), "minisgs": (3000, 0.08, ("--glide",)),
    "mk82": (10000, 0.6, ()), "p51d": (10000, 0.45, ()), "pa28": (5000, 0.15, ()),
    "paraglider": (1000, 0.03, ("--glide",)), "pc7": (10000, 0.35, ()), "pogo-jsbsim": (5000, 0.15, ()),
    "sgs126": (3000, 0.08, ("--glide",)), "sgs233": (3000, 0.08, ("--glide",)),
    "t6texan2": (10000, 0.35, ()), "weather-balloon": (3000, 0.02, ()), "wrightFlyer1903": (100, 0.04, ()),
    "x24b": (40000, 0.8, ("--glide",)),
}
DEFAULT = (10000, 0.3, ())
SHIPPED_ADAPTERS = ("f16", "f104", "F4N", "f15")
COLUMNS = ("aircraft", "condition", "outcome", "reason", "checks", "import_s", "wall_s", "exit")
ADVICE = "try --throttle 1"


def wheel_aircraft() -> list[str]:
    """Every aircraft of the installed jsbsim wheel (``aircraft/NAME/NAME.xml``), sorted.

    Returns
    -------
    list of str
    """
    from ..jsbsim_bridge.native import shipped_root

    root = shipped_root() / "aircraft"
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (p / f"{p.name}.xml").is_file())


def condition_of(aircraft: str, overrides: dict | None = None) -> tuple[float, float, tuple[str, ...]]:
    """The (altitude ft, Mach, extra options) an aircraft is imported at: the block's override, else
    :data:`CONDITIONS`, else :data:`DEFAULT`.

    Parameters
    ----------
    aircraft : JSBSim aircraft name.
    overrides : aircraft -> (altitude_ft, mach, options), from the block.

    Returns
    -------
    tuple
    """
    if overrides and aircraft in overrides:
        h, m, extra = overrides[aircraft]
        return float(h), float(m), tuple(extra)
    h, m, extra = CONDITIONS.get(aircraft, DEFAULT)
    return float(h), float(m), tuple(extra)


def attempts(names, generic_too: bool = True) -> list[tuple[str, bool]]:
    """(aircraft, generic) per attempt: each aircraft as it imports by default, then the shipped-adapter
    aircraft through the generic adapter as well (when ``generic_too``)."""
    return [(a, False) for a in names] + [(a, True) for a in names if generic_too and a in SHIPPED_ADAPTERS]


def _label(aircraft: str, generic: bool) -> str:
    return aircraft + (" (generic)" if generic else "")


def _cond_text(h: float, m: float, extra) -> str:
    return f"{h:g} ft, Mach {m:g}" + (f" {' '.join(extra)}" if extra else "")


def import_once(aircraft: str, folder: Path, timeout_s: float, generic: bool, h: float, m: float,
                extra=()) -> dict:
    """One ``pss import-jsbsim`` in its own process, classified.

    Parameters
    ----------
    aircraft : JSBSim aircraft name.
    folder : where the airplane file, stdout.txt and stderr.txt go (created).
    timeout_s : the process is killed after this many seconds (outcome ``hung``).
    generic : through the generic adapter (``--generic``).
    h, m : trim altitude (ft) and Mach number.
    extra : further options of ``pss import-jsbsim``.

    Returns
    -------
    dict
        One row, keys :data:`COLUMNS` (import_s: the import's own time as it prints it, NaN when it
        printed none; wall_s: with the interpreter's start; exit: the exit code, None when hung).
    """
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "pss.cli", "import-jsbsim", aircraft, "--altitude-ft", f"{h:g}", "--mach", f"{m:g}",
           *extra, *(["--generic"] if generic else []), "--out", str(folder / f"{aircraft}.yaml")]
    row = dict(aircraft=_label(aircraft, generic), condition=_cond_text(h, m, extra))
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return {**row, "outcome": "hung", "reason": f"killed after {timeout_s:g} s", "checks": "",
                "import_s": float("nan"), "wall_s": round(time.perf_counter() - t0, 2), "exit": None}
    wall = round(time.perf_counter() - t0, 2)
    (folder / "stdout.txt").write_text(p.stdout)
    (folder / "stderr.txt").write_text(p.stderr)
    failed = [ln[:78].strip() for ln in p.stdout.splitlines() if ln.rstrip().endswith("  NO")]
    n_checks = sum(1 for ln in p.stdout.splitlines() if ln.rstrip().endswith(("  yes", "  NO")))
    m_s = re.search(r"\((\d+\.\d+) s; open-loop", p.stdout)
    err = p.stderr.strip()
    if p.returncode == 0:
        outcome, reason = ("imported" if not failed else "imported, checks failed"), ""
    elif p.returncode == 2 and "Traceback" not in err:
        outcome = "refused"
        reason = (err.splitlines()[-1] if err else "").replace("pss import-jsbsim: ", "")
    else:
        outcome, reason = "internal error", (err.splitlines()[-1] if err else f"exit {p.returncode}")
    checks = (f"all {n_checks} pass" if not failed else "failed: " + "; ".join(failed)) if p.returncode == 0 else ""
    return {**row, "outcome": outcome, "reason": reason, "checks": checks,
            "import_s": float(m_s.group(1)) if m_s else float("nan"), "wall_s": wall, "exit": p.returncode}


def import_row(aircraft: str, generic: bool, folder: Path, timeout_s: float, h: float, m: float,
               extra=(), follow_advice: bool = True) -> dict:
    """One row of the table: :func:`import_once`, and, where it is refused with the advice
    ``--throttle 1`` (and the options fix no throttle), once more with that advice followed (replacing
    ``--afterburner``); the outcome then says so and a refusal keeps the first reason.

    Parameters
    ----------
    aircraft, generic, folder, timeout_s, h, m, extra : as :func:`import_once`.
    follow_advice : follow the ``--throttle 1`` advice once.

    Returns
    -------
    dict
        The row (keys :data:`COLUMNS`).
    """
    r = import_once(aircraft, folder, timeout_s, generic, h, m, extra)
    if follow_advice and r["outcome"] == "refused" and ADVICE in r["reason"] and "--throttle" not in extra:
        first = r["reason"]
        more = (*[x for x in extra if x != "--afterburner"], "--throttle", "1")
        r = import_once(aircraft, folder, timeout_s, generic, h, m, more)
        r["outcome"] += " (after the trim's advice --throttle 1)"
        if r["outcome"].startswith("refused"):
            r["reason"] += f" [first: {first}]"
    return r


def row_key(aircraft: str, generic: bool, h: float, m: float, extra, timeout_s: float, follow_advice: bool,
            code: str) -> str:
    """SHA-256 (hex) of one attempt: its inputs, the pss code digest ``code`` and the jsbsim version."""
    import jsbsim

    body = dict(aircraft=aircraft, generic=generic, altitude_ft=h, mach=m, extra=list(extra), timeout_s=timeout_s,
                follow_advice=follow_advice, code=code, jsbsim=getattr(jsbsim, "__version__", "?"))
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.\-]", "_", name)


def run_table(block, out: Path, code: str, console=None) -> tuple[pd.DataFrame, dict]:
    """Every attempt of an ``import_table:`` block, finished rows reused.

    Parameters
    ----------
    block : :class:`~pss.campaign.schema.ImportTable`.
    out : the run's output folder (rows and imports under ``out/import_table/``).
    code : digest of the pss code (part of each row's key: changed code reruns the rows).
    console : a rich console for the progress lines (None: silent).

    Returns
    -------
    (pandas.DataFrame, dict)
        The table (columns :data:`COLUMNS`, one row per attempt, in the order of the attempts) and its
        :func:`summary` with ``reused`` (rows taken from an earlier run) added.
    """
    names = wheel_aircraft() if block.aircraft == "wheel" else list(block.aircraft)
    overrides = {a: (c.altitude_ft, c.mach, c.options) for a, c in block.conditions.items()}
    base = Path(out) / "import_table"
    rows_dir = base / "rows"
    rows_dir.mkdir(parents=True, exist_ok=True)
    jobs = []
    for a, generic in attempts(names, block.generic_too):
        h, m, extra = condition_of(a, overrides)
        if not block.step_check and "--no-step-check" not in extra:
            extra = (*extra, "--no-step-check")
        key = row_key(a, generic, h, m, extra, block.timeout_s, block.follow_advice, code)
        jobs.append((a, generic, h, m, extra, rows_dir / f"{_safe(a)}{'_generic' if generic else ''}__{key[:16]}.json",
                     key))
    rows: list[dict | None] = [None] * len(jobs)
    reused = 0
    todo = []
    for i, (*_, path, key) in enumerate(jobs):
        try:
            body = json.loads(path.read_text())
            if body.get("key") == key and set(COLUMNS) <= set(body.get("row", {})):
                rows[i] = body["row"]
                reused += 1
                continue
        except (OSError, ValueError):
            pass
        todo.append(i)
    if console is not None:
        console.print(f"import table: {len(jobs)} attempts, {reused} finished before, {len(todo)} to run "
                      f"(one process each, timeout {block.timeout_s:g} s, {block.workers} at a time)")

    def one(i):
        a, generic, h, m, extra, path, key = jobs[i]
        folder = base / "imports" / (_safe(a) + ("_generic" if generic else ""))
        r = import_row(a, generic, folder, block.timeout_s, h, m, extra, block.follow_advice)
        _atomic_write_bytes(path, json.dumps({"key": key, "row": r}, allow_nan=True).encode())
        return i, r

    with ThreadPoolExecutor(max_workers=block.workers) as pool:
        for n, (i, r) in enumerate(pool.map(one, todo), 1):
            rows[i] = r
            if console is not None:
                imp = "-" if r["import_s"] != r["import_s"] else f"{r['import_s']:.2f}"
                console.print(f"  [{n}/{len(todo)}] {r['aircraft']:<22} {r['outcome']:<24} {imp:>6} s  "
                              f"{r['reason'][:100]}", markup=False, highlight=False)
    df = pd.DataFrame(rows, columns=list(COLUMNS))
    df["exit"] = pd.array([None if v is None or v != v else int(v) for v in df["exit"]], dtype="Int64")
    df["import_s"] = df["import_s"].astype(float)
    df["wall_s"] = df["wall_s"].astype(float)
    s = summary(df)
    s["reused"] = reused
    return df, s


def passed_without_adapter(df: pd.DataFrame) -> list[str]:
    """The distinct aircraft imported without a hand-written adapter with every check passing (the
    shipped-adapter aircraft count by their generic import)."""
    ok = df[df["outcome"].str.startswith("imported") & ~df["outcome"].str.contains("checks failed")]
    return sorted({a.replace(" (generic)", "") for a in ok["aircraft"]
                   if a.endswith(" (generic)") or a not in SHIPPED_ADAPTERS})


def summary(df: pd.DataFrame) -> dict:
    """Counts of the table.

    Parameters
    ----------
    df : the table (:func:`run_table`).

    Returns
    -------
    dict
        attempts, counts (outcome -> n, most common first), passed (the aircraft of
        :func:`passed_without_adapter`), median_import_s and max_import_s (NaN without an import time).
    """
    counts = Counter(df["outcome"])
    secs = df["import_s"].astype(float).dropna()
    return {"attempts": int(len(df)), "counts": dict(counts.most_common()), "passed": passed_without_adapter(df),
            "median_import_s": float(secs.median()) if len(secs) else float("nan"),
            "max_import_s": float(secs.max()) if len(secs) else float("nan")}


def summary_line(s: dict) -> str:
    """The run's line for the table: the counts per outcome and the aircraft that pass."""
    counts = ", ".join(f"{n} {k}" for k, n in s["counts"].items())
    return (f"import table: {s['attempts']} attempts ({s.get('reused', 0)} reused): {counts}; "
            f"{len(s['passed'])} distinct aircraft imported without a hand-written adapter, every check passing")


def write_markdown(df: pd.DataFrame, s: dict, path: Path) -> None:
    """The table as markdown: counts, the aircraft that pass, then one row per attempt."""
    lines = ["| outcome | n |", "|---|---|", *(f"| {k} | {n} |" for k, n in s["counts"].items()),
             "", f"Imported without a hand-written adapter, every check passing ({len(s['passed'])}): "
             + ", ".join(s["passed"]), "",
             "| aircraft | condition | outcome | reason or checks | import s |", "|---|---|---|---|---|"]
    for r in df.itertuples():
        why = (r.reason or r.checks).replace("|", "/")
        imp = "-" if r.import_s != r.import_s else f"{r.import_s:.2f}"
        lines.append(f"| {r.aircraft} | {r.condition} | {r.outcome} | {why} | {imp} |")
    path.write_text("\n".join(lines) + "\n")

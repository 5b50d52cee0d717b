"""Try `pss import-jsbsim` on every aircraft of the jsbsim wheel, as a new user would, and tabulate.

    python benchmarks/import_wheel.py OUT [--only A,B,...] [--timeout S]
    python benchmarks/import_wheel.py OUT --time F80C,f16     # in-process import times

A thin caller of :mod:`pss.campaign.import_table` (the campaign block ``import_table:``, run by
``pss run campaigns/jsbsim_wheel.yaml --out DIR``, is the same code). Each aircraft is imported by the
command line in its own process (so a hang or a crash of one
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
import os
import statistics
import sys
from pathlib import Path

from pss.campaign.import_table import CONDITIONS, DEFAULT, run_table, summary_line, write_markdown
from pss.campaign.runner import _code_digest
from pss.campaign.schema import ImportTable


def time_imports(names, out: Path, repeat: int = 3) -> None:
    """In-process import times (the import's own ``seconds``; interpreter and jsbsim start excluded)
    of each aircraft at its condition, default alpha grid, step checks on: min and median of
    ``repeat`` runs, with and without the step checks (their share of the time)."""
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
    block = ImportTable(aircraft=tuple(args.only.split(",")) if args.only else "wheel", timeout_s=args.timeout)
    df, s = run_table(block, out, _code_digest(), console=_Print())
    df.to_csv(out / "import_wheel.csv", index=False)
    write_markdown(df, s, out / "import_wheel.md")
    print()
    for k, n in s["counts"].items():
        print(f"{n:>3}  {k}")
    print(summary_line(s))
    if s["median_import_s"] == s["median_import_s"]:
        n = int(df["import_s"].notna().sum())
        print(f"import time (the import's own): median {s['median_import_s']:.2f} s, max {s['max_import_s']:.2f} s "
              f"over {n} imports")
    print(f"written: {out / 'import_wheel.csv'}, {out / 'import_wheel.md'} (rows kept in {out / 'import_table'})")
    return 0


class _Print:
    """The progress lines on stdout (the console interface run_table uses)."""

    def print(self, text, **_):
        print(text, flush=True)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    sys.exit(main())

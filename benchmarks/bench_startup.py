"""Start-up time of the command line: ``pss --help`` (and ``pss --version``) against ``python -c pass``,
and the two predictor commands a user runs first against ``python -c "import numpy"``.

Side by side in one run (the machine's load affects every row alike): each command is started
``--repeat`` times as a fresh subprocess, and the median wall time is reported with its ratio to
``python -c pass``, together with the median CPU time (user + system of the child process, which a
loaded machine inflates far less than the wall time). The predictor commands
(``pss critical A --de 0 --da=-30:30``, ``pss solve A --da 6``) are also given as CPU seconds above
the floor ``python -c "import numpy"``, whose budget is 0.6 s. ``--before DIR`` adds the
same rows for another checkout (e.g. the main branch before a change), run with ``PYTHONPATH=DIR``.
``--importtime`` prints the slowest imports of ``pss --help`` and of the two predictor commands from
``python -X importtime`` (cumulative, microseconds).

    python benchmarks/bench_startup.py --before /work/main --importtime

Figures of 2026-12-22, 08:29-08:31 (``--before /work/main`` at 5273f84, ``--repeat 5``, a 2-core machine
shared with seven other jobs, load average 9.8-10.5, so differences below about 0.15 CPU s are noise):
CPU above the floor for ``pss critical A --de 0 --da=-30:30`` 0.365 s (before 0.771 s) and
``pss solve A --da 6`` 0.335 s (before 0.708 s): within the 0.6 s budget. ``pss --help`` 0.066 CPU s
(before 0.063 s). What went: pandas, which the predictor commands no longer import (they print the
result objects' columns through :mod:`pss.console_table`; pandas loads in :func:`pss.results.frame`, for
``--csv``, ``.to_frame()`` and the DataFrame-style access). What remains of ``import pss.api`` (by
``--importtime``, wall on that load, which varies by a factor 2 between runs): numpy, the core predictor
modules, and :mod:`pss.airplane_file` (0.45-0.6 s cumulative, of which pydantic 0.08-0.17 s and yaml
0.05-0.09 s); with the commands inside the budget, airplane-file validation is left exactly as it is.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]


#: the predictor commands a user runs first, timed against :data:`FLOOR`
PREDICTOR_COMMANDS = [("pss critical A --de 0 --da=-30:30", ["critical", "A", "--de", "0", "--da=-30:30"]),
                      ("pss solve A --da 6", ["solve", "A", "--da", "6"])]
FLOOR = ["-c", "import numpy"]
#: CPU seconds above the floor that a predictor command may take (a sub-second answer)
BUDGET_CPU_S = 0.6


def _run(cmd: list[str], env: dict, repeat: int, cwd: Path | None = None) -> tuple[float, float]:
    """Median wall and median CPU seconds (user + system of the child) of ``repeat`` fresh runs."""
    walls, cpus = [], []
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        # cwd = the tree: ``python -m`` puts the current directory first on sys.path
        subprocess.run(cmd, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        walls.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append((r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime))
    return statistics.median(walls), statistics.median(cpus)


def _time(cmd: list[str], env: dict, repeat: int, cwd: Path | None = None) -> float:
    return _run(cmd, env, repeat, cwd)[0]


def _env(root: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root)
    return env


def _importtime(root: Path, n: int = 10, argv: tuple[str, ...] = ("--help",)) -> list[tuple[int, str]]:
    r = subprocess.run([sys.executable, "-X", "importtime", "-m", "pss.cli", *argv], env=_env(root), cwd=root,
                       capture_output=True, text=True, check=True)
    rows = []
    for line in r.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            parts = line.split("|")
            try:
                rows.append((int(parts[1]), parts[2].rstrip()))
            except ValueError:
                pass
    return sorted(rows, reverse=True)[:n]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, default=None, help="another checkout to time side by side")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--importtime", action="store_true")
    a = ap.parse_args()
    roots = [("this tree", HERE)] + ([("before", a.before.resolve())] if a.before else [])
    base, base_cpu = _run([sys.executable, "-c", "pass"], dict(os.environ), a.repeat, cwd=HERE)
    print(f"{'command':40} {'tree':10} {'median s':>9} {'x python -c pass':>17} {'CPU s':>7}")
    print(f"{'python -c pass':40} {'':10} {base:9.3f} {1.0:17.1f} {base_cpu:7.3f}")
    cmds = [("pss --help", ["-m", "pss.cli", "--help"]), ("pss --version", ["-m", "pss.cli", "--version"]),
            ("pss run --help", ["-m", "pss.cli", "run", "--help"]), ("import pss", ["-c", "import pss"])]
    for label, args in cmds:
        for tree, root in roots:
            if label == "pss --version" and tree == "before":
                continue  # the option did not exist
            t, cpu = _run([sys.executable, *args], _env(root), a.repeat, cwd=root)
            print(f"{label:40} {tree:10} {t:9.3f} {t / base:17.1f} {cpu:7.3f}")
    floor, floor_cpu = _run([sys.executable, *FLOOR], dict(os.environ), a.repeat, cwd=HERE)
    print(f"\npredictor commands against the floor `python {' '.join(FLOOR)}` "
          f"(wall {floor:.3f} s, CPU {floor_cpu:.3f} s); budget {BUDGET_CPU_S} CPU s above it")
    print(f"{'command':40} {'tree':10} {'median s':>9} {'CPU s':>7} {'CPU above floor':>16} {'within':>7}")
    for label, argv in PREDICTOR_COMMANDS:
        for tree, root in roots:
            t, cpu = _run([sys.executable, "-m", "pss.cli", *argv], _env(root), a.repeat, cwd=root)
            above = cpu - floor_cpu
            print(f"{label:40} {tree:10} {t:9.3f} {cpu:7.3f} {above:16.3f} "
                  f"{'yes' if above <= BUDGET_CPU_S else 'no':>7}")
    if a.importtime:
        for tree, root in roots:
            for label, argv in [("pss --help", ("--help",))] + [(lab, tuple(v)) for lab, v in PREDICTOR_COMMANDS]:
                print(f"\nslowest cumulative imports of `{label}` ({tree}), microseconds:")
                for us, name in _importtime(root, 15 if argv != ("--help",) else 10, argv):
                    print(f"  {us:>9}  {name}")


if __name__ == "__main__":
    main()

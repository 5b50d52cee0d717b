"""``pss calibrate`` as a plain function (:func:`run_calibrate`) and its targets-vs-achieved table."""

from __future__ import annotations

from pathlib import Path

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from ..airplane_file import builtin_names, load_airplane
from ..core.errors import PssError
from .airplanes import SPECS
from .files import default_dir, fmt_value, same_file, write_airplane
from .fit import MAX_NFEV, FitResult, evaluate, fit
from .spec import is_fitted


class CalibrationError(PssError, ValueError):
    """A calibration request naming an airplane that has no calibration spec."""


def report_table(results: list) -> str:
    """Plain-text table of every target against the achieved value."""
    head = f"{'airplane':8} {'target':18} {'kind':7} {'goal':22} {'achieved':>10}  met  statement"
    out = [head, "-" * len(head)]
    for res in results:
        s = res.spec
        n_fit = sum(1 for x in s.targets if is_fitted(x))
        n_chk = sum(1 for x in s.targets if x.kind != "info" and not is_fitted(x))
        for t, v, ok in res.rows:
            kind = "fit" if is_fitted(t) else ("info" if t.kind == "info" else "check")
            out.append(f"{s.name:8} {t.key:18} {kind:7} {t.goal_text():22} {fmt_value(v):>10}  {'yes' if ok else 'NO ':3}  "
                       f"{t.statement}")
        extra = " (+ C_lda from the classical estimate)" if s.classical else ""
        out.append(f"{s.name:8} free parameters: {len(s.free)} ({', '.join(s.free)}){extra}; fitted targets: {n_fit}; "
                   f"checked statements: {n_chk}; "
                   f"pinned: {len(s.pinned)} "
                   f"({', '.join(s.pinned)}); optimiser evaluations: {res.nfev}")
        out.append("")
    return "\n".join(out)


def run_calibrate(names: list[str], out_dir: Path | None = None, check: bool = False, report: bool = False,
                  echo=print) -> int:
    """The ``pss calibrate`` command on plain arguments.

    Parameters
    ----------
    names : airplanes to calibrate (empty: all of :data:`~pss.calibration.airplanes.SPECS`).
    out_dir : folder of the airplane files (None: the package's ``pss/airplanes/``).
    check : compare each regenerated airplane with its file instead of writing it.
    report : print the targets-vs-achieved table only (nothing is written).
    echo : where each output line goes.

    Returns
    -------
    int
        The exit code: 0, or 1 when ``check`` found a difference.

    Raises
    ------
    CalibrationError
        An unknown airplane name.
    """
    names = names or list(SPECS)
    unknown = [n for n in names if n not in SPECS]
    if unknown:
        raise CalibrationError(f"unknown airplane(s) {', '.join(unknown)}; calibrated airplanes: {', '.join(SPECS)}")
    out_dir = Path(out_dir) if out_dir is not None else default_dir()
    results = []
    # one bar per airplane over its optimiser's evaluation budget (starts x MAX_NFEV x finite-difference
    # columns is the most it can use; the fit usually stops earlier, and the bar then jumps to done)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("evaluations"),
                  TimeElapsedColumn(), transient=True) as progress:
        for n in names:
            spec = SPECS[n]
            budget = max(1, (1 + len(spec.extra_starts)) * MAX_NFEV * (1 + len(spec.free))) if spec.free else 1
            task = progress.add_task(f"calibrating {n}", total=budget)
            results.append(fit(spec, on_eval=lambda k, task=task: progress.update(task, completed=k)))
            progress.update(task, completed=budget)
    code = 0
    if check:
        for res in results:
            path = out_dir / f"{res.spec.name}.yaml"
            diffs = same_file(path, res)
            echo(f"{path}: {'matches the regenerated calibration' if not diffs else 'DIFFERS'}")
            for d in diffs:
                echo(f"  {d}")
            code = code or (1 if diffs else 0)
    elif not report:
        for res in results:
            echo(f"wrote {write_airplane(res, out_dir)}")
    if report or not check:
        echo(report_table(results))
    return code


def shipped_report(names) -> str | None:
    """The targets-vs-achieved table of the shipped built-in airplanes among ``names``, evaluated on their
    files without re-fitting (about 1 s for all four; a re-fit takes minutes and ``pss calibrate --check``
    already verifies that it reproduces the files), with a preface saying so.

    Parameters
    ----------
    names : airplane references (built-in names or paths), in the order to report; repeats are skipped.

    Returns
    -------
    str or None
        The text of ``calibration_report.txt``; None when none of ``names`` is a calibrated built-in.
    """
    builtin = set(builtin_names())
    results = []
    for ref in dict.fromkeys(names):
        if ref in builtin and ref in SPECS:
            spec, ap = SPECS[ref], load_airplane(ref)
            results.append(FitResult(spec, {}, ap, evaluate(spec, ap), 0, 0.0))
    if not results:
        return None
    return ("Targets of the reconstruction (the paper's own PSS statements) against the values achieved by\n"
            "the shipped airplane files, evaluated now without re-fitting (as `pss calibrate --report`\n"
            "prints them after a re-fit; `optimiser evaluations: 0` because nothing was fitted here).\n\n"
            + report_table(results))

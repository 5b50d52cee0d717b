"""``pss diff RUN_A RUN_B [--csv FILE]``: the cases and agreement rows whose verdict, onset or grade changed
between two run folders (:func:`pss.campaign.diff.diff_runs`)."""

from __future__ import annotations

from .common import csv_target, emit


def add_arguments(p) -> None:
    p.add_argument("run_a", metavar="RUN_A", help="output folder of the reference run")
    p.add_argument("run_b", metavar="RUN_B", help="output folder of the new run")
    p.add_argument("--csv", help="write the differences to this CSV file")


def run(args) -> None:
    csv_target(args.csv)
    from ..campaign.diff import ONSET_TOL, diff_runs

    d = diff_runs(args.run_a, args.run_b)
    if d.empty and not args.csv:
        print(f"no differences between {args.run_a} and {args.run_b} (verdicts and grades equal, onsets "
              f"within {ONSET_TOL:g} deg or s)")
        return
    emit(d, args.csv)
    if not args.csv:
        print(f"{len(d)} differences (a: {args.run_a}, b: {args.run_b}; change = b - a for an onset, "
              "in the column's unit: *_deg deg, *_s s)")

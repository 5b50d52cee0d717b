"""``pss branches A --de 0 --da=-30:30``: every PSS branch over an aileron range."""

from __future__ import annotations

from .common import emit, predictor_arguments, range_query

UNITS = {"p": "rad/s", "q": "rad/s", "r": "rad/s", "p_min": "rad/s", "p_max": "rad/s",
         "max_real_eig": "1/s"}


def add_arguments(p) -> None:
    predictor_arguments(p)


def run(args) -> None:
    df = range_query(args, "branches")
    if args.csv:
        emit(df, args.csv)
    else:  # thousands of points: one line per branch, the full table goes to --csv
        from ..api import branch_summary

        emit(branch_summary(df), None, units=UNITS)
        print(f"({len(df)} points on {df['segment'].nunique()} branch segments; --csv FILE writes them all)")

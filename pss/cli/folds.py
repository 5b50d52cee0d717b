"""``pss folds A --de 0 --da=-30:30``: the fold points of every branch over an aileron range."""

from __future__ import annotations

from .common import emit, predictor_arguments, range_query

UNITS = {"p": "rad/s", "q": "rad/s", "r": "rad/s", "min_abs_eig": "1/s"}


def add_arguments(p) -> None:
    predictor_arguments(p)


def run(args) -> None:
    df = range_query(args, "folds")
    if len(df) or args.csv:
        emit(df, args.csv, units=UNITS)
    else:
        print(f"no fold with da in {args.da} deg (a fold is reported only where the exact Jacobian has a "
              "zero eigenvalue)")

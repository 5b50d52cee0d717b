"""``pss solve A --da 6 --de 0``: every PSS solution at one control setting, with its stability."""

from __future__ import annotations

from .common import csv_target, emit, predictor_arguments

UNITS = {"p": "rad/s", "q": "rad/s", "r": "rad/s", "max_real_eig": "1/s"}


def add_arguments(p) -> None:
    predictor_arguments(p, da_range=False)


def run(args) -> None:
    csv_target(args.csv)
    from .. import api

    ap = api.load_airplane(args.airplane)
    res = api.solve(ap, da_deg=args.da, de_deg=args.de, dr_deg=args.dr, degree=args.degree, label=True)
    emit(res, args.csv, units=UNITS)
    if not args.csv:
        print("*_deg in degrees; branch: label as in `pss branches` (I = basic)")

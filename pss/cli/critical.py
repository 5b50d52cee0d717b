"""``pss critical A --de 0 --da=-30:30``: the critical aileron values, with Phillips' rate and the
classical estimate."""

from __future__ import annotations

import math

from .common import emit, predictor_arguments, range_query

UNITS = {"basic_fold_p": "rad/s", "first_other_stable_p": "rad/s", "phillips_p": "rad/s", "hopf_p": "rad/s"}


def add_arguments(p) -> None:
    predictor_arguments(p)


def run(args) -> None:
    res = range_query(args, "critical_controls")
    emit(res, args.csv, units=UNITS)
    if res.rows and all(math.isnan(r.phillips_p) for r in res.rows):
        print("phillips_p and classical_phillips_da_deg are empty: Q(p) (Eq. 11) has no positive real root, "
              "so there is no Phillips critical roll rate")

"""``pss calibrate [A B C D] [--check] [--report]``: regenerate the built-in airplanes from their targets."""

from __future__ import annotations

import sys

from .common import output_folder


def add_arguments(p) -> None:
    p.add_argument("airplanes", nargs="*", metavar="NAME", help="airplanes to calibrate (default: A B C D)")
    p.add_argument("--out", help="output folder (default: the package's pss/airplanes/)")
    p.add_argument("--check", action="store_true", help="verify the shipped files instead of writing them")
    p.add_argument("--report", action="store_true", help="print the targets-vs-achieved table only")


def run(args) -> None:
    output_folder(args.out)
    from ..calibration import run_calibrate  # an unknown name is its CalibrationError (bad input, exit 2)

    code = run_calibrate(args.airplanes, args.out, check=args.check, report=args.report)
    if code:
        sys.exit(code)

"""``pss import-jsbsim f16 --altitude-ft 20000 --mach 1.2 --out f16.yaml``: an airplane file (Appendix-B
tables) extracted from one of JSBSim's own aircraft through its adapter, with the import checks."""

from __future__ import annotations

import math


#: the trim condition the importer accepts (its own check raises a plain ValueError, which the command
#: line would report as an internal error; checked here first so that bad input exits with code 2)
ALTITUDE_FT = (-1000.0, 100000.0)
MACH = (0.05, 5.0)  # open at both ends


def add_arguments(p) -> None:
    # the importer's options, in one block (new ones go here)
    p.add_argument("aircraft", help="JSBSim aircraft with an adapter (f16, f104, F4N, f15) or --adapter")
    p.add_argument("--altitude-ft", type=float, required=True, help="trim altitude, ft")
    p.add_argument("--mach", type=float, required=True, help="trim Mach number")
    p.add_argument("--adapter", help="adapter YAML (default: the shipped adapter of AIRCRAFT)")
    p.add_argument("--alpha-deg", default="-10:40:2", help="alpha grid LO:HI:STEP, deg (default -10:40:2)")
    p.add_argument("--linear", action="store_true", help="every derivative at its trim value (no tables)")
    p.add_argument("--no-step-check", action="store_true", help="skip the aileron/elevator steps against JSBSim")
    p.add_argument("--without-rate-terms", action="store_true",
                   help="write z_q, y_p, y_r, z_alphadot as 0 (the paper's equations), for comparison")
    p.add_argument("--out", required=True, help="airplane YAML to write (the private JSBSim root goes beside it)")


def _importer_kwargs(args) -> dict:
    """The options above as the importer's keyword arguments."""
    return dict(adapter=args.adapter, alpha_deg=args.alpha_deg, out=args.out,
                step_checks=not args.no_step_check, linear=args.linear,
                rate_terms=not args.without_rate_terms)


def check_condition(args) -> None:
    """``--altitude-ft``, ``--mach`` and ``--alpha-deg`` inside what the importer accepts."""
    from .common import UsageError, check_number

    check_number(args.altitude_ft, "--altitude-ft", *ALTITUDE_FT, "ft")
    if not (math.isfinite(args.mach) and MACH[0] < args.mach < MACH[1]):
        raise UsageError(f"--mach: must be in ({MACH[0]:g}, {MACH[1]:g}), got {args.mach!r}")
    from ..jsbsim_bridge.importer import _parse_grid

    try:
        _parse_grid(args.alpha_deg)  # the importer's own parser of the grid (pure)
    except ValueError as err:
        raise UsageError(f"--alpha-deg: {err}") from None


def run(args) -> None:
    check_condition(args)
    from ..jsbsim_bridge.importer import check_table, import_jsbsim
    from ..jsbsim_bridge.run import JSBSimError
    from .common import UsageError

    try:
        res = import_jsbsim(args.aircraft, args.altitude_ft, args.mach, **_importer_kwargs(args))
    except JSBSimError as err:  # JSBSim refusing the aircraft or the trim: the input, not pss
        raise UsageError(str(err)) from None
    print(check_table(res))
    for w in res.warnings:
        print(f"warning: {w}")
    print(f"wrote {args.out} ({res.seconds:.2f} s; open-loop JSBSim root {res.root})")

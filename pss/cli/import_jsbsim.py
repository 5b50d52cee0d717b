"""``pss import-jsbsim f16 --altitude-ft 20000 --mach 1.2 --out f16.yaml``: an airplane file (Appendix-B
tables) extracted from one of JSBSim's own aircraft through its adapter, with the import checks."""

from __future__ import annotations

HELP = "extract an airplane file from one of JSBSim's own aircraft"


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


def run(args) -> None:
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

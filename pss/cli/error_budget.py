"""``pss error-budget f16 --altitude-ft 20000 --mach 1.2 --de=-2,0,2 [--out DIR]``: what separates the PSS
prediction of a JSBSim aircraft from its original model's onset, per elevator: the extracted file's
critical aileron, the file with each missing ingredient added alone, the full model's, the step's
transient and the weight terms (step runs of the full model), and the native onset by the rule-free
departure test and by the jump rule, with the unexplained remainder
(:func:`pss.jsbsim_bridge.full_model_budget.run_error_budget`).

AIRCRAFT is a JSBSim aircraft (imported at the condition first, into ``--out`` or a temporary folder
that is removed) or an airplane file made by ``pss import-jsbsim``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from .common import UsageError


def add_arguments(p) -> None:
    p.add_argument("aircraft", help="JSBSim aircraft (f16, f15, ...), or an airplane file made by `pss import-jsbsim`")
    p.add_argument("--altitude-ft", type=float, default=None, help="trim altitude, ft (needed with an aircraft name)")
    p.add_argument("--mach", type=float, default=None, help="trim Mach number (needed with an aircraft name)")
    p.add_argument("--de", default="0", help="elevator values, deg from trim: a comma list (--de=-2,0,2; default 0)")
    p.add_argument("--da-max", type=float, default=45.0, help="aileron range 0..this, deg (default 45)")
    p.add_argument("--adapter", default=None, help="adapter YAML (default: the shipped adapter, else the generic one)")
    p.add_argument("--alpha-deg", default="-10:40:2", help="import's alpha grid LO:HI:STEP, deg (default -10:40:2)")
    p.add_argument("--t-end", type=float, default=10.0, help="length of each run and the jump rule's window, s (default 10)")
    p.add_argument("--no-native", action="store_true", help="skip the original model's runs (the native rows stay empty)")
    p.add_argument("--out", default=None,
                   help="folder to write error_budget.csv (and the import) into (default: print only, write nothing)")


def _numbers(text: str, what: str) -> list[float]:
    try:
        vals = [float(x) for x in str(text).split(",") if x.strip()]
    except ValueError:
        raise UsageError(f"{what}: expected a comma list of numbers, got {text!r}") from None
    if not vals or not all(math.isfinite(v) for v in vals):
        raise UsageError(f"{what}: expected finite numbers, got {text!r}")
    return vals


def run(args) -> None:
    import tempfile

    from ..airplane_file import load_airplane
    from ..jsbsim_bridge.common import JSBSimError
    from ..jsbsim_bridge.full_model_budget import budget_text, run_error_budget
    from ..jsbsim_bridge.importer import import_jsbsim
    from ..paths import UnsafePathError, atomic_write, output_folder

    des = _numbers(args.de, "--de")
    if any(abs(v) > 30 for v in des):
        raise UsageError(f"--de: elevator values must lie within +-30 deg of trim, got {args.de!r}")
    if not (math.isfinite(args.da_max) and 0 < args.da_max <= 90):
        raise UsageError(f"--da-max: must be above 0 and at most 90 deg, got {args.da_max!r}")
    if not (math.isfinite(args.t_end) and 1 <= args.t_end <= 120):
        raise UsageError(f"--t-end: must be 1 .. 120 s, got {args.t_end!r}")
    out = None
    if args.out is not None:
        try:
            out = output_folder(args.out)
        except UnsafePathError as err:
            raise UsageError(str(err)) from None
    is_file = args.aircraft.endswith((".yaml", ".yml")) or Path(args.aircraft).is_file()
    if not is_file and (args.altitude_ft is None or args.mach is None):
        raise UsageError(f"{args.aircraft}: give --altitude-ft and --mach with an aircraft name "
                         "(or an airplane file made by `pss import-jsbsim`)")
    progress = lambda msg: print(f"error budget: {msg}", file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory(prefix="pss-error-budget-") as tmp:
        if is_file:
            ap = load_airplane(args.aircraft)
        else:
            where = (out / "imported") if out is not None else Path(tmp)
            stem = f"{args.aircraft}_h{args.altitude_ft:g}_M{args.mach:g}".replace(".", "p").replace("-", "m")
            try:
                progress(f"importing {args.aircraft} at {args.altitude_ft:g} ft, Mach {args.mach:g}")
                ap = import_jsbsim(args.aircraft, args.altitude_ft, args.mach, adapter=args.adapter,
                                   alpha_deg=args.alpha_deg, out=where / f"{stem}.yaml", step_checks=False).airplane
            except JSBSimError as err:
                raise UsageError(str(err)) from None
        df = run_error_budget(ap, des, args.da_max, native=not args.no_native, t_end=args.t_end, progress=progress)
        print(budget_text(df))
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            atomic_write(out / "error_budget.csv", lambda p: df.to_csv(p, index=False))
            print(f"wrote {out / 'error_budget.csv'}")

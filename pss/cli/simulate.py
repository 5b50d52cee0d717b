"""``pss simulate A --da 6 --de 0 --model appendix_a --t-end 10``: one time history and its jump verdict."""

from __future__ import annotations

from ..simulators import NAMES as SIMULATORS  # the one registry (a light module: pss --help stays fast)
from .common import MAX_SAMPLES, UsageError, csv_target, write_csv


def add_arguments(p) -> None:
    p.add_argument("airplane", help="built-in name (A, B, C, D) or path to an airplane YAML file")
    p.add_argument("--da", type=float, default=0.0, help="aileron, deg")
    p.add_argument("--de", type=float, default=0.0, help="elevator, deg (positive = pitch-down)")
    p.add_argument("--dr", type=float, default=0.0, help="rudder, deg")
    p.add_argument("--model", choices=SIMULATORS, default="appendix_a", metavar="MODEL",
                   help="simulator: %(choices)s (jsbsim_native: airplanes made by `pss import-jsbsim`)")
    p.add_argument("--t-end", type=float, default=10.0, help="duration, s")
    p.add_argument("--dt-out", type=float, default=0.01, help="output spacing, s")
    p.add_argument("--pulse", type=float, default=None, help="aileron pulse length, s (Fig. 1)")
    p.add_argument("--csv", help="write the time history to this CSV file")


def run(args) -> None:
    csv_target(args.csv)
    if args.t_end / args.dt_out > MAX_SAMPLES:
        raise UsageError(f"--t-end {args.t_end:g} s with --dt-out {args.dt_out:g} s asks for "
                         f"{args.t_end / args.dt_out:.3g} samples; at most {MAX_SAMPLES} (raise --dt-out)")
    if args.pulse is not None and args.pulse > args.t_end:
        raise UsageError(f"--pulse {args.pulse:g} s is longer than the run (--t-end {args.t_end:g} s)")
    import warnings

    from .. import simulation as sim
    from ..core.simulate.integrate import output_grid

    try:
        output_grid(args.t_end, args.dt_out)  # the integrator's own check of the output grid, pure
    except ValueError as err:
        raise UsageError(f"--t-end/--dt-out: {err}") from None

    ap = sim.load_airplane(args.airplane)
    if args.model == "jsbsim":
        try:
            from ..jsbsim_bridge import simulate_jsbsim  # noqa: F401
        except ImportError as err:
            raise UsageError(f"--model jsbsim is not available: {err}") from None
    if args.model == "jsbsim_native" and "jsbsim-source: " not in (ap.provenance or ""):
        raise UsageError(f"--model jsbsim_native: airplane {ap.name!r} ({ap.source or 'no file'}) was not "
                         "imported from a JSBSim aircraft (make one with `pss import-jsbsim`)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # divergence is printed in the summary
        res = sim.simulate(ap, args.da, args.de, args.dr, t_end=args.t_end, model=args.model,
                           pulse_s=args.pulse, dt_out=args.dt_out)
        df = res.to_frame()
        usable = len(df) > 1 and all(c in df.columns for c in sim.COLUMNS)
        # the verdict of pss.simulate: an unresolved run is run on (up to 3x) before it is judged
        jump = res.verdict.to_dict() if usable and res.verdict is not None else None
    if args.csv:
        write_csv(df, args.csv)
    print(sim.summary(df, jump))

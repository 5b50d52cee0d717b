"""``pss ensemble A [--n N] [--seed S] [--pick]``: airplanes A-D as ensembles of derivative sets."""

from __future__ import annotations

from ..console_table import render
from .common import UsageError, output_folder


def add_arguments(p) -> None:
    p.add_argument("airplane", choices=("A", "B", "C", "D"), help="calibrated airplane")
    p.add_argument("--n", type=int, default=1024, help="number of samples (default 1024)")
    p.add_argument("--seed", type=int, default=0, help="Sobol scrambling and JSBSim subsample seed")
    p.add_argument("--out", default=None, help="output folder (default: reports/ensemble_<AIRPLANE>)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786")
    p.add_argument("--jsbsim", type=int, default=0, help="JSBSim on this many accepted members, seeded (default 0)")
    p.add_argument("--chunk", type=int, default=32, help="members per job (default 32)")
    p.add_argument("--critical", type=int, default=16,
                   help="simulated critical aileron (Appendix A grid) on this many accepted members, seeded")
    p.add_argument("--prior", default="fighter_1970s", help="prior file: built-in name or YAML path")
    p.add_argument("--pick", action="store_true",
                   help="then write the cross-validated pick <A>_xv.yaml (into --pick-out)")
    p.add_argument("--pick-out", default=None,
                   help="folder for the pick (default: the --out folder; the shipped picks live in pss/airplanes/)")


def run(args) -> None:
    out = args.out or f"reports/ensemble_{args.airplane}"
    pick_out = args.pick_out or out  # never into the installed package unless asked for
    output_folder(out)
    output_folder(pick_out, "--pick-out")
    if args.workers is not None and args.scheduler:
        raise UsageError("--workers and --scheduler exclude each other")
    if args.n < 1:
        raise UsageError(f"--n: must be a positive number of samples, got {args.n}")
    if args.jsbsim < 0:
        raise UsageError(f"--jsbsim: must be >= 0, got {args.jsbsim}")
    if args.scheduler:
        from ..campaign.engine import check_scheduler

        try:
            check_scheduler(args.scheduler)
        except ConnectionError as err:  # nothing listening there: the address is the input
            raise UsageError(str(err)) from None
    from ..ensemble.run import check_identity, identity, run_ensemble

    try:  # documented to raise ValueError when --out holds another ensemble: the folder is the input
        check_identity(out, identity(args.airplane, args.n, args.seed, args.prior, args.chunk, args.jsbsim,
                                     args.critical))
    except ValueError as err:
        raise UsageError(str(err)) from None
    res = run_ensemble(args.airplane, args.n, args.seed, out, workers=args.workers, scheduler=args.scheduler,
                       jsbsim=args.jsbsim, critical=args.critical, chunk=args.chunk, prior=args.prior)
    if args.pick:
        from ..ensemble.xv import pick
        from ..report.ensemble import write_report

        s = pick(args.airplane, res["out"], out_dir=pick_out)
        write_report(res["out"])
        if s["file"]:
            line = (f"cross-validated pick: member {s['member']} -> {s['file']} "
                    f"(fitted: {', '.join(s['fitted']) or 'PSS only'}; held out: {', '.join(s['held_out'])})")
        else:
            line = f"cross-validated pick: none (held out: {', '.join(s['held_out'])})"
        print(line + (f"; {s['note']}" if s["note"] else ""))
    c = res["claims"]
    print(render(c[c["criterion"].isin(["window", ""])]))
    print(f"\nwrote {res['out'] / 'members.parquet'}, claims.csv, separation.csv"
          + (f", {res['report']}" if res.get("report") else ""))

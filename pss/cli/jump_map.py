"""``pss jump-map f16 --altitude-ft 0:40000:5000 --mach 0.4:2.0:0.1 [--de=-2,0,2] [--predictor full|file|both]
--out DIR``: the predicted critical aileron of a JSBSim aircraft over altitude x Mach (by its full model,
the extracted file or both), the aileron stop beside it, conditions that do
not trim or where gravity dominates marked, and the native onset checked at a sample
(:func:`pss.campaign.jump_map.run_jump_map`)."""

from __future__ import annotations

from .common import UsageError


def add_arguments(p) -> None:
    p.add_argument("aircraft", help="JSBSim aircraft (its shipped adapter for f16, f104, F4N, f15, else the generic one)")
    p.add_argument("--altitude-ft", required=True, help="altitudes, ft: LO:HI:STEP or a comma list (0:40000:5000)")
    p.add_argument("--mach", required=True, help="Mach numbers: LO:HI:STEP or a comma list (0.4:2.0:0.1)")
    p.add_argument("--de", default="0", help="elevator values, deg: a comma list or LO:HI:STEP (--de=-2,0,2; default 0)")
    p.add_argument("--out", default=None, help="output folder (default: reports/jump_map_<AIRCRAFT>)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786")
    p.add_argument("--predictor", choices=("full", "file", "both"), default=None,
                   help="full: JSBSim's own model evaluates the PSS equations (default); file: the extracted "
                        "Appendix-B file; both: the full model with the file beside it")
    p.add_argument("--da-max", type=float, default=None, help="aileron range 0..this, deg (default 40)")
    p.add_argument("--degree", type=int, choices=(5, 9), default=None, help="PSS polynomial degree (default 5)")
    p.add_argument("--check-every", type=int, default=None,
                   help="native onset search at every Nth condition (altitude-major order; default 0: none)")
    p.add_argument("--check", action="append", default=[], metavar="ALT_FT,MACH",
                   help="native onset search at this condition of the grid (repeatable)")
    p.add_argument("--no-gravity", action="store_true", help="skip the gravity-dominance test")
    p.add_argument("--adapter", default=None, help="adapter YAML (default: the shipped adapter, else the generic one)")
    p.add_argument("--alpha-deg", default=None, help="alpha grid LO:HI:STEP, deg (default -10:40:2)")
    p.add_argument("--root", default=None, help="a JSBSim root of your own (default: the jsbsim wheel's)")
    p.add_argument("--generic", action="store_true", help="the generic adapter even where a shipped one exists")
    p.add_argument("--surface-deg", action="append", default=[], metavar="PROP=MIN:MAX",
                   help="deflection range (deg) of a surface whose range the FCS does not state (repeatable)")
    p.add_argument("--set", action="append", default=[], metavar="PROP=VALUE", help="set a property after loading")
    p.add_argument("--gamma-deg", type=float, default=None, help="trim flight-path angle, deg (default 0)")
    p.add_argument("--throttle", type=float, default=None, help="fix every throttle (0..2), speed hold on")
    p.add_argument("--afterburner", action="store_true", help="fix the throttle at full afterburner")
    p.add_argument("--fuel-pct", type=float, default=None, help="fill every tank to this percentage")
    p.add_argument("--pointmass-lb", action="append", default=[], metavar="INDEX=LB", help="point mass weight, lb")



def run(args) -> None:
    from ..campaign.jump_map import run_jump_map
    from ..campaign.schema import CampaignError
    from ..campaign.store import StoreError

    def axis(text, what):  # "LO:HI:STEP" as it is (the schema reads it), else a comma list of numbers
        try:
            return text if ":" in text else [float(x) for x in text.split(",")]
        except ValueError:
            raise UsageError(f"{what}: expected LO:HI:STEP or a comma list of numbers, got {text!r}") from None

    def pairs(items, what, value):
        out = {}
        for item in items:
            k, sep, v = item.partition("=")
            try:
                out[k.strip()] = value(v) if sep and k.strip() else None
            except ValueError:
                out[k.strip()] = None
            if out[k.strip()] is None:
                raise UsageError(f"{what} {item!r}: expected KEY=VALUE")
        return out

    checks = []
    for c in args.check:
        try:
            h, m = (float(x) for x in c.split(","))
        except ValueError:
            raise UsageError(f"--check {c!r}: expected ALT_FT,MACH") from None
        checks.append([h, m])
    trim = {k: v for k, v in (("gamma_deg", args.gamma_deg), ("throttle", args.throttle),
                              ("fuel_pct", args.fuel_pct)) if v is not None}
    if args.afterburner:
        trim["afterburner"] = True
    if args.pointmass_lb:
        trim["pointmass_lb"] = {int(k) if k.isdigit() else k: w for k, w in
                                pairs(args.pointmass_lb, "--pointmass-lb", float).items()}
    keys = dict(predictor_key=args.predictor, da_max_deg=args.da_max, degree=args.degree, check_every=args.check_every,
                check=checks or None, gravity=False if args.no_gravity else None, adapter=args.adapter,
                alpha_deg=args.alpha_deg, root=args.root, generic=True if args.generic else None,
                surface_deg={k: list(v) for k, v in pairs(
                    args.surface_deg, "--surface-deg", lambda v: tuple(float(x) for x in v.split(":"))).items()}
                or None, set=pairs(args.set, "--set", float) or None, trim=trim or None)
    out = args.out or f"reports/jump_map_{args.aircraft}"
    try:
        df, s = run_jump_map(args.aircraft, axis(args.altitude_ft, "--altitude-ft"), axis(args.mach, "--mach"),
                             axis(args.de, "--de"), out, workers=args.workers, scheduler=args.scheduler, **keys)
    except (CampaignError, StoreError, ConnectionError) as err:
        text = str(err).replace("pss jump-map: jump_map[0].", "").replace("pss jump-map: jump_map[0]: ", "")
        for key, opt in (("altitude_ft", "--altitude-ft"), ("mach", "--mach"), ("de_deg", "--de"),
                         ("da_max_deg", "--da-max"), ("check_every", "--check-every"), ("aircraft", "AIRCRAFT")):
            text = text.replace(f"{key}:", f"{opt}:", 1) if text.startswith(f"{key}:") else text
        raise UsageError(text) from None
    from ..report.jump_map import summary_text

    print(f"jump map of {args.aircraft}: {summary_text(s)} ({s['wall_s']:.1f} s)")
    print(f"wrote {out}/tables/jump_map__*.csv, .parquet and {out}/figures/jump_map__*.png")


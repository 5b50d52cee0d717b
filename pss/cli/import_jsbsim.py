"""``pss import-jsbsim f16 --altitude-ft 20000 --mach 1.2 --out f16.yaml``: an airplane file (Appendix-B
tables) extracted from one of JSBSim's own aircraft (through its shipped adapter, a given one, or the
generic adapter found from the surfaces its aerodynamics read), with the import checks. Without
``--altitude-ft`` and ``--mach`` the condition is the aircraft's own: its first reset file in flight.

The importer checks the condition, the alpha grid and every option itself and raises
:class:`~pss.jsbsim_bridge.importer.ImportRefused` (bad input, exit 2) before anything is written.
"""

from __future__ import annotations

import math


def add_arguments(p) -> None:
    # the importer's options, in one block (new ones go here)
    p.add_argument("aircraft", help="JSBSim aircraft (its shipped adapter for f16, f104, F4N, f15, else the generic one)")
    p.add_argument("--altitude-ft", type=float, default=None,
                   help="trim altitude, ft (default, with --mach: the first of the aircraft's reset files in flight)")
    p.add_argument("--mach", type=float, default=None, help="trim Mach number")
    p.add_argument("--adapter", help="adapter YAML (default: the shipped adapter of AIRCRAFT)")
    p.add_argument("--alpha-deg", default="-10:40:2", help="alpha grid LO:HI:STEP, deg (default -10:40:2)")
    p.add_argument("--linear", action="store_true", help="every derivative at its trim value (no tables)")
    p.add_argument("--no-step-check", action="store_true", help="skip the aileron/elevator steps against JSBSim")
    p.add_argument("--without-rate-terms", action="store_true",
                   help="write z_q, y_p, y_r, z_alphadot as 0 (the paper's equations), for comparison")
    p.add_argument("--out", required=True, help="airplane YAML to write (the private JSBSim root goes beside it)")
    # generic import and trim options (pss/jsbsim_bridge/surfaces.py, native.TrimOptions)
    p.add_argument("--root", default=None, help="a JSBSim root of your own (aircraft/, engine/, systems/); "
                                                "default: the jsbsim wheel's")
    p.add_argument("--generic", action="store_true", help="use the generic adapter even where a shipped one exists")
    p.add_argument("--surface-deg", action="append", default=[], metavar="PROP=MIN:MAX",
                   help="deflection range (deg) of a surface whose range the FCS does not state (repeatable)")
    p.add_argument("--set", action="append", default=[], metavar="PROP=VALUE",
                   help="set a property after loading (an input FlightGear provides; repeatable)")
    p.add_argument("--gamma-deg", type=float, default=0.0, help="trim flight-path angle, deg (default 0, level)")
    p.add_argument("--throttle", type=float, default=None,
                   help="fix every throttle (0..2) and trim with the speed hold on (default: throttle trimmed)")
    p.add_argument("--afterburner", action="store_true", help="fix the throttle at full afterburner (speed hold on)")
    p.add_argument("--glide", action="store_true",
                   help="trim descending at the angle where the speed hold carries nothing (gliders; throttle fixed, "
                        "0 unless --throttle; --gamma-deg is the first guess)")
    p.add_argument("--fuel-pct", type=float, default=None, help="fill every tank to this percentage of capacity")
    p.add_argument("--pointmass-lb", action="append", default=[], metavar="INDEX=LB",
                   help="weight of point mass INDEX, lb (payload; repeatable)")


def _pairs(items, what: str, parse_value) -> dict:
    """``["KEY=VALUE", ...]`` -> {key: parse_value(value)}; a malformed item names the option."""
    from ..jsbsim_bridge.importer import ImportRefused

    out = {}
    for item in items or []:
        key, sep, val = str(item).partition("=")
        if not sep or not key.strip():
            raise ImportRefused(f"{what} {item!r}: expected KEY=VALUE")
        try:
            out[key.strip()] = parse_value(val.strip())
        except ValueError:
            raise ImportRefused(f"{what} {item!r}: cannot read the value {val!r}") from None
    return out


def _deg_range(text: str) -> tuple[float, float]:
    lo, hi = (float(x) for x in text.split(":"))
    if not (math.isfinite(lo) and math.isfinite(hi) and -90.0 <= lo < hi <= 90.0):
        raise ValueError(text)
    return lo, hi


def _finite(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(text)
    return v


def _importer_kwargs(args) -> dict:
    """The options above as the keyword arguments of :func:`pss.jsbsim_bridge.importer.import_jsbsim`."""
    from ..jsbsim_bridge import native as nv
    from ..jsbsim_bridge.importer import ImportRefused
    from ..jsbsim_bridge.surfaces import afterburner_throttle

    throttle = args.throttle
    if args.afterburner:
        if throttle is not None:
            raise ImportRefused("--afterburner and --throttle: give one of them")
        throttle = afterburner_throttle(args.aircraft, args.root)
    points = _pairs(args.pointmass_lb, "--pointmass-lb", _finite)
    try:
        pm = tuple(sorted((int(k), float(v)) for k, v in points.items()))
    except ValueError:
        raise ImportRefused(f"--pointmass-lb: the index must be an integer, got {sorted(points)}") from None
    trim = nv.TrimOptions(gamma_deg=float(args.gamma_deg or 0.0), throttle=throttle, fuel_pct=args.fuel_pct,
                          pointmass_lb=pm)
    return dict(adapter=args.adapter, alpha_deg=args.alpha_deg, out=args.out,
                step_checks=not args.no_step_check, linear=args.linear,
                rate_terms=not args.without_rate_terms, jsbsim_root=args.root, generic=bool(args.generic),
                surface_deg=_pairs(args.surface_deg, "--surface-deg", _deg_range) or None,
                set_props=_pairs(args.set, "--set", _finite) or None, trim=trim, glide=bool(args.glide))


def run(args) -> None:
    from ..jsbsim_bridge.common import JSBSimError
    from ..jsbsim_bridge.importer import check_table, import_jsbsim
    from .common import UsageError

    h, m = args.altitude_ft, args.mach
    if h is None and m is None:
        from ..jsbsim_bridge.importer import default_condition

        h, m, where = default_condition(args.aircraft, args.root)
        print(f"condition: {h:g} ft, Mach {m:.4g}, from {where}")
    elif h is None or m is None:
        from ..jsbsim_bridge.importer import ImportRefused

        raise ImportRefused("--altitude-ft and --mach: give both, or neither (the aircraft's own reset file)")
    try:
        res = import_jsbsim(args.aircraft, h, m, **_importer_kwargs(args))
    except JSBSimError as err:  # JSBSim refusing the aircraft or the trim: the input, not pss
        raise UsageError(str(err)) from None
    print(check_table(res))
    for w in res.warnings:
        print(f"warning: {w}")
    print(f"wrote {args.out} ({res.seconds:.2f} s; open-loop JSBSim root {res.root}; adapter {res.adapter.source})")

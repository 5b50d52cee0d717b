"""Command line: ``pss <command> ...``. Each command's work lives in its own module; this file only parses.

Bad input (unknown airplane, malformed file or range) prints one clear message and exits with code 2.
"""

from __future__ import annotations

import argparse
import re
import sys

#: an option's value that argparse would mistake for an option: a range with a negative low end
_NEGATIVE_RANGE = re.compile(r"^-[0-9.]+:-?[0-9.]+$")


class UsageError(Exception):
    """Bad input from the command line or an input file: message to stderr, exit code 2."""


# --- numeric arguments: finite, inside a physical range (issue 16) ---------------------------------
MAX_ANGLE_DEG = 90.0      # control deflections, deg
MAX_T_END_S = 3600.0      # one simulated run, s
MIN_DT_OUT_S = 1e-4       # output spacing, s
MAX_SAMPLES = 1_000_000   # output samples of one run (t_end / dt_out)


#: physical range of each numeric option (argparse reads them with ``float``; :func:`check_numbers`
#: checks them after parsing, so that the message has this CLI's one-line form)
BOUNDS = {"da": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "de": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "dr": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "t_end": (0.0, MAX_T_END_S, "s", True),
          "dt_out": (MIN_DT_OUT_S, 1.0, "s", False),
          "pulse": (0.0, MAX_T_END_S, "s", True)}


def check_number(v: float, what: str, lo: float, hi: float, unit: str, lo_open: bool = False) -> float:
    import math

    if not math.isfinite(v):
        raise UsageError(f"{what}: must be a finite number ({unit}), got {v!r}")
    if v < lo or v > hi or (lo_open and v == lo):
        raise UsageError(f"{what}: must be in {'(' if lo_open else '['}{lo:g}, {hi:g}] {unit}, got {v!r}")
    return v


def check_numbers(args) -> None:
    """Every numeric option of ``args`` inside its :data:`BOUNDS` (nan, inf, 1e308 refused)."""
    for dest, b in BOUNDS.items():
        v = getattr(args, dest, None)
        if isinstance(v, float):
            check_number(v, "--" + dest.replace("_", "-"), *b)


def parse_range(text: str, what: str = "--da") -> tuple[float, float]:
    """``"-30:30"`` -> (-30.0, 30.0)."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise UsageError(f"{what}: expected LOW:HIGH in degrees (e.g. -30:30), got {text!r}") from None
    for v in (lo, hi):
        check_number(v, what, *BOUNDS["da"])
    if not lo < hi:
        raise UsageError(f"{what}: LOW must be below HIGH, got {text!r}")
    return lo, hi


def _folder(what: str, path) -> None:
    """An output folder that is a file (or lies under one) is a usage error, not a traceback."""
    if path is None:
        return
    from .paths import UnsafePathError, output_folder

    try:
        output_folder(path, what)
    except UnsafePathError as err:
        raise UsageError(str(err)) from None


def _csv_target(path) -> None:
    if path is None:
        return
    from pathlib import Path

    if Path(path).is_dir():
        raise UsageError(f"--csv {path}: is a folder; give a file name")
    _folder("--csv", Path(path).parent)


def _emit(df, csv: str | None) -> None:
    if csv:
        from pathlib import Path

        _csv_target(csv)
        Path(csv).parent.mkdir(parents=True, exist_ok=True)
        from .paths import atomic_write

        atomic_write(csv, lambda tmp: df.to_csv(tmp, index=False))  # never leave a half-written file
        print(f"wrote {len(df)} rows to {csv}")
    else:
        import pandas as pd

        with pd.option_context("display.max_rows", 60, "display.width", 160,
                               "display.float_format", "{:.6g}".format):
            print(df.to_string(index=False) if len(df) <= 60 else df)


# --- predictor commands -------------------------------------------------------------------------
def _cmd_solve(args) -> None:
    from . import api

    ap = api.load_airplane(args.airplane)
    _emit(api.solve(ap, da_deg=args.da, de_deg=args.de, dr_deg=args.dr, degree=args.degree, label=True),
          args.csv)
    if not args.csv:
        print("units: p, q, r rad/s; *_deg degrees; max_real_eig 1/s. branch: label as in `pss branches` "
              "(I = basic)")


def _cmd_branches(args) -> None:
    from . import api

    ap = api.load_airplane(args.airplane)
    df = api.branches(ap, de_deg=args.de, dr_deg=args.dr, da_deg=parse_range(args.da),
                      degree=args.degree)
    if args.csv:
        _emit(df, args.csv)
    else:  # thousands of points: print one line per branch, the full table goes to --csv
        _emit(api.branch_summary(df), None)
        print(f"({len(df)} points on {df['segment'].nunique()} branch segments; --csv FILE writes them all)")


def _cmd_folds(args) -> None:
    from . import api

    ap = api.load_airplane(args.airplane)
    df = api.folds(ap, de_deg=args.de, dr_deg=args.dr, da_deg=parse_range(args.da), degree=args.degree)
    if len(df) or args.csv:
        _emit(df, args.csv)
    else:
        print(f"no fold with da in {args.da} deg (a fold is reported only where the exact Jacobian has a "
              "zero eigenvalue)")


def _cmd_critical(args) -> None:
    from . import api

    ap = api.load_airplane(args.airplane)
    df = api.critical_controls(ap, de_deg=args.de, dr_deg=args.dr, da_deg=parse_range(args.da),
                               degree=args.degree)
    _emit(df, args.csv)
    if len(df) and df["phillips_p"].isna().all():
        print("phillips_p and classical_phillips_da_deg are empty: Q(p) (Eq. 11) has no positive real root, "
              "so there is no Phillips critical roll rate")


def _predictor_parser(sub, name, func, help_, da_range=True):
    p = sub.add_parser(name, help=help_)
    p.add_argument("airplane", help="built-in name (A, B, C, D) or path to an airplane YAML file")
    if da_range:
        p.add_argument("--da", default="-30:30", help="aileron range LOW:HIGH, deg (e.g. --da -30:30)")
    else:
        p.add_argument("--da", type=float, default=0.0, help="aileron, deg")
    p.add_argument("--de", type=float, default=0.0, help="elevator, deg (positive = pitch-down)")
    p.add_argument("--dr", type=float, default=0.0, help="rudder, deg")
    p.add_argument("--degree", type=int, choices=(5, 9), default=5,
                   help="5: Eq. (16), qr term dropped; 9: Eq. (15), with qr")
    p.add_argument("--csv", help="write the table to this CSV file instead of printing")
    p.set_defaults(func=func)
    return p


# --- time histories (issue 4) ------------------------------------------------------------------
def _cmd_simulate(args) -> None:
    from .simulation import cli_simulate

    _csv_target(args.csv)
    if args.t_end / args.dt_out > MAX_SAMPLES:
        raise UsageError(f"--t-end {args.t_end:g} s with --dt-out {args.dt_out:g} s asks for "
                         f"{args.t_end / args.dt_out:.3g} samples; at most {MAX_SAMPLES} (raise --dt-out)")
    if args.pulse is not None and args.pulse > args.t_end:
        raise UsageError(f"--pulse {args.pulse:g} s is longer than the run (--t-end {args.t_end:g} s)")
    try:
        cli_simulate(args)
    except ValueError as err:
        raise UsageError(str(err)) from None


def _cmd_validate_paper(args) -> None:
    from .campaign.runner import cli_validate_paper  # an alias of `pss run` on the paper campaign
    from .campaign.schema import CampaignError

    _folder("--out", args.out)
    try:
        cli_validate_paper(args)
    except CampaignError as err:
        raise UsageError(str(err)) from None


class _VersionAction(argparse.Action):
    """``--version``: the version is looked up only when asked for (start-up time)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from . import __version__

        print(f"{parser.prog} {__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pss", description="Pseudosteady-state prediction of roll-coupling jumps (Schy & Hannah 1977)")
    parser.add_argument("--version", action=_VersionAction, nargs=0, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    _predictor_parser(sub, "solve", _cmd_solve, "all PSS solutions at one control setting", da_range=False)
    _predictor_parser(sub, "branches", _cmd_branches, "every PSS branch over an aileron range")
    _predictor_parser(sub, "folds", _cmd_folds, "fold points of every branch over an aileron range")
    _predictor_parser(sub, "critical", _cmd_critical,
                      "critical controls: basic-branch fold, first other stable branch, autorotation")
    # --- other rooms add their subcommands below (one block each) ---
    # calibrate (pss/calibrate.py)
    cal = sub.add_parser("calibrate", help="regenerate the airplanes A-D from their calibration targets")
    cal.add_argument("airplanes", nargs="*", metavar="NAME", help="airplanes to calibrate (default: A B C D)")
    cal.add_argument("--out", help="output folder (default: the package's pss/airplanes/)")
    cal.add_argument("--check", action="store_true", help="verify the shipped files instead of writing them")
    cal.add_argument("--report", action="store_true", help="print the targets-vs-achieved table only")

    def _cmd_calibrate(args) -> None:
        from . import calibrate

        _folder("--out", args.out)
        try:
            code = calibrate.run(args.airplanes, args.out, check=args.check, report=args.report)
        except ValueError as err:
            raise UsageError(str(err)) from None
        if code:
            sys.exit(code)

    cal.set_defaults(func=_cmd_calibrate)

    p = sub.add_parser("simulate", help="time history of Eqs. (A1)-(A7), with the jump verdict")
    p.add_argument("airplane", help="built-in name (A, B, C, D) or path to an airplane YAML file")
    p.add_argument("--da", type=float, default=0.0, help="aileron, deg")
    p.add_argument("--de", type=float, default=0.0, help="elevator, deg (positive = pitch-down)")
    p.add_argument("--dr", type=float, default=0.0, help="rudder, deg")
    p.add_argument("--model", choices=("appendix_a", "gravity_free", "jsbsim"), default="appendix_a")
    p.add_argument("--t-end", type=float, default=10.0, help="duration, s")
    p.add_argument("--dt-out", type=float, default=0.01, help="output spacing, s")
    p.add_argument("--pulse", type=float, default=None, help="aileron pulse length, s (Fig. 1)")
    p.add_argument("--csv", help="write the time history to this CSV file")
    p.set_defaults(func=_cmd_simulate)
    p = sub.add_parser("validate-paper", help="alias of `pss run` on the paper campaign "
                                              "(campaigns/schy_hannah_1977.yaml)")
    p.add_argument("--out", default="paper_validation", help="output folder of the run")
    p.add_argument("--cases", default=None, help="comma-separated study names of the paper campaign "
                                                 "(default: all)")
    p.add_argument("--models", default=None, help="comma-separated checks (default: the campaign's: "
                                                  "appendix_a,gravity_free,jsbsim)")
    p.set_defaults(func=_cmd_validate_paper)
    # --- run (campaigns: pss/campaign/runner.py) ---
    p = sub.add_parser("run", help="run a campaign: PSS candidates, three-way onset search, tables, "
                                   "rerun recordings, HTML report")
    p.add_argument("file", nargs="?", default=None,
                   help="campaign YAML (default: campaigns/schy_hannah_1977.yaml in the current directory, "
                        "else in the repository)")
    p.add_argument("--out", default=None, help="output folder (default: the campaign's output, else "
                                               "reports/<campaign name>)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786")
    def _cmd_run(args):
        from .campaign.runner import cli_run

        cli_run(args)

    p.set_defaults(func=_cmd_run)
    # --- export-jsbsim (pss/jsbsim_bridge/export.py) ---
    p = sub.add_parser("export-jsbsim", help="write JSBSim models (aircraft/<name>/<name>.xml) of airplanes")
    p.add_argument("airplanes", nargs="*", metavar="AIRPLANE",
                   help="built-in name or airplane YAML path (default: every built-in airplane)")
    p.add_argument("--out", default="jsbsim_models", help="JSBSim root folder to write (default: jsbsim_models)")

    def _cmd_export_jsbsim(args):
        from .jsbsim_bridge.export import cli_export

        _folder("--out", args.out)
        try:
            cli_export(args)
        except ValueError as err:
            raise UsageError(str(err)) from None

    p.set_defaults(func=_cmd_export_jsbsim)
    # --- certify (issue 15: pss/core/certify.py) ---
    p = sub.add_parser("certify", help="prove (ball arithmetic) or refute 'no jump' over a box of controls")
    p.add_argument("airplane", help="built-in name (A, B, C, D) or path to an airplane YAML file")
    p.add_argument("--da", default="-25:25", help="aileron range LOW:HIGH, deg (use --da=-25:25)")
    p.add_argument("--de", default="0", help="elevator, deg: a range LOW:HIGH or one value")
    p.add_argument("--dr", default="0", help="rudder, deg: a range LOW:HIGH or one value")
    p.add_argument("--degree", type=int, choices=(5, 9), default=5,
                   help="5: Eq. (16), qr term dropped; 9: Eq. (15), with qr")
    p.add_argument("--level", choices=("basic", "unique"), default="basic",
                   help="basic: the basic branch exists, no fold, attractor; unique: and no other solution")
    p.add_argument("--max-pieces", type=int, default=4000, help="budget of control pieces (default 4000)")
    p.add_argument("--csv", help="write the record of pieces to this CSV file")

    def _cmd_certify(args):
        from . import api
        from .cli_certify import run_certify

        def value_or_range(text, what):
            if ":" in text:
                try:
                    lo, hi = (float(x) for x in text.split(":"))
                except ValueError:
                    raise UsageError(f"{what}: expected LOW:HIGH or a value in degrees, got {text!r}") from None
                if not lo <= hi:
                    raise UsageError(f"{what}: LOW must not exceed HIGH, got {text!r}")
                return lo, hi
            try:
                return float(text)
            except ValueError:
                raise UsageError(f"{what}: expected LOW:HIGH or a value in degrees, got {text!r}") from None

        ap = api.load_airplane(args.airplane)
        try:
            run_certify(ap, parse_range(args.da), value_or_range(args.de, "--de"),
                        value_or_range(args.dr, "--dr"), args, _emit)
        except ValueError as err:
            raise UsageError(str(err)) from None

    p.set_defaults(func=_cmd_certify)
    # --- import-jsbsim (pss/jsbsim_bridge/importer.py, issue 13) ---
    p = sub.add_parser("import-jsbsim", help="extract an airplane file from one of JSBSim's own aircraft")
    p.add_argument("aircraft", help="JSBSim aircraft (its shipped adapter for f16, f104, F4N, f15, else the generic one)")
    p.add_argument("--altitude-ft", type=float, required=True, help="trim altitude, ft")
    p.add_argument("--mach", type=float, required=True, help="trim Mach number")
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
    p.add_argument("--fuel-pct", type=float, default=None, help="fill every tank to this percentage of capacity")
    p.add_argument("--pointmass-lb", action="append", default=[], metavar="INDEX=LB",
                   help="weight of point mass INDEX, lb (payload; repeatable)")
    p.set_defaults(func=lambda args: _cmd_import_jsbsim(args))
    # --- ensemble (pss/ensemble/run.py, issue 12) ---
    p = sub.add_parser("ensemble", help="airplane A-D as an ensemble: sample priors, accept PSS statements, "
                                        "run every time-history claim, claims table + report")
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
    p.add_argument("--pick", action="store_true", help="then write the cross-validated pick <A>_xv.yaml (into --pick-out)")
    p.add_argument("--pick-out", default=None, help="folder for the pick (default: the --out folder; the shipped picks live in pss/airplanes/)")

    def _cmd_ensemble(args):
        from .ensemble.priors import PriorError
        from .ensemble.run import cli_ensemble

        args.out = args.out or f"reports/ensemble_{args.airplane}"
        args.pick_out = args.pick_out or args.out  # never into the installed package unless asked for
        try:
            cli_ensemble(args)
        except (ValueError, ConnectionError, PriorError) as err:
            raise UsageError(str(err)) from None

    p.set_defaults(func=_cmd_ensemble)
    # --- jump-map (pss/campaign/jump_map.py, issue 23): one block, it only parses and calls run_jump_map ---
    p = sub.add_parser("jump-map", help="predicted critical aileron of a JSBSim aircraft over altitude x Mach")
    p.add_argument("aircraft", help="JSBSim aircraft (its shipped adapter for f16, f104, F4N, f15, else the generic one)")
    p.add_argument("--altitude-ft", required=True, help="altitudes, ft: LO:HI:STEP or a comma list (0:40000:5000)")
    p.add_argument("--mach", required=True, help="Mach numbers: LO:HI:STEP or a comma list (0.4:2.0:0.1)")
    p.add_argument("--de", default="0", help="elevator values, deg: a comma list or LO:HI:STEP (--de=-2,0,2; default 0)")
    p.add_argument("--out", default=None, help="output folder (default: reports/jump_map_<AIRCRAFT>)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786")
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

    def _cmd_jump_map(args):
        from .campaign.jump_map import run_jump_map
        from .campaign.schema import CampaignError
        from .campaign.store import StoreError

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
        keys = dict(da_max_deg=args.da_max, degree=args.degree, check_every=args.check_every,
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
        from .report.jump_map import summary_text

        print(f"jump map of {args.aircraft}: {summary_text(s)} ({s['wall_s']:.1f} s)")
        print(f"wrote {out}/tables/jump_map__*.csv, .parquet and {out}/figures/jump_map__*.png")

    p.set_defaults(func=_cmd_jump_map)
    # --- end of jump-map ---
    return parser


def join_negative_ranges(argv: list[str]) -> list[str]:
    """``--da -30:30`` -> ``--da=-30:30`` (argparse reads a leading ``-`` as the start of an option)."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        tok = argv[i]
        if (tok.startswith("--") and "=" not in tok and i + 1 < len(argv)
                and _NEGATIVE_RANGE.match(argv[i + 1])):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def _cmd_import_jsbsim(args) -> None:
    from .jsbsim_bridge.importer import cli_import

    try:
        cli_import(args)
    except ValueError as err:
        raise UsageError(str(err)) from None


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_negative_ranges(sys.argv[1:] if argv is None else list(argv)))

    try:
        check_numbers(args)
        if args.command in ("solve", "branches", "folds", "critical"):
            _csv_target(args.csv)
            try:
                args.func(args)
            except ValueError as err:  # the predictor refusing an input (e.g. a range with no solution)
                raise UsageError(str(err)) from None
        else:
            args.func(args)
    except UsageError as err:
        print(f"pss {args.command}: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except Exception as err:
        # imported only here: the airplane-file module pulls in pydantic and the core (start-up time)
        from .airplane_file import AirplaneFileError

        if not isinstance(err, AirplaneFileError):
            raise
        print(f"pss {args.command}: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

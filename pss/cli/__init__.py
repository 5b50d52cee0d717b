"""Command line: ``pss <command> ...``, one module per command in this package.

Each command module has ``add_arguments(parser)`` and ``run(args)`` (its one-line help is in
:data:`COMMANDS`); ``run`` reads the parsed options and calls the domain functions with plain
arguments (no argparse namespace leaves this package). Only the module of the command being run is
imported, and importing it costs only the standard library; each ``run`` imports what its command
needs.

Errors: a :class:`pss.core.errors.PssError` (bad input: an unknown airplane, a malformed file or range,
a folder that is not a run) prints one line and exits with code 2 before anything is written. Anything
else is a fault of pss: one line saying so, exit code 1, and the traceback in a log file whose path is
printed (:mod:`pss.cli.crash`). ``PSS_TRACEBACK=1`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from ..core.errors import PssError
from .common import UsageError, check_numbers, join_negative_ranges, parse_range

__all__ = ["main", "build_parser", "UsageError", "join_negative_ranges", "parse_range"]

#: command -> (module of this package, one-line help), in the order ``pss --help`` lists them. Only the
#: module of the command being run is imported (``pss --help`` imports none).
COMMANDS = {
    "solve": ("solve", "all PSS solutions at one control setting"),
    "branches": ("branches", "every PSS branch over an aileron range"),
    "folds": ("folds", "fold points of every branch over an aileron range"),
    "cycles": ("cycles", "limit cycles from every Hopf point: periodic orbits, Floquet stability, events"),
    "critical": ("critical",
                 "critical controls: basic-branch fold, first other stable branch, autorotation"),
    "calibrate": ("calibrate", "regenerate the airplanes A-D from their calibration targets"),
    "simulate": ("simulate", "time history of Eqs. (A1)-(A7), with the jump verdict"),
    "validate-paper": ("validate_paper",
                       "alias of `pss run` on the paper campaign (campaigns/schy_hannah_1977.yaml)"),
    "run": ("run", "run a campaign: PSS candidates, three-way onset search, tables, rerun recordings, "
                   "HTML report"),
    "export-jsbsim": ("export_jsbsim", "write JSBSim models (aircraft/<name>/<name>.xml) of airplanes"),
    "certify": ("certify", "prove (ball arithmetic) or refute 'no jump' over a box of controls"),
    "import-jsbsim": ("import_jsbsim", "extract an airplane file from one of JSBSim's own aircraft"),
    "full-model": ("full_model", "the PSS of a JSBSim aircraft's full model: checks, branches, folds, Hopf "
                                 "points, critical controls"),
    "error-budget": ("error_budget", "what separates a JSBSim aircraft's PSS prediction from its original model's "
                                     "onset: ingredients, step transient, weight terms, unexplained"),
    "jump-map": ("jump_map", "predicted critical aileron of a JSBSim aircraft over altitude x Mach, the stop "
                             "beside it, native onset at a sample"),
    "ensemble": ("ensemble", "airplane A-D as an ensemble: sample priors, accept PSS statements, run every "
                             "time-history claim, claims table + report"),
    "diff": ("diff", "the cases and agreement rows whose verdict, onset or grade changed between two "
                     "run folders"),
}


class _VersionAction(argparse.Action):
    """``--version``: the version is looked up only when asked for (start-up time)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__

        print(f"{parser.prog} {__version__}")
        parser.exit()


def build_parser(commands=None) -> argparse.ArgumentParser:
    """The parser: every command listed, with the options of ``commands`` (names; default: every
    command) read from their modules."""
    parser = argparse.ArgumentParser(
        prog="pss", description="Pseudosteady-state prediction of roll-coupling jumps (Schy & Hannah 1977)")
    parser.add_argument("--version", action=_VersionAction, nargs=0, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, (module, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=help_)
        if commands is None or name in commands:
            mod = importlib.import_module(f".{module}", __name__)
            mod.add_arguments(p)
            p.set_defaults(func=mod.run)
    return parser


def _commands_of(argv: list[str]) -> list[str]:
    """The command an argument list names (its first word), as a list; empty for ``pss --help`` or an
    unknown command (argparse then lists the commands)."""
    first = next((a for a in argv if not a.startswith("-")), None)
    return [first] if first in COMMANDS else []


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit code (0 done, 1 internal error, 2 bad input)."""
    argv = join_negative_ranges(sys.argv[1:] if argv is None else list(argv))
    args = build_parser(_commands_of(argv)).parse_args(argv)
    try:
        check_numbers(args)
        args.func(args)
    except PssError as err:
        print(f"pss {args.command}: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `pss ... | head`: the reader has what it wanted
        return 0
    except KeyboardInterrupt:
        print(f"pss {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as err:
        if os.environ.get("PSS_TRACEBACK"):
            raise
        from .crash import report_internal_error

        report_internal_error(args, err)
        return 1
    return 0

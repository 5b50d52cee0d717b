"""Command line: ``pss <command> ...``, one module per command in this package.

Each command module has ``HELP``, ``add_arguments(parser)`` and ``run(args)``; ``run`` reads the parsed
options and calls the domain functions with plain arguments (no argparse namespace leaves this
package). Importing a command module costs only the standard library, so that ``pss --help`` is fast;
each ``run`` imports what its command needs.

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

#: command -> module of this package, in the order ``pss --help`` lists them
COMMANDS = {
    "solve": "solve", "branches": "branches", "folds": "folds", "critical": "critical",
    "calibrate": "calibrate", "simulate": "simulate", "validate-paper": "validate_paper", "run": "run",
    "export-jsbsim": "export_jsbsim", "certify": "certify", "import-jsbsim": "import_jsbsim",
    "ensemble": "ensemble", "diff": "diff",
}


class _VersionAction(argparse.Action):
    """``--version``: the version is looked up only when asked for (start-up time)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__

        print(f"{parser.prog} {__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command (each command's options are defined in its module)."""
    parser = argparse.ArgumentParser(
        prog="pss", description="Pseudosteady-state prediction of roll-coupling jumps (Schy & Hannah 1977)")
    parser.add_argument("--version", action=_VersionAction, nargs=0, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, module in COMMANDS.items():
        mod = importlib.import_module(f".{module}", __name__)
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(func=mod.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit code (0 done, 1 internal error, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(join_negative_ranges(sys.argv[1:] if argv is None else list(argv)))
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

"""What every command shares: the usage error, the physical range of each numeric option, aileron ranges,
output targets, and printing or writing a table.

Importing this module costs nothing beyond the standard library (``pss --help`` loads every command's
module); numpy and the domain are imported by the commands when they run, pandas only where a table is
written to a file (``--csv``) or a command's domain call builds a DataFrame.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from ..console_table import console_width, render
from ..core.errors import PssError

#: an option's value that argparse would mistake for an option: a range with a negative low end
NEGATIVE_RANGE = re.compile(r"^-[0-9.]+:-?[0-9.]+$")

MAX_ANGLE_DEG = 90.0      # control deflections, deg
MAX_T_END_S = 3600.0      # one simulated run, s
MIN_DT_OUT_S = 1e-4       # output spacing, s
MAX_SAMPLES = 1_000_000   # output samples of one run (t_end / dt_out)

#: physical range of each numeric option: (low, high, unit, low end open). argparse reads them with
#: ``float``; :func:`check_numbers` checks them after parsing, so that the message has the one-line form.
BOUNDS = {"da": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "de": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "dr": (-MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg", False),
          "t_end": (0.0, MAX_T_END_S, "s", True),
          "dt_out": (MIN_DT_OUT_S, 1.0, "s", False),
          "pulse": (0.0, MAX_T_END_S, "s", True)}


class UsageError(PssError):
    """Bad input on the command line: message to stderr, exit code 2."""


def check_number(v: float, what: str, lo: float, hi: float, unit: str, lo_open: bool = False) -> float:
    """``v`` if it is finite and inside [lo, hi] (or (lo, hi]); else :class:`UsageError` naming the option."""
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
    """``"-30:30"`` -> (-30.0, 30.0), deg; LOW below HIGH, both within +-90 deg."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise UsageError(f"{what}: expected LOW:HIGH in degrees (e.g. -30:30), got {text!r}") from None
    for v in (lo, hi):
        check_number(v, what, *BOUNDS["da"])
    if not lo < hi:
        raise UsageError(f"{what}: LOW must be below HIGH, got {text!r}")
    return lo, hi


def value_or_range(text: str, what: str) -> float | tuple[float, float]:
    """``"2"`` -> 2.0 or ``"-1:1"`` -> (-1.0, 1.0), deg (LOW may equal HIGH)."""
    msg = f"{what}: expected LOW:HIGH or a value in degrees, got {text!r}"
    try:
        vals = [float(x) for x in text.split(":")]
    except ValueError:
        raise UsageError(msg) from None
    if len(vals) > 2:
        raise UsageError(msg)
    for v in vals:
        check_number(v, what, *BOUNDS["da"])
    if len(vals) == 1:
        return vals[0]
    if not vals[0] <= vals[1]:
        raise UsageError(f"{what}: LOW must not exceed HIGH, got {text!r}")
    return vals[0], vals[1]


def join_negative_ranges(argv: list[str]) -> list[str]:
    """``--da -30:30`` -> ``--da=-30:30`` (argparse reads a leading ``-`` as the start of an option)."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        tok = argv[i]
        if (tok.startswith("--") and "=" not in tok and i + 1 < len(argv)
                and NEGATIVE_RANGE.match(argv[i + 1])):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def output_folder(path, what: str = "--out") -> None:
    """An output folder that is a file (or lies under one) is a usage error, not a traceback."""
    if path is None:
        return
    from ..paths import output_folder as check

    check(path, what)  # raises UnsafePathError (a PssError)


def csv_target(path) -> None:
    """A ``--csv`` file name that can be written (not a folder, not under a file)."""
    if path is None:
        return
    if Path(path).is_dir():
        raise UsageError(f"--csv {path}: is a folder; give a file name")
    output_folder(Path(path).parent, "--csv")


def write_csv(df, path) -> None:
    """``df`` to ``path`` through a temporary file (never half-written), and say so."""
    from ..paths import atomic_write

    csv_target(path)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))
    print(f"wrote {len(df)} rows to {path}")


def emit(table, csv: str | None, units: dict[str, str] | None = None) -> None:
    """Write ``table`` (a result object of :mod:`pss.results` or a DataFrame) to ``csv``, or print it to
    the console (:func:`pss.console_table.render`, from its columns without pandas: a number is never
    cut; below 100 columns the table turns into key/value blocks)."""
    if csv:
        write_csv(table.to_frame() if hasattr(table, "to_frame") else table, csv)
        return
    print(render(table, units=units))


#: console width for rich output that goes into a file or a CI log (COLUMNS unset, not a terminal):
#: wide enough that the run summary's table is never cut
LOG_WIDTH = 200


def run_console():
    """The rich console of a campaign run: the terminal's (or ``COLUMNS``) width, and :data:`LOG_WIDTH`
    when the output is piped, where rich would otherwise assume 80 columns and cut the table."""
    from rich.console import Console

    return Console(width=console_width() or LOG_WIDTH)


def predictor_arguments(p, da_range: bool = True) -> None:
    """The options the predictor commands share (airplane, controls, degree, --csv)."""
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


def range_query(args, function: str):
    """Run the public API's ``function`` (``branches``, ``folds``, ``critical_controls``, ``cycles``) on the
    options of :func:`predictor_arguments` with an aileron range: the --csv target and the range are
    checked before the airplane is loaded."""
    csv_target(args.csv)
    da = parse_range(args.da)
    from .. import api

    ap = api.load_airplane(args.airplane)
    return getattr(api, function)(ap, de_deg=args.de, dr_deg=args.dr, da_deg=da, degree=args.degree)

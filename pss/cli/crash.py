"""An internal error (anything but a :class:`~pss.core.errors.PssError`): one line on the console, the
traceback in a log file.

The log goes into the output folder the user named with ``--out`` when that folder exists (a run's
folder, next to what it wrote), else into the user's cache folder (``$XDG_CACHE_HOME/pss/logs``,
``~/.cache/pss/logs``; ``%LOCALAPPDATA%\\pss\\logs`` on Windows), else the system's temporary folder.
pss writes nowhere else.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
import traceback
from pathlib import Path

#: commands whose ``--out`` names a folder (import-jsbsim's ``--out`` is a file)
FOLDER_OUT = ("run", "validate-paper", "ensemble", "calibrate", "export-jsbsim")


def cache_dir() -> Path:
    """The user's cache folder for pss's logs."""
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "pss" / "logs"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "pss" / "logs"


def log_folders(args) -> list[Path]:
    """Where the log may go, first choice first."""
    out = getattr(args, "out", None) if getattr(args, "command", None) in FOLDER_OUT else None
    folders = [Path(out)] if out and Path(out).is_dir() else []
    return folders + [cache_dir(), Path(tempfile.gettempdir()) / "pss-logs"]


def write_log(args, err: BaseException) -> Path | None:
    """The traceback of ``err`` with the command line, in the first folder of :func:`log_folders` that
    takes it; None if none does."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    text = (f"pss {' '.join(sys.argv[1:])}\ncommand: {getattr(args, 'command', '?')}\n"
            f"python {sys.version.split()[0]} on {sys.platform}\n\n"
            + "".join(traceback.format_exception(type(err), err, err.__traceback__)))
    for folder in log_folders(args):
        path = folder / f"pss-error-{stamp}-{os.getpid()}.log"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            return path
        except OSError:
            continue
    return None


def report_internal_error(args, err: BaseException) -> None:
    """One line on stderr naming the error and where its traceback is."""
    cmd = getattr(args, "command", "?")
    what = f"{type(err).__name__}: {err}".splitlines()[0][:300]
    path = write_log(args, err)
    if path is None:  # no folder took the log: the traceback is not lost
        print(f"pss {cmd}: internal error ({what}); no log folder was writable, traceback follows",
              file=sys.stderr)
        traceback.print_exception(type(err), err, err.__traceback__, file=sys.stderr)
        return
    print(f"pss {cmd}: internal error ({what}). This is a fault of pss, not of the input; "
          f"the traceback is in {path}", file=sys.stderr)

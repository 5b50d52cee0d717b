"""Where pss may write: every path a writer builds from data (airplane names, case ids, study names) is
checked with :func:`inside` against the folder the user chose, so that no name can climb out of it."""

from __future__ import annotations

import os
import secrets
from pathlib import Path

from .core.errors import PssError


class UnsafePathError(PssError, ValueError):
    """A path built from data would lie outside the folder the user chose."""


def inside(root: str | os.PathLike, path: str | os.PathLike) -> Path:
    """``path`` (relative paths are taken under ``root``), after checking that it lies inside ``root``.

    Both are resolved (symbolic links and ``..`` included) before the comparison; ``root`` itself
    does not count as inside. Raises :class:`UnsafePathError` naming both otherwise."""
    root_r = Path(root).resolve()
    p = Path(path)
    p = p if p.is_absolute() else Path(root) / p
    p_r = p.resolve()
    if p_r == root_r or root_r not in p_r.parents:
        raise UnsafePathError(f"refusing to write {p}: it is not inside the output folder {root}")
    return p


def output_folder(path: str | os.PathLike, what: str = "--out") -> Path:
    """A folder to write into: it may not exist yet, but must not be an existing file."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise UnsafePathError(f"{what} {p}: exists and is not a folder")
    for parent in p.parents:
        if parent.exists() and not parent.is_dir():
            raise UnsafePathError(f"{what} {p}: {parent} is a file, not a folder")
    return p


def temp_name(path: str | os.PathLike) -> Path:
    """A temporary name beside ``path``, unique to this process and call (two runs never share one)."""
    path = Path(path)
    return path.with_name(f"{path.name}.{os.getpid()}-{secrets.token_hex(4)}.tmp")


def atomic_write(path: str | os.PathLike, writer) -> None:
    """Call ``writer(tmp)`` on a unique temporary name beside ``path``, then move it into place: a reader
    never sees a half-written file, and a failed write leaves nothing behind. The one implementation
    of this in pss: every writer of a user-visible file goes through it."""
    path = Path(path)
    tmp = temp_name(path)
    try:
        writer(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """:func:`atomic_write` of a UTF-8 text."""
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
